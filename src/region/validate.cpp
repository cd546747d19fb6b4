#include "region/validate.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>
#include <fmt/format.h>

#include <algorithm>
#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <cmath>
#include <optional>
#include <utility>

#include "core/error.hpp"

namespace paraquad {

namespace {

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using KPoint = Kernel::Point_2;
using KSegment = Kernel::Segment_2;

KPoint kp(Point p) { return {p.x, p.y}; }

/// The first problem found, kept as the one with the smallest (ring, vertex) so that the
/// message does not depend on the order in which candidates were visited.
struct Problem {
  std::int64_t ring = -1, vertex = -1;
  std::string message;
  void offer(std::int64_t r, std::int64_t v, std::string msg) {
    if (ring < 0 || std::pair(r, v) < std::pair(ring, vertex)) {
      ring = r;
      vertex = v;
      message = std::move(msg);
    }
  }
  explicit operator bool() const { return ring >= 0; }
};

[[noreturn]] void fail(const Region& region, std::int64_t r, std::int64_t i,
                       std::string_view what) {
  throw InputError(fmt::format("{}: {}: {}: {}", region.source, ring_label(region, r),
                               vertex_label(region, i), what));
}

std::vector<std::int64_t> ring_of_points(const Region& region) {
  std::vector<std::int64_t> ring(region.points.size());
  for (std::int64_t r = 0; r < region.n_rings(); ++r)
    std::fill(ring.begin() + region.ring_start[r], ring.begin() + region.ring_start[r + 1], r);
  return ring;
}

/// Removes consecutive repeated points (also last == first) in place.
std::int64_t remove_repeated_points(Region& region) {
  std::int64_t removed = 0, out = 0;
  std::vector<std::int64_t> start{0};
  for (std::int64_t r = 0; r < region.n_rings(); ++r) {
    const auto b = region.ring_start[r], e = region.ring_start[r + 1];
    const auto ring_out = out;
    for (auto i = b; i < e; ++i) {
      if (out > ring_out && region.points[i] == region.points[out - 1]) {
        ++removed;
        region.segment_tag[out - 1] = region.segment_tag[i];  // the kept run's last segment
        continue;
      }
      region.points[out] = region.points[i];
      region.segment_tag[out] = region.segment_tag[i];
      region.vertex_source[out] = region.vertex_source[i];
      ++out;
    }
    while (out - ring_out > 1 && region.points[out - 1] == region.points[ring_out]) {
      --out;
      ++removed;
    }
    start.push_back(out);
  }
  region.points.resize(out);
  region.segment_tag.resize(out);
  region.vertex_source.resize(out);
  region.ring_start = std::move(start);
  return removed;
}

/// Coordinates beyond this magnitude are refused: the shoelace products of two of them
/// would overflow a double (fuzz_validate found 1.4e277 accepted with a NaN area).
constexpr double kMaxCoordinate = 1e150;

void check_finite(const Region& region, const std::vector<std::int64_t>& ring) {
  for (std::int64_t i = 0; i < region.n_points(); ++i) {
    const Point p = region.points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      fail(region, ring[i], i, "the coordinates are not finite numbers");
    if (std::abs(p.x) > kMaxCoordinate || std::abs(p.y) > kMaxCoordinate)
      fail(region, ring[i], i,
           fmt::format("the coordinates are too large (beyond ±{:g}, where their products "
                       "overflow)",
                       kMaxCoordinate));
  }
}

/// Segments shorter than this fraction of their coordinates' magnitude (2^-36: 2^16 ulps)
/// leave the mesher too few representable points along them (fuzz_geometry: a segment of
/// 1e-6 at an offset of 2^24, only ~270 doubles long, got a refinement point exactly on it
/// and was split by the triangulation; boundary points coincided after resampling).
constexpr double kSegmentPrecision = 0x1p-36;

double magnitude(Point a, Point b) {
  return std::max({std::abs(a.x), std::abs(a.y), std::abs(b.x), std::abs(b.y)});
}

/// What a user can do about a feature (a segment's length, a gap) of size `feature` that is
/// below the precision at its coordinates: moving the region nearer the origin helps only
/// when the region is far from it for its size (its coordinates would then be about its
/// `extent`); otherwise the feature itself must grow (`otherwise`, e.g. "remove the vertex").
std::string precision_advice(double feature, double extent, const std::string& otherwise) {
  if (feature >= kSegmentPrecision * extent)
    return fmt::format("move the region nearer the origin (it is {:.3g} across), or {}", extent,
                       otherwise);
  return otherwise;
}

void check_precision(const Region& region, const std::vector<std::int64_t>& ring, double extent) {
  for (std::int64_t r = 0; r < region.n_rings(); ++r)
    for (auto i = region.ring_start[r]; i < region.ring_start[r + 1]; ++i) {
      const Point a = region.points[i], b = region.points[region.next_in_ring(r, i)];
      const double length = std::hypot(b.x - a.x, b.y - a.y);
      if (length < kSegmentPrecision * magnitude(a, b))
        fail(region, ring[i], i,
             fmt::format("the segment from here is {:.3g} long at coordinates of {:.3g}: "
                         "below the precision meshing needs (2^-36 of the coordinates); {}",
                         length, magnitude(a, b),
                         precision_advice(length, extent, "remove the vertex")));
    }
}

void check_ring_sizes(const Region& region) {
  for (std::int64_t r = 0; r < region.n_rings(); ++r)
    if (region.ring_size(r) == 0)
      // No vertex to name: ring_start[r] is the next ring's first point, or one past the
      // last (fuzz_validate: an empty last ring read out of bounds here).
      throw InputError(
          fmt::format("{}: {}: the ring has no points", region.source, ring_label(region, r)));
    else if (region.ring_size(r) < 3)
      fail(region, r, region.ring_start[r],
           fmt::format("the ring has {} distinct points; a ring needs at least 3",
                       region.ring_size(r)));
}

/// Spikes: two consecutive segments that fold back onto each other.
void check_spikes(const Region& region, Problem& problem) {
  for (std::int64_t r = 0; r < region.n_rings(); ++r) {
    const auto b = region.ring_start[r], e = region.ring_start[r + 1];
    for (auto i = b; i < e; ++i) {
      const auto prev = i == b ? e - 1 : i - 1, next = region.next_in_ring(r, i);
      const Point p = region.points[prev], v = region.points[i], n = region.points[next];
      if (CGAL::orientation(kp(p), kp(v), kp(n)) == CGAL::COLLINEAR &&
          CGAL::angle(kp(p), kp(v), kp(n)) == CGAL::ACUTE)
        problem.offer(r, i,
                      "the ring folds back on itself here (a zero-width spike): "
                      "self-touching ring");
    }
  }
}

/// Every pair of segments whose boxes meet, tested exactly (touching counts).
void check_crossings(const Region& region, const std::vector<std::int64_t>& ring, double extent,
                     Problem& problem) {
  using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 2, std::int64_t,
                                                        CGAL::Box_intersection_d::ID_EXPLICIT>;
  std::vector<Box> boxes;
  boxes.reserve(region.points.size());
  for (std::int64_t i = 0; i < region.n_points(); ++i) {
    const Point a = region.points[i], b = region.points[region.next_in_ring(ring[i], i)];
    // Widened by the precision margin, so that segments nearer than it are tested too.
    const double m = kSegmentPrecision * magnitude(a, b);
    boxes.emplace_back(CGAL::Bbox_2(std::min(a.x, b.x) - m, std::min(a.y, b.y) - m,
                                    std::max(a.x, b.x) + m, std::max(a.y, b.y) + m),
                       i);
  }
  auto on_overlap = [&](const Box& ba, const Box& bb) {
    auto i = ba.info(), j = bb.info();
    if (i > j) std::swap(i, j);
    const auto ri = ring[i], rj = ring[j];
    const auto ni = region.next_in_ring(ri, i), nj = region.next_in_ring(rj, j);
    if (ri == rj && (ni == j || nj == i)) return;  // neighbours: checked by check_spikes
    const KSegment si(kp(region.points[i]), kp(region.points[ni]));
    const KSegment sj(kp(region.points[j]), kp(region.points[nj]));
    if (!CGAL::do_intersect(si, sj)) {
      // Apart, but nearer than the coordinates' precision allows meshing between them.
      const Point a = region.points[i], b = region.points[ni];
      const Point c = region.points[j], d = region.points[nj];
      const double gap = std::min({point_segment_distance(a, c, d), point_segment_distance(b, c, d),
                                   point_segment_distance(c, a, b), point_segment_distance(d, a, b)});
      const double scale = std::max(magnitude(a, b), magnitude(c, d));
      if (gap < kSegmentPrecision * scale)
        problem.offer(
            ri, i,
            fmt::format("the segment from here comes within {:.3g} of {} (segment from "
                        "vertex {}) at coordinates of {:.3g}: below the precision "
                        "meshing needs (2^-36 of the coordinates); {}",
                        gap, ri == rj ? std::string("its own ring") : ring_label(region, rj),
                        region.vertex_source[j], scale,
                        precision_advice(gap, extent,
                                         fmt::format("widen the gap to at least {:.3g}, "
                                                     "or join the two",
                                                     kSegmentPrecision * scale))));
      return;
    }
    // Name the vertex that touches the other segment, if one does.
    auto on = [&](const KSegment& seg, std::int64_t v) { return seg.has_on(kp(region.points[v])); };
    std::int64_t at = i, other = j;
    if (on(si, j))
      at = j, other = i;
    else if (on(si, nj))
      at = nj, other = i;
    else if (on(sj, ni))
      at = ni, other = j;
    const auto other_ring = ring[other];
    std::string what;
    if (ri == rj)
      what = fmt::format(
          "the ring intersects or touches itself (segment from vertex {} meets "
          "segment from vertex {})",
          region.vertex_source[i], region.vertex_source[j]);
    else
      what = fmt::format("it crosses or touches {} (segment from vertex {})",
                         ring_label(region, other_ring), region.vertex_source[other]);
    problem.offer(ring[at], at, what);
  };
  CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), on_overlap);
}

/// A ring whose points all lie on one line has zero area (checked before the crossing
/// tests, which would otherwise report it as a fold).
void check_collinear_rings(const Region& region) {
  for (std::int64_t r = 0; r < region.n_rings(); ++r) {
    const auto b = region.ring_start[r], e = region.ring_start[r + 1];
    bool all_collinear = true;
    for (auto i = b + 2; i < e && all_collinear; ++i)
      all_collinear = CGAL::orientation(kp(region.points[b]), kp(region.points[b + 1]),
                                        kp(region.points[i])) == CGAL::COLLINEAR;
    if (all_collinear) fail(region, r, b, "the ring has zero area (all its points are collinear)");
  }
}

/// Which rings contain a point: a ray to +x, tested exactly against the segments an
/// R-tree over all segments returns (half-open rule on y).
class RingLocator {
 public:
  RingLocator(const Region& region, const std::vector<std::int64_t>& ring)
      : region_(region), ring_(ring), crossings_(region.n_rings(), 0) {
    std::vector<Value> values;
    values.reserve(region.points.size());
    for (std::int64_t i = 0; i < region.n_points(); ++i) {
      const Point a = region.points[i], b = region.points[region.next_in_ring(ring[i], i)];
      values.emplace_back(BBox(BPoint(std::min(a.x, b.x), std::min(a.y, b.y)),
                               BPoint(std::max(a.x, b.x), std::max(a.y, b.y))),
                          i);
    }
    tree_ = Tree(values.begin(), values.end());  // packed (STR) build
    xmax_ = region_bounds(region).xmax;
  }

  /// The rings other than `skip` that contain p (p must lie on none of their segments).
  std::vector<std::int64_t> containers(Point p, std::int64_t skip = -1) {
    hits_.clear();
    tree_.query(bgi::intersects(BBox(BPoint(p.x, p.y), BPoint(xmax_, p.y))),
                std::back_inserter(hits_));
    touched_.clear();
    for (const auto& [box, i] : hits_) {
      const auto s = ring_[i];
      if (s == skip) continue;
      const Point a = region_.points[i], b = region_.points[region_.next_in_ring(s, i)];
      const bool up = a.y <= p.y && p.y < b.y, down = b.y <= p.y && p.y < a.y;
      if (!up && !down) continue;
      const auto o = CGAL::orientation(kp(a), kp(b), kp(p));
      if ((up && o == CGAL::LEFT_TURN) || (down && o == CGAL::RIGHT_TURN))
        if (crossings_[s]++ == 0) touched_.push_back(s);
    }
    std::vector<std::int64_t> out;
    for (auto s : touched_) {
      if (crossings_[s] % 2) out.push_back(s);
      crossings_[s] = 0;
    }
    return out;
  }

 private:
  using BPoint = bg::model::point<double, 2, bg::cs::cartesian>;
  using BBox = bg::model::box<BPoint>;
  using Value = std::pair<BBox, std::int64_t>;
  using Tree = bgi::rtree<Value, bgi::rstar<16>>;
  const Region& region_;
  const std::vector<std::int64_t>& ring_;
  Tree tree_;
  double xmax_ = 0;
  std::vector<std::int64_t> crossings_, touched_;
  std::vector<Value> hits_;
};

/// For every ring, the innermost ring containing it. Rings no longer cross, so one vertex
/// of a ring decides.
std::vector<std::int64_t> nesting_parents(const Region& region, RingLocator& locator) {
  const auto n = region.n_rings();
  std::vector<std::vector<std::int64_t>> containers(n);
  for (std::int64_t r = 0; r < n; ++r)
    containers[r] = locator.containers(region.points[region.ring_start[r]], r);
  std::vector<std::int64_t> parent(n, -1);
  for (std::int64_t r = 0; r < n; ++r) {
    // The innermost container is the one that has the most containers itself.
    std::size_t best_depth = 0;
    for (auto s : containers[r])
      if (parent[r] < 0 || containers[s].size() > best_depth) {
        parent[r] = s;
        best_depth = containers[s].size();
      }
  }
  return parent;
}

/// Reverses ring r's orientation, keeping its first point first (p0, p_{n-1}, ..., p1).
void reverse_ring(Region& region, std::int64_t r) {
  const auto b = region.ring_start[r], e = region.ring_start[r + 1], n = e - b;
  std::reverse(region.points.begin() + b + 1, region.points.begin() + e);
  std::reverse(region.vertex_source.begin() + b + 1, region.vertex_source.begin() + e);
  // Segment j of the reversed ring is the old segment n-1-j.
  std::vector<std::int32_t> tags(region.segment_tag.begin() + b, region.segment_tag.begin() + e);
  for (std::int64_t j = 0; j < n; ++j) region.segment_tag[b + j] = tags[n - 1 - j];
}

}  // namespace

std::vector<std::int64_t> ring_parents(const Region& region) {
  const auto ring = ring_of_points(region);
  RingLocator locator(region, ring);
  return nesting_parents(region, locator);
}

std::string ring_label(const Region& region, std::int64_t r) {
  const auto& s = region.ring_source[r];
  if (s.feature < 0) return fmt::format("ring {}", r);
  return fmt::format("ring {} (feature {}, polygon {}, {})", r, s.feature, s.polygon,
                     s.ring == 0 ? std::string("exterior ring") : fmt::format("hole {}", s.ring));
}

std::string vertex_label(const Region& region, std::int64_t i) {
  return fmt::format("vertex {} ({}, {})", region.vertex_source[i], region.points[i].x,
                     region.points[i].y);
}

ValidationSummary validate_region(Region& region, const Context& ctx) {
  ValidationSummary summary;
  if (region.n_rings() <= 0)
    throw InputError(fmt::format("{}: the region has no ring", region.source));
  {
    const auto ring = ring_of_points(region);
    check_finite(region, ring);
  }
  summary.repeated_points_removed = remove_repeated_points(region);
  if (summary.repeated_points_removed)
    ctx.log(fmt::format("{}: removed {} repeated consecutive points", region.source,
                        summary.repeated_points_removed));
  check_ring_sizes(region);
  check_collinear_rings(region);
  const auto ring = ring_of_points(region);
  const Box bounds = region_bounds(region);
  const double extent = std::max(bounds.xmax - bounds.xmin, bounds.ymax - bounds.ymin);
  check_precision(region, ring, extent);
  Problem problem;
  check_spikes(region, problem);
  check_crossings(region, ring, extent, problem);
  if (problem) fail(region, problem.ring, problem.vertex, problem.message);
  // A simple ring that is not collinear has a non-zero area; the rounded shoelace sum can
  // still cancel for a sliver of a few ulps.
  for (std::int64_t r = 0; r < region.n_rings(); ++r)
    if (const double a = ring_signed_area(region, r); a == 0.0)
      fail(region, r, region.ring_start[r], "the ring has zero area");
    else if (!std::isfinite(a))
      fail(region, r, region.ring_start[r], "the ring's area overflows");

  RingLocator locator(region, ring);
  const auto parent = nesting_parents(region, locator);
  const auto n = region.n_rings();
  std::vector<std::int64_t> depth(n, 0);
  for (std::int64_t r = 0; r < n; ++r)
    for (auto p = parent[r]; p >= 0; p = parent[p]) ++depth[r];
  if (region.ring_roles_from_nesting) {
    for (std::int64_t r = 0; r < n; ++r) region.ring_is_hole[r] = depth[r] % 2;
    std::int64_t misplaced = 0;
    for (const auto& h : region.hole_points) {
      // A hole point must fall outside the meshed area: an even number of rings around it.
      const auto around = locator.containers(h).size();
      misplaced += around % 2 == 1;  // inside an odd number of rings: a meshed area
    }
    if (misplaced)
      ctx.log(
          fmt::format("{}: {} hole points lie in the meshed area; holes are taken from the "
                      "nesting of the rings (even-odd), not from hole points",
                      region.source, misplaced));
  } else {
    auto outer_of = [&](std::int64_t h) {
      for (auto r = h; r >= 0; --r)
        if (!region.ring_is_hole[r] &&
            region.ring_source[r].feature == region.ring_source[h].feature &&
            region.ring_source[r].polygon == region.ring_source[h].polygon)
          return r;
      return std::int64_t{-1};
    };
    for (std::int64_t r = 0; r < n; ++r) {
      const auto p = parent[r];
      const auto first = region.ring_start[r];
      if (region.ring_is_hole[r]) {
        const auto own = outer_of(r);
        if (p < 0) fail(region, r, first, "the hole lies outside every outer ring");
        if (p != own)
          fail(region, r, first,
               fmt::format("the hole lies outside its own exterior ring {}, inside {}", own,
                           ring_label(region, p)));
      } else if (p >= 0 && !region.ring_is_hole[p]) {
        fail(region, r, first,
             fmt::format("this outer ring lies inside outer {} (nested outer rings: polygons "
                         "overlap)",
                         ring_label(region, p)));
      }
    }
  }
  region.ring_parent = parent;
  for (std::int64_t r = 0; r < n; ++r) {
    // The exact orientation, at the lowest-leftmost vertex (a strictly convex corner of a
    // simple ring): the rounded shoelace sum can have the wrong sign when the coordinates
    // span many magnitudes (fuzz_validate: a ring from 1e-319 to 4.6e80 was left
    // clockwise as an outer ring, its two summation orders disagreeing).
    const auto b = region.ring_start[r], e = region.ring_start[r + 1];
    auto lowest = b;
    for (auto i = b + 1; i < e; ++i)
      if (std::pair{region.points[i].x, region.points[i].y} <
          std::pair{region.points[lowest].x, region.points[lowest].y})
        lowest = i;
    const auto prev = lowest == b ? e - 1 : lowest - 1;
    const auto next = region.next_in_ring(r, lowest);
    const bool ccw = CGAL::orientation(kp(region.points[prev]), kp(region.points[lowest]),
                                       kp(region.points[next])) == CGAL::LEFT_TURN;
    if (ccw == static_cast<bool>(region.ring_is_hole[r])) {
      reverse_ring(region, r);
      ++summary.rings_reversed;
    }
    // Every later stage takes the orientation from the rounded area: refuse a ring whose
    // rounded area does not have the sign of its exact orientation.
    const double area = ring_signed_area(region, r);
    if (region.ring_is_hole[r] ? !(area < 0) : !(area > 0))
      fail(region, r, b,
           fmt::format("the ring's area is lost to rounding (computed as {:g}, of the wrong "
                       "sign): its coordinates span too many magnitudes",
                       area));
  }
  return summary;
}

}  // namespace paraquad
