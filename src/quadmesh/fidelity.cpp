// Geometric fidelity of a mesh boundary to the input region (quadmesh/fidelity.hpp).
#include "quadmesh/fidelity.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <boost/geometry.hpp>
#include <boost/geometry/algorithms/point_on_surface.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <cmath>
#include <map>
#include <optional>
#include <unordered_map>

#include "quadmesh/boundary_index.hpp"
#include "quadmesh/quality.hpp"

namespace paraquad {
namespace {

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;
using BPoint = bg::model::d2::point_xy<double>;
using BBox = bg::model::box<BPoint>;
using BPolygon = bg::model::polygon<BPoint, false, false>;

/// The segments of a set of rings in an R-tree, for exact nearest-segment distances.
class SegmentTree {
 public:
  explicit SegmentTree(const Region& r) : region_(r) {
    std::vector<std::pair<BBox, std::int64_t>> values;
    values.reserve(r.points.size());
    next_.resize(r.points.size());
    ring_.resize(r.points.size());
    for (std::int64_t ring = 0; ring < r.n_rings(); ++ring)
      for (auto i = r.ring_start[ring]; i < r.ring_start[ring + 1]; ++i) {
        next_[i] = r.next_in_ring(ring, i);
        ring_[i] = ring;
        const Point a = r.points[i], b = r.points[next_[i]];
        values.emplace_back(BBox(BPoint(std::min(a.x, b.x), std::min(a.y, b.y)),
                                 BPoint(std::max(a.x, b.x), std::max(a.y, b.y))),
                            i);
      }
    tree_ = decltype(tree_)(values.begin(), values.end());
  }
  /// The parameter of p on ring r (s = j + t: at fraction t of the ring's j-th segment) of
  /// its nearest segment of ring r within `tolerance`, or -1 when it is not on ring r.
  double locate(Point p, std::int64_t r, double tolerance) const {
    auto& hits_ = scratch();
    hits_.clear();
    tree_.query(bgi::intersects(BBox(BPoint(p.x - tolerance, p.y - tolerance),
                                     BPoint(p.x + tolerance, p.y + tolerance))),
                std::back_inserter(hits_));
    const auto start = region_.ring_start[r], end = region_.ring_start[r + 1];
    double best = INFINITY, s = -1.0;
    std::int64_t best_i = -1;
    for (const auto& [box, i] : hits_) {
      if (i < start || i >= end) continue;
      const Point a = region_.points[i], d = region_.points[next_[i]] - a;
      const double l2 = dot(d, d);
      const double t = l2 > 0 ? std::clamp(dot(p - a, d) / l2, 0.0, 1.0) : 0.0;
      const double dist = distance(p, a + t * d);
      if (dist <= tolerance && (dist < best || (dist == best && i < best_i)))
        best = dist, best_i = i, s = static_cast<double>(i - start) + t;
    }
    const auto n = static_cast<double>(end - start);
    return s >= n ? s - n : s;
  }
  /// The exact distance from p to the nearest segment, and that segment's ring (the
  /// smallest segment index among equally near ones).
  double nearest(Point p, std::int64_t* ring = nullptr) const {
    // A first bound from the segments of the few nearest boxes, then every segment whose box
    // is within that bound (a box is never farther than its segment): exact.
    double best = INFINITY;
    std::int64_t best_i = -1;
    auto consider = [&](std::int64_t i) {
      const double d = point_segment_distance(p, region_.points[i], region_.points[next_[i]]);
      if (d < best || (d == best && i < best_i)) best = d, best_i = i;
    };
    auto& hits_ = scratch();
    hits_.clear();
    tree_.query(bgi::nearest(BPoint(p.x, p.y), 4), std::back_inserter(hits_));
    for (const auto& [box, i] : hits_) consider(i);
    if (std::isfinite(best)) {
      hits_.clear();
      tree_.query(
          bgi::intersects(BBox(BPoint(p.x - best, p.y - best), BPoint(p.x + best, p.y + best))),
          std::back_inserter(hits_));
      for (const auto& [box, i] : hits_) consider(i);
    }
    if (ring) *ring = best_i >= 0 ? ring_[best_i] : -1;
    return best;
  }

 private:
  const Region& region_;
  std::vector<std::int64_t> next_, ring_;
  bgi::rtree<std::pair<BBox, std::int64_t>, bgi::rstar<16>> tree_;
  /// The queries' hits: one buffer per thread (the queries run on every worker at once).
  static std::vector<std::pair<BBox, std::int64_t>>& scratch() {
    thread_local std::vector<std::pair<BBox, std::int64_t>> hits;
    return hits;
  }
};

/// Calls f(point) for the samples of segment a→b (FidelityOptions::sample_fraction): its
/// start and its inner piece ends.
template <class F>
void for_each_sample(Point a, Point b, double delta, F&& f) {
  const double l = distance(a, b);
  const auto m = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(l / delta)));
  f(a);
  for (std::int64_t j = 1; j < m; ++j)
    f(a + (static_cast<double>(j) / static_cast<double>(m)) * (b - a));
}

/// Per point of `r`: its ring.
std::vector<std::int64_t> ring_of_points(const Region& r) {
  std::vector<std::int64_t> ring(r.points.size());
  for (std::int64_t q = 0; q < r.n_rings(); ++q)
    std::fill(ring.begin() + r.ring_start[q], ring.begin() + r.ring_start[q + 1], q);
  return ring;
}

/// Runs f(i) for i in [0, n) on the workers (the results go into slots keyed by i, folded
/// afterwards in index order: the same figures whatever the threads).
template <class F>
void for_each_index(std::int64_t n, F&& f) {
  tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, n, 256),
                    [&](const tbb::blocked_range<std::int64_t>& range) {
                      for (auto i = range.begin(); i != range.end(); ++i) f(i);
                    });
}

}  // namespace

Region mesh_boundary_region(const QuadMesh& mesh) {
  std::vector<std::array<std::int64_t, 2>> edges = mesh.boundary_edges;
  if (edges.empty()) {
    // Edges used by one quad only, in the quad's direction (the domain on their left).
    std::map<std::pair<std::int64_t, std::int64_t>, int> count;
    for (const auto& q : mesh.quads)
      for (int c = 0; c < 4; ++c) {
        const auto a = q[c], b = q[(c + 1) % 4];
        ++count[{std::min(a, b), std::max(a, b)}];
      }
    for (const auto& q : mesh.quads)
      for (int c = 0; c < 4; ++c) {
        const auto a = q[c], b = q[(c + 1) % 4];
        if (count[{std::min(a, b), std::max(a, b)}] == 1) edges.push_back({a, b});
      }
  }
  std::unordered_map<std::int64_t, std::int64_t> succ;
  for (const auto& e : edges) succ.emplace(e[0], e[1]);
  Region out;
  out.crs = mesh.crs;
  walk_boundary_loops(edges, mesh.n_vertices(), [&](std::span<const std::int64_t> loop) {
    const auto it = succ.find(loop.back());
    if (loop.size() < 3 || it == succ.end() || it->second != loop.front()) return;
    out.begin_ring(false);
    for (const auto v : loop) out.add_point(mesh.coords[v]);
    out.end_ring();
  });
  for (std::int64_t r = 0; r < out.n_rings(); ++r)
    out.ring_is_hole[r] = ring_signed_area(out, r) < 0 ? 1 : 0;
  return out;
}

Fidelity measure_fidelity(const Region& input, const Region& boundary, const Sizing& sizing,
                          const FidelityOptions& options) {
  if (options.threads > 0) {
    tbb::task_arena arena(options.threads);
    FidelityOptions inner = options;
    inner.threads = 0;
    return arena.execute([&] { return measure_fidelity(input, boundary, sizing, inner); });
  }
  Fidelity f;
  const Box bounds = region_bounds(input);
  f.tolerance = on_boundary_tolerance(bounds, options.on_boundary_rel);
  const double delta = options.sample_fraction * sizing.h;
  f.sample_spacing = delta;
  const SegmentTree input_tree(input), mesh_tree(boundary);
  const std::int64_t nb = boundary.n_points(), ni = input.n_points();
  const std::vector<std::int64_t> boundary_ring = ring_of_points(boundary);
  const std::vector<std::int64_t> input_ring = ring_of_points(input);
  const auto boundary_next = [&](std::int64_t i) {
    return boundary.points[boundary.next_in_ring(boundary_ring[i], i)];
  };

  // Vertices, and which input ring each mesh loop follows (most of its vertices nearest).
  std::vector<double> vertex_distance(nb);
  std::vector<std::int64_t> vertex_ring(nb);
  for_each_index(nb, [&](std::int64_t i) {
    vertex_distance[i] = input_tree.nearest(boundary.points[i], &vertex_ring[i]);
  });
  std::vector<std::int64_t> loop_ring(boundary.n_rings(), -1);
  for (std::int64_t l = 0; l < boundary.n_rings(); ++l) {
    std::map<std::int64_t, std::int64_t> votes;
    for (auto i = boundary.ring_start[l]; i < boundary.ring_start[l + 1]; ++i) {
      const double d = vertex_distance[i];
      ++f.boundary_vertices;
      f.max_vertex_distance = std::max(f.max_vertex_distance, d);
      if (d > f.tolerance) ++f.boundary_vertices_off_input;
      ++votes[vertex_ring[i]];
    }
    std::int64_t best = 0;
    for (const auto& [ring, n] : votes)
      if (n > best) best = n, loop_ring[l] = ring;
  }

  // Hausdorff, both ways, per input ring: each segment's samples' largest distance to the
  // other boundary (and relative to the size there), then the maxima folded.
  struct Directed {
    double d = 0.0, dh = 0.0;
  };
  const auto sample_segment = [&](Point a, Point b, const SegmentTree& other) {
    Directed out;
    for_each_sample(a, b, delta, [&](Point p) {
      const double d = other.nearest(p);
      out.d = std::max(out.d, d);
      out.dh = std::max(out.dh, d / sizing.at(p));
    });
    return out;
  };
  std::vector<Directed> mesh_side(nb), input_side(ni);
  for_each_index(nb, [&](std::int64_t i) {
    mesh_side[i] = sample_segment(boundary.points[i], boundary_next(i), input_tree);
  });
  for_each_index(ni, [&](std::int64_t i) {
    input_side[i] = sample_segment(input.points[i],
                                   input.points[input.next_in_ring(input_ring[i], i)], mesh_tree);
  });
  std::vector<RingFidelity> per_ring(input.n_rings());
  for (std::int64_t r = 0; r < input.n_rings(); ++r) per_ring[r].ring = r;
  const auto record = [&](std::int64_t ring, const Directed& s, double& directed) {
    directed = std::max(directed, s.d);
    f.hausdorff_h = std::max(f.hausdorff_h, s.dh);
    if (ring >= 0) {
      per_ring[ring].hausdorff = std::max(per_ring[ring].hausdorff, s.d);
      per_ring[ring].hausdorff_h = std::max(per_ring[ring].hausdorff_h, s.dh);
    }
  };
  for (std::int64_t l = 0; l < boundary.n_rings(); ++l) {
    if (loop_ring[l] >= 0) ++per_ring[loop_ring[l]].loops;
    for (auto i = boundary.ring_start[l]; i < boundary.ring_start[l + 1]; ++i)
      record(loop_ring[l], mesh_side[i], f.mesh_to_input);
  }
  for (std::int64_t i = 0; i < ni; ++i) record(input_ring[i], input_side[i], f.input_to_mesh);
  f.hausdorff = std::max(f.mesh_to_input, f.input_to_mesh);
  for (std::int64_t r = 0; r < input.n_rings(); ++r) {
    if (per_ring[r].loops > 0) {
      f.rings.push_back(per_ring[r]);
      continue;
    }
    ++f.rings_dropped_count;
    if (f.rings_dropped.size() < options.max_listed)
      f.rings_dropped.push_back(
          {r, input.points[input.ring_start[r]], std::abs(ring_signed_area(input, r))});
  }

  // Areas.
  f.area_input = region_area(input);
  f.area_mesh = region_area(boundary);
  f.area_difference = f.area_mesh - f.area_input;
  f.area_relative_difference = f.area_difference / f.area_input;

  // Features: the pieces between the mesh boundary and the input ring it follows. Every
  // mesh segment whose ends lie on that ring (parameters sa, sb) and between which the ring
  // has vertices bounds one piece with that stretch of the ring: a local symmetric
  // difference, computed without a global overlay (which on a coastline with thousands of
  // islands and most vertices shared takes minutes). Each segment's piece is found on the
  // workers, then the pieces are taken in segment order.
  const double min_area = options.feature_area_rel * std::abs(f.area_input);
  std::vector<std::optional<ClosedFeature>> piece_of(nb);
  for_each_index(nb, [&](std::int64_t i) {
    const auto r = loop_ring[boundary_ring[i]];
    if (r < 0) return;
    const auto start = input.ring_start[r];
    const auto n = input.ring_size(r);
    const Point a = boundary.points[i], b = boundary_next(i);
    const double sa = input_tree.locate(a, r, f.tolerance);
    double sb = input_tree.locate(b, r, f.tolerance);
    if (sa < 0 || sb < 0) return;
    if (sb <= sa) sb += static_cast<double>(n);
    // The ring's vertices strictly between a and b.
    const auto j0 = static_cast<std::int64_t>(std::floor(sa)) + 1;
    const auto j1 = static_cast<std::int64_t>(std::ceil(sb)) - 1;
    if (j1 < j0 || j1 - j0 >= n) return;
    BPolygon piece;
    const Point o = a;  // local origin
    piece.outer().push_back(BPoint(0, 0));
    double depth = 0.0;
    for (auto j = j0; j <= j1; ++j) {
      const Point q = input.points[start + j % n];
      depth = std::max(depth, point_segment_distance(q, a, b));
      piece.outer().push_back(BPoint(q.x - o.x, q.y - o.y));
    }
    piece.outer().push_back(BPoint(b.x - o.x, b.y - o.y));
    const double signed_area = bg::area(piece);
    const double area = std::abs(signed_area);
    if (!(area > min_area) || !(depth > f.tolerance)) return;
    const double perimeter = bg::perimeter(piece);
    if (!(depth >= options.feature_depth_of_perimeter * perimeter)) return;
    ClosedFeature c;
    c.area = area, c.width = 2.0 * area / perimeter, c.depth = depth;
    // The ring runs to the right of the segment (outside the mesh): counter-clockwise.
    c.lost = signed_area > 0;
    bg::correct(piece);
    BPoint inside(0, 0);
    try {
      bg::point_on_surface(piece, inside);
    } catch (const std::exception&) {
      bg::centroid(piece, inside);
    }
    c.location = {inside.x() + o.x, inside.y() + o.y};
    piece_of[i] = c;
  });
  for (const auto& c : piece_of) {
    if (!c) continue;
    ++f.features_closed_count;
    f.features_closed_area += c->area;
    f.features_closed.push_back(*c);
  }
  std::stable_sort(f.features_closed.begin(), f.features_closed.end(),
                   [](const auto& a, const auto& b) { return a.area > b.area; });
  if (f.features_closed.size() > options.max_listed) f.features_closed.resize(options.max_listed);
  return f;
}

}  // namespace paraquad
