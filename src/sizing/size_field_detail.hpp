// paraquad — the size field's inner parts (size_field.cpp, gradation.cpp, feature_size.cpp,
// region_index.cpp, nearest_sites.cpp, estimated_quads.cpp): the region's segments in an R-tree for
// exact distances, a banded point-in-region locator, the gradation pass and the medial axis.
#pragma once

#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <cstdint>
#include <functional>
#include <vector>

#include "core/geometry.hpp"
#include "region/region.hpp"

namespace paraquad::sizing_detail {

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;
using BPoint = bg::model::point<double, 2, bg::cs::cartesian>;
using BSegment = bg::model::segment<BPoint>;

/// Distance from q to the segment [a, b] (a point when a == b); by sqrt, not hypot (3x faster,
/// no overflow at these scales), unlike core/geometry.hpp's point_segment_distance.
double distance_to_segment(Point q, Point a, Point b);

/// The region's boundary segments in an R-tree: exact distance from a point to the
/// boundary. Immutable after construction; queries are thread-safe.
class SegmentIndex {
 public:
  explicit SegmentIndex(const Region& region);
  /// Distance from p to the nearest boundary segment (+inf for an empty region).
  double distance(Point p) const;

 private:
  using Value = std::pair<BSegment, std::int64_t>;
  bgi::rtree<Value, bgi::rstar<16>> tree_;
};

/// Point-in-region by crossing parity: the region's segments bucketed in horizontal bands
/// (holes and islands need no special case: the rings of a validated region do not cross).
/// Immutable after construction; queries are thread-safe.
class RegionLocator {
 public:
  explicit RegionLocator(const Region& region);
  /// True when p is inside the region (on the boundary: either answer).
  bool inside(Point p) const;
  /// The x of every crossing of the boundary with the line at height y, sorted (segments
  /// counted half-open in y, so that a vertex on the line is crossed once or twice, as the
  /// parity needs).
  void crossings(double y, std::vector<double>& xs) const;

 private:
  std::int64_t band_of(double y) const;
  std::vector<Point> a_, b_;  ///< segment endpoints
  double y0_ = 0, band_h_ = 1;
  std::int64_t n_bands_ = 1;
  std::vector<std::int64_t> band_start_, band_segments_;
};

/// A background grid: nx × ny nodes, node (i, j) at origin + (i, j) · cell.
struct GridGeometry {
  Point origin;
  double cell = 1;
  std::int64_t nx = 0, ny = 0;
};

/// The distance from every node of `grid` (row-major) to the nearest of `sites` (segments
/// [a, b]; points when a == b), +inf when there are none: each node next to a site seeded
/// with it, then every node offered its neighbours' nearest sites in raster sweeps until
/// nothing changes (vector propagation, as 8SSEDT: a distance to a real site, so never
/// below the true one, and above it only in rare configurations, by a fraction of a cell).
/// Serial and deterministic.
std::vector<double> nearest_site_distance(const std::vector<std::pair<Point, Point>>& sites,
                                          const GridGeometry& grid);

/// Calls body(j) for every j in [0, n), in parallel on up to `threads` threads (oneTBB, in
/// its own arena). Each j must write only its own outputs (so results do not depend on the
/// thread count).
void parallel_rows(int threads, std::int64_t n, const std::function<void(std::int64_t)>& body);

/// Runs a() and b(), side by side when `threads` > 1 (they must not share outputs).
void both(int threads, const std::function<void()>& a, const std::function<void()>& b);

/// The gradation limit on an nx × ny grid of spacing `cell` (row-major, h[j * nx + i]):
/// h(x) = min over y of h(y) + grade · d_G(x, y), d_G the shortest path in the graph of
/// every node's 16 neighbours (the 8 around it and the 8 a knight's move away, edges of
/// their Euclidean lengths): a Dijkstra sweep, exact for that graph. Afterwards h(x) <=
/// h(y) + grade·|x - y| for every pair within the stencil, and d_G <= 1.03 |x - y| for
/// every pair. +inf values stay +inf only when nothing finite reaches them.
void limit_gradation(std::vector<double>& h, std::int64_t nx, std::int64_t ny, double cell,
                     double grade);

/// Points along the region's medial axis, for the feature-size rule: the primary finite
/// edges of the segment Voronoi diagram (Boost.Polygon) that are inside the region, sampled
/// every `spacing`, keeping the samples at which the two nearest boundary points are seen
/// at more than `min_angle_deg` (so that the bisectors of convex corners are not medial
/// axis, but those of corners sharper than 180° - min_angle_deg are, whether the corner's
/// sides are one segment each or many: no separate test of adjacent sites, which would
/// drop a sharp corner's bisector only when its sides are single segments). Deterministic.
std::vector<Point> medial_axis_samples(const Region& region, const RegionLocator& locator,
                                       double spacing, double min_angle_deg);

}  // namespace paraquad::sizing_detail
