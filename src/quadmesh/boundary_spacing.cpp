// Mesher step 1: the boundary spacing for resampling: h, or less where the region is thinner than
// h.
#include <algorithm>
#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <cmath>

#include "quadmesh/mesher_detail.hpp"

namespace paraquad::detail {
namespace {
namespace bgi = boost::geometry::index;
using BPoint = SegmentBoxes::BPoint;
using BBox = SegmentBoxes::BBox;
using Value = SegmentBoxes::Value;
}  // namespace

RingArcs::RingArcs(const Region& region, const std::vector<std::int64_t>& next)
    : ring_of(region.points.size()), arc(region.points.size()), perimeter(region.n_rings(), 0.0) {
  for (std::int64_t r = 0; r < region.n_rings(); ++r)
    for (auto i = region.ring_start[r]; i < region.ring_start[r + 1]; ++i) {
      ring_of[i] = r;
      arc[i] = perimeter[r];
      perimeter[r] += distance(region.points[i], region.points[next[i]]);
    }
}

std::vector<double> boundary_spacing(const Region& region, const Sizing& sizing) {
  const double h = sizing.h;  // the largest size (graded: h_max)
  const auto n = region.n_points();
  const auto [values, next] = segment_boxes(region);
  const RingArcs arcs(region, next);
  const auto& ring_of = arcs.ring_of;
  const auto& arc = arcs.arc;
  const bgi::rtree<Value, bgi::rstar<16>> tree(values.begin(), values.end());
  std::vector<double> s(n, h);
  std::vector<Value> hits;
  for (std::int64_t i = 0; i < n; ++i) {
    const Point p = region.points[i];
    // The size field's h at the vertex (h itself when uniform), then the local width.
    const double h_here = sizing.at(p);
    const auto r = ring_of[i];
    const auto b = region.ring_start[r], e = region.ring_start[r + 1];
    const Point d1 = p - region.points[i == b ? e - 1 : i - 1], d2 = region.points[next[i]] - p;
    // Whether direction v leaves p into the domain (on the left of both its segments at a
    // convex vertex, of either at a reflex one).
    auto into_domain = [&](Point v) {
      const bool left1 = cross(d1, v) > 0, left2 = cross(d2, v) > 0;
      return cross(d1, d2) >= 0 ? left1 && left2 : left1 || left2;
    };
    hits.clear();
    tree.query(bgi::intersects(
                   BBox(BPoint(p.x - h_here, p.y - h_here), BPoint(p.x + h_here, p.y + h_here))),
               std::back_inserter(hits));
    double best = h_here;
    for (const auto& [box, j] : hits) {
      if (j == i || next[j] == i) continue;
      const Point a = region.points[j], c = region.points[next[j]];
      // Across the domain only (the domain is on the left of every segment): the width of
      // the water, not of an island.
      const Point dc = c - a;
      if (!(cross(dc, p - a) > 0)) continue;
      const double l2 = dot(dc, dc);
      const Point q = a + (l2 > 0 ? std::clamp(dot(p - a, dc) / l2, 0.0, 1.0) : 0.0) * dc;
      // The tests below on the squared distance first, with a margin far above rounding,
      // so that only a segment that may count pays for the exact distance (most of the
      // segments near a vertex are its own ring's, passed on the test along the ring).
      const double d2 = dot(q - p, q - p);
      if (d2 > best * best * (1 + 1e-9)) continue;
      // Along its own ring, a segment counts only when it is much farther along the ring
      // than across (a fold, a pinch, a narrow inlet), not where the ring merely goes on.
      const double along_ring = ring_of[j] == r ? std::min(arcs.along(r, arc[i], arc[j]),
                                                           arcs.along(r, arc[i], arc[next[j]]))
                                                : INFINITY;
      if (along_ring * along_ring < 9.0 * d2 * (1 - 1e-9) || !into_domain(q - p)) continue;
      const double d = point_segment_distance(p, a, c);
      if (d >= best || along_ring <= 3.0 * d) continue;
      best = d;
    }
    s[i] = std::max(best, 1e-6 * h_here);
  }
  // Graded along each ring: s grows by at most half the distance travelled.
  constexpr double kGrowth = 0.5;
  for (std::int64_t r = 0; r < region.n_rings(); ++r) {
    const auto b = region.ring_start[r], e = region.ring_start[r + 1];
    for (int pass = 0; pass < 2; ++pass) {
      for (auto i = b; i < e; ++i) {
        const auto j = next[i];
        s[j] = std::min(s[j], s[i] + kGrowth * distance(region.points[i], region.points[j]));
      }
      for (auto i = e - 1; i >= b; --i) {
        const auto j = next[i];
        s[i] = std::min(s[i], s[j] + kGrowth * distance(region.points[i], region.points[j]));
      }
    }
  }
  return s;
}

Region with_pinch_points(const Region& region, const Sizing& sizing) {
  const auto n = region.n_points();
  const auto [values, next] = segment_boxes(region);
  const bgi::rtree<Value, bgi::rstar<16>> tree(values.begin(), values.end());
  // (segment, parameter) of every foot point to insert.
  std::vector<std::pair<std::int64_t, double>> feet;
  std::vector<Value> hits;
  for (std::int64_t i = 0; i < n; ++i) {
    const Point p = region.points[i];
    const double reach = 0.25 * sizing.at(p);
    hits.clear();
    tree.query(
        bgi::intersects(BBox(BPoint(p.x - reach, p.y - reach), BPoint(p.x + reach, p.y + reach))),
        std::back_inserter(hits));
    for (const auto& [box, j] : hits) {
      if (j == i || next[j] == i) continue;
      const Point a = region.points[j], c = region.points[next[j]];
      const Point dc = c - a;
      const double l2 = dot(dc, dc);
      if (!(l2 > 0)) continue;
      const double t = dot(p - a, dc) / l2;
      const double l = std::sqrt(l2);
      if (t * l < 1e-3 * l || (1 - t) * l < 1e-3 * l) continue;
      const double d = distance(p, a + t * dc);
      // A vertex much nearer to the segment than the segment is long, far from its ends.
      if (d < reach && d < 0.1 * std::min(t, 1 - t) * l) feet.emplace_back(j, t);
    }
  }
  if (feet.empty()) return region;
  std::sort(feet.begin(), feet.end());
  Region out;
  out.source = region.source;
  out.crs = region.crs;
  out.hole_points = region.hole_points;
  out.ring_roles_from_nesting = region.ring_roles_from_nesting;
  std::size_t f = 0;
  for (std::int64_t r = 0; r < region.n_rings(); ++r) {
    out.begin_ring(region.ring_is_hole[r], region.ring_source[r]);
    for (auto i = region.ring_start[r]; i < region.ring_start[r + 1]; ++i) {
      out.add_point(region.points[i], region.segment_tag[i], region.vertex_source[i]);
      const Point a = region.points[i], dc = region.points[next[i]] - a;
      double last = 0;
      for (; f < feet.size() && feet[f].first == i; ++f) {
        const double t = feet[f].second;
        if ((t - last) * norm(dc) < 1e-3 * norm(dc)) continue;  // the same foot twice
        out.add_point(a + t * dc, region.segment_tag[i], -1);
        last = t;
      }
    }
    out.end_ring();
  }
  out.ring_parent = region.ring_parent;
  return out;
}

}  // namespace paraquad::detail
