// Mesher step 3: the background triangulation (CGAL constrained Delaunay).
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <fmt/format.h>

#include <deque>

#include "core/error.hpp"
#include "quadmesh/mesher_detail.hpp"

namespace paraquad::detail {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
struct FaceInfo {
  int nesting = -1;         // -1: not visited
  std::int64_t index = -1;  // triangle index when inside the domain
};
using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::int64_t, Kernel>;
using Fbi = CGAL::Triangulation_face_base_with_info_2<FaceInfo, Kernel>;
using Fb = CGAL::Constrained_triangulation_face_base_2<Kernel, Fbi>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Tds, CGAL::Exact_predicates_tag>;

/// Nesting depth of every face: flood fill from the infinite face, one more level each time
/// a constrained edge is crossed. Faces of odd depth are inside the domain.
void mark_nesting(Cdt& cdt) {
  std::deque<std::pair<Cdt::Face_handle, int>> border{{cdt.infinite_face(), 0}};
  while (!border.empty()) {
    auto [start, level] = border.front();
    border.pop_front();
    if (start->info().nesting != -1) continue;
    std::deque<Cdt::Face_handle> queue{start};
    start->info().nesting = level;
    while (!queue.empty()) {
      auto f = queue.front();
      queue.pop_front();
      for (int i = 0; i < 3; ++i) {
        auto n = f->neighbor(i);
        if (n->info().nesting != -1) continue;
        if (cdt.is_constrained({f, i})) {
          border.emplace_back(n, level + 1);
        } else {
          n->info().nesting = level;
          queue.push_back(n);
        }
      }
    }
  }
}

}  // namespace

Triangulation triangulate(const Region& boundary, const std::vector<Point>& interior) {
  Triangulation out;
  out.xy = boundary.points;
  out.xy.insert(out.xy.end(), interior.begin(), interior.end());
  const auto n = static_cast<std::int64_t>(out.xy.size());

  std::vector<std::pair<Kernel::Point_2, std::int64_t>> input;
  input.reserve(n);
  for (std::int64_t i = 0; i < n; ++i)
    input.emplace_back(Kernel::Point_2(out.xy[i].x, out.xy[i].y), i);
  Cdt cdt;
  cdt.insert(input.begin(), input.end());  // spatially sorted insertion
  std::vector<Cdt::Vertex_handle> handle(n);
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v)
    handle[v->info()] = v;
  for (std::int64_t i = 0; i < n; ++i)
    if (handle[i] == Cdt::Vertex_handle())
      throw InternalError(fmt::format("triangulation: point {} ({}, {}) coincides with another", i,
                                      out.xy[i].x, out.xy[i].y));
  for (std::int64_t r = 0; r < boundary.n_rings(); ++r)
    for (auto i = boundary.ring_start[r]; i < boundary.ring_start[r + 1]; ++i)
      cdt.insert_constraint(handle[i], handle[boundary.next_in_ring(r, i)]);
  // Every prepared segment must be one edge: a point on a segment would have split it.
  for (std::int64_t r = 0; r < boundary.n_rings(); ++r)
    for (auto i = boundary.ring_start[r]; i < boundary.ring_start[r + 1]; ++i)
      if (!cdt.is_edge(handle[i], handle[boundary.next_in_ring(r, i)]))
        throw InternalError(fmt::format("triangulation: boundary segment {} was split", i));

  mark_nesting(cdt);
  std::int64_t count = 0;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
    if (f->info().nesting % 2 == 1) f->info().index = count++;
  out.tri.resize(count);
  out.nbr.resize(count);
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    const auto t = f->info().index;
    if (t < 0) continue;
    for (int i = 0; i < 3; ++i) {
      out.tri[t][i] = f->vertex(i)->info();
      // Edge (v[i], v[i+1]) is opposite vertex i+2 in CGAL's numbering.
      const auto nb = f->neighbor((i + 2) % 3);
      out.nbr[t][i] = cdt.is_constrained({f, (i + 2) % 3}) ? -1 : nb->info().index;
    }
  }
  return out;
}

}  // namespace paraquad::detail
