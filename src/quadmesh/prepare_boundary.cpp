// Boundary preparation (mesher step 1).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "quadmesh/mesher.hpp"
#include "region/validate.hpp"

namespace paraquad {

namespace {

/// Turning angle at point i of ring r (radians, signed: positive turns left).
double turning_angle(const Region& region, std::int64_t r, std::int64_t i) {
  const auto b = region.ring_start[r], e = region.ring_start[r + 1];
  const Point prev = region.points[i == b ? e - 1 : i - 1], p = region.points[i],
              next = region.points[region.next_in_ring(r, i)];
  const Point d1 = p - prev, d2 = next - p;
  return std::atan2(cross(d1, d2), dot(d1, d2));
}

bool ring_fits(const Region& region, std::int64_t r, double h) {
  for (auto i = region.ring_start[r]; i < region.ring_start[r + 1]; ++i) {
    const double l = distance(region.points[i], region.points[region.next_in_ring(r, i)]);
    if (l < 0.5 * h || l > 2.0 * h) return false;
  }
  return true;
}

/// Appends ring r of `in` to `out` resampled at spacing about h: the ring is cut at its
/// feature vertices (turning more than `feature` radians) and each piece is divided into
/// equal arc-length parts. Tags follow the input segment each new point falls on.
void resample_ring(const Region& in, std::int64_t r, double h, double feature, Region& out) {
  const auto b = in.ring_start[r], e = in.ring_start[r + 1], n = e - b;
  // Arc length at every point of the ring.
  std::vector<double> arc(static_cast<std::size_t>(n) + 1, 0.0);
  for (auto i = b; i < e; ++i)
    arc[i - b + 1] = arc[i - b] + distance(in.points[i], in.points[in.next_in_ring(r, i)]);
  const double perimeter = arc[n];
  // A small ring (an island much smaller than h) keeps a minimum of points: equal arc-length
  // parts, no feature (or the ring as given when it has no more points than that).
  constexpr std::int64_t kMinRingPoints = 6;
  if (perimeter < kMinRingPoints * h) {
    const auto parts = std::max<std::int64_t>(kMinRingPoints, std::llround(perimeter / h));
    out.begin_ring(in.ring_is_hole[r], in.ring_source[r]);
    if (n <= parts) {
      for (auto i = b; i < e; ++i)
        out.add_point(in.points[i], in.segment_tag[i], in.vertex_source[i]);
    } else {
      std::int64_t k = 0;
      for (std::int64_t j = 0; j < parts; ++j) {
        const double s = perimeter * static_cast<double>(j) / static_cast<double>(parts);
        while (k + 1 < n && arc[k + 1] <= s) ++k;
        const double t = (s - arc[k]) / std::max(arc[k + 1] - arc[k], 1e-300);
        const Point a = in.points[b + k], c = in.points[in.next_in_ring(r, b + k)];
        if (t == 0.0)
          out.add_point(a, in.segment_tag[b + k], in.vertex_source[b + k]);
        else
          out.add_point(a + t * (c - a), in.segment_tag[b + k], -1);
      }
    }
    out.end_ring();
    return;
  }
  // Features: vertices turning more than `feature`, but none closer than h/2 (along the
  // ring) to the feature kept before it, unless it turns very sharply (more than 120°):
  // a wiggly coastline must not keep every wiggle.
  constexpr double kSharp = 2.0 * std::numbers::pi / 3.0;
  std::vector<std::int64_t> features;
  for (auto i = b; i < e; ++i) {
    const double turn = std::abs(turning_angle(in, r, i));
    if (turn <= feature) continue;
    if (turn <= kSharp && !features.empty() && arc[i - b] - arc[features.back() - b] < 0.5 * h)
      continue;
    features.push_back(i);
  }
  // The last feature against the first (round the ring).
  while (features.size() > 1 && std::abs(turning_angle(in, r, features.back())) <= kSharp &&
         perimeter - arc[features.back() - b] + arc[features.front() - b] < 0.5 * h)
    features.pop_back();
  // A smooth closed ring (a circle) has no feature: cut it at its first point.
  if (features.empty()) features.push_back(b);
  out.begin_ring(in.ring_is_hole[r], in.ring_source[r]);
  const auto nf = static_cast<std::int64_t>(features.size());
  for (std::int64_t f = 0; f < nf; ++f) {
    const auto start = features[f];
    const auto stop = features[(f + 1) % nf];
    // The piece from `start` to `stop` along the ring (the whole ring when nf == 1).
    std::vector<std::int64_t> piece{start};
    for (auto i = in.next_in_ring(r, start);; i = in.next_in_ring(r, i)) {
      piece.push_back(i);
      if (i == stop) break;
    }
    std::vector<double> cum{0.0};
    for (std::size_t k = 1; k < piece.size(); ++k)
      cum.push_back(cum.back() + distance(in.points[piece[k - 1]], in.points[piece[k]]));
    const double length = cum.back();
    const auto parts = std::max<std::int64_t>(1, std::llround(length / h));
    out.add_point(in.points[start], in.segment_tag[start], in.vertex_source[start]);
    std::size_t k = 1;
    for (std::int64_t j = 1; j < parts; ++j) {
      const double s = length * static_cast<double>(j) / static_cast<double>(parts);
      while (k + 1 < cum.size() && cum[k] < s) ++k;
      const double t = (s - cum[k - 1]) / std::max(cum[k] - cum[k - 1], 1e-300);
      const Point a = in.points[piece[k - 1]], c = in.points[piece[k]];
      out.add_point(a + t * (c - a), in.segment_tag[piece[k - 1]], -1);
    }
  }
  out.end_ring();
  (void)n;
}

/// Appends ring r of `in` to `out` with every input vertex kept and every segment longer
/// than 1.5 h divided into equal parts of about h. It cannot make rings cross: the
/// geometry is unchanged.
void subdivide_ring(const Region& in, std::int64_t r, double h, Region& out) {
  out.begin_ring(in.ring_is_hole[r], in.ring_source[r]);
  for (auto i = in.ring_start[r]; i < in.ring_start[r + 1]; ++i) {
    const Point a = in.points[i], b = in.points[in.next_in_ring(r, i)];
    out.add_point(a, in.segment_tag[i], in.vertex_source[i]);
    const double l = distance(a, b);
    const auto parts = l > 1.5 * h ? std::llround(l / h) : 1;
    for (std::int64_t j = 1; j < parts; ++j)
      out.add_point(a + (double(j) / double(parts)) * (b - a), in.segment_tag[i], -1);
  }
  out.end_ring();
}

/// Whether the prepared rings are still simple and apart (resampling replaces pieces of a
/// ring by chords, which can cut across a narrow feature or a nearby ring).
bool still_valid(const Region& prepared) {
  Region copy = prepared;
  copy.ring_roles_from_nesting = false;
  try {
    validate_region(copy, Context{});
  } catch (const InputError&) {
    return false;
  }
  return true;
}

/// The rings of `p` with a segment that crosses or touches a segment other than its two
/// neighbours (of its own ring or another), or with fewer than 3 points (sorted, unique).
std::vector<std::int64_t> rings_in_trouble(const Region& p) {
  namespace bg = boost::geometry;
  namespace bgi = boost::geometry::index;
  using BPoint = bg::model::point<double, 2, bg::cs::cartesian>;
  using BBox = bg::model::box<BPoint>;
  using Value = std::pair<BBox, std::int64_t>;
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  std::vector<std::int64_t> ring_of(p.points.size()), next(p.points.size());
  std::vector<std::int64_t> bad;
  std::vector<Value> values;
  for (std::int64_t r = 0; r < p.n_rings(); ++r) {
    if (p.ring_size(r) < 3) bad.push_back(r);
    for (auto i = p.ring_start[r]; i < p.ring_start[r + 1]; ++i) {
      ring_of[i] = r;
      next[i] = p.next_in_ring(r, i);
      const Point a = p.points[i], b = p.points[next[i]];
      values.emplace_back(BBox(BPoint(std::min(a.x, b.x), std::min(a.y, b.y)),
                               BPoint(std::max(a.x, b.x), std::max(a.y, b.y))),
                          i);
    }
  }
  const bgi::rtree<Value, bgi::rstar<16>> tree(values.begin(), values.end());
  std::vector<Value> hits;
  auto kp = [&](std::int64_t i) { return Kernel::Point_2(p.points[i].x, p.points[i].y); };
  for (const auto& [box, i] : values) {
    if (p.points[i] == p.points[next[i]]) {
      bad.push_back(ring_of[i]);
      continue;
    }
    hits.clear();
    tree.query(bgi::intersects(box), std::back_inserter(hits));
    const Kernel::Segment_2 si(kp(i), kp(next[i]));
    for (const auto& [other, j] : hits) {
      if (j <= i) continue;
      const bool adjacent = next[i] == j || next[j] == i;
      const Kernel::Segment_2 sj(kp(j), kp(next[j]));
      if (adjacent) {
        // Neighbours share one endpoint; they must not overlap beyond it.
        const auto x = CGAL::intersection(si, sj);
        if (x && boost::get<Kernel::Point_2>(&*x) == nullptr)
          bad.push_back(ring_of[i]), bad.push_back(ring_of[j]);
        continue;
      }
      if (CGAL::do_intersect(si, sj)) bad.push_back(ring_of[i]), bad.push_back(ring_of[j]);
    }
  }
  std::sort(bad.begin(), bad.end());
  bad.erase(std::unique(bad.begin(), bad.end()), bad.end());
  return bad;
}

Region prepare(const Region& region, const MeshOptions& options, MeshStats& stats,
               const std::vector<std::uint8_t>& subdivide_only);

}  // namespace

Region prepare_boundary(const Region& region, const MeshOptions& options, MeshStats& stats) {
  // Resampling replaces pieces of a ring by chords, which can cut across a narrow feature
  // or a nearby ring: such rings (and those they cross) are kept with every input vertex
  // instead, ring by ring, until no ring crosses another.
  std::vector<std::uint8_t> subdivide(region.n_rings(), 0);
  const MeshStats before = stats;
  Region out = prepare(region, options, stats, subdivide);
  for (int round = 0; round < 16 && stats.rings_resampled > 0; ++round) {
    const auto bad = rings_in_trouble(out);
    bool changed = false;
    for (auto r : bad)
      if (out.ring_source[r].ring >= 0 && r < region.n_rings() && !subdivide[r])
        subdivide[r] = 1, changed = true;
    if (bad.empty() || !changed) break;
    stats = before;
    out = prepare(region, options, stats, subdivide);
  }
  if (stats.rings_resampled > 0 && !still_valid(out)) {
    stats = before;
    out = prepare(region, options, stats, std::vector<std::uint8_t>(region.n_rings(), 1));
  }
  return out;
}

namespace {

Region prepare(const Region& region, const MeshOptions& options, MeshStats& stats,
               const std::vector<std::uint8_t>& subdivide_only) {
  const double h = options.size > 0 ? options.size : mean_segment_length(region);
  stats.size = h;
  const double feature = options.feature_angle_deg * std::numbers::pi / 180.0;
  Region out;
  out.source = region.source;
  out.crs = region.crs;
  for (std::int64_t r = 0; r < region.n_rings(); ++r) {
    if (!options.resample && ring_fits(region, r, h)) {
      out.begin_ring(region.ring_is_hole[r], region.ring_source[r]);
      for (auto i = region.ring_start[r]; i < region.ring_start[r + 1]; ++i)
        out.add_point(region.points[i], region.segment_tag[i], region.vertex_source[i]);
      out.end_ring();
    } else {
      if (subdivide_only[r])
        subdivide_ring(region, r, h, out);
      else
        resample_ring(region, r, h, feature, out);
      ++stats.rings_resampled;
    }
    // A resampled ring keeps at least a triangle.
    if (out.ring_size(out.n_rings() - 1) < 3) {
      out.points.resize(out.ring_start[out.n_rings() - 1]);
      out.segment_tag.resize(out.points.size());
      out.vertex_source.resize(out.points.size());
      out.ring_start.pop_back();
      out.ring_is_hole.pop_back();
      out.ring_source.pop_back();
      out.begin_ring(region.ring_is_hole[r], region.ring_source[r]);
      for (auto i = region.ring_start[r]; i < region.ring_start[r + 1]; ++i)
        out.add_point(region.points[i], region.segment_tag[i], region.vertex_source[i]);
      out.end_ring();
    }
  }
  out.ring_parent = region.ring_parent;

  // Parity per connected component (an outer ring and the holes whose parent it is): a
  // quad mesh of a connected domain has an even number of boundary edges.
  const auto n = out.n_rings();
  std::vector<std::int64_t> count(n, 0);
  for (std::int64_t r = 0; r < n; ++r) {
    const auto owner = out.ring_is_hole[r] ? out.ring_parent[r] : r;
    count[owner] += out.ring_size(r);
  }
  for (std::int64_t o = 0; o < n; ++o) {
    if (out.ring_is_hole[o] || count[o] % 2 == 0) continue;
    // The longest segment of the component, split at its midpoint.
    std::int64_t best = -1, best_ring = -1;
    double best_len = -1;
    for (std::int64_t r = 0; r < n; ++r) {
      if (r != o && !(out.ring_is_hole[r] && out.ring_parent[r] == o)) continue;
      for (auto i = out.ring_start[r]; i < out.ring_start[r + 1]; ++i) {
        const double l = distance(out.points[i], out.points[out.next_in_ring(r, i)]);
        if (l > best_len) best_len = l, best = i, best_ring = r;
      }
    }
    const Point a = out.points[best], c = out.points[out.next_in_ring(best_ring, best)];
    out.points.insert(out.points.begin() + best + 1, 0.5 * (a + c));
    out.segment_tag.insert(out.segment_tag.begin() + best + 1, out.segment_tag[best]);
    out.vertex_source.insert(out.vertex_source.begin() + best + 1, -1);
    for (auto r = best_ring + 1; r <= n; ++r) ++out.ring_start[r];
    ++stats.segments_split_for_parity;
  }
  stats.n_boundary_segments = out.n_points();
  return out;
}

}  // namespace

}  // namespace paraquad
