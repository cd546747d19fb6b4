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
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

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
  // Not a structured binding: the lambdas below use `next`, which clang 14 (the fuzz
  // build's compiler) does not let a lambda capture from a binding.
  const SegmentBoxes boxes = segment_boxes(region);
  const auto& values = boxes.values;
  const auto& next = boxes.next;
  const detail::RingArcs arcs(region, next);
  const auto& ring_of = arcs.ring_of;
  const auto& arc = arcs.arc;
  const bgi::rtree<Value, bgi::rstar<16>> tree(values.begin(), values.end());
  constexpr int kSamples = 32;  // composite Simpson intervals along a segment
  // Per segment, then summed in segment order (the same figures for any thread count).
  struct Channel {
    double quads = 0.0, narrowest = INFINITY, len = 0.0;
    Point at{};
  };
  std::vector<Channel> per_segment(static_cast<std::size_t>(n));
  const auto segment_channel = [&](std::int64_t i, std::vector<Value>& hits,
                                   std::vector<std::int64_t>& facing) {
    const Point a = region.points[i], b = region.points[next[i]];
    const double len = distance(a, b);
    if (!(len > 0)) return;
    // Only what is narrower than half the size there costs more than the area term.
    const double reach = 0.5 * sizing.at(0.5 * (a + b));
    hits.clear();
    tree.query(
        bgi::intersects(BBox(BPoint(std::min(a.x, b.x) - reach, std::min(a.y, b.y) - reach),
                             BPoint(std::max(a.x, b.x) + reach, std::max(a.y, b.y) + reach))),
        std::back_inserter(hits));
    facing.clear();
    const Point ab = b - a;
    const Point mid_i = 0.5 * (a + b);
    for (const auto& [box, j] : hits) {
      if (j == i || next[j] == i || next[i] == j) continue;
      const Point c = region.points[j], d = region.points[next[j]];
      // Across the water: each segment has the domain on its left, and the other on it.
      const Point mid_j = 0.5 * (c + d);
      if (!(cross(ab, mid_j - a) > 0) || !(cross(d - c, mid_i - c) > 0)) continue;
      // No nearer than `reach` anywhere along the segment: it cannot narrow it (the two
      // segments do not cross, so their distance is that of an end to the other).
      // (Squared distances: glibc's hypot was a third of the time.)
      const double end_gap2 = std::min(point_segment_distance2(a, c, d),
                                       point_segment_distance2(b, c, d));
      const double apart2 = std::min(
          end_gap2, std::min(point_segment_distance2(c, a, b), point_segment_distance2(d, a, b)));
      if (!(apart2 < reach * reach)) continue;
      // On its own ring only far along it (a fold, an inlet), as boundary_spacing counts.
      if (ring_of[j] == ring_of[i]) {
        const double gap = std::sqrt(end_gap2);
        const double far = std::min(arcs.along(ring_of[i], arc[i], arc[j]),
                                    arcs.along(ring_of[i], arc[i], arc[next[j]]));
        if (far <= 3.0 * gap) continue;
      }
      facing.push_back(j);
    }
    if (facing.empty()) return;
    const auto width_at = [&](Point p) {
      double w2 = reach * reach;
      for (const auto j : facing)
        w2 = std::min(w2, point_segment_distance2(p, region.points[j], region.points[next[j]]));
      return std::max(std::sqrt(w2), 1e-12 * reach);
    };
    const auto cost = [&](double w) { return w < reach ? 1 / w - 1 / reach : 0.0; };
    // ∫ ds / w(s) along the segment where the width w (to the nearest facing segment) is
    // below `reach`: the boundary samples this side of the channel needs beyond h's. A
    // segment much shorter than the width at its ends and middle (a coast sampled at 150 m
    // in water kilometres wide) takes Simpson's rule on those three points: the integrand
    // varies by len / w there (the Gulf of Mexico at 20 km spent 11 s here on 32).
    Channel& c = per_segment[static_cast<std::size_t>(i)];
    c.len = len;
    const double wa = width_at(a), wm = width_at(mid_i), wb = width_at(b);
    const double w3 = std::min(wa, std::min(wm, wb));
    double integral = 0;
    if (len <= 0.05 * w3) {
      integral = len / 6.0 * (cost(wa) + 4.0 * cost(wm) + cost(wb));
      c.narrowest = w3;
      c.at = w3 == wa ? a : w3 == wm ? mid_i : b;
    } else {
      for (int k = 0; k <= kSamples; ++k) {
        const Point p = a + (static_cast<double>(k) / kSamples) * ab;
        const double w = width_at(p);
        if (w < c.narrowest) c.narrowest = w, c.at = p;
        const double weight = (k == 0 || k == kSamples) ? 1 : (k % 2 ? 4 : 2);
        integral += weight * cost(w);
      }
      integral *= len / (3.0 * kSamples);
    }
    // Both sides are counted (each from its own segments); a quad has two boundary edges
    // in a channel one quad wide: quads ≈ samples / 2 per side pair, i.e. samples / 2 here
    // summed over both sides gives samples.
    c.quads = 0.5 * integral;
  };
  const int workers = std::max(1, threads);
  tbb::task_arena arena(workers);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, n, 4096),
                      [&](const tbb::blocked_range<std::int64_t>& range) {
                        std::vector<Value> hits;
                        std::vector<std::int64_t> facing;
                        for (auto i = range.begin(); i < range.end(); ++i)
                          segment_channel(i, hits, facing);
                      });
  });
  for (const Channel& c : per_segment) {
    if (!(c.narrowest < INFINITY)) continue;
    out.channel_quads += c.quads;
    if (c.narrowest < out.narrowest_width) {
      out.narrowest_width = c.narrowest;
      out.narrowest_at = c.at;
    }
    if (c.quads > out.worst_segment_quads) {
      out.worst_segment_quads = c.quads;
      out.worst_at = c.at;
      out.worst_width = c.narrowest;
      out.worst_length = c.len;
    }
  }
  out.quads = out.area_quads + out.channel_quads;
  return out;
}

}  // namespace paraquad
