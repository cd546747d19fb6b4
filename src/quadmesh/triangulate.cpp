// Mesher step 3: the background triangulation (CGAL constrained Delaunay).
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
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

/// Renumbers the triangles in an order that depends only on their vertex ids (each
/// rotated to start at its smallest vertex, then sorted), not on CGAL's memory layout: a
/// refinement that adds a few points then changes the triangles' order only where it
/// changes the triangles, so the pairing and the closure, which break ties by index,
/// decide the same way everywhere else.
void canonical_order(Triangulation& t) {
  const auto n = static_cast<std::int64_t>(t.tri.size());
  for (std::int64_t f = 0; f < n; ++f) {
    auto& v = t.tri[f];
    auto& g = t.nbr[f];
    const int k = v[0] < v[1] ? (v[0] < v[2] ? 0 : 2) : (v[1] < v[2] ? 1 : 2);
    std::rotate(v.begin(), v.begin() + k, v.end());
    std::rotate(g.begin(), g.begin() + k, g.end());
  }
  std::vector<std::int64_t> order(n), rank(n);
  for (std::int64_t f = 0; f < n; ++f) order[f] = f;
  std::sort(order.begin(), order.end(),
            [&](std::int64_t a, std::int64_t b) { return t.tri[a] < t.tri[b]; });
  for (std::int64_t i = 0; i < n; ++i) rank[order[i]] = i;
  std::vector<std::array<std::int64_t, 3>> tri(n), nbr(n);
  for (std::int64_t i = 0; i < n; ++i) {
    tri[i] = t.tri[order[i]];
    for (int j = 0; j < 3; ++j) {
      const auto g = t.nbr[order[i]][j];
      nbr[i][j] = g < 0 ? -1 : rank[g];
    }
  }
  t.tri = std::move(tri);
  t.nbr = std::move(nbr);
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
  canonical_order(out);
  return out;
}

std::vector<Point> refine_points(const Region& boundary, const std::vector<Point>& points,
                                 const SizeField& size, const BoundaryIndex& index) {
  std::vector<Point> added;
  if (size.uniform()) return added;
  const double h = size.h();
  Cdt cdt;
  {
    std::vector<Kernel::Point_2> all;
    all.reserve(boundary.points.size() + points.size());
    for (const Point& p : boundary.points) all.emplace_back(p.x, p.y);
    for (const Point& p : points) all.emplace_back(p.x, p.y);
    std::vector<std::pair<Kernel::Point_2, std::int64_t>> input;
    input.reserve(all.size());
    for (std::size_t i = 0; i < all.size(); ++i)
      input.emplace_back(all[i], static_cast<std::int64_t>(i));
    cdt.insert(input.begin(), input.end());
    std::vector<Cdt::Vertex_handle> handle(all.size());
    for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v)
      handle[v->info()] = v;
    for (std::int64_t r = 0; r < boundary.n_rings(); ++r)
      for (auto i = boundary.ring_start[r]; i < boundary.ring_start[r + 1]; ++i)
        if (handle[i] != Cdt::Vertex_handle() &&
            handle[boundary.next_in_ring(r, i)] != Cdt::Vertex_handle())
          cdt.insert_constraint(handle[i], handle[boundary.next_in_ring(r, i)]);
  }
  // From here a vertex's info is the round in which its faces are to be looked at (again):
  // 0 for every vertex, r + 1 for the points added in round r and the corners of triangles
  // whose candidate lost to a nearby one (only faces with such a corner can change).
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) v->info() = 0;
  const Box bounds = region_bounds(boundary);
  // Every point, against which a candidate is checked: a circumcircle may reach across a
  // narrow feature of the boundary, where the Delaunay property says nothing.
  PointGrid all_points(bounds, 0.25 * h,
                       static_cast<std::int64_t>(boundary.points.size() + 2 * points.size()));
  for (const Point& p : boundary.points) all_points.insert(p);
  for (const Point& p : points) all_points.insert(p);
  constexpr int kMaxRounds = 200;
  std::vector<Point> round_points;
  std::vector<Cdt::Vertex_handle> deferred;
  for (int round = 0; round < kMaxRounds; ++round) {
    for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info().nesting = -1;
    mark_nesting(cdt);
    // Candidates of this round, kept apart from each other by the local size.
    PointGrid taken(bounds, 0.25 * h, static_cast<std::int64_t>(cdt.number_of_faces() / 8 + 16));
    round_points.clear();
    deferred.clear();
    for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
      if (f->info().nesting % 2 != 1) continue;
      if (f->vertex(0)->info() != round && f->vertex(1)->info() != round &&
          f->vertex(2)->info() != round)
        continue;
      const auto &a = f->vertex(0)->point(), &b = f->vertex(1)->point(), &c = f->vertex(2)->point();
      const Point pa{a.x(), a.y()}, pb{b.x(), b.y()}, pc{c.x(), c.y()};
      const auto cc = CGAL::circumcenter(a, b, c);
      const Point q{cc.x(), cc.y()};
      const double radius = distance(q, pa);
      const double s = size(q);
      if (!(radius > 0.75 * s) || s >= h) continue;
      // The circumcentre when it lies in the domain clear of the boundary, else the centroid
      // when it is far enough from the triangle's corners.
      Point x = q;
      bool ok = std::isfinite(q.x) && std::isfinite(q.y);
      if (ok) {
        const auto located = cdt.locate(cc, f);
        ok = !cdt.is_infinite(located) && located->info().nesting % 2 == 1 &&
             index.clear_of(q, 0.35 * s);
      }
      if (!ok) {
        x = (1.0 / 3.0) * (pa + pb + pc);
        const double sx = size(x);
        ok = std::min({distance(x, pa), distance(x, pb), distance(x, pc)}) > 0.45 * sx &&
             index.clear_of(x, 0.3 * sx);
      }
      if (!ok) continue;
      const double sx = size(x);
      if (all_points.any_within(x, 0.45 * sx)) continue;
      if (taken.any_within(x, 0.5 * sx)) {
        for (int i = 0; i < 3; ++i) deferred.push_back(f->vertex(i));
        continue;
      }
      taken.insert(x);
      round_points.push_back(x);
    }
    if (round_points.empty()) break;
    for (auto v : deferred) v->info() = round + 1;
    for (const Point& p : round_points) all_points.insert(p);
    for (const Point& p : round_points) cdt.insert(Kernel::Point_2(p.x, p.y))->info() = round + 1;
    added.insert(added.end(), round_points.begin(), round_points.end());
  }
  return added;
}

}  // namespace paraquad::detail
