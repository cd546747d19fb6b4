// Mesher step 3: the background triangulation (CGAL constrained Delaunay).
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Spatial_sort_traits_adapter_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/spatial_sort.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <memory>

#include "core/error.hpp"
#include "quadmesh/mesher_detail.hpp"

namespace paraquad::detail {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
// The CDT is the mesher's memory peak, so its face is kept at 56 bytes (6 handles, CGAL's
// flags and the 3 constraint flags): one int of info, no triangle index (the neighbours are
// found once the CDT is gone, see triangulate), and the info layered over the constrained
// base, not under it, which made the face 64 bytes (the base's tail padding is reused).
struct FaceInfo {
  int nesting = -1;  // -1: not visited
};
using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::int64_t, Kernel>;
using Fb =
    CGAL::Triangulation_face_base_with_info_2<FaceInfo, Kernel,
                                              CGAL::Constrained_triangulation_face_base_2<Kernel>>;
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

/// The triangles inside the domain (odd nesting depth) of `cdt`, each rotated to start at its
/// smallest vertex id and sorted by its vertex ids: an order that depends only on the
/// triangles, not on CGAL's memory layout, so that a refinement that adds a few points
/// changes the order only where it changes the triangles (the pairing and the closure break
/// ties by index). Distinct triangles have distinct triples: the order is total. The general
/// case (64-bit ids); extract_bucketed below is the compact one.
std::vector<std::array<std::int64_t, 3>> extract_sorted(const Cdt& cdt) {
  std::size_t count = 0;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
    count += f->info().nesting % 2 == 1;
  std::vector<std::array<std::int64_t, 3>> out;
  out.reserve(count);
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (f->info().nesting % 2 != 1) continue;
    std::array<std::int64_t, 3> v;
    for (int i = 0; i < 3; ++i) v[i] = f->vertex(i)->info();
    const int k = v[0] < v[1] ? (v[0] < v[2] ? 0 : 2) : (v[1] < v[2] ? 1 : 2);
    out.push_back({v[k], v[(k + 1) % 3], v[(k + 2) % 3]});
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// The same triangles, compactly, for a triangulation whose vertex ids and triangle count
/// fit 32 bits: bucketed by their smallest vertex (CSR: `first` per vertex, then the two
/// other vertices per triangle, 8 bytes each instead of 12 for a sorted triple, while the
/// CDT is still alive); take_bucketed then gives them the order of extract_sorted.
struct Bucketed {
  std::vector<std::uint32_t> first;                 // per vertex, then the total
  std::vector<std::array<std::uint32_t, 2>> other;  // (v[1], v[2]) of each triangle
};

Bucketed extract_bucketed(const Cdt& cdt, std::int64_t n_vertices) {
  Bucketed b;
  b.first.assign(static_cast<std::size_t>(n_vertices) + 1, 0);
  auto rotated = [](Cdt::Finite_faces_iterator f) {
    std::array<std::int64_t, 3> v;
    for (int i = 0; i < 3; ++i) v[i] = f->vertex(i)->info();
    const int k = v[0] < v[1] ? (v[0] < v[2] ? 0 : 2) : (v[1] < v[2] ? 1 : 2);
    return std::array<std::int64_t, 3>{v[k], v[(k + 1) % 3], v[(k + 2) % 3]};
  };
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
    if (f->info().nesting % 2 == 1) ++b.first[rotated(f)[0] + 1];
  for (std::int64_t x = 0; x < n_vertices; ++x) b.first[x + 1] += b.first[x];
  b.other.resize(b.first[n_vertices]);
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (f->info().nesting % 2 != 1) continue;
    const auto v = rotated(f);
    b.other[b.first[v[0]]++] = {static_cast<std::uint32_t>(v[1]), static_cast<std::uint32_t>(v[2])};
  }
  for (std::int64_t x = n_vertices; x > 0; --x) b.first[x] = b.first[x - 1];  // back to each first
  b.first[0] = 0;
  return b;
}

/// Sorts each bucket (the CDT is gone by then) and moves the triangles into t.tri: by
/// smallest vertex, then the other two, the order of extract_sorted.
void take_bucketed(Bucketed&& b, Triangulation& t) {
  const auto nv = static_cast<std::int64_t>(b.first.size()) - 1;
  t.tri.resize(b.other.size());
  for (std::int64_t x = 0; x < nv; ++x) {
    std::sort(b.other.begin() + b.first[x], b.other.begin() + b.first[x + 1]);
    for (auto f = b.first[x]; f < b.first[x + 1]; ++f)
      t.tri[f] = {x, static_cast<std::int64_t>(b.other[f][0]),
                  static_cast<std::int64_t>(b.other[f][1])};
  }
  release(b.first);
  release(b.other);
}

/// t.nbr from t.tri: the triangle across edge (a, b) of f is the one with edge (b, a), found
/// among the triangles around b (CSR); -1 on a boundary segment (the constrained edges: each
/// was checked to be one edge) or where there is none (the other side is outside the
/// domain). The same as asking the CDT, without keeping it alive.
void find_neighbours(Triangulation& t, const Region& boundary) {
  std::vector<std::int64_t> next(boundary.points.size());
  for (std::int64_t r = 0; r < boundary.n_rings(); ++r)
    for (auto i = boundary.ring_start[r]; i < boundary.ring_start[r + 1]; ++i)
      next[i] = boundary.next_in_ring(r, i);
  const auto nb = static_cast<std::int64_t>(next.size());
  auto constrained = [&](std::int64_t a, std::int64_t b) {
    return a < nb && b < nb && (next[a] == b || next[b] == a);
  };
  const auto n = static_cast<std::int64_t>(t.tri.size());
  const auto nv = static_cast<std::int64_t>(t.xy.size());
  t.nbr.resize(n);
  if (3 * n < static_cast<std::int64_t>(std::numeric_limits<std::uint32_t>::max())) {
    // The directed edges leaving each vertex (CSR), as (head, triangle), 8 bytes each: the
    // triangle across (a, b) is found among b's few edges, read contiguously (looking
    // through the triangles around b instead cost a cache miss per candidate).
    std::vector<std::uint32_t> start(nv + 1, 0);
    std::vector<std::array<std::uint32_t, 2>> out(static_cast<std::size_t>(n) * 3);
    for (const auto& v : t.tri)
      for (auto x : v) ++start[x + 1];
    for (std::int64_t x = 0; x < nv; ++x) start[x + 1] += start[x];
    for (std::int64_t f = 0; f < n; ++f)
      for (int i = 0; i < 3; ++i)
        out[start[t.tri[f][i]]++] = {static_cast<std::uint32_t>(t.tri[f][(i + 1) % 3]),
                                     static_cast<std::uint32_t>(f)};
    for (std::int64_t x = nv; x > 0; --x) start[x] = start[x - 1];  // back to each first
    start[0] = 0;
    for (std::int64_t f = 0; f < n; ++f)
      for (int i = 0; i < 3; ++i) {
        std::int64_t g = -1;
        const auto a = t.tri[f][i], b = t.tri[f][(i + 1) % 3];
        if (!constrained(a, b))
          for (auto j = start[b]; j < start[b + 1]; ++j)
            if (out[j][0] == a) g = out[j][1];
        t.nbr[f][i] = g;
      }
    return;
  }
  std::vector<std::int64_t> start(nv + 1, 0), around(static_cast<std::size_t>(n) * 3);
  for (const auto& v : t.tri)
    for (auto x : v) ++start[x + 1];
  for (std::int64_t x = 0; x < nv; ++x) start[x + 1] += start[x];
  for (std::int64_t f = 0; f < n; ++f)
    for (auto x : t.tri[f]) around[start[x]++] = f;
  for (std::int64_t x = nv; x > 0; --x) start[x] = start[x - 1];  // back to the first
  start[0] = 0;
  for (std::int64_t f = 0; f < n; ++f)
    for (int i = 0; i < 3; ++i) {
      std::int64_t g = -1;
      const auto a = t.tri[f][i], b = t.tri[f][(i + 1) % 3];
      if (!constrained(a, b)) {
        for (auto j = start[b]; j < start[b + 1] && g < 0; ++j) {
          const auto& w = t.tri[around[j]];
          for (int k = 0; k < 3; ++k)
            if (w[k] == b && w[(k + 1) % 3] == a) g = around[j];
        }
      }
      t.nbr[f][i] = g;
    }
}

/// Point index -> CGAL point, read in place (a readable property map for spatial_sort).
struct XyMap {
  using key_type = std::size_t;
  using value_type = Kernel::Point_2;
  using reference = Kernel::Point_2;
  using category = boost::readable_property_map_tag;
  const Point* p;
  friend Kernel::Point_2 get(const XyMap& m, std::size_t i) { return {m.p[i].x, m.p[i].y}; }
};

/// Inserts xy[0..n) into `cdt` as CGAL's range insertion with info does (Hilbert-sorted
/// indices, each point inserted with the previous one's face as hint, its index as info),
/// but reading the points in place: CGAL's own version copies points, infos and indices
/// into three growing vectors, which lived at the CDT's largest.
void insert_points(Cdt& cdt, const std::vector<Point>& xy) {
  std::vector<std::size_t> indices(xy.size());
  for (std::size_t i = 0; i < indices.size(); ++i) indices[i] = i;
  CGAL::spatial_sort(indices.begin(), indices.end(),
                     CGAL::Spatial_sort_traits_adapter_2<Kernel, XyMap>(XyMap{xy.data()}));
  Cdt::Face_handle hint;
  for (const auto i : indices) {
    const auto v = cdt.insert(Kernel::Point_2(xy[i].x, xy[i].y), hint);
    if (v != Cdt::Vertex_handle()) {
      v->info() = static_cast<std::int64_t>(i);
      hint = v->face();
    }
  }
}

}  // namespace

Triangulation triangulate(const Region& boundary, std::vector<Point> interior,
                          std::int64_t trim_heap_from) {
  Triangulation out;
  const auto n = static_cast<std::int64_t>(boundary.points.size() + interior.size());
  // Spare capacity for the closure's split points (xy moves on into the mixed and the quad
  // mesh): they then need no reallocation, which would copy every point. Capacity that is
  // never written costs no resident memory.
  out.xy.reserve(static_cast<std::size_t>(n + n / 8 + 64));
  out.xy = boundary.points;
  out.xy.insert(out.xy.end(), interior.begin(), interior.end());
  release(interior);
  // The CDT is the mesher's largest structure: nothing else that is big lives beside it
  // (the triangles are extracted compactly, the neighbours found once it is gone).
  auto cdt = std::make_unique<Cdt>();
  insert_points(*cdt, out.xy);
  {
    std::vector<Cdt::Vertex_handle> handle(n);
    for (auto v = cdt->finite_vertices_begin(); v != cdt->finite_vertices_end(); ++v)
      handle[v->info()] = v;
    for (std::int64_t i = 0; i < n; ++i)
      if (handle[i] == Cdt::Vertex_handle())
        throw InternalError(fmt::format("triangulation: point {} ({}, {}) coincides with another",
                                        i, out.xy[i].x, out.xy[i].y));
    for (std::int64_t r = 0; r < boundary.n_rings(); ++r)
      for (auto i = boundary.ring_start[r]; i < boundary.ring_start[r + 1]; ++i)
        cdt->insert_constraint(handle[i], handle[boundary.next_in_ring(r, i)]);
    // Every prepared segment must be one edge: a point on a segment would have split it.
    for (std::int64_t r = 0; r < boundary.n_rings(); ++r)
      for (auto i = boundary.ring_start[r]; i < boundary.ring_start[r + 1]; ++i)
        if (!cdt->is_edge(handle[i], handle[boundary.next_in_ring(r, i)]))
          throw InternalError(fmt::format("triangulation: boundary segment {} was split", i));
  }
  trim_heap(n, trim_heap_from);  // the sorted indices and the handles, freed beside the CDT
  mark_nesting(*cdt);
  // A CDT of n vertices has fewer than 2n triangles.
  if (2 * n < static_cast<std::int64_t>(std::numeric_limits<std::uint32_t>::max())) {
    auto bucketed = extract_bucketed(*cdt, n);
    cdt.reset();
    trim_heap(n, trim_heap_from);
    take_bucketed(std::move(bucketed), out);
  } else {
    out.tri = extract_sorted(*cdt);
    cdt.reset();
    trim_heap(n, trim_heap_from);
  }
  find_neighbours(out, boundary);
  trim_heap(n, trim_heap_from);  // the neighbour search's arrays, before the pairing's
  return out;
}

std::vector<Point> refine_points(const Region& boundary, const std::vector<Point>& points,
                                 const SizeField& size, const BoundaryIndex& index) {
  std::vector<Point> added;
  if (size.uniform()) return added;
  const double h = size.h();
  // Only the graded zone (size below h) and a margin of 2h around it are triangulated: a
  // candidate lies where the size is below h and is checked against points within 0.45 of
  // its size, and a Delaunay triangle whose circumcentre is in the zone has a circle of
  // about h at most, so beyond the margin no point changes a candidate. Every boundary
  // point and segment is kept, so the faces' nesting (inside or outside) is the full CDT's.
  // (A full CDT of the Gulf of Mexico at 2 km was the mesher's memory peak.)
  std::vector<Point> near;
  near.reserve(boundary.points.size() + points.size());  // untouched capacity is not resident
  near.insert(near.end(), boundary.points.begin(), boundary.points.end());
  for (const Point& p : points)
    if (size.below(p, 2.0 * h)) near.push_back(p);
  Cdt cdt;
  insert_points(cdt, near);
  {
    std::vector<Cdt::Vertex_handle> handle(boundary.points.size());
    for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v)
      if (v->info() < static_cast<std::int64_t>(handle.size())) handle[v->info()] = v;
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
  PointGrid all_points(bounds, 0.25 * h, static_cast<std::int64_t>(2 * near.size()));
  for (const Point& p : near) all_points.insert(p);
  release(near);
  constexpr int kMaxRounds = 200;
  std::vector<Point> round_points;
  std::vector<Cdt::Vertex_handle> deferred;
  // The faces' nesting, once: a round's points are inserted strictly inside the domain, and
  // every face an insertion makes is incident to the new vertex, inside the constrained
  // region of the face that held the point, whose nesting it takes.
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info().nesting = -1;
  mark_nesting(cdt);
  for (int round = 0; round < kMaxRounds; ++round) {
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
      const double radius = length(q, pa);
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
        ok = std::min({length(x, pa), length(x, pb), length(x, pc)}) > 0.45 * sx &&
             index.clear_of(x, 0.3 * sx);
      }
      if (!ok) continue;
      const double sx = size(x);
      // Every point within 0.45 s of x must be in `near`: x no further into the margin than
      // its inner half (then such a point is at most 1.725 h into it, of 2 h).
      if (!size.below(x, 1.5 * h)) continue;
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
    Cdt::Face_handle hint;
    for (const Point& p : round_points) {
      const Kernel::Point_2 at(p.x, p.y);
      Cdt::Locate_type type{};
      int li = 0;
      // With a hint the walk is short; a point on an edge is then placed from whichever of
      // the two faces the walk reached, and CGAL's flips after it may resolve cocircular
      // points otherwise than from the face the walk from CGAL's default start reaches: such
      // points (the circumcentre of a right triangle) are located again from there.
      auto face = cdt.locate(at, type, li, hint);
      if (type != Cdt::FACE) face = cdt.locate(at, type, li);
      const int nesting = face->info().nesting;
      const auto v = cdt.insert(at, type, face, li);
      v->info() = round + 1;
      auto f = cdt.incident_faces(v), done = f;
      do f->info().nesting = nesting;
      while (++f != done);
      hint = v->face();
    }
    added.insert(added.end(), round_points.begin(), round_points.end());
  }
  return added;
}

}  // namespace paraquad::detail
