// The METIS baseline's triangulation: CGAL's Delaunay mesher (Ruppert–Shewchuk refinement
// of the constrained Delaunay triangulation of the boundary), size bound h and the usual
// shape bound, as a user's triangle mesher would give it — not the quad mesher's aligned
// lattice, whose right triangles would hand METIS straight separators it never sees in
// practice.
#include "partition/triangle_tessellation.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <map>

#include "core/error.hpp"

namespace paraquad {
namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::int64_t, K>;
using Fb = CGAL::Delaunay_mesh_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;
using Criteria = CGAL::Delaunay_mesh_size_criteria_2<CDT>;
}  // namespace

Tessellation triangle_tessellation(const Region& region, const Sizing& sizing) {
  const double h = sizing.h;
  CDT cdt;
  for (std::int64_t r = 0; r < region.n_rings(); ++r) {
    std::vector<CDT::Vertex_handle> vs;
    for (auto i = region.ring_start[r]; i < region.ring_start[r + 1]; ++i)
      vs.push_back(cdt.insert(K::Point_2(region.points[i].x, region.points[i].y)));
    for (std::size_t j = 0; j < vs.size(); ++j)
      cdt.insert_constraint(vs[j], vs[(j + 1) % vs.size()]);
  }
  std::vector<K::Point_2> seeds;
  for (std::int64_t r = 0; r < region.n_rings(); ++r)
    if (region.ring_is_hole[r]) {
      const Point p = point_inside_hole(region, r);
      seeds.emplace_back(p.x, p.y);
    }
  // Outside points (beyond the outer rings) are excluded by CGAL's own in-domain marking
  // (faces reachable from infinity without crossing a constraint), the seeds exclude holes.
  CGAL::refine_Delaunay_mesh_2(cdt, seeds.begin(), seeds.end(), Criteria(0.125, h), false);

  Tessellation t;
  std::int64_t id = 0;
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) v->info() = -1;
  t.cell_ring_start.push_back(0);
  t.ring_start.push_back(0);
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!f->is_in_domain()) continue;
    std::array<std::int64_t, 3> tri{};
    for (int i = 0; i < 3; ++i) {
      auto v = f->vertex(i);
      if (v->info() < 0) {
        v->info() = id++;
        t.vertices.push_back({v->point().x(), v->point().y()});
        t.vertex_on_boundary.push_back(0);
      }
      tri[i] = v->info();
    }
    for (int i = 0; i < 3; ++i)
      if (cdt.is_constrained({f, i})) {
        t.vertex_on_boundary[tri[(i + 1) % 3]] = 1;
        t.vertex_on_boundary[tri[(i + 2) % 3]] = 1;
      }
    const Point a = t.vertices[tri[0]], b = t.vertices[tri[1]], c = t.vertices[tri[2]];
    t.ring_vertex.insert(t.ring_vertex.end(), tri.begin(), tri.end());
    t.ring_start.push_back(static_cast<std::int64_t>(t.ring_vertex.size()));
    t.cell_ring_start.push_back(static_cast<std::int64_t>(t.ring_start.size()) - 1);
    t.cell_site.push_back(-1);
    t.cell_area.push_back(0.5 * cross(b - a, c - a));
  }
  if (t.n_cells() == 0) throw InternalError(region.source + ": the triangulation is empty");
  build_tessellation_edges(t);
  return t;
}

}  // namespace paraquad
