// The prepared boundary's segment index (quadmesh/boundary_index.hpp).
#include "quadmesh/boundary_index.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace paraquad {

namespace bgi = boost::geometry::index;

namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
Kernel::Point_2 kp(Point p) { return {p.x, p.y}; }
}  // namespace

SegmentBoxes segment_boxes(const Region& region) {
  using BPoint = SegmentBoxes::BPoint;
  using BBox = SegmentBoxes::BBox;
  SegmentBoxes out;
  out.next.resize(region.points.size());
  out.values.reserve(region.points.size());
  for (std::int64_t r = 0; r < region.n_rings(); ++r)
    for (auto i = region.ring_start[r]; i < region.ring_start[r + 1]; ++i) {
      out.next[i] = region.next_in_ring(r, i);
      const Point a = region.points[i], b = region.points[out.next[i]];
      out.values.emplace_back(BBox(BPoint(std::min(a.x, b.x), std::min(a.y, b.y)),
                                   BPoint(std::max(a.x, b.x), std::max(a.y, b.y))),
                              i);
    }
  return out;
}

BoundaryIndex::BoundaryIndex(const Region& boundary) : boundary_(boundary) {
  SegmentBoxes boxes = segment_boxes(boundary);
  next_ = std::move(boxes.next);
  tree_ = decltype(tree_)(boxes.values.begin(), boxes.values.end());
}

bool BoundaryIndex::crosses(Point a, Point b, std::int64_t skip) const {
  hits_.clear();
  tree_.query(bgi::intersects(BBox(BPoint(std::min(a.x, b.x), std::min(a.y, b.y)),
                                   BPoint(std::max(a.x, b.x), std::max(a.y, b.y)))),
              std::back_inserter(hits_));
  const Kernel::Segment_2 s(kp(a), kp(b));
  for (const auto& [box, i] : hits_) {
    if (i == skip || next_[i] == skip) continue;
    if (CGAL::do_intersect(
            s, Kernel::Segment_2(kp(boundary_.points[i]), kp(boundary_.points[next_[i]]))))
      return true;
  }
  return false;
}

bool BoundaryIndex::clear_of(Point q, double d) const {
  hits_.clear();
  tree_.query(bgi::intersects(BBox(BPoint(q.x - d, q.y - d), BPoint(q.x + d, q.y + d))),
              std::back_inserter(hits_));
  for (const auto& [box, i] : hits_)
    if (point_segment_distance(q, boundary_.points[i], boundary_.points[next_[i]]) < d)
      return false;
  return true;
}

bool BoundaryIndex::segment_clear_of(Point a, Point b, double d, std::int64_t skip) const {
  hits_.clear();
  tree_.query(bgi::intersects(BBox(BPoint(std::min(a.x, b.x) - d, std::min(a.y, b.y) - d),
                                   BPoint(std::max(a.x, b.x) + d, std::max(a.y, b.y) + d))),
              std::back_inserter(hits_));
  const Kernel::Segment_2 s(kp(a), kp(b));
  for (const auto& [box, i] : hits_) {
    if (i == skip || next_[i] == skip) continue;
    const Point c = boundary_.points[i], e = boundary_.points[next_[i]];
    if (CGAL::do_intersect(s, Kernel::Segment_2(kp(c), kp(e)))) return false;
    if (std::min({point_segment_distance(a, c, e), point_segment_distance(b, c, e),
                  point_segment_distance(c, a, b), point_segment_distance(e, a, b)}) < d)
      return false;
  }
  return true;
}

}  // namespace paraquad
