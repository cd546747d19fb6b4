// Tests of the built-in shapes (region/builtin.hpp): exact segment counts, orientation,
// uniform sampling with exact corners, simplicity, area convergence, parsing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "region/builtin.hpp"

namespace paraquad {
namespace {

constexpr double kPi = std::numbers::pi;

std::string shape_name(const std::string& shape, std::int64_t n) {
  return "builtin:" + shape + ":" + std::to_string(n);
}

double ring_perimeter(const Region& g, std::int64_t r) {
  double len = 0.0;
  for (auto i = g.ring_start[r]; i < g.ring_start[r + 1]; ++i)
    len += distance(g.points[i], g.points[g.next_in_ring(r, i)]);
  return len;
}

// Segments of the region as (ring, index of the start point).
struct Seg {
  std::int64_t ring, i;
  Point a, b;
};
std::vector<Seg> segments(const Region& g) {
  std::vector<Seg> s;
  for (std::int64_t r = 0; r < g.n_rings(); ++r)
    for (auto i = g.ring_start[r]; i < g.ring_start[r + 1]; ++i)
      s.push_back({r, i, g.points[i], g.points[g.next_in_ring(r, i)]});
  return s;
}

double orient(Point a, Point b, Point c) { return cross(b - a, c - a); }

bool on_segment(Point a, Point b, Point p) {  // p collinear with ab: inside its box?
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}

// Closed segments ab and cd share a point (touching counts).
bool intersect(Point a, Point b, Point c, Point d) {
  if (std::max(a.x, b.x) < std::min(c.x, d.x) || std::max(c.x, d.x) < std::min(a.x, b.x) ||
      std::max(a.y, b.y) < std::min(c.y, d.y) || std::max(c.y, d.y) < std::min(a.y, b.y))
    return false;
  const double o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a),
               o4 = orient(c, d, b);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0)))
    return true;
  return (o1 == 0 && on_segment(a, b, c)) || (o2 == 0 && on_segment(a, b, d)) ||
         (o3 == 0 && on_segment(c, d, a)) || (o4 == 0 && on_segment(c, d, b));
}

// Number of pairs of segments that meet other than adjacent ones at their shared vertex.
int count_crossings(const Region& g) {
  const auto s = segments(g);
  int bad = 0;
  for (std::size_t u = 0; u < s.size(); ++u)
    for (std::size_t v = u + 1; v < s.size(); ++v) {
      if (s[u].ring == s[v].ring) {
        const auto r = s[u].ring;
        if (g.next_in_ring(r, s[u].i) == s[v].i || g.next_in_ring(r, s[v].i) == s[u].i) continue;
      }
      if (intersect(s[u].a, s[u].b, s[v].a, s[v].b)) ++bad;
    }
  return bad;
}

bool has_vertex(const Region& g, Point p) {
  return std::find(g.points.begin(), g.points.end(), p) != g.points.end();
}

TEST(Builtin, IsBuiltin) {
  EXPECT_TRUE(is_builtin("builtin:key"));
  EXPECT_TRUE(is_builtin("builtin:pipe:5000"));
  EXPECT_FALSE(is_builtin("key.poly"));
  EXPECT_FALSE(is_builtin("Builtin:key"));
  EXPECT_FALSE(is_builtin(""));
}

TEST(Builtin, SegmentCountIsExactlyN) {
  for (const std::string shape : {"key", "pipe"})
    for (std::int64_t n : {100, 101, 1000, 4000, 4001, 12345, 99999, 200001}) {
      const Region g = make_builtin(shape_name(shape, n));
      EXPECT_EQ(g.n_points(), n) << shape << " " << n;
      EXPECT_EQ(static_cast<std::int64_t>(g.segment_tag.size()), n);
      EXPECT_EQ(static_cast<std::int64_t>(g.vertex_source.size()), n);
      EXPECT_EQ(g.ring_start.back(), n);
      for (std::int64_t r = 0; r < g.n_rings(); ++r) EXPECT_GE(g.ring_size(r), 8) << shape << n;
    }
  EXPECT_EQ(make_builtin("builtin:key").n_points(), 4000);
  EXPECT_EQ(make_builtin("builtin:pipe").n_points(), 4000);
}

TEST(Builtin, RingsAndMetadata) {
  for (const auto& [input, rings] :
       {std::pair{"builtin:key", 2}, std::pair{"builtin:pipe:12345", 10}}) {
    const Region g = make_builtin(input);
    ASSERT_EQ(g.n_rings(), rings) << input;
    EXPECT_EQ(g.source, input);
    EXPECT_EQ(g.crs, "");
    ASSERT_EQ(g.ring_source.size(), static_cast<std::size_t>(rings));
    for (std::int64_t r = 0; r < rings; ++r) {
      EXPECT_EQ(g.ring_is_hole[r], r > 0 ? 1 : 0);
      EXPECT_EQ(g.ring_source[r].feature, -1);
      EXPECT_EQ(g.ring_source[r].polygon, 0);
      EXPECT_EQ(g.ring_source[r].ring, r);
    }
    for (auto t : g.segment_tag) ASSERT_EQ(t, 1);
  }
}

TEST(Builtin, OuterCounterClockwiseHolesClockwise) {
  for (const char* input : {"builtin:key", "builtin:pipe", "builtin:key:101", "builtin:pipe:100"}) {
    const Region g = make_builtin(input);
    EXPECT_GT(ring_signed_area(g, 0), 0.0) << input;
    for (std::int64_t r = 1; r < g.n_rings(); ++r) EXPECT_LT(ring_signed_area(g, r), 0.0) << input;
  }
}

TEST(Builtin, RingCountsProportionalToPerimeter) {
  for (const char* input : {"builtin:key:4001", "builtin:pipe:4001", "builtin:pipe:100000"}) {
    const Region g = make_builtin(input);
    const double total = region_perimeter(g), n = static_cast<double>(g.n_points());
    for (std::int64_t r = 0; r < g.n_rings(); ++r)
      EXPECT_LE(std::abs(static_cast<double>(g.ring_size(r)) - n * ring_perimeter(g, r) / total),
                0.5 * static_cast<double>(g.n_rings()))
          << input << " ring " << r;
  }
}

// Segment lengths per ring: max/min <= 1.1 at N = 4000 and <= 1.05 ("within 5 %") from
// N = 20000 on; the sampling guarantees (2m + 1) / (2m - 1) with m the fewest pieces of a
// primitive (builtin.hpp), m >= 12 at N = 4000.
TEST(Builtin, SegmentLengthsUniformPerRing) {
  for (const std::string shape : {"key", "pipe"})
    for (const auto& [n, bound] : {std::pair{4000, 1.1}, std::pair{4001, 1.1},
                                   std::pair{20000, 1.05}, std::pair{200000, 1.05}}) {
      const Region g = make_builtin(shape_name(shape, n));
      for (std::int64_t r = 0; r < g.n_rings(); ++r) {
        double lo = INFINITY, hi = 0.0;
        for (auto i = g.ring_start[r]; i < g.ring_start[r + 1]; ++i) {
          const double len = distance(g.points[i], g.points[g.next_in_ring(r, i)]);
          lo = std::min(lo, len), hi = std::max(hi, len);
        }
        EXPECT_GT(lo, 0.0);
        EXPECT_LE(hi / lo, bound) << shape << ":" << n << " ring " << r;
      }
    }
}

TEST(Builtin, CornersAreVertices) {
  const double xb = std::sqrt(1000.0 * 1000.0 - 480.0 * 480.0);
  const std::vector<Point> key = {{xb, 480},    {xb, -480},   {1250, -480}, {1250, 280},
                                  {5300, -150}, {5300, 160},  {5150, -300}, {5180, 280},
                                  {1650, -150}, {2740, -300}, {3000, -300}, {4200, 220},
                                  {3380, -120}, {-30, 0}};
  const std::vector<Point> pipe = {{300, 2250},   {-300, -2250}, {-1850, 150}, {2000, -150},
                                   {1600, -2000}, {2000, -1600}, {700, 0},     {1480, 1300},
                                   {250, 1230},   {1230, -250}};
  for (std::int64_t n : {100, 4001, 100000}) {
    const Region k = make_builtin(shape_name("key", n)), p = make_builtin(shape_name("pipe", n));
    for (Point c : key) EXPECT_TRUE(has_vertex(k, c)) << "key:" << n << " " << c.x << "," << c.y;
    for (Point c : pipe) EXPECT_TRUE(has_vertex(p, c)) << "pipe:" << n << " " << c.x << "," << c.y;
  }
}

TEST(Builtin, RingsSimpleAndDisjoint) {
  for (const char* input : {"builtin:key:100", "builtin:key:1000", "builtin:key:4001",
                            "builtin:pipe:100", "builtin:pipe:1000", "builtin:pipe:4001"})
    EXPECT_EQ(count_crossings(make_builtin(input)), 0) << input;
}

// The checker itself must see a crossing: a hole pushed onto the outer boundary.
TEST(Builtin, CrossingCheckerDetects) {
  Region g = make_builtin("builtin:key:1000");
  for (auto i = g.ring_start[1]; i < g.ring_start[2]; ++i) g.points[i].x -= 400.0;
  EXPECT_GT(count_crossings(g), 0);
}

TEST(Builtin, BoundingBoxes) {
  const Box k = region_bounds(make_builtin("builtin:key"));
  EXPECT_EQ(k.xmax, 5300.0);
  EXPECT_GE(k.xmin, -1000.0);
  EXPECT_LT(k.xmin, -999.0);
  EXPECT_LE(k.ymax, 1000.0);
  EXPECT_GT(k.ymax, 999.0);
  EXPECT_GE(k.ymin, -1000.0);
  EXPECT_LT(k.ymin, -999.0);
  const Box p = region_bounds(make_builtin("builtin:pipe"));
  EXPECT_EQ(p.xmin, -2000.0);
  EXPECT_EQ(p.xmax, 2000.0);
  EXPECT_EQ(p.ymin, -2250.0);
  EXPECT_EQ(p.ymax, 2250.0);
}

TEST(Builtin, ExactAreas) {
  // The pipe by hand: plate with rounded corners, + tabs, - keyways, - bore, bolts, slots.
  const double pipe = 4000.0 * 4000.0 - (4.0 - kPi) * 400.0 * 400.0 + 2 * 600.0 * 250.0 -
                      2 * 300.0 * 150.0 - kPi * 700.0 * 700.0 - 4 * kPi * 180.0 * 180.0 -
                      4 * (500.0 * 240.0 + kPi * 120.0 * 120.0);
  EXPECT_NEAR(builtin_exact_area("builtin:pipe"), pipe, 1e-9 * pipe);
  EXPECT_NEAR(builtin_exact_area("builtin:pipe:777"), pipe, 1e-9 * pipe);
  EXPECT_NEAR(pipe, 1.3465e7, 1e-3 * 1.3465e7);  // the reference flange plate
  // The key against the reference key's area (same features, parameters differ a little).
  EXPECT_NEAR(builtin_exact_area("builtin:key"), 5.12e6, 0.02 * 5.12e6);
}

// The sampled area converges to the exact one as O(1/N^2) (chords of the arcs): it must
// be close at N = 4000, closer at N = 200000, and the gain must be real (~ 50^2 = 2500).
TEST(Builtin, SampledAreaConvergesToExact) {
  for (const std::string shape : {"key", "pipe"}) {
    const double exact = builtin_exact_area("builtin:" + shape);
    const double e1 = std::abs(region_area(make_builtin(shape_name(shape, 4000))) - exact) / exact;
    const double e2 =
        std::abs(region_area(make_builtin(shape_name(shape, 200000))) - exact) / exact;
    std::cout << shape << ": exact area " << std::setprecision(12) << exact
              << ", relative error at N=4000 " << e1 << ", at N=200000 " << e2 << "\n";
    EXPECT_LT(e1, 1e-3) << shape;
    EXPECT_LT(e2, 1e-5) << shape;
    EXPECT_GT(e1, 0.0) << shape;  // chords do cut the arcs
    EXPECT_LT(e2, e1 / 1000.0) << shape;
  }
}

TEST(Builtin, Deterministic) {
  for (const char* input : {"builtin:key:54321", "builtin:pipe"}) {
    const Region a = make_builtin(input), b = make_builtin(input);
    ASSERT_EQ(a.points.size(), b.points.size());
    EXPECT_EQ(std::memcmp(a.points.data(), b.points.data(), a.points.size() * sizeof(Point)), 0);
    EXPECT_EQ(a.ring_start, b.ring_start);
  }
}

TEST(Builtin, BadInputThrows) {
  for (const char* input :
       {"builtin:", "builtin:foo", "builtin:KEY", "builtin:key:", "builtin:key:99", "builtin:key:0",
        "builtin:key:100000001", "builtin:key:abc", "builtin:key:1e5", "builtin:key:-4000",
        "builtin:key:+4000", "builtin:key: 4000", "builtin:key:4000:1", "builtin:key:4000.0",
        "builtin:pipe:99999999999999999999999", "key", "builtin:key 4000"}) {
    EXPECT_THROW(make_builtin(input), InputError) << input;
    EXPECT_THROW(builtin_exact_area(input), InputError) << input;
  }
  try {
    make_builtin("builtin:spoon");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("spoon"), std::string::npos) << what;
    EXPECT_NE(what.find("builtin:key"), std::string::npos) << what;
    EXPECT_NE(what.find("builtin:pipe"), std::string::npos) << what;
    EXPECT_NE(what.find("100000000"), std::string::npos) << what;
  }
  // The limits themselves are allowed (parsing only: 10^8 points would be 2.8 GB).
  EXPECT_NO_THROW(builtin_exact_area("builtin:key:100000000"));
  EXPECT_NO_THROW(make_builtin("builtin:key:100"));
}

// 10^7 segments: the shape is built with every point (its speed is measured by
// bench/bench_region.cpp's BM_MakeBuiltinKey, not here).
TEST(Builtin, TenMillionSegments) {
  const Region g = make_builtin("builtin:key:10000000");
  EXPECT_EQ(g.n_points(), 10'000'000);
  EXPECT_EQ(g.n_rings(), 2);
  EXPECT_EQ(g.ring_start.back(), 10'000'000);
}

}  // namespace
}  // namespace paraquad
