// Property test of partition_region on random regions (star outer rings with star holes,
// tests/support/random_regions.hpp): for every method that promises connected parts
// (cvt-gp without, with the default and with a strong angle term; metis; madd), every part is one
// edge-connected piece, computed from the tessellation's edges; cvt-gp also keeps every part inside
// its balance window and k parts exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "../support/random_regions.hpp"
#include "partition/figures.hpp"
#include "pipeline/partition_region.hpp"

namespace paraquad {
namespace {

struct Case {
  Region region;
  std::int64_t cells = 0;
  int k = 0;
};

/// Case `seed`: a random star region, 150..600 CVT cells, k in [2, cells / 25].
Case random_partition_case(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Case c;
  c.region = testing::validated(testing::random_star_shape(rng, "random:" + std::to_string(seed)));
  c.cells = std::uniform_int_distribution<std::int64_t>(150, 600)(rng);
  c.k = std::uniform_int_distribution<int>(2, static_cast<int>(c.cells / 25))(rng);
  return c;
}

/// Max over parts of |A_i / (A / k) − 1|.
double max_area_deviation(const PartitionFigures& f) {
  double total = 0.0;
  for (const double a : f.areas) total += a;
  const double ideal = total / static_cast<double>(f.areas.size());
  double d = 0.0;
  for (const double a : f.areas) d = std::max(d, std::abs(a / ideal - 1.0));
  return d;
}

TEST(RandomRegions, EveryPartConnectedForEveryMethodAndK) {
  const int n_cases = 24;
  int with_holes = 0;
  for (int seed = 1; seed <= n_cases; ++seed) {
    const Case c = random_partition_case(static_cast<std::uint64_t>(seed));
    with_holes += c.region.n_rings() > 1;
    // "cvt-gp" alone: the default angle weight; "cvt-gp:L": --angle-weight L.
    for (const std::string method : {"cvt-gp:0", "cvt-gp", "cvt-gp:0.5", "metis", "madd"}) {
      SCOPED_TRACE(c.region.source + " " + method + " k=" + std::to_string(c.k) +
                   " cells=" + std::to_string(c.cells));
      PartitionOptions o;
      o.method = method.substr(0, method.find(':'));
      if (const auto colon = method.find(':'); colon != std::string::npos)
        o.angle_weight = std::stod(method.substr(colon + 1));
      o.k = c.k;
      o.cvt.cells = c.cells;
      o.cvt.iterations = 30;
      o.cvt.jitter = 0.5;  // with the context's seed: a different start per case
      const RegionPartition rp = partition_region(c.region, settle_sizing(c.region, 0.0), o,
                                                  Context{1, static_cast<std::uint64_t>(seed)});
      const PartitionFigures& f = rp.figures;
      EXPECT_TRUE(f.connected);
      // Computed, not assumed: one component per part from the tessellation itself.
      const std::vector<std::int64_t> comps = part_components(rp.tessellation, rp.partition);
      EXPECT_TRUE(std::all_of(comps.begin(), comps.end(), [](std::int64_t n) { return n == 1; }));
      ASSERT_EQ(f.areas.size(), static_cast<std::size_t>(c.k));
      EXPECT_TRUE(std::all_of(f.areas.begin(), f.areas.end(), [](double a) { return a > 0; }));
      if (o.method == "cvt-gp") {
        std::string notes;
        for (const std::string& n : rp.report.notes) notes += n + "; ";
        EXPECT_TRUE(rp.report.balanced) << notes;
        EXPECT_LE(max_area_deviation(f), o.imbalance + 1e-9) << notes;
      }
    }
  }
  EXPECT_GE(with_holes, n_cases / 2);  // the generator really makes holes
}

// Regression (bug "angle term costs balance", found by the test above): on random:4 with
// 165 cells and k = 6, the angle term folded into the bisection weights steered the first
// cut so that a later bisection missed its window (max deviation 0.069 > 0.045) where the
// plain partition balanced. The plain bisections with the term in the k-way refinement
// are now taken instead.
TEST(RandomRegions, AngleTermNeverCostsTheBalanceOfThePlainPartition) {
  const Case c = random_partition_case(4);
  ASSERT_EQ(c.cells, 165);
  PartitionOptions o;
  o.angle_weight = 0.0;
  o.k = 6;
  o.cvt.cells = c.cells;
  o.cvt.iterations = 30;
  o.cvt.jitter = 0.5;
  const Context ctx{1, 4};
  const RegionPartition plain = partition_region(c.region, settle_sizing(c.region, 0.0), o, ctx);
  o.angle_weight = 0.5;
  const RegionPartition angle = partition_region(c.region, settle_sizing(c.region, 0.0), o, ctx);
  ASSERT_TRUE(plain.report.balanced);
  EXPECT_TRUE(angle.report.balanced);
  EXPECT_LE(max_area_deviation(angle.figures), o.imbalance + 1e-9);
  const bool fell_back = std::any_of(
      angle.report.notes.begin(), angle.report.notes.end(),
      [](const std::string& n) { return n.find("kept the plain") != std::string::npos; });
  EXPECT_TRUE(fell_back);
  EXPECT_LE(angle.figures.delta_theta, plain.figures.delta_theta);
}

}  // namespace
}  // namespace paraquad
