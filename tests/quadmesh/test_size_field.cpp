// Tests of the mesher's size field (detail::SizeField, quadmesh/mesher_detail.hpp): its
// fast paths — the ring scan that stops when no farther vertex can matter, the squared-
// distance pass, the per-cell lower bound that returns the cap far from every fine vertex —
// give exactly the formula min(cap, min_v (l_v + g |p − v|)) over the fine boundary
// vertices (l_v, the mean of v's two segments, below h/2), at random points inside and
// outside the fine vertices' box, for the caps the mesher uses (h and 2h); and `below`,
// which stops at the first vertex under the cap, answers as the formula does.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "core/context.hpp"
#include "quadmesh/mesher_detail.hpp"
#include "region/validate.hpp"

namespace paraquad {
namespace {

/// A 100 x 60 rectangle whose bottom and left sides are sampled at 0.2 (a notch of the
/// bottom at 0.05), the other two at 4 (= h): a field graded toward two sides, so that the
/// fine vertices' box is the whole rectangle and most queries fall inside it, far from them.
Region graded_rectangle() {
  Region r;
  r.source = "graded";
  r.begin_ring(false);
  for (double x = 0; x < 40; x += 0.2) r.add_point({x, 0});
  for (double x = 40; x < 45; x += 0.05) r.add_point({x, 0.3 * std::sin(x)});
  for (double x = 45; x < 100; x += 0.2) r.add_point({x, 0});
  for (double y = 0; y < 60; y += 4) r.add_point({100, y});
  for (double x = 100; x > 0; x -= 4) r.add_point({x, 60});
  for (double y = 60; y > 0; y -= 0.2) r.add_point({0, y});
  r.end_ring();
  validate_region(r, Context{});
  return r;
}

TEST(SizeField, CappedAndBelowAreTheFormulaEverywhere) {
  const Region region = graded_rectangle();
  constexpr double h = 4.0, growth = 0.5;
  const detail::SizeField field(region, h);
  ASSERT_FALSE(field.uniform());
  // The fine vertices and their spacing, as the field defines them.
  std::vector<std::pair<Point, double>> fine;
  const auto b = region.ring_start[0], e = region.ring_start[1];
  for (auto i = b; i < e; ++i) {
    const Point p = region.points[i];
    const double l = 0.5 * (distance(region.points[i == b ? e - 1 : i - 1], p) +
                            distance(p, region.points[region.next_in_ring(0, i)]));
    if (l < 0.5 * h) fine.emplace_back(p, l);
  }
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> x(-30, 130), y(-30, 90);
  int below_cap = 0, at_cap = 0;
  for (int k = 0; k < 20000; ++k) {
    const Point p{x(rng), y(rng)};
    for (const double cap : {h, 2 * h}) {
      double expected = cap;
      for (const auto& [v, l] : fine)
        expected = std::min(expected, l + growth * detail::length(p, v));
      ASSERT_EQ(field.capped(p, cap), expected) << p.x << ", " << p.y << " cap " << cap;
      ASSERT_EQ(field.below(p, cap), expected < cap) << p.x << ", " << p.y << " cap " << cap;
      // The mesher's other threshold: 1.5 h, below the 2 h cap of the refinement's margin.
      if (cap == 2 * h) {
        ASSERT_EQ(field.below(p, 1.5 * h), expected < 1.5 * h) << p.x << ", " << p.y;
      }
      (expected < cap ? below_cap : at_cap) += 1;
    }
  }
  // Both regimes are exercised: near the fine side and far from it.
  EXPECT_GT(below_cap, 5000);
  EXPECT_GT(at_cap, 5000);
}

}  // namespace
}  // namespace paraquad
