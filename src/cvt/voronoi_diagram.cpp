// paraquad — the Voronoi diagram of the CVT sites, as the dual of CGAL's Delaunay
// triangulation.
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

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

  // Number the finite faces in a deterministic order: by their sorted site triple (packed
  // into one 64-bit key when the ids fit 21 bits: a plain integer sort, the serial part of
  // every energy evaluation).
  std::vector<Delaunay::Face_handle> handle;
  handle.reserve(dt.number_of_faces());
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) handle.push_back(f);
  const auto nf = static_cast<std::int64_t>(handle.size());
  auto sorted_sites = [&](std::int64_t k) {
    std::array<std::int64_t, 3> t = {handle[k]->vertex(0)->info(), handle[k]->vertex(1)->info(),
                                     handle[k]->vertex(2)->info()};
    std::sort(t.begin(), t.end());
    return t;
  };
  std::vector<std::int64_t> order(nf);
  if (d.all_sites.size() < (std::size_t{1} << 21)) {
    std::vector<std::pair<std::uint64_t, std::int64_t>> key(nf);
    tbb::parallel_for(std::int64_t{0}, nf, [&](std::int64_t k) {
      const auto t = sorted_sites(k);
      key[k] = {(static_cast<std::uint64_t>(t[0]) << 42) | (static_cast<std::uint64_t>(t[1]) << 21) |
                    static_cast<std::uint64_t>(t[2]),
                k};
    });
    std::sort(key.begin(), key.end());
    for (std::int64_t k = 0; k < nf; ++k) order[k] = key[k].second;
  } else {
    std::vector<std::pair<std::array<std::int64_t, 3>, std::int64_t>> key(nf);
    tbb::parallel_for(std::int64_t{0}, nf, [&](std::int64_t k) { key[k] = {sorted_sites(k), k}; });
    std::sort(key.begin(), key.end());
    for (std::int64_t k = 0; k < nf; ++k) order[k] = key[k].second;
  }
  d.face_center.resize(nf);
  d.face_sites.resize(nf);
  tbb::parallel_for(std::int64_t{0}, nf, [&](std::int64_t k) {
    auto f = handle[order[k]];
    f->info() = k;
    d.face_sites[k] = {f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()};
    const auto c =
        CGAL::circumcenter(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point());
    d.face_center[k] = {c.x(), c.y()};
  });

  // Each real site's cell: its incident faces counter-clockwise (degrees first, then the
  // cells filled in parallel).
  std::vector<Delaunay::Vertex_handle> vertex_of(d.n_sites);
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v)
    if (v->info() < d.n_sites) vertex_of[v->info()] = v;
  // A duplicate site is not a vertex of its own (CGAL keeps the first): empty cell.
  auto has_cell = [&](std::int64_t i) {
    return vertex_of[i] != Delaunay::Vertex_handle() && vertex_of[i]->info() == i;
  };
  d.cell_start.assign(d.n_sites + 1, 0);
  tbb::parallel_for(std::int64_t{0}, d.n_sites, [&](std::int64_t i) {
    if (has_cell(i)) d.cell_start[i + 1] = static_cast<std::int64_t>(vertex_of[i]->degree());
  });
  for (std::int64_t i = 0; i < d.n_sites; ++i) d.cell_start[i + 1] += d.cell_start[i];
  d.cell_face.resize(d.cell_start[d.n_sites]);
  d.cell_neighbor.resize(d.cell_start[d.n_sites]);
  tbb::parallel_for(std::int64_t{0}, d.n_sites, [&](std::int64_t i) {
    if (!has_cell(i)) return;
    auto v = vertex_of[i];
    const auto first = d.cell_start[i];
    auto at = first;
    auto fc = dt.incident_faces(v), done = fc;
    do {
      d.cell_face[at] = fc->info();
      // The site across the edge from this face to the next face counter-clockwise around
      // v: with the face's corners v, a, b counter-clockwise, the next face shares (v, b).
      const int iv = fc->index(v);
      d.cell_neighbor[at] = fc->vertex(Delaunay::cw(iv))->info();
      ++at;
      ++fc;
    } while (fc != done);
    // Start every cell at its smallest face id, so the cell does not depend on CGAL's
    // internal circulator start.
    auto begin = d.cell_face.begin() + first, end = d.cell_face.begin() + at;
    const auto shift = std::min_element(begin, end) - begin;
    std::rotate(begin, begin + shift, end);
    std::rotate(d.cell_neighbor.begin() + first, d.cell_neighbor.begin() + first + shift,
                d.cell_neighbor.begin() + at);
  });
  return d;
}

}  // namespace paraquad::cvt_detail
