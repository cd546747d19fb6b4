// paraquad — the prepared boundary's segments in an R-tree, for crossing and clearance
// queries: made and used by the mesher (quadmesh/mesher_detail.hpp) and by the subregion
// builder (pipeline/subregions_detail.hpp), which tests its separators against the same
// boundary. Needs only the Region; lives with the mesher, its first user.
#pragma once

#include <algorithm>
#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/geometry.hpp"
#include "region/region.hpp"

namespace paraquad {

/// What an R-tree of a region's segments is built from: the bounding box of every segment
/// (point i → its successor in its ring), tagged with i, in point order, and every point's
/// successor.
struct SegmentBoxes {
  using BPoint = boost::geometry::model::point<double, 2, boost::geometry::cs::cartesian>;
  using BBox = boost::geometry::model::box<BPoint>;
  using Value = std::pair<BBox, std::int64_t>;
  std::vector<Value> values;
  std::vector<std::int64_t> next;
};
SegmentBoxes segment_boxes(const Region& region);

/// The segments of a region (held by reference: it must outlive the index) in an R-tree.
/// Queries are not thread-safe (they share a buffer of hits).
class BoundaryIndex {
 public:
  explicit BoundaryIndex(const Region& boundary);
  /// True when segment (a, b) crosses or touches a boundary segment that does not have
  /// boundary point `skip` (a region point index, or -1) as an endpoint. Exact predicates.
  bool crosses(Point a, Point b, std::int64_t skip) const;
  /// True when no boundary segment comes closer to q than d.
  bool clear_of(Point q, double d) const;
  /// True when no boundary segment without boundary point `skip` (or -1) as an endpoint
  /// comes closer than d to the segment (a, b).
  bool segment_clear_of(Point a, Point b, double d, std::int64_t skip) const;

 private:
  using BPoint = SegmentBoxes::BPoint;
  using BBox = SegmentBoxes::BBox;
  using Value = SegmentBoxes::Value;  // segment from point i to its successor
  const Region& boundary_;
  std::vector<std::int64_t> next_;
  boost::geometry::index::rtree<Value, boost::geometry::index::rstar<16>> tree_;
  mutable std::vector<Value> hits_;
};

}  // namespace paraquad
