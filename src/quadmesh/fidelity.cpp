// Geometric fidelity of a mesh boundary to the input region (quadmesh/fidelity.hpp).
#include "quadmesh/fidelity.hpp"

// Boost.Geometry's overlay (sym_difference) trips GCC's -Wmaybe-uninitialized in its own
// rescale policy.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include <algorithm>
#include <boost/geometry.hpp>
#include <boost/geometry/algorithms/point_on_surface.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <cmath>
#include <map>
#include <unordered_map>

#include "quadmesh/boundary_index.hpp"
#include "quadmesh/quality.hpp"

namespace paraquad {
namespace {

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;
using BPoint = bg::model::d2::point_xy<double>;
using BBox = bg::model::box<BPoint>;
using BRing = bg::model::ring<BPoint, false, false>;
using BPolygon = bg::model::polygon<BPoint, false, false>;
using BMulti = bg::model::multi_polygon<BPolygon>;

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
  /// The exact distance from p to the nearest segment, and that segment's ring (the
  /// smallest segment index among equally near ones).
  double nearest(Point p, std::int64_t* ring = nullptr) const {
    double best = INFINITY;
    std::int64_t best_i = -1;
    const BPoint q(p.x, p.y);
    for (auto it = tree_.qbegin(bgi::nearest(q, static_cast<unsigned>(tree_.size())));
         it != tree_.qend(); ++it) {
      if (bg::distance(q, it->first) > best) break;
      const double d =
          point_segment_distance(p, region_.points[it->second], region_.points[next_[it->second]]);
      if (d < best || (d == best && it->second < best_i)) best = d, best_i = it->second;
    }
    if (ring) *ring = best_i >= 0 ? ring_[best_i] : -1;
    return best;
  }

 private:
  const Region& region_;
  std::vector<std::int64_t> next_, ring_;
  bgi::rtree<std::pair<BBox, std::int64_t>, bgi::rstar<16>> tree_;
};

/// Calls f(point) for the samples of ring r's segments (FidelityOptions::sample_fraction):
/// each segment's start and its inner piece ends.
template <class F>
void for_each_sample(const Region& r, std::int64_t ring, double delta, F&& f) {
  for (auto i = r.ring_start[ring]; i < r.ring_start[ring + 1]; ++i) {
    const Point a = r.points[i], b = r.points[r.next_in_ring(ring, i)];
    const double l = distance(a, b);
    const auto m = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(l / delta)));
    f(a);
    for (std::int64_t j = 1; j < m; ++j)
      f(a + (static_cast<double>(j) / static_cast<double>(m)) * (b - a));
  }
}

bool ring_contains(const Region& r, std::int64_t ring, Point p) {
  bool in = false;
  for (auto i = r.ring_start[ring]; i < r.ring_start[ring + 1]; ++i) {
    const Point a = r.points[i], b = r.points[r.next_in_ring(ring, i)];
    if ((a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x)) in = !in;
  }
  return in;
}

/// Per ring, the innermost ring containing it (its first point), or -1: the region's own
/// ring_parent when set, else by containment (bounding boxes first).
std::vector<std::int64_t> parents(const Region& r) {
  if (static_cast<std::int64_t>(r.ring_parent.size()) == r.n_rings()) return r.ring_parent;
  const auto n = r.n_rings();
  std::vector<Box> box(n);
  std::vector<double> area(n);
  for (std::int64_t i = 0; i < n; ++i) {
    Box b{INFINITY, INFINITY, -INFINITY, -INFINITY};
    for (auto j = r.ring_start[i]; j < r.ring_start[i + 1]; ++j) {
      b.xmin = std::min(b.xmin, r.points[j].x), b.xmax = std::max(b.xmax, r.points[j].x);
      b.ymin = std::min(b.ymin, r.points[j].y), b.ymax = std::max(b.ymax, r.points[j].y);
    }
    box[i] = b;
    area[i] = std::abs(ring_signed_area(r, i));
  }
  std::vector<std::int64_t> out(n, -1);
  for (std::int64_t i = 0; i < n; ++i) {
    const Point p = r.points[r.ring_start[i]];
    for (std::int64_t j = 0; j < n; ++j) {
      if (j == i || !(area[j] > area[i]) || p.x < box[j].xmin || p.x > box[j].xmax ||
          p.y < box[j].ymin || p.y > box[j].ymax)
        continue;
      if (ring_contains(r, j, p) && (out[i] < 0 || area[j] < area[out[i]])) out[i] = j;
    }
  }
  return out;
}

/// The region as polygons: every counter-clockwise ring an outer ring, every clockwise
/// ring a hole of its parent. Coordinates shifted by -origin.
BMulti polygons(const Region& r, Point origin) {
  const auto parent = parents(r);
  BMulti out;
  std::vector<std::int64_t> polygon_of(r.n_rings(), -1);
  auto ring_of = [&](std::int64_t i) {
    BRing ring;
    for (auto j = r.ring_start[i]; j < r.ring_start[i + 1]; ++j)
      ring.push_back(BPoint(r.points[j].x - origin.x, r.points[j].y - origin.y));
    return ring;
  };
  for (std::int64_t i = 0; i < r.n_rings(); ++i)
    if (ring_signed_area(r, i) > 0) {
      polygon_of[i] = static_cast<std::int64_t>(out.size());
      out.emplace_back();
      out.back().outer() = ring_of(i);
    }
  for (std::int64_t i = 0; i < r.n_rings(); ++i)
    if (ring_signed_area(r, i) < 0 && parent[i] >= 0 && polygon_of[parent[i]] >= 0)
      out[polygon_of[parent[i]]].inners().push_back(ring_of(i));
  return out;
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
  Fidelity f;
  const Box bounds = region_bounds(input);
  f.tolerance = options.on_boundary_rel * std::hypot(bounds.width(), bounds.height());
  const double delta = options.sample_fraction * sizing.h;
  f.sample_spacing = delta;
  const SegmentTree input_tree(input), mesh_tree(boundary);

  // Vertices, and which input ring each mesh loop follows (most of its vertices nearest).
  std::vector<std::int64_t> loop_ring(boundary.n_rings(), -1);
  for (std::int64_t l = 0; l < boundary.n_rings(); ++l) {
    std::map<std::int64_t, std::int64_t> votes;
    for (auto i = boundary.ring_start[l]; i < boundary.ring_start[l + 1]; ++i) {
      std::int64_t ring = -1;
      const double d = input_tree.nearest(boundary.points[i], &ring);
      ++f.boundary_vertices;
      f.max_vertex_distance = std::max(f.max_vertex_distance, d);
      if (d > f.tolerance) ++f.boundary_vertices_off_input;
      ++votes[ring];
    }
    std::int64_t best = 0;
    for (const auto& [ring, n] : votes)
      if (n > best) best = n, loop_ring[l] = ring;
  }

  // Hausdorff, both ways, per input ring.
  std::vector<RingFidelity> per_ring(input.n_rings());
  for (std::int64_t r = 0; r < input.n_rings(); ++r) per_ring[r].ring = r;
  auto record = [&](std::int64_t ring, double d, Point p, double& directed) {
    directed = std::max(directed, d);
    const double dh = d / sizing.at(p);
    f.hausdorff_h = std::max(f.hausdorff_h, dh);
    if (ring >= 0) {
      per_ring[ring].hausdorff = std::max(per_ring[ring].hausdorff, d);
      per_ring[ring].hausdorff_h = std::max(per_ring[ring].hausdorff_h, dh);
    }
  };
  for (std::int64_t l = 0; l < boundary.n_rings(); ++l) {
    if (loop_ring[l] >= 0) ++per_ring[loop_ring[l]].loops;
    for_each_sample(boundary, l, delta, [&](Point p) {
      record(loop_ring[l], input_tree.nearest(p), p, f.mesh_to_input);
    });
  }
  for (std::int64_t r = 0; r < input.n_rings(); ++r)
    for_each_sample(input, r, delta,
                    [&](Point p) { record(r, mesh_tree.nearest(p), p, f.input_to_mesh); });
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

  // Features: pieces of the symmetric difference, deep for their width.
  const Point origin{0.5 * (bounds.xmin + bounds.xmax), 0.5 * (bounds.ymin + bounds.ymax)};
  try {
    const BMulti in = polygons(input, origin), mesh = polygons(boundary, origin);
    BMulti diff;
    bg::sym_difference(in, mesh, diff);
    const double min_area = options.feature_area_rel * std::abs(f.area_input);
    for (const BPolygon& piece : diff) {
      const double area = std::abs(bg::area(piece));
      if (!(area > min_area)) continue;
      double depth = 0.0;
      auto deepest = [&](const BRing& ring) {
        for (const BPoint& q : ring)
          depth = std::max(depth, mesh_tree.nearest({q.x() + origin.x, q.y() + origin.y}));
      };
      deepest(piece.outer());
      for (const auto& inner : piece.inners()) deepest(inner);
      const double perimeter = bg::perimeter(piece);
      if (!(depth >= options.feature_depth_of_perimeter * perimeter)) continue;
      const double width = 2.0 * area / perimeter;
      BPoint inside;
      bg::point_on_surface(piece, inside);
      ClosedFeature c;
      c.location = {inside.x() + origin.x, inside.y() + origin.y};
      c.area = area, c.width = width, c.depth = depth;
      c.lost = bg::within(inside, in);
      ++f.features_closed_count;
      f.features_closed_area += area;
      f.features_closed.push_back(c);
    }
  } catch (const std::exception&) {
    f.features_computed = false;
    f.features_closed.clear();
  }
  std::stable_sort(f.features_closed.begin(), f.features_closed.end(),
                   [](const auto& a, const auto& b) { return a.area > b.area; });
  if (f.features_closed.size() > options.max_listed) f.features_closed.resize(options.max_listed);
  return f;
}

}  // namespace paraquad
