// paraquad — the Voronoi diagram of the CVT sites, as the dual of CGAL's Delaunay
// triangulation.
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>

#include "cvt/clipped_voronoi.hpp"

namespace paraquad::cvt_detail {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::int64_t, Kernel>;
using Fb = CGAL::Triangulation_face_base_with_info_2<std::int64_t, Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Delaunay = CGAL::Delaunay_triangulation_2<Kernel, Tds>;

}  // namespace

VoronoiDiagram voronoi_diagram(const std::vector<Point>& sites, const Box& region_box) {
  VoronoiDiagram d;
  d.n_sites = static_cast<std::int64_t>(sites.size());
  d.all_sites = sites;
  // A frame of fixed sites far outside everything bounds every real cell. It is far enough
  // that every point of the region (and every site) is nearer to some real site than to any
  // frame site, so the frame never changes a clipped cell.
  Box box = region_box;
  for (const Point& s : sites) box.add(s);
  const double cx = 0.5 * (box.xmin + box.xmax), cy = 0.5 * (box.ymin + box.ymax);
  const double r = 4.0 * std::hypot(box.width(), box.height()) + 1.0;
  for (int k = 0; k < 8; ++k) {
    const double a = k * (M_PI / 4.0);
    d.all_sites.push_back({cx + r * std::cos(a), cy + r * std::sin(a)});
  }

  std::vector<std::pair<Kernel::Point_2, std::int64_t>> input;
  input.reserve(d.all_sites.size());
  for (std::size_t i = 0; i < d.all_sites.size(); ++i)
    input.emplace_back(Kernel::Point_2(d.all_sites[i].x, d.all_sites[i].y),
                       static_cast<std::int64_t>(i));
  Delaunay dt;
  dt.insert(input.begin(), input.end());

  // Number the finite faces in a deterministic order: by their sorted site triple.
  std::vector<std::pair<std::array<std::int64_t, 3>, Delaunay::Face_handle>> faces;
  faces.reserve(dt.number_of_faces());
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) {
    std::array<std::int64_t, 3> s = {f->vertex(0)->info(), f->vertex(1)->info(),
                                     f->vertex(2)->info()};
    faces.emplace_back(s, f);
  }
  std::sort(faces.begin(), faces.end(), [](const auto& a, const auto& b) {
    auto sa = a.first, sb = b.first;
    std::sort(sa.begin(), sa.end());
    std::sort(sb.begin(), sb.end());
    return sa < sb;
  });
  d.face_center.resize(faces.size());
  d.face_sites.resize(faces.size());
  for (std::size_t k = 0; k < faces.size(); ++k) {
    auto f = faces[k].second;
    f->info() = static_cast<std::int64_t>(k);
    d.face_sites[k] = faces[k].first;
    const auto c =
        CGAL::circumcenter(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point());
    d.face_center[k] = {c.x(), c.y()};
  }

  // Each real site's cell: its incident faces counter-clockwise.
  std::vector<Delaunay::Vertex_handle> vertex_of(d.n_sites);
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v)
    if (v->info() < d.n_sites) vertex_of[v->info()] = v;
  d.cell_start.assign(d.n_sites + 1, 0);
  for (std::int64_t i = 0; i < d.n_sites; ++i) {
    auto v = vertex_of[i];
    // A duplicate site is not a vertex of its own (CGAL keeps the first): empty cell.
    if (v != Delaunay::Vertex_handle() && v->info() == i) {
      auto fc = dt.incident_faces(v), done = fc;
      std::size_t first = d.cell_face.size();
      do {
        d.cell_face.push_back(fc->info());
        // The site across the edge from this face to the next face counter-clockwise around
        // v: with the face's corners v, a, b counter-clockwise, the next face shares (v, b).
        const int iv = fc->index(v);
        d.cell_neighbor.push_back(fc->vertex(Delaunay::cw(iv))->info());
        ++fc;
      } while (fc != done);
      // Start every cell at its smallest face id, so the cell does not depend on CGAL's
      // internal circulator start.
      auto begin = d.cell_face.begin() + static_cast<std::ptrdiff_t>(first);
      auto min_it = std::min_element(begin, d.cell_face.end());
      const auto shift = min_it - begin;
      std::rotate(begin, min_it, d.cell_face.end());
      std::rotate(d.cell_neighbor.begin() + static_cast<std::ptrdiff_t>(first),
                  d.cell_neighbor.begin() + static_cast<std::ptrdiff_t>(first) + shift,
                  d.cell_neighbor.end());
    }
    d.cell_start[i + 1] = static_cast<std::int64_t>(d.cell_face.size());
  }
  return d;
}

}  // namespace paraquad::cvt_detail
