// Mesher step 1: boundary preparation.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <cmath>
#include <numbers>
#include <optional>

#include <fmt/format.h>

#include "core/error.hpp"
#include "quadmesh/mesher_detail.hpp"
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

/// Whether every segment of ring r lies within [h/2, 2h] of the size at its midpoint.
bool ring_fits(const Region& region, std::int64_t r, const Sizing& sizing) {
  for (auto i = region.ring_start[r]; i < region.ring_start[r + 1]; ++i) {
    const Point a = region.points[i], b = region.points[region.next_in_ring(r, i)];
    const double l = distance(a, b);
    const double h = sizing.uniform() ? sizing.h : sizing.at(0.5 * (a + b));
    if (l < 0.5 * h || l > 2.0 * h) return false;
  }
  return true;
}

/// The number of spacings along a segment of length l whose spacing goes linearly from s0
/// to s1: the integral of 1 / s.
double spacings_along(double l, double s0, double s1) {
  const double ds = s1 - s0;
  return std::abs(ds) <= 1e-9 * s0 ? l / s0 : l * std::log(s1 / s0) / ds;
}

/// Where, as a fraction of the segment, `f` spacings are reached from its start.
double fraction_at(double f, double l, double s0, double s1) {
  if (l <= 0) return 0.0;
  const double ds = s1 - s0;
  const double x = std::abs(ds) <= 1e-9 * s0 ? f * s0 : s0 * std::expm1(f * ds / l) * l / ds;
  return std::clamp(x / l, 0.0, 1.0);
}

/// A point of a resampled ring: where, its tag and source (as Region's), and its position
/// along the input ring in spacings from the ring's first point (resample_ring's phi).
struct Sample {
  Point at;
  std::int32_t tag;
  std::int64_t source;
  double phi;
};

/// The point `f` spacings along ring r of `in` from its first point (any f: taken modulo
/// the ring's total), as a new sample (no source vertex).
Sample sample_at(const Region& in, std::int64_t r, const std::vector<double>& phi,
                 const std::vector<double>& spacing, double f) {
  const auto b = in.ring_start[r], n = in.ring_size(r);
  const double total = phi[n];
  f = std::fmod(f, total);
  if (f < 0) f += total;
  const auto k = std::clamp<std::int64_t>(
      std::upper_bound(phi.begin(), phi.begin() + n, f) - phi.begin() - 1, 0, n - 1);
  const auto i = b + k, j = in.next_in_ring(r, i);
  const double t =
      fraction_at(f - phi[k], distance(in.points[i], in.points[j]), spacing[i], spacing[j]);
  return {in.points[i] + t * (in.points[j] - in.points[i]), in.segment_tag[i], -1, f};
}

/// Replaces every tip of a resampled ring sharper than 25° (interior angle, on the domain
/// side) by two points on the input ring, as far along it on either side (half the way to
/// the nearer neighbour, half a spacing at most): the two new corners are about 90° + half
/// the tip, and the chord between them cuts off at most h/2 of the tip. A quad with a
/// corner of angle θ has SJ ≤ sin θ, so a tip sharper than asin 0.2 ≈ 11.5° caps the mesh's
/// worst quad (the Gulf of Mexico at 2 km had 4, the sharpest 4.45°); tips of 15–22° were
/// still split between two quads or more there, SJ about 0.1, hence the margin. Only
/// resampled rings come here: a ring kept as given keeps its own sharp corners, they are the
/// user's.
void blunt_sharp_tips(const Region& in, std::int64_t r, const std::vector<double>& phi,
                      const std::vector<double>& spacing, std::vector<Sample>& ring) {
  const double min_angle = 25.0 * std::numbers::pi / 180.0;
  const double total = phi[in.ring_size(r)];
  auto ahead = [&](double from, double to) {  // spacings from `from` forward to `to`
    const double d = std::fmod(to - from, total);
    return d < 0 ? d + total : d;
  };
  // Twice: a tip blunted once can leave a corner still sharper than the bound beside it.
  for (int pass = 0; pass < 2 && ring.size() >= 3; ++pass) {
    std::vector<Sample> next;
    next.reserve(ring.size() + 4);
    bool any = false;
    const auto m = ring.size();
    for (std::size_t i = 0; i < m; ++i) {
      const Sample& prev = ring[(i + m - 1) % m];
      const Sample& cur = ring[i];
      const Sample& succ = ring[(i + 1) % m];
      const Point u = succ.at - cur.at, w = prev.at - cur.at;
      const double angle = std::atan2(cross(u, w), dot(u, w));
      // Half a spacing at most (a spacing is at most h long): within h/2 of the input.
      const double delta =
          std::min(0.5, 0.5 * std::min(ahead(prev.phi, cur.phi), ahead(cur.phi, succ.phi)));
      if (!(angle > 0 && angle < min_angle) || !(delta > 1e-9)) {
        next.push_back(cur);
        continue;
      }
      next.push_back(sample_at(in, r, phi, spacing, cur.phi - delta));
      next.push_back(sample_at(in, r, phi, spacing, cur.phi + delta));
      any = true;
    }
    ring = std::move(next);
    if (!any) break;
  }
}

/// Appends ring r of `in` to `out` resampled at the local spacing (`spacing`, per input
/// point: about h, less where the region is thin): the ring is cut at its feature vertices
/// (turning more than `feature` radians) and each piece is divided into parts of equal
/// spacing count; tips sharper than 25° are blunted (blunt_sharp_tips). Tags follow the
/// input segment each new point falls on.
void resample_ring(const Region& in, std::int64_t r, double feature,
                   const std::vector<double>& spacing, Region& out) {
  const auto b = in.ring_start[r], e = in.ring_start[r + 1], n = e - b;
  // Spacings counted from the ring's first point.
  std::vector<double> phi(static_cast<std::size_t>(n) + 1, 0.0);
  for (auto i = b; i < e; ++i) {
    const auto j = in.next_in_ring(r, i);
    phi[i - b + 1] =
        phi[i - b] + spacings_along(distance(in.points[i], in.points[j]), spacing[i], spacing[j]);
  }
  const double total = phi[n];
  // The point `f` spacings along the ring from its first point (in [0, total)).
  auto point_at = [&](double f, std::int64_t& k, Point& at) {
    while (k + 1 < n && phi[k + 1] <= f) ++k;
    const auto i = b + k, j = in.next_in_ring(r, i);
    const double t =
        fraction_at(f - phi[k], distance(in.points[i], in.points[j]), spacing[i], spacing[j]);
    at = in.points[i] + t * (in.points[j] - in.points[i]);
    return t;
  };
  // A small ring (an island much smaller than its spacing) keeps a minimum of points, no
  // feature (or the ring as given when it has no more points than that).
  constexpr std::int64_t kMinRingPoints = 6;
  if (total < kMinRingPoints) {
    out.begin_ring(in.ring_is_hole[r], in.ring_source[r]);
    if (n <= kMinRingPoints) {
      for (auto i = b; i < e; ++i)
        out.add_point(in.points[i], in.segment_tag[i], in.vertex_source[i]);
    } else {
      std::int64_t k = 0;
      for (std::int64_t j = 0; j < kMinRingPoints; ++j) {
        Point at;
        const double t = point_at(total * static_cast<double>(j) / kMinRingPoints, k, at);
        if (t == 0.0)
          out.add_point(in.points[b + k], in.segment_tag[b + k], in.vertex_source[b + k]);
        else
          out.add_point(at, in.segment_tag[b + k], -1);
      }
    }
    out.end_ring();
    return;
  }
  // Features: vertices turning more than `feature`, but none closer than half a spacing
  // (along the ring) to the feature kept before it, unless it turns very sharply (more
  // than 120°): a wiggly coastline must not keep every wiggle.
  constexpr double kSharp = 2.0 * std::numbers::pi / 3.0;
  std::vector<std::int64_t> features;
  for (auto i = b; i < e; ++i) {
    const double turn = std::abs(turning_angle(in, r, i));
    if (turn <= feature) continue;
    if (turn <= kSharp && !features.empty() && phi[i - b] - phi[features.back() - b] < 0.5)
      continue;
    features.push_back(i);
  }
  // The last feature against the first (round the ring).
  while (features.size() > 1 && std::abs(turning_angle(in, r, features.back())) <= kSharp &&
         total - phi[features.back() - b] + phi[features.front() - b] < 0.5)
    features.pop_back();
  // A smooth closed ring (a circle) has no feature: cut it at its first point.
  if (features.empty()) features.push_back(b);
  std::vector<Sample> ring;
  const auto nf = static_cast<std::int64_t>(features.size());
  for (std::int64_t f = 0; f < nf; ++f) {
    const auto start = features[f];
    const auto stop = features[(f + 1) % nf];
    // The piece from `start` to `stop` along the ring (the whole ring when nf == 1).
    const double f0 = phi[start - b];
    double f1 = phi[stop - b];
    if (f1 <= f0) f1 += total;
    const double length = f1 - f0;
    const auto parts = std::max<std::int64_t>(1, std::llround(length));
    ring.push_back({in.points[start], in.segment_tag[start], in.vertex_source[start], f0});
    std::int64_t k = start - b;
    double lap = 0;  // total once the piece passes the ring's first point
    for (std::int64_t j = 1; j < parts; ++j) {
      double g = f0 + length * static_cast<double>(j) / static_cast<double>(parts);
      if (g >= total) {
        if (lap == 0) lap = total, k = 0;
        g -= total;
      }
      Point at;
      point_at(g, k, at);
      ring.push_back({at, in.segment_tag[b + k], -1, g});
    }
  }
  blunt_sharp_tips(in, r, phi, spacing, ring);
  out.begin_ring(in.ring_is_hole[r], in.ring_source[r]);
  for (const auto& x : ring) out.add_point(x.at, x.tag, x.source);
  out.end_ring();
}

/// Appends ring r of `in` to `out` with every input vertex kept and every segment longer
/// than `over_h` × h (the size at its midpoint) divided into equal parts of about h, and
/// every segment more than 2 local spacings long (`spacing`, per input point: below h where
/// the region is thin) divided into parts of one spacing, graded as the spacing. It cannot
/// make rings cross: the geometry is unchanged. With over_h infinite it is the ring kept as
/// given but for the second rule: the side of a channel whose other side is resampled at the
/// channel's width gets the same spacing (one 470 m segment facing 200 points 2.5 m apart
/// could not be closed, sweep seed 82).
void subdivide_ring(const Region& in, std::int64_t r, const Sizing& sizing,
                    const std::vector<double>& spacing, double over_h, Region& out) {
  out.begin_ring(in.ring_is_hole[r], in.ring_source[r]);
  for (auto i = in.ring_start[r]; i < in.ring_start[r + 1]; ++i) {
    const auto k = in.next_in_ring(r, i);
    const Point a = in.points[i], b = in.points[k];
    out.add_point(a, in.segment_tag[i], in.vertex_source[i]);
    const double l = distance(a, b);
    const double h = sizing.uniform() ? sizing.h : sizing.at(0.5 * (a + b));
    const double count = spacings_along(l, spacing[i], spacing[k]);
    if (count > 2.0) {
      const auto parts = std::llround(count);
      for (std::int64_t j = 1; j < parts; ++j) {
        const double t = fraction_at(count * double(j) / double(parts), l, spacing[i], spacing[k]);
        out.add_point(a + t * (b - a), in.segment_tag[i], -1);
      }
      continue;
    }
    const auto parts = l > over_h * h ? std::llround(l / h) : 1;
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
  namespace bgi = boost::geometry::index;
  using Value = SegmentBoxes::Value;
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  const auto [values, next] = segment_boxes(p);
  std::vector<std::int64_t> ring_of(p.points.size());
  std::vector<std::int64_t> bad;
  for (std::int64_t r = 0; r < p.n_rings(); ++r) {
    if (p.ring_size(r) < 3) bad.push_back(r);
    for (auto i = p.ring_start[r]; i < p.ring_start[r + 1]; ++i) ring_of[i] = r;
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

Region prepare(const Region& region, const Sizing& sizing, const MeshOptions& options,
               MeshStats& stats, const std::vector<std::uint8_t>& subdivide_only,
               const std::vector<double>& spacing);

}  // namespace

PreparedRegion prepare_boundary(const Region& input, const MeshOptions& options, MeshStats& stats) {
  // Resampling replaces pieces of a ring by chords, which can cut across a narrow feature
  // or a nearby ring: such rings (and those they cross) are kept with every input vertex
  // instead, ring by ring, until no ring crosses another. The spacing follows the local
  // width of the region (boundary_spacing), with the feet of pinches inserted first.
  const Sizing sizing = options.size_field
                            ? Sizing{options.size_field->h_max(), options.size_field}
                            : settle_sizing(input, options.size);
  stats.estimate = estimate_quads(input, sizing, options.estimate_threads);
  if (options.max_quads > 0 && stats.estimate.quads > options.max_quads) {
    const auto& e = stats.estimate;
    throw InputError(fmt::format(
        "{}: about {:.3g} quads needed at this size, more than --max-quads {:.3g} ({:.3g} for "
        "the area, {:.3g} for narrow places); the narrowest place is at ({:.9g}, {:.9g}), "
        "{:.3g} wide, and the channel at ({:.9g}, {:.9g}), {:.3g} wide along {:.3g}, needs "
        "about {:.3g} quads alone: widen or close it in the input, or mesh it coarser",
        input.source, e.quads, options.max_quads, e.area_quads, e.channel_quads,
        e.narrowest_at.x, e.narrowest_at.y, e.narrowest_width, e.worst_at.x, e.worst_at.y,
        e.worst_width, e.worst_length, e.worst_segment_quads));
  }
  const Region region = detail::with_pinch_points(input, sizing);
  std::vector<std::uint8_t> subdivide(region.n_rings(), 0);
  const MeshStats before = stats;
  const auto spacing = detail::boundary_spacing(region, sizing);
  Region out = prepare(region, sizing, options, stats, subdivide, spacing);
  for (int round = 0; round < 16 && stats.rings_resampled > 0; ++round) {
    const auto bad = rings_in_trouble(out);
    bool changed = false;
    for (auto r : bad)
      if (out.ring_source[r].ring >= 0 && r < region.n_rings() && !subdivide[r])
        subdivide[r] = 1, changed = true;
    if (bad.empty() || !changed) break;
    stats = before;
    out = prepare(region, sizing, options, stats, subdivide, spacing);
  }
  if (stats.rings_resampled > 0 && !still_valid(out)) {
    stats = before;
    out = prepare(region, sizing, options, stats, std::vector<std::uint8_t>(region.n_rings(), 1),
                  spacing);
  }
  return {std::move(out), sizing};
}

namespace {

Region prepare(const Region& region, const Sizing& sizing, const MeshOptions& options,
               MeshStats& stats, const std::vector<std::uint8_t>& subdivide_only,
               const std::vector<double>& spacing) {
  stats.size = sizing.h;
  const double feature = options.feature_angle_deg * std::numbers::pi / 180.0;
  Region out;
  out.source = region.source;
  out.crs = region.crs;
  for (std::int64_t r = 0; r < region.n_rings(); ++r) {
    if (!options.resample && ring_fits(region, r, sizing)) {
      subdivide_ring(region, r, sizing, spacing, INFINITY, out);
    } else {
      if (subdivide_only[r])
        subdivide_ring(region, r, sizing, spacing, 1.5, out);
      else
        resample_ring(region, r, feature, spacing, out);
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
  std::optional<detail::BoundaryIndex> input_index;
  for (std::int64_t o = 0; o < n; ++o) {
    if (out.ring_is_hole[o] || count[o] % 2 == 0) continue;
    // The longest segment of the component whose midpoint lies on the input boundary (a
    // resampled chord's midpoint would not: the mesh's boundary vertices must), split at
    // its midpoint; the longest of all when none does.
    if (!input_index) input_index.emplace(region);
    const Box bounds = region_bounds(region);
    const double on = on_boundary_tolerance(bounds);
    std::int64_t best = -1, best_ring = -1;
    double best_len = -1;
    for (const bool on_input : {true, false}) {
      for (std::int64_t r = 0; r < n; ++r) {
        if (r != o && !(out.ring_is_hole[r] && out.ring_parent[r] == o)) continue;
        for (auto i = out.ring_start[r]; i < out.ring_start[r + 1]; ++i) {
          const Point a = out.points[i], c = out.points[out.next_in_ring(r, i)];
          const double l = distance(a, c);
          if (!(l > best_len)) continue;
          if (on_input && input_index->clear_of(0.5 * (a + c), on)) continue;
          best_len = l, best = i, best_ring = r;
        }
      }
      if (best >= 0) break;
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
