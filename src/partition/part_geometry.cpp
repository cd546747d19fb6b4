// part_polygons: the parts' boundary edges chained into rings, split where a ring touches
// itself, classified by orientation and grouped into polygons by edge-connected piece.
//
// Chaining. Each boundary edge is directed with its part on the left. Where a vertex has
// several outgoing edges of the same part, the walk takes the first one met turning
// clockwise from the incoming edge (seen from the vertex): that is the edge bounding the
// same angular sector of the part, so the walk always keeps one wedge of the part on its
// left and the choice is a bijection between a vertex's incoming and outgoing edges.
// Splitting. A walk can still come back to a vertex (a hole touching the outer boundary, or
// any pinch of the part): every such return closes a sub-ring, cut off on the spot, so
// every ring is simple. A counter-clockwise ring is an outer boundary, a clockwise one a
// hole; every ring's edges border cells of one piece, which tells which polygon it belongs
// to without any point location (point-in-polygon is only the fallback for a piece with
// several outer rings, which a planar subdivision should not produce).
// Orientations and angular orders use CGAL's exact predicates on the input coordinates.
#include "partition/part_geometry.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "partition/figures.hpp"

namespace paraquad {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using P2 = Kernel::Point_2;

P2 to_cgal(Point p) { return {p.x, p.y}; }

/// A boundary edge of a part, directed with the part on its left.
struct HalfEdge {
  std::int64_t from, to;
  std::int64_t cell;  ///< the part's cell on the left
  std::int32_t part;
};

/// Exact sign of the direction w − v relative to v (−1, 0, +1 per coordinate order).
int side_of(double a, double b) { return (a > b) - (a < b); }

/// Whether direction a (from v to a) comes strictly before direction b counter-clockwise
/// from the reference direction r (from v to r), angles taken in [0, 2π), all exact.
class AngleFromReference {
 public:
  AngleFromReference(Point v, Point r) : v_(v), r_(r) {}
  bool before(Point a, Point b) const {
    const int ha = half(a), hb = half(b);
    if (ha != hb) return ha < hb;
    return CGAL::orientation(to_cgal(v_), to_cgal(a), to_cgal(b)) == CGAL::LEFT_TURN;
  }

 private:
  /// 0 for angles in [0, π) from r, 1 for [π, 2π).
  int half(Point a) const {
    const auto o = CGAL::orientation(to_cgal(v_), to_cgal(r_), to_cgal(a));
    if (o == CGAL::LEFT_TURN) return 0;
    if (o == CGAL::RIGHT_TURN) return 1;
    // Collinear: same direction as r (angle 0) or opposite (π). Rounded differences keep
    // their signs, so comparing coordinates is exact.
    const bool same =
        side_of(a.x, v_.x) == side_of(r_.x, v_.x) && side_of(a.y, v_.y) == side_of(r_.y, v_.y);
    return same ? 0 : 1;
  }
  Point v_, r_;
};

/// A simple ring found by the walk: its half-edges in order.
struct Loop {
  std::vector<std::int64_t> half_edges;
  bool counter_clockwise = false;
  double area = 0.0;  ///< |signed area|
};

double shoelace(const Tessellation& t, const std::int64_t* ids, std::int64_t n) {
  if (n < 3) return 0.0;
  const Point o = t.vertices[ids[0]];
  double twice = 0.0;
  for (std::int64_t i = 1; i + 1 < n; ++i)
    twice += cross(t.vertices[ids[i]] - o, t.vertices[ids[i + 1]] - o);
  return 0.5 * twice;
}

}  // namespace

// Input: tessellation with edges, valid partition. Output: the parts' polygons (see header).
PartPolygons part_polygons(const Tessellation& t, const Partition& partition) {
  const PartPieces pieces = part_pieces(t, partition);  // validates the partition
  const std::int64_t nv = t.n_vertices();

  // 1. Boundary half-edges, in edge order, and the outgoing ones per vertex (CSR).
  std::vector<HalfEdge> half;
  for (std::int64_t e = 0; e < t.n_edges(); ++e) {
    const auto [v0, v1] = t.edge_vertices[e];
    const auto [l, r] = t.edge_cells[e];
    const std::int32_t pl = l >= 0 ? partition.part[l] : -1;
    const std::int32_t pr = r >= 0 ? partition.part[r] : -1;
    if (pl == pr) continue;
    if (pl >= 0) half.push_back({v0, v1, l, pl});
    if (pr >= 0) half.push_back({v1, v0, r, pr});
  }
  const auto n_half = static_cast<std::int64_t>(half.size());
  std::vector<std::int64_t> out_start(static_cast<std::size_t>(nv) + 1, 0);
  for (const auto& h : half) ++out_start[h.from + 1];
  for (std::int64_t v = 0; v < nv; ++v) out_start[v + 1] += out_start[v];
  std::vector<std::int64_t> out(static_cast<std::size_t>(n_half));
  {
    std::vector<std::int64_t> fill(out_start.begin(), out_start.end() - 1);
    for (std::int64_t h = 0; h < n_half; ++h) out[fill[half[h].from]++] = h;
  }

  // The half-edge that follows h (see the file comment), or -1 when there is none.
  auto next_of = [&](std::int64_t h) -> std::int64_t {
    const std::int64_t v = half[h].to;
    std::int64_t best = -1;
    for (auto i = out_start[v]; i < out_start[v + 1]; ++i) {
      const std::int64_t c = out[i];
      if (half[c].part != half[h].part) continue;
      if (best < 0) {
        best = c;
        continue;
      }
      // First met turning clockwise from the incoming edge = largest counter-clockwise
      // angle from it.
      const AngleFromReference angle(t.vertices[v], t.vertices[half[h].from]);
      if (angle.before(t.vertices[half[best].to], t.vertices[half[c].to])) best = c;
    }
    return best;
  };

  // 2. Walk every half-edge once, cutting off a sub-ring whenever a vertex comes back.
  std::vector<Loop> loops;
  std::vector<std::uint8_t> walked(static_cast<std::size_t>(n_half), 0);
  std::vector<std::int64_t> position(static_cast<std::size_t>(nv), -1);  // in `stack`
  std::vector<std::int64_t> walk, stack;
  auto emit = [&](std::size_t from_index) {
    Loop loop;
    loop.half_edges.assign(stack.begin() + static_cast<std::ptrdiff_t>(from_index), stack.end());
    for (const auto h : loop.half_edges) position[half[h].from] = -1;
    stack.resize(from_index);
    loops.push_back(std::move(loop));
  };
  for (std::int64_t h0 = 0; h0 < n_half; ++h0) {
    if (walked[h0]) continue;
    walk.clear();
    for (std::int64_t h = h0;;) {
      walked[h] = 1;
      walk.push_back(h);
      h = next_of(h);
      if (h == h0) break;
      if (h < 0 || walked[h])
        throw InternalError(
            fmt::format("part {}: its boundary does not close into rings at vertex {} (edge cells "
                        "inconsistent with the cells' rings?)",
                        half[h0].part, half[walk.back()].to));
    }
    stack.clear();
    for (const auto h : walk) {
      const std::int64_t x = half[h].from;
      if (position[x] >= 0) emit(static_cast<std::size_t>(position[x]));
      position[x] = static_cast<std::int64_t>(stack.size());
      stack.push_back(h);
    }
    emit(0);
  }

  // 3. Orientation: exact, at the lowest-leftmost vertex (a convex corner of a simple ring).
  std::vector<std::int64_t> ids;
  for (auto& loop : loops) {
    ids.clear();
    for (const auto h : loop.half_edges) ids.push_back(half[h].from);
    const auto n = static_cast<std::int64_t>(ids.size());
    std::int64_t m = 0;
    for (std::int64_t i = 1; i < n; ++i) {
      const Point a = t.vertices[ids[i]], b = t.vertices[ids[m]];
      if (a.x < b.x || (a.x == b.x && a.y < b.y)) m = i;
    }
    const double signed_area = shoelace(t, ids.data(), n);
    const auto o =
        CGAL::orientation(to_cgal(t.vertices[ids[(m + n - 1) % n]]), to_cgal(t.vertices[ids[m]]),
                          to_cgal(t.vertices[ids[(m + 1) % n]]));
    loop.counter_clockwise = o == CGAL::COLLINEAR ? signed_area > 0 : o == CGAL::LEFT_TURN;
    loop.area = std::fabs(signed_area);
  }

  // 4. Group the rings by piece: its outer ring(s), then its holes.
  const std::int64_t n_pieces = pieces.n_pieces();
  std::vector<std::vector<std::int64_t>> piece_outer(static_cast<std::size_t>(n_pieces)),
      piece_holes(static_cast<std::size_t>(n_pieces));
  for (std::size_t l = 0; l < loops.size(); ++l) {
    const auto piece = pieces.cell_piece[half[loops[l].half_edges.front()].cell];
    (loops[l].counter_clockwise ? piece_outer : piece_holes)[piece].push_back(
        static_cast<std::int64_t>(l));
  }

  PartPolygons result;
  result.part_polygon_start.assign(static_cast<std::size_t>(partition.k) + 1, 0);
  result.polygon_ring_start.push_back(0);
  result.ring_start.push_back(0);
  auto add_ring = [&](std::int64_t l) {
    for (const auto h : loops[l].half_edges) result.ring_vertex.push_back(half[h].from);
    result.ring_start.push_back(static_cast<std::int64_t>(result.ring_vertex.size()));
  };
  auto close_polygon = [&](std::int32_t part) {
    result.polygon_part.push_back(part);
    result.polygon_ring_start.push_back(result.n_rings());
    ++result.part_polygon_start[part + 1];
  };
  std::vector<std::vector<std::int64_t>> part_pieces_list(static_cast<std::size_t>(partition.k));
  for (std::int64_t q = 0; q < n_pieces; ++q) part_pieces_list[pieces.piece_part[q]].push_back(q);
  std::vector<std::uint8_t> on_outer(static_cast<std::size_t>(nv), 0);
  std::vector<P2> outer_pts;
  for (std::int32_t p = 0; p < partition.k; ++p)
    for (const auto q : part_pieces_list[p]) {
      const auto& outers = piece_outer[q];
      const auto& holes = piece_holes[q];
      if (outers.empty())
        throw InternalError(fmt::format("part {}: its piece {} has no outer ring", p, q));
      if (outers.size() == 1) {
        add_ring(outers[0]);
        for (const auto l : holes) add_ring(l);
        close_polygon(p);
        continue;
      }
      // Fallback: each hole goes to the smallest outer ring of the piece that contains it,
      // tested at a hole vertex off that ring (rings do not cross, so it is strictly inside
      // or strictly outside).
      std::vector<std::int64_t> owner(holes.size(), -1);
      for (const auto o : outers) {
        outer_pts.clear();
        for (const auto h : loops[o].half_edges) {
          on_outer[half[h].from] = 1;
          outer_pts.push_back(to_cgal(t.vertices[half[h].from]));
        }
        for (std::size_t i = 0; i < holes.size(); ++i) {
          std::int64_t probe = -1;
          for (const auto h : loops[holes[i]].half_edges)
            if (!on_outer[half[h].from]) {
              probe = half[h].from;
              break;
            }
          if (probe < 0) continue;
          const auto side = CGAL::bounded_side_2(outer_pts.begin(), outer_pts.end(),
                                                 to_cgal(t.vertices[probe]), Kernel());
          if (side == CGAL::ON_BOUNDED_SIDE &&
              (owner[i] < 0 || loops[o].area < loops[owner[i]].area))
            owner[i] = o;
        }
        for (const auto h : loops[o].half_edges) on_outer[half[h].from] = 0;
      }
      for (std::size_t i = 0; i < holes.size(); ++i)
        if (owner[i] < 0)
          throw InternalError(
              fmt::format("part {}: a hole (at vertex {}) lies in none of its outer rings", p,
                          half[loops[holes[i]].half_edges[0]].from));
      for (const auto o : outers) {
        add_ring(o);
        for (std::size_t i = 0; i < holes.size(); ++i)
          if (owner[i] == o) add_ring(holes[i]);
        close_polygon(p);
      }
    }
  for (std::int32_t p = 0; p < partition.k; ++p)
    result.part_polygon_start[p + 1] += result.part_polygon_start[p];
  return result;
}

// Input: tessellation, its part polygons, a ring id. Output: the ring's signed area.
double ring_signed_area(const Tessellation& t, const PartPolygons& polygons, std::int64_t r) {
  const auto b = polygons.ring_start[r], e = polygons.ring_start[r + 1];
  return shoelace(t, polygons.ring_vertex.data() + b, e - b);
}

// Input: tessellation, its part polygons, a polygon id. Output: outer area minus holes'.
double polygon_area(const Tessellation& t, const PartPolygons& polygons, std::int64_t q) {
  double area = 0.0;
  for (auto r = polygons.polygon_ring_start[q]; r < polygons.polygon_ring_start[q + 1]; ++r)
    area += std::fabs(ring_signed_area(t, polygons, r)) *
            (r == polygons.polygon_ring_start[q] ? 1 : -1);
  return area;
}

}  // namespace paraquad
