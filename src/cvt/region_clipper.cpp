// paraquad — the region's boundary segments in an R-tree, for clipping and point location.
#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>

#include "cvt/clipped_voronoi.hpp"

namespace paraquad::cvt_detail {
namespace {
namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;
using BPoint = bg::model::point<double, 2, bg::cs::cartesian>;
using BSegment = bg::model::segment<BPoint>;
using BBox = bg::model::box<BPoint>;
using Value = std::pair<BSegment, std::int64_t>;
}  // namespace

struct RegionClipper::Index {
  bgi::rtree<Value, bgi::rstar<16>> tree;
};

RegionClipper::RegionClipper(const Region& region)
    : region_(region), bounds_(region_bounds(region)), index_(std::make_unique<Index>()) {
  std::vector<Value> values;
  values.reserve(region.points.size());
  segment_ring_.resize(region.points.size());
  for (std::int64_t r = 0; r < region.n_rings(); ++r)
    for (std::int64_t i = region.ring_start[r]; i < region.ring_start[r + 1]; ++i) {
      const Point a = region.points[i], b = region.points[region.next_in_ring(r, i)];
      values.emplace_back(BSegment(BPoint(a.x, a.y), BPoint(b.x, b.y)), i);
      segment_ring_[i] = r;
    }
  index_->tree = bgi::rtree<Value, bgi::rstar<16>>(values.begin(), values.end());  // packed
}

RegionClipper::~RegionClipper() = default;

void RegionClipper::segments_near(const Box& box, std::vector<std::int64_t>& out) const {
  out.clear();
  const BBox q(BPoint(box.xmin, box.ymin), BPoint(box.xmax, box.ymax));
  for (auto it = index_->tree.qbegin(bgi::intersects(q)); it != index_->tree.qend(); ++it)
    out.push_back(it->second);
  std::sort(out.begin(), out.end());
}

bool RegionClipper::inside(Point p) const {
  if (p.x < bounds_.xmin || p.x > bounds_.xmax || p.y < bounds_.ymin || p.y > bounds_.ymax)
    return false;
  auto it = index_->tree.qbegin(bgi::nearest(BPoint(p.x, p.y), 1));
  if (it == index_->tree.qend()) return false;
  // The region lies to the left of every segment. At the nearest point of the nearest
  // segment the side of p is that of the segment — unless the nearest point is a vertex,
  // where both segments meeting there decide: at a convex corner p must be left of both,
  // at a reflex corner left of either.
  const std::int64_t s = it->second;
  const std::int64_t r = segment_ring_[s];
  const Point a = region_.points[s], b = region_.points[region_.next_in_ring(r, s)];
  const Point ab = b - a;
  const double len2 = dot(ab, ab);
  const double t = len2 > 0 ? dot(p - a, ab) / len2 : 0.0;
  if (t > 0.0 && t < 1.0) return cross(ab, p - a) > 0.0;
  // Vertex v = a (t ≤ 0) with the previous segment, or v = b (t ≥ 1) with the next one.
  Point u, v, w;
  if (t <= 0.0) {
    const std::int64_t prev = s == region_.ring_start[r] ? region_.ring_start[r + 1] - 1 : s - 1;
    u = region_.points[prev], v = a, w = b;
  } else {
    u = a, v = b, w = region_.points[region_.next_in_ring(r, region_.next_in_ring(r, s))];
  }
  const bool left_in = cross(v - u, p - u) > 0.0;
  const bool left_out = cross(w - v, p - v) > 0.0;
  return cross(v - u, w - v) >= 0.0 ? (left_in && left_out) : (left_in || left_out);
}

}  // namespace paraquad::cvt_detail
