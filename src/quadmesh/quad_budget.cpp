// Before meshing: the quads a region will need at its sizing, and where it is narrowest.
// A channel w wide and L long between two rings (or two far-apart stretches of one ring)
// is sampled at about its width on both sides, so it needs about L / w quads along it
// however large h is; the area term ∫ h⁻² dA does not see it (a 1e-7 gap 30 long has no
// area). Both are summed, so that a region that cannot be meshed in memory is refused at
// once, naming the place, instead of refining for minutes (issue 20: near-touching
// islands).
#include <algorithm>
#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <cmath>

#include "quadmesh/mesher.hpp"
#include "quadmesh/mesher_detail.hpp"
#include "sizing/size_field.hpp"

namespace paraquad {
namespace {

namespace bgi = boost::geometry::index;
using BPoint = SegmentBoxes::BPoint;
using BBox = SegmentBoxes::BBox;
using Value = SegmentBoxes::Value;

}  // namespace

QuadEstimate estimate_quads(const Region& region, const Sizing& sizing, int threads) {
  QuadEstimate out;
  out.area_quads = estimated_quads(region, sizing, threads);
  const auto n = region.n_points();
  if (n == 0) return out;
  const auto [values, next] = segment_boxes(region);
  const detail::RingArcs arcs(region, next);
  const auto& ring_of = arcs.ring_of;
  const auto& arc = arcs.arc;
  const bgi::rtree<Value, bgi::rstar<16>> tree(values.begin(), values.end());
  constexpr int kSamples = 32;  // composite Simpson intervals along a segment
  std::vector<Value> hits;
  std::vector<std::int64_t> facing;
  for (std::int64_t i = 0; i < n; ++i) {
    const Point a = region.points[i], b = region.points[next[i]];
    const double len = distance(a, b);
    if (!(len > 0)) continue;
    // Only what is narrower than half the size there costs more than the area term.
    const double reach = 0.5 * sizing.at(0.5 * (a + b));
    hits.clear();
    tree.query(
        bgi::intersects(BBox(BPoint(std::min(a.x, b.x) - reach, std::min(a.y, b.y) - reach),
                             BPoint(std::max(a.x, b.x) + reach, std::max(a.y, b.y) + reach))),
        std::back_inserter(hits));
    facing.clear();
    const Point ab = b - a;
    for (const auto& [box, j] : hits) {
      if (j == i || next[j] == i || next[i] == j) continue;
      const Point c = region.points[j], d = region.points[next[j]];
      // Across the water: each segment has the domain on its left, and the other on it.
      const Point mid_j = 0.5 * (c + d), mid_i = 0.5 * (a + b);
      if (!(cross(ab, mid_j - a) > 0) || !(cross(d - c, mid_i - c) > 0)) continue;
      // On its own ring only far along it (a fold, an inlet), as boundary_spacing counts.
      if (ring_of[j] == ring_of[i]) {
        const double gap = std::min(detail::point_segment_distance(a, c, d),
                                    detail::point_segment_distance(b, c, d));
        const double far = std::min(arcs.along(ring_of[i], arc[i], arc[j]),
                                    arcs.along(ring_of[i], arc[i], arc[next[j]]));
        if (far <= 3.0 * gap) continue;
      }
      facing.push_back(j);
    }
    if (facing.empty()) continue;
    // ∫ ds / w(s) along the segment where the width w (to the nearest facing segment) is
    // below `reach`: the boundary samples this side of the channel needs beyond h's.
    double integral = 0, narrowest = INFINITY;
    Point at{};
    for (int k = 0; k <= kSamples; ++k) {
      const Point p = a + (static_cast<double>(k) / kSamples) * ab;
      double w = reach;
      for (const auto j : facing)
        w = std::min(w,
                     detail::point_segment_distance(p, region.points[j], region.points[next[j]]));
      w = std::max(w, 1e-12 * reach);
      if (w < narrowest) narrowest = w, at = p;
      const double weight = (k == 0 || k == kSamples) ? 1 : (k % 2 ? 4 : 2);
      integral += weight * (w < reach ? 1 / w - 1 / reach : 0.0);
    }
    integral *= len / (3.0 * kSamples);
    // Both sides are counted (each from its own segments); a quad has two boundary edges
    // in a channel one quad wide: quads ≈ samples / 2 per side pair, i.e. samples / 2 here
    // summed over both sides gives samples.
    out.channel_quads += 0.5 * integral;
    if (narrowest < out.narrowest_width) {
      out.narrowest_width = narrowest;
      out.narrowest_at = at;
    }
    if (0.5 * integral > out.worst_segment_quads) {
      out.worst_segment_quads = 0.5 * integral;
      out.worst_at = at;
      out.worst_width = narrowest;
      out.worst_length = len;
    }
  }
  out.quads = out.area_quads + out.channel_quads;
  return out;
}

}  // namespace paraquad
