// Tests of the joint optimisation of the worst quads (optimize_quads_jointly,
// quadmesh/mesher.hpp) on jittered grids: the boundary stays bitwise where it was, no quad
// around the moved vertices ends below the worst one before, the worst quad rises, and
// the result is the same bytes on a second run. The case it was written for (a quad that
// optimize_quads cannot lift) is MesherRegression.PipeBayQuadStuckAtSingleVertexOptimum.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "grid_mesh.hpp"
#include "quadmesh/mesher.hpp"
#include "quadmesh/quality.hpp"

namespace paraquad {
namespace {

double smallest(const QuadMesh& m) {
  const auto sj = scaled_jacobians(m);
  return *std::min_element(sj.begin(), sj.end());
}

/// A grid whose interior points are jittered by up to `amount` of a cell (seeded).
QuadMesh jittered_grid(int n, double amount, unsigned seed) {
  QuadMesh m = testing::grid(n);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-amount, amount);
  for (std::int64_t v = 0; v < m.n_vertices(); ++v)
    if (m.vertex_tag[v] == 0) m.coords[v] = m.coords[v] + Point{jitter(rng), jitter(rng)};
  return m;
}

TEST(OptimizeJointly, WorstQuadRisesBoundaryStaysDeterministic) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    SCOPED_TRACE(seed);
    QuadMesh m = jittered_grid(10, 0.3, seed);
    const double before = smallest(m);
    ASSERT_GT(before, 0.0);
    ASSERT_LT(before, 0.9);
    const QuadMesh start = m;
    const auto lifted = optimize_quads_jointly(m, 0.9);
    EXPECT_GT(lifted, 0);
    for (std::int64_t v = 0; v < m.n_vertices(); ++v)
      if (m.vertex_tag[v] != 0) {
        EXPECT_EQ(m.coords[v].x, start.coords[v].x);
        EXPECT_EQ(m.coords[v].y, start.coords[v].y);
      }
    EXPECT_EQ(m.quads, start.quads);
    const double after = smallest(m);
    EXPECT_GT(after, before + 0.01);
    QuadMesh again = start;
    optimize_quads_jointly(again, 0.9);
    for (std::int64_t v = 0; v < m.n_vertices(); ++v) {
      EXPECT_EQ(again.coords[v].x, m.coords[v].x);
      EXPECT_EQ(again.coords[v].y, m.coords[v].y);
    }
  }
}

// Every quad at or above `below` to start with: nothing moves.
TEST(OptimizeJointly, GoodMeshIsLeftAlone) {
  QuadMesh m = jittered_grid(8, 0.05, 7);
  const QuadMesh start = m;
  ASSERT_GE(smallest(m), 0.8);
  EXPECT_EQ(optimize_quads_jointly(m, 0.8), 0);
  for (std::int64_t v = 0; v < m.n_vertices(); ++v) {
    EXPECT_EQ(m.coords[v].x, start.coords[v].x);
    EXPECT_EQ(m.coords[v].y, start.coords[v].y);
  }
}

// No quad of the mesh ends below the smallest SJ before, whichever quads were visited
// (each search keeps a trial only when the smallest SJ of every quad it touches rises).
TEST(OptimizeJointly, NoQuadFallsBelowTheMinimumBefore) {
  for (unsigned seed = 21; seed <= 40; ++seed) {
    QuadMesh m = jittered_grid(12, 0.35, seed);
    const double before = smallest(m);
    optimize_quads_jointly(m, 0.95);
    const auto sj = scaled_jacobians(m);
    for (double x : sj) EXPECT_GE(x, before) << seed;
  }
}

}  // namespace
}  // namespace paraquad
