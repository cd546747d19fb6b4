// Tests of the graded size field (sizing/size_field.hpp): the distance rule exact at every
// query (h_min on the boundary), the gradation bound, a point source growing at `grade`,
// the clip at h_max, the feature-size rule in a channel (and not at a square's corners),
// the estimated quad count on a disc, determinism across thread counts, and the errors
// that name the option at fault.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <random>
#include <vector>

#include "core/error.hpp"
#include "region/validate.hpp"
#include "sizing/size_field.hpp"
#include "sizing/size_field_detail.hpp"

namespace paraquad {
namespace {

constexpr double kPi = std::numbers::pi;

/// The rectangle [0, w] x [0, h], its sides cut into pieces of about `step` (collinear
/// vertices: the Voronoi diagram then has edges between non-adjacent sites at the corners).
Region rectangle(double w, double h, double step) {
  Region r;
  r.source = "rectangle";
  r.begin_ring(false);
  const Point c[4] = {{0, 0}, {w, 0}, {w, h}, {0, h}};
  for (int s = 0; s < 4; ++s) {
    const Point a = c[s], b = c[(s + 1) % 4];
    const int n = std::max(1, static_cast<int>(std::ceil(distance(a, b) / step)));
    for (int k = 0; k < n; ++k) r.add_point(a + (static_cast<double>(k) / n) * (b - a));
  }
  r.end_ring();
  validate_region(r, Context{});
  return r;
}

Region disc(double radius, int n) {
  Region r;
  r.source = "disc";
  r.begin_ring(false);
  for (int k = 0; k < n; ++k) {
    const double t = 2 * kPi * k / n;
    r.add_point({radius * std::cos(t), radius * std::sin(t)});
  }
  r.end_ring();
  validate_region(r, Context{});
  return r;
}

double rectangle_distance(Point p, double w, double h) {
  const double dx = std::max({-p.x, p.x - w, 0.0}), dy = std::max({-p.y, p.y - h, 0.0});
  if (dx > 0 || dy > 0) return std::hypot(dx, dy);
  return std::min({p.x, w - p.x, p.y, h - p.y});
}

SizeRules rules(double h_min, double h_max, double grade, bool distance, int cells_across) {
  SizeRules r;
  r.h_min = h_min;
  r.h_max = h_max;
  r.grade = grade;
  r.distance = distance;
  r.cells_across = cells_across;
  return r;
}

TEST(GridSizeField, DistanceRuleIsExactAndHMinOnTheBoundary) {
  const Region square = rectangle(10, 10, 1);
  // With the feature-size rule on as well: a square has no medial axis (its diagonals are
  // corner bisectors, seen at 90°), so it changes nothing, at the corners either.
  for (const int across : {0, 3}) {
    SizeFieldStats stats;
    const auto f = build_size_field(square, rules(0.1, 100, 0.2, true, across), Context{}, &stats);
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> u(-3, 13);
    double worst = 0;
    for (int k = 0; k < 20000; ++k) {
      const Point p{u(rng), u(rng)};
      worst = std::max(worst, std::abs(f->at(p) - (0.1 + 0.2 * rectangle_distance(p, 10, 10))));
    }
    EXPECT_LT(worst, 1e-12) << "cells_across " << across;
    std::uniform_real_distribution<double> side(0, 10);
    for (int k = 0; k < 1000; ++k) {
      const double s = side(rng);
      for (const Point p : {Point{s, 0}, Point{10, s}, Point{s, 10}, Point{0, s}}) {
        EXPECT_DOUBLE_EQ(f->at(p), 0.1);
        EXPECT_DOUBLE_EQ(f->unclipped(p), 0.1);
      }
    }
    EXPECT_NEAR(stats.h_min, 0.1, 0.2 * f->cell());
    EXPECT_NEAR(stats.h_max, 0.1 + 0.2 * 5, 0.2 * f->cell());
    ASSERT_EQ(stats.rule_share.size(), 1u);  // no medial axis: no feature-size rule
    EXPECT_EQ(stats.rule_share[0].first, "distance");
    EXPECT_EQ(stats.rule_share[0].second, 1.0);
  }
}

/// A rough sampled rule: a hash of the point, in [lo, hi].
SampledRule noise_rule(double lo, double hi) {
  return {"noise", [lo, hi](std::span<const Point> points, std::span<double> out) {
            for (std::size_t k = 0; k < points.size(); ++k) {
              const double v = std::sin(points[k].x * 12.9898 + points[k].y * 78.233) * 43758.5453;
              out[k] = lo + (hi - lo) * (v - std::floor(v));
            }
          }};
}

TEST(GridSizeField, GradationBoundHolds) {
  const Region region = rectangle(40, 30, 2);
  SizeRules r = rules(0.5, 8, 0.25, true, 0);
  r.sampled.push_back(noise_rule(0.5, 8));
  const auto f = build_size_field(region, r, Context{});
  // On the grid, within the stencil: exact (but for the float rounding of the nodes).
  const int di[] = {1, 0, 1, 1, 2, 1}, dj[] = {0, 1, 1, -1, 1, 2};
  for (std::int64_t j = 2; j + 2 < f->ny(); ++j)
    for (std::int64_t i = 0; i + 2 < f->nx(); ++i)
      for (int s = 0; s < 6; ++s) {
        const double a = f->grid_value(i, j), b = f->grid_value(i + di[s], j + dj[s]);
        ASSERT_LE(std::abs(a - b), 0.25 * f->cell() * std::hypot(di[s], dj[s]) + 1e-6 * a);
      }
  // At random pairs a cell or more apart: the 16-neighbour graph's 2.7 % and the bilinear
  // interpolation's excess within a cell.
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> x(-2, 42), y(-2, 32), len(0, 6), angle(0, 2 * kPi);
  double worst = 0;
  for (int k = 0; k < 50000; ++k) {
    const Point p{x(rng), y(rng)};
    const double l = f->cell() + len(rng), t = angle(rng);
    const Point q = p + l * Point{std::cos(t), std::sin(t)};
    worst = std::max(worst, std::abs(f->unclipped(p) - f->unclipped(q)) / (0.25 * l));
  }
  std::printf("gradation: worst |dh| / (grade |dx|) at pairs >= 1 cell apart: %.4f\n", worst);
  EXPECT_LT(worst, 1.1);
  EXPECT_GT(worst, 0.5);  // the noise is limited, not flattened
  // Within a cell the bilinear interpolation's gradient reaches up to sqrt(2) grade.
  double within = 0;
  for (int k = 0; k < 50000; ++k) {
    const Point p{x(rng), y(rng)};
    const double l = 0.01 * f->cell() + 0.99 * f->cell() * len(rng) / 6, t = angle(rng);
    const Point q = p + l * Point{std::cos(t), std::sin(t)};
    within = std::max(within, std::abs(f->unclipped(p) - f->unclipped(q)) / (0.25 * l));
  }
  std::printf("gradation: worst |dh| / (grade |dx|) at pairs within a cell: %.4f\n", within);
  EXPECT_LT(within, std::sqrt(2.0) + 0.01);
}

TEST(GridSizeField, PointSourceGrowsAtGradeAndClipsAtHMax) {
  const Region region = rectangle(100, 100, 10);
  SizeRules r = rules(1, 20, 0.25, false, 0);
  // A first build only to learn the grid (the grid depends on the region and h_min alone).
  r.sampled.push_back({"none", [](std::span<const Point>, std::span<double> out) {
                         std::fill(out.begin(), out.end(), INFINITY);
                       }});
  const auto probe = build_size_field(region, r, Context{});
  EXPECT_DOUBLE_EQ(probe->at({50, 50}), 20);  // no bound anywhere: h_max
  const double cell = probe->cell();
  const std::int64_t i0 = probe->nx() / 2, j0 = probe->ny() / 2;
  const Point s{probe->origin().x + i0 * cell, probe->origin().y + j0 * cell};
  r.sampled[0] = {"source", [s, cell](std::span<const Point> points, std::span<double> out) {
                    for (std::size_t k = 0; k < points.size(); ++k)
                      out[k] = distance(points[k], s) < 1e-6 * cell ? 1.0 : INFINITY;
                  }};
  SizeFieldStats stats;
  const auto f = build_size_field(region, r, Context{}, &stats);
  EXPECT_DOUBLE_EQ(f->at(s), 1.0);
  // Along the stencil's directions, node by node: exactly h_min + grade · distance.
  for (int k = 1; k < 40; ++k)
    for (const auto& [a, b] :
         {std::pair{1, 0}, std::pair{0, -1}, std::pair{1, 1}, std::pair{2, 1}}) {
      const Point p = s + (k * cell) * Point{double(a), double(b)};
      const double expected = std::min(20.0, 1 + 0.25 * distance(p, s));
      EXPECT_NEAR(f->at(p), expected, 1e-5 * expected) << k << " (" << a << ", " << b << ")";
      EXPECT_NEAR(f->unclipped(p), 1 + 0.25 * distance(p, s), 1e-5 * expected);
    }
  // Anywhere on the grid: between the cone and the cone 2.7 % steeper plus a cell's
  // interpolation.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 100);
  for (int k = 0; k < 20000; ++k) {
    const Point p{u(rng), u(rng)};
    const double d = distance(p, s);
    const double h = f->at(p);
    ASSERT_GE(h, std::min(20.0, 1 + 0.25 * d) * (1 - 1e-6));
    ASSERT_LE(h, std::min(20.0, 1 + 0.25 * (1.03 * d + cell)));
    ASSERT_EQ(h, std::min(20.0, f->unclipped(p)));
    if (d > 77) {
      ASSERT_GT(f->unclipped(p), 20);
    }
  }
  ASSERT_EQ(stats.rule_share.size(), 1u);
  EXPECT_EQ(stats.rule_share[0].first, "source");
  EXPECT_GT(stats.rule_share[0].second, 0);
  EXPECT_LT(stats.rule_share[0].second, 1e-3);  // one node is the source
}

TEST(GridSizeField, FeatureSizeResolvesAChannelButNotASquaresCorners) {
  // A channel 100 x 2: at least 3 quads across, at its centreline and at its walls.
  const Region channel = rectangle(100, 2, 0.5);
  const auto f = build_size_field(channel, rules(0.05, 10, 0.2, false, 3), Context{});
  double lo = INFINITY, hi = 0;
  for (double x = 5; x <= 95; x += 0.173)
    for (const double y : {0.0, 0.5, 1.0, 1.5, 2.0}) {
      lo = std::min(lo, f->at({x, y}));
      hi = std::max(hi, f->at({x, y}));
    }
  std::printf("channel w = 2, N = 3: h in [%.4f, %.4f] (w / N = %.4f)\n", lo, hi, 2.0 / 3);
  EXPECT_LE(hi, 2.0 / 3 + 0.02);
  EXPECT_GE(lo, 2.0 / 3 - 0.02);
  // Away from the channel (a square no medial axis crosses) nothing is forced down, not at
  // the corners either.
  const Region square = rectangle(100, 100, 1);
  const auto g = build_size_field(square, rules(0.5, 5, 0.2, false, 3), Context{});
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(0, 100), corner(0, 3);
  for (int k = 0; k < 5000; ++k) {
    ASSERT_EQ(g->at({u(rng), u(rng)}), 5.0);
    ASSERT_EQ(g->at({corner(rng), corner(rng)}), 5.0);
    ASSERT_EQ(g->at({100 - corner(rng), 100 - corner(rng)}), 5.0);
  }
}

TEST(GridSizeField, FeatureSizeResolvesTheGapBetweenAnIslandAndTheShore) {
  // A 20 x 20 square with an island [5, 15] x [1.5, 15]: a gap 1.5 wide below it, 5 wide
  // on each side, 5 above.
  Region r;
  r.source = "island";
  r.begin_ring(false);
  for (const Point p : {Point{0, 0}, Point{20, 0}, Point{20, 20}, Point{0, 20}}) r.add_point(p);
  r.end_ring();
  r.begin_ring(true);
  for (const Point p : {Point{5, 1.5}, Point{5, 15}, Point{15, 15}, Point{15, 1.5}}) r.add_point(p);
  r.end_ring();
  validate_region(r, Context{});
  SizeFieldStats stats;
  const auto f = build_size_field(r, rules(0.05, 3, 0.2, false, 3), Context{}, &stats);
  double lo = INFINITY, hi = 0;
  for (double x = 7; x <= 13; x += 0.1)
    for (const double y : {0.0, 0.375, 0.75, 1.125, 1.5}) {
      lo = std::min(lo, f->at({x, y}));
      hi = std::max(hi, f->at({x, y}));
    }
  std::printf("gap w = 1.5, N = 3: h in [%.4f, %.4f] (w / N = 0.5)\n", lo, hi);
  EXPECT_LE(hi, 0.5 + 0.02);
  EXPECT_GE(lo, 0.5 - 0.02);
  // The side channels, 5 wide: h <= 5/3 at their middle, well away from the narrow gap.
  EXPECT_NEAR(f->at({2.5, 10}), 5.0 / 3, 0.02);
  EXPECT_NEAR(f->at({17.5, 10}), 5.0 / 3, 0.02);
  ASSERT_EQ(stats.rule_share.size(), 1u);
  EXPECT_EQ(stats.rule_share[0].first, "feature size");
  EXPECT_GT(stats.rule_share[0].second, 0.3);
}

TEST(GridSizeField, FeatureSizeNarrowsIntoASharpCornerHoweverItsSidesAreCut) {
  // A 30° wedge of water: the width at x along its bisector is 2 x tan 15°, the rule's h
  // there 2 d / N with d = x sin 15°. The same whether its sides are one segment each (the
  // bisector is then between adjacent segments) or cut every 0.5.
  const double t = std::tan(15 * kPi / 180);
  for (const double step : {100.0, 0.5}) {
    Region r;
    r.source = "wedge";
    r.begin_ring(false);
    const Point c[3] = {{0, 0}, {20, -20 * t}, {20, 20 * t}};
    for (int s = 0; s < 3; ++s) {
      const int n = std::max(1, static_cast<int>(std::ceil(distance(c[s], c[(s + 1) % 3]) / step)));
      for (int k = 0; k < n; ++k)
        r.add_point(c[s] + (static_cast<double>(k) / n) * (c[(s + 1) % 3] - c[s]));
    }
    r.end_ring();
    validate_region(r, Context{});
    const auto f = build_size_field(r, rules(0.05, 5, 0.2, false, 3), Context{});
    for (const double x : {1.0, 2.0, 4.0, 8.0})
      EXPECT_NEAR(f->at({x, 0}), 2 * x * std::sin(15 * kPi / 180) / 3, 0.02)
          << "x " << x << ", sides cut every " << step;
  }
}

TEST(GridSizeField, PropagatedNodeDistancesAreWithinHalfACellAboveExact) {
  // A star-shaped ring of 600 random radii: the distances the field keeps at its nodes
  // (sizing_detail::nearest_site_distance) against brute force, at every node.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> radius(5, 10);
  std::vector<std::pair<Point, Point>> segments;
  std::vector<Point> ring;
  for (int k = 0; k < 600; ++k) {
    const double t = 2 * kPi * k / 600, rr = radius(rng);
    ring.push_back({rr * std::cos(t), rr * std::sin(t)});
  }
  for (std::size_t k = 0; k < ring.size(); ++k)
    segments.emplace_back(ring[k], ring[(k + 1) % ring.size()]);
  const sizing_detail::GridGeometry grid{{-12, -12}, 0.1, 241, 241};
  const auto d = sizing_detail::nearest_site_distance(segments, grid);
  double worst = 0;
  for (std::int64_t j = 0; j < grid.ny; ++j)
    for (std::int64_t i = 0; i < grid.nx; ++i) {
      const Point p{-12 + 0.1 * i, -12 + 0.1 * j};
      double exact = INFINITY;
      for (const auto& [a, b] : segments)
        exact = std::min(exact, sizing_detail::distance_to_segment(p, a, b));
      const double e = d[j * grid.nx + i] - exact;
      ASSERT_GE(e, -1e-12);
      worst = std::max(worst, e);
    }
  std::printf("propagated distances: at most %.4f cell above exact\n", worst / 0.1);
  EXPECT_LT(worst, 0.25 * 0.1);
}

TEST(GridSizeField, EstimatedQuadsOnADisc) {
  constexpr double R = 10;
  const Region fine = disc(R, 200000);
  EXPECT_NEAR(estimated_quads(fine, Sizing{0.5, nullptr}) / (kPi * R * R / 0.25), 1.0, 1e-9);
  // Graded by distance: ∫ min(h_max, h_min + g (R - r))⁻² 2πr dr, by a fine midpoint rule.
  const Region region = disc(R, 4000);
  SizeFieldStats stats;
  const auto f = build_size_field(region, rules(0.1, 1.5, 0.3, true, 0), Context{}, &stats);
  double exact = 0;
  constexpr int n = 1000000;
  for (int k = 0; k < n; ++k) {
    const double r = (k + 0.5) * R / n;
    const double h = std::min(1.5, 0.1 + 0.3 * (R - r));
    exact += 2 * kPi * r / (h * h) * (R / n);
  }
  const double estimate = estimated_quads(region, Sizing{1.5, f});
  std::printf("graded disc: estimated %.1f quads, integral %.1f (%.3f %%)\n", estimate, exact,
              100 * (estimate / exact - 1));
  EXPECT_NEAR(estimate / exact, 1.0, 0.02);
  EXPECT_NEAR(stats.estimated_quads, estimate, 1e-9 * estimate);
  EXPECT_EQ(estimated_quads(region, Sizing{1.5, f}, 2), estimate);
}

TEST(GridSizeField, EstimatedQuadsOnAnAnnulus) {
  // A hole: the rows' crossing parity must skip it. Radii 10 and 4, graded from both rings.
  Region r;
  r.source = "annulus";
  for (const double radius : {10.0, 4.0}) {
    r.begin_ring(radius < 5);
    for (int k = 0; k < 4000; ++k) {
      const double t = 2 * kPi * k / 4000 * (radius < 5 ? -1 : 1);
      r.add_point({radius * std::cos(t), radius * std::sin(t)});
    }
    r.end_ring();
  }
  validate_region(r, Context{});
  EXPECT_NEAR(estimated_quads(r, Sizing{0.5, nullptr}) / (kPi * (100 - 16) / 0.25), 1.0, 1e-5);
  const auto f = build_size_field(r, rules(0.1, 1.5, 0.3, true, 0), Context{});
  double exact = 0;
  constexpr int n = 1000000;
  for (int k = 0; k < n; ++k) {
    const double rho = 4 + (k + 0.5) * 6.0 / n;
    const double h = std::min(1.5, 0.1 + 0.3 * std::min(10 - rho, rho - 4));
    exact += 2 * kPi * rho / (h * h) * (6.0 / n);
  }
  const double estimate = estimated_quads(r, Sizing{1.5, f});
  std::printf("graded annulus: estimated %.1f quads, integral %.1f (%.3f %%)\n", estimate, exact,
              100 * (estimate / exact - 1));
  EXPECT_NEAR(estimate / exact, 1.0, 0.02);
}

TEST(GridSizeField, SameBytesOnOneAndTwoThreads) {
  const Region region = rectangle(60, 8, 0.7);
  SizeRules r = rules(0.2, 4, 0.3, true, 3);
  r.sampled.push_back(noise_rule(0.3, 6));
  Context one, two;
  one.threads = 1;
  two.threads = 2;
  SizeFieldStats s1, s2;
  const auto a = build_size_field(region, r, one, &s1);
  const auto b = build_size_field(region, r, two, &s2);
  ASSERT_EQ(a->nx(), b->nx());
  ASSERT_EQ(a->ny(), b->ny());
  for (std::int64_t j = 0; j < a->ny(); ++j)
    for (std::int64_t i = 0; i < a->nx(); ++i) {
      const double x = a->node(i, j), y = b->node(i, j);
      ASSERT_EQ(std::memcmp(&x, &y, sizeof x), 0) << i << ", " << j;
      const double gx = a->grid_value(i, j), gy = b->grid_value(i, j);
      ASSERT_EQ(std::memcmp(&gx, &gy, sizeof gx), 0) << i << ", " << j;
    }
  EXPECT_EQ(s1.estimated_quads, s2.estimated_quads);
  EXPECT_EQ(s1.rule_share, s2.rule_share);
}

TEST(GridSizeField, BadRulesNameTheirOption) {
  const Region square = rectangle(10, 10, 1);
  auto message = [&](const SizeRules& r) -> std::string {
    try {
      build_size_field(square, r, Context{});
    } catch (const InputError& e) {
      return e.what();
    }
    return "no InputError";
  };
  EXPECT_NE(message(rules(0, 1, 0.2, true, 3)).find("--size-min"), std::string::npos);
  EXPECT_NE(message(rules(-1, 1, 0.2, true, 3)).find("--size-min"), std::string::npos);
  EXPECT_NE(message(rules(1, 1, 0.2, true, 3)).find("--size-max"), std::string::npos);
  EXPECT_NE(message(rules(1, INFINITY, 0.2, true, 3)).find("--size-max"), std::string::npos);
  EXPECT_NE(message(rules(1, 2, 0, true, 3)).find("--grade"), std::string::npos);
  EXPECT_NE(message(rules(1, 2, NAN, true, 3)).find("--grade"), std::string::npos);
  EXPECT_NE(message(rules(1, 2, 0.2, true, -1)).find("--cells-across"), std::string::npos);
}

}  // namespace
}  // namespace paraquad
