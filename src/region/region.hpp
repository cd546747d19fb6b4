// paraquad — the Region: the 2D domain to mesh (SPEC §1.1).
//
// A region is a set of rings stored as one struct of arrays: ring r owns the points
// points[ring_start[r] .. ring_start[r+1]), closed implicitly (the last point joins the
// first). Segment i of the region is the edge from point i to the next point of its ring,
// and carries the boundary tag segment_tag[i] (Triangle .poly segment markers, or 1).
// After validation (region/validate.hpp) outer rings are counter-clockwise, holes
// clockwise, and no two rings cross or touch.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/geometry.hpp"

namespace paraquad {

/// Where a ring came from, for messages that name it as the user knows it.
struct RingSource {
  std::int64_t feature = -1;  ///< OGR feature id, or -1 (for .poly and built-ins)
  std::int32_t polygon = 0;   ///< polygon index within a MultiPolygon feature
  std::int32_t ring = 0;      ///< ring index within its polygon (0 = its outer ring)
};

struct Region {
  std::vector<Point> points;                ///< every ring's points, ring after ring
  std::vector<std::int32_t> segment_tag;    ///< boundary tag of the segment leaving point i
  std::vector<std::int64_t> vertex_source;  ///< vertex index in the input ring (messages)
  std::vector<std::int64_t> ring_start;     ///< n_rings + 1 offsets into points
  std::vector<std::uint8_t> ring_is_hole;   ///< 1 for a hole, 0 for an outer ring
  std::vector<RingSource> ring_source;      ///< per ring
  /// Per ring, the innermost ring that contains it (-1 for none): a hole's parent is its
  /// outer ring, an island in a lake has that lake (a hole) as parent. Set by validation.
  std::vector<std::int64_t> ring_parent;
  std::string source;  ///< the file name or builtin:NAME as given
  std::string crs;     ///< e.g. "EPSG:6372", or "" for model units
  /// True when the input did not say which rings are holes (Triangle .poly): validation
  /// then assigns roles by nesting depth (even: outer, odd: hole).
  bool ring_roles_from_nesting = false;
  std::vector<Point> hole_points;  ///< Triangle .poly hole points (cross-checked)

  std::int64_t n_rings() const { return static_cast<std::int64_t>(ring_start.size()) - 1; }
  std::int64_t n_points() const { return static_cast<std::int64_t>(points.size()); }
  std::int64_t ring_size(std::int64_t r) const { return ring_start[r + 1] - ring_start[r]; }
  /// Index of the point after point i along its ring r.
  std::int64_t next_in_ring(std::int64_t r, std::int64_t i) const {
    return i + 1 == ring_start[r + 1] ? ring_start[r] : i + 1;
  }
  /// Starts a new ring; then add its points with add_point.
  void begin_ring(bool is_hole, RingSource src = {});
  void add_point(Point p, std::int32_t tag = 1, std::int64_t source_index = -1);
  /// Closes the ring begun last (call once after its last add_point).
  void end_ring();
};

/// Signed area of ring r (shoelace, relative to the ring's first point for accuracy):
/// positive for counter-clockwise rings.
double ring_signed_area(const Region& region, std::int64_t r);

/// Area of the region: Σ signed ring areas of a validated (oriented) region.
double region_area(const Region& region);

/// Total boundary length and the mean length of a boundary segment.
double region_perimeter(const Region& region);
double mean_segment_length(const Region& region);

/// A point strictly inside hole ring `h` and outside every ring whose parent is h (a point
/// for Triangle's hole list). Requires a validated region.
Point point_inside_hole(const Region& region, std::int64_t h);

/// Bounding box of every point.
Box region_bounds(const Region& region);

}  // namespace paraquad
