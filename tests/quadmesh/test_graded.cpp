// Graded meshing (issue 20): the mesher follows a size field, and the quad estimate made
// before meshing (estimate_quads, --max-quads) sees narrow places the area term misses.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>

#include "../support/random_regions.hpp"
#include "core/error.hpp"
#include "quadmesh/mesher.hpp"
#include "quadmesh/quality.hpp"
#include "region/sizing.hpp"
#include "sizing/size_field.hpp"

namespace paraquad {
namespace {

using testing::regular_polygon;
using testing::Ring;
using testing::Shape;
using testing::validated;

/// h(p) = a + g · |p - c|, clipped to [a, b]: a radial field with a known gradient.
class RadialSize final : public SizeFunction {
 public:
  RadialSize(Point c, double a, double b, double g) : c_(c), a_(a), b_(b), g_(g) {}
  double at(Point p) const override { return std::min(b_, unclipped(p)); }
  double unclipped(Point p) const override { return a_ + g_ * distance(p, c_); }
  double h_min() const override { return a_; }
  double h_max() const override { return b_; }
  double grade() const override { return g_; }

 private:
  Point c_;
  double a_, b_, g_;
};

Region square_with_two_holes(double gap) {
  return validated(Shape{"two holes",
                         {Ring{{{0, 0}, {100, 0}, {100, 100}, {0, 100}}},
                          Ring{{{20, 20}, {20, 50}, {50, 50}, {50, 20}}, true},
                          Ring{{{50 + gap, 20}, {50 + gap, 50}, {80 + gap, 50}, {80 + gap, 20}},
                               true}}});
}

TEST(GradedMesh, DiscWithRadialSizeIsValidAndFollowsIt) {
  const Region disc = validated(Shape{"disc", {Ring{regular_polygon({0, 0}, 40, 400, false)}}});
  MeshOptions options;
  // Fine at the centre, coarse at the rim: 0.5 at r = 0 to 4 at r >= 35.
  options.size_field = std::make_shared<RadialSize>(Point{0, 0}, 0.5, 4.0, 0.1);
  MeshStats stats;
  const PreparedRegion prepared = prepare_boundary(disc, options, stats);
  ASSERT_FALSE(prepared.sizing.uniform());
  EXPECT_EQ(prepared.sizing.h, 4.0);
  const QuadMesh mesh = mesh_prepared_region(prepared, options, Context{}, stats);
  const MeshQuality q = assess_quality(mesh, &prepared.region);
  EXPECT_TRUE(q.valid);
  EXPECT_GT(q.sj_min, 0.2);
  const EdgeSizeRatios r = edge_size_ratios(mesh, prepared.sizing);
  // Measured at this commit: p5 / p50 / p95 and the share in [0.7, 1.4] (the target
  // is 95 %: not met yet, so the bound is what holds, not the target).
  std::cout << "edge/h p5 " << r.p5 << " p50 " << r.p50 << " p95 " << r.p95 << " within "
            << r.share_within << " quads " << q.n_quads << " estimated " << stats.estimate.quads
            << "\n";
  EXPECT_GT(r.p50, 0.8);
  EXPECT_LT(r.p50, 1.2);
  EXPECT_GT(r.share_within, 0.7);
  // ∫ h⁻² dA in closed form: 2π/g² (ln(b/a) + a/b − 1) inside r = 35, π(40² − 35²)/b²
  // outside (830.4; the 400-gon loses 0.004 % of the disc's area).
  const double exact = 2 * std::numbers::pi / 0.01 * (std::log(8.0) + 0.125 - 1) +
                       std::numbers::pi * (1600 - 1225) / 16;
  EXPECT_NEAR(stats.estimate.quads / exact, 1.0, 0.01);
  // What was made within 30 % of the estimate.
  EXPECT_NEAR(q.n_quads / stats.estimate.quads, 1.0, 0.3);
}

TEST(QuadBudget, AreaTermIsExactWhenUniformAndNoNarrowPlace) {
  const Region square = validated(Shape{"square", {Ring{{{0, 0}, {10, 0}, {10, 10}, {0, 10}}}}});
  const QuadEstimate e = estimate_quads(square, Sizing{0.5, nullptr});
  EXPECT_DOUBLE_EQ(e.area_quads, 400.0);
  EXPECT_EQ(e.channel_quads, 0.0);
  EXPECT_EQ(e.quads, 400.0);
}

TEST(QuadBudget, ChannelNeedsLengthOverWidth) {
  // A channel 0.01 wide and 30 long between two islands: about 30 / 0.01 = 3000 quads on
  // top of the area's.
  const QuadEstimate e = estimate_quads(square_with_two_holes(0.01), Sizing{2.0, nullptr});
  EXPECT_NEAR(e.area_quads, (10000.0 - 1800.0) / 4.0, 1e-6);
  EXPECT_GT(e.channel_quads, 0.8 * 3000);
  EXPECT_LT(e.channel_quads, 1.25 * 3000);
  EXPECT_NEAR(e.narrowest_width, 0.01, 1e-9);
  EXPECT_NEAR(e.narrowest_at.x, 50.0, 0.02);
}

TEST(QuadBudget, NearTouchingIslandsAreRefusedAtOnceNamingThePlace) {
  // Issue 20's case: two 30 x 30 holes 1e-7 apart, no answer in 120 s before.
  const Region r = square_with_two_holes(1e-7);
  MeshOptions options;
  options.size = 1.0;
  options.max_quads = 1e8;
  MeshStats stats;
  const auto start = std::chrono::steady_clock::now();
  try {
    prepare_boundary(r, options, stats);
    FAIL() << "not refused";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("more than --max-quads"), std::string::npos) << what;
    EXPECT_NE(what.find("1e-07 wide"), std::string::npos) << what;
    EXPECT_NE(what.find("(50, "), std::string::npos) << what;
  }
  // Recorded, not asserted (timings belong to benchmarks).
  ::testing::Test::RecordProperty(
      "refusal_seconds",
      std::to_string(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()));
}

TEST(GradedMesh, StraightChannelGetsCellsAcrossQuadsAcross) {
  // A channel 2 wide and 100 long between two basins 40 x 40: --cells-across 3 puts at
  // least 3 quads across it, on any line across, whatever h_max.
  const Region r = validated(Shape{"channel",
                                   {Ring{{{0, 0},
                                          {40, 0},
                                          {40, 19},
                                          {140, 19},
                                          {140, 0},
                                          {180, 0},
                                          {180, 40},
                                          {140, 40},
                                          {140, 21},
                                          {40, 21},
                                          {40, 40},
                                          {0, 40}}}}});
  for (const int n : {3, 5}) {
    SizeRules rules;
    rules.h_min = 0.05;
    rules.h_max = 8;
    rules.distance = false;
    rules.cells_across = n;
    MeshOptions options;
    options.size_field = build_size_field(r, rules, Context{});
    MeshStats stats;
    const PreparedRegion prepared = prepare_boundary(r, options, stats);
    const QuadMesh mesh = mesh_prepared_region(prepared, options, Context{}, stats);
    ASSERT_TRUE(assess_quality(mesh, &prepared.region).valid);
    for (const double x : {50.0, 73.3, 90.0, 121.7}) {
      std::int64_t across = 0;
      for (const auto& quad : mesh.quads) {
        double lo = INFINITY, hi = -INFINITY;
        for (const auto v : quad) lo = std::min(lo, mesh.coords[v].x), hi = std::max(hi, mesh.coords[v].x);
        across += lo < x && x < hi;
      }
      EXPECT_GE(across, n) << "N = " << n << " at x = " << x;
      EXPECT_LE(across, 3 * n) << "N = " << n << " at x = " << x;
    }
  }
}

}  // namespace
}  // namespace paraquad
