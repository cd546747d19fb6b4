// Quality figures and validity (SPEC §2) on hand-made meshes with known answers.
#include <gtest/gtest.h>

#include <cmath>

#include "quadmesh/quality.hpp"

namespace paraquad {
namespace {

QuadMesh make_mesh(std::vector<Point> coords, std::vector<std::array<std::int64_t, 4>> quads) {
  QuadMesh m;
  m.coords = std::move(coords);
  m.quads = std::move(quads);
  m.vertex_tag.assign(m.coords.size(), 0);
  m.quad_part.assign(m.quads.size(), 0);
  return m;
}

/// The (n x n) grid of unit squares on [0, n]², vertex (i, j) = j (n + 1) + i.
QuadMesh grid(int n) {
  std::vector<Point> xy;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) xy.push_back({double(i), double(j)});
  std::vector<std::array<std::int64_t, 4>> q;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const std::int64_t v = j * (n + 1) + i;
      q.push_back({v, v + 1, v + n + 2, v + n + 1});
    }
  return make_mesh(xy, q);
}

Region rectangle(double w, double h) {
  Region r;
  r.source = "rectangle";
  r.begin_ring(false);
  for (Point p : {Point{0, 0}, Point{w, 0}, Point{w, h}, Point{0, h}}) r.add_point(p);
  r.end_ring();
  r.ring_parent = {-1};
  return r;
}

bool has_problem(const MeshQuality& q, const std::string& words) {
  for (const auto& p : q.problems)
    if (p.find(words) != std::string::npos) return true;
  return false;
}

TEST(Quality, ScaledJacobianOfKnownShapes) {
  EXPECT_DOUBLE_EQ(scaled_jacobian({0, 0}, {2, 0}, {2, 1}, {0, 1}), 1.0);
  // A rhombus with 60° and 120° corners: SJ = sin 60°.
  const double s = std::sqrt(3.0) / 2;
  EXPECT_NEAR(scaled_jacobian({0, 0}, {1, 0}, {1.5, s}, {0.5, s}), s, 1e-15);
  // Clockwise (inverted) and non-convex quads are <= 0; a collapsed edge is -1.
  EXPECT_LT(scaled_jacobian({0, 0}, {0, 1}, {1, 1}, {1, 0}), 0.0);
  EXPECT_LT(scaled_jacobian({0, 0}, {2, 0}, {0.5, 0.5}, {0, 2}), 0.0);
  EXPECT_EQ(scaled_jacobian({0, 0}, {0, 0}, {1, 1}, {0, 1}), -1.0);
}

TEST(Quality, TwoByTwoGridIsPerfect) {
  const auto region = rectangle(2, 2);
  const auto q = assess_quality(grid(2), &region);
  EXPECT_TRUE(q.valid) << (q.problems.empty() ? "" : q.problems[0]);
  EXPECT_EQ(q.n_vertices, 9);
  EXPECT_EQ(q.n_quads, 4);
  EXPECT_EQ(q.sj_mean, 1.0);
  EXPECT_EQ(q.sj_std, 0.0);
  EXPECT_EQ(q.sj_min, 1.0);
  EXPECT_EQ(q.inverted, 0);
  EXPECT_EQ(q.singularities, 0);
  EXPECT_EQ(q.singularities_boundary, 0);
  EXPECT_EQ(q.n_boundary_edges, 8);
  EXPECT_EQ(q.n_boundary_loops, 1);
  EXPECT_EQ(q.mesh_area, 4.0);
  EXPECT_EQ(q.area_rel_diff, 0.0);
  EXPECT_FALSE(q.clockwise);
}

TEST(Quality, ClockwiseMeshIsFlippedAndReported) {
  auto m = grid(2);
  for (auto& v : m.quads) std::swap(v[1], v[3]);
  const auto q = assess_quality(m, nullptr);
  EXPECT_TRUE(q.clockwise);
  EXPECT_TRUE(q.valid);
  EXPECT_EQ(q.sj_min, 1.0);
}

// Three quads on [0,2]², two of them meeting at the corner (0,0): one interior vertex of
// valence 3 and one boundary vertex with two quads at a right angle.
TEST(Quality, ExactFiguresOfAnIrregularMesh) {
  const auto m = make_mesh({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}, {2, 2}},
                           {{0, 1, 2, 3}, {0, 3, 4, 5}, {3, 2, 6, 4}});
  const auto region = rectangle(2, 2);
  const auto q = assess_quality(m, &region);
  EXPECT_TRUE(q.valid) << (q.problems.empty() ? "" : q.problems[0]);
  const double r = 1 / std::sqrt(2.0);
  EXPECT_NEAR(q.sj_min, r, 1e-15);
  EXPECT_NEAR(q.sj_mean, (2 * r + 1) / 3, 1e-15);
  const double mean = (2 * r + 1) / 3;
  EXPECT_NEAR(q.sj_std, std::sqrt((2 * (r - mean) * (r - mean) + (1 - mean) * (1 - mean)) / 3),
              1e-15);
  EXPECT_EQ(q.singularities, 1);
  EXPECT_EQ(q.singularities_boundary, 1);
  ASSERT_EQ(q.singular_vertices.size(), 2u);
  EXPECT_EQ(q.singular_vertices[0].vertex, 0);
  EXPECT_TRUE(q.singular_vertices[0].on_boundary);
  EXPECT_EQ(q.singular_vertices[1].vertex, 3);
  EXPECT_EQ(q.singular_vertices[1].valence, 3);
}

// A 3×1 strip whose middle quad is listed clockwise: one inverted quad, and its two
// interior edges are traversed the same way by both neighbours.
TEST(Quality, OneInvertedQuad) {
  const auto m = make_mesh({{0, 0}, {1, 0}, {2, 0}, {3, 0}, {0, 1}, {1, 1}, {2, 1}, {3, 1}},
                           {{0, 1, 5, 4}, {1, 5, 6, 2}, {2, 3, 7, 6}});
  const auto region = rectangle(3, 1);
  const auto q = assess_quality(m, &region);
  EXPECT_FALSE(q.valid);
  EXPECT_EQ(q.inverted, 1);
  EXPECT_EQ(q.quad_sj[1], -1.0);
  EXPECT_EQ(q.quad_sj[0], 1.0);
  EXPECT_TRUE(has_problem(q, "1 quads have SJ <= 0"));
  EXPECT_TRUE(has_problem(q, "2 interior edges with inconsistent orientation"));
}

// The centre of the 2×2 grid pulled past the far corner: the mesh folds over (one quad
// inverted, two non-convex), while the signed areas still add up to the region's, so the
// area check alone would not see it.
TEST(Quality, FoldedMesh) {
  auto m = grid(2);
  m.coords[4] = {2.2, 2.2};
  const auto region = rectangle(2, 2);
  const auto q = assess_quality(m, &region);
  EXPECT_FALSE(q.valid);
  EXPECT_EQ(q.inverted, 3);
  EXPECT_GT(q.quad_sj[0], 0.0);
  EXPECT_TRUE(has_problem(q, "SJ <= 0"));
  EXPECT_NEAR(q.area_rel_diff, 0.0, 1e-15);
}

// Two quads side by side that do not share their vertices: the common edge is two
// overlapping boundary edges.
TEST(Quality, NonConformingPair) {
  const auto m = make_mesh({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {1, 0}, {2, 0}, {2, 1}, {1, 1}},
                           {{0, 1, 2, 3}, {4, 5, 6, 7}});
  const auto q = assess_quality(m, nullptr);
  EXPECT_FALSE(q.valid);
  EXPECT_TRUE(has_problem(q, "cross, touch or overlap"));
  EXPECT_EQ(q.n_boundary_loops, 2);
}

// One tall quad beside two short ones: the middle vertex (1, 1) hangs on the tall quad's
// edge.
TEST(Quality, TJunction) {
  const auto m = make_mesh({{0, 0}, {1, 0}, {1, 2}, {0, 2}, {2, 0}, {2, 1}, {1, 1}, {2, 2}},
                           {{0, 1, 2, 3}, {1, 4, 5, 6}, {6, 5, 7, 2}});
  const auto region = rectangle(2, 2);
  const auto q = assess_quality(m, &region);
  EXPECT_FALSE(q.valid);
  EXPECT_TRUE(has_problem(q, "cross, touch or overlap"));
  EXPECT_EQ(q.inverted, 0);
  EXPECT_NEAR(q.area_rel_diff, 0.0, 1e-15);  // the area is right: only conformity is wrong
}

TEST(Quality, MeshOffItsRegion) {
  const auto region = rectangle(2.5, 2);
  const auto q = assess_quality(grid(2), &region);
  EXPECT_FALSE(q.valid);
  EXPECT_NEAR(q.area_rel_diff, 1.0 / 5.0, 1e-15);
  EXPECT_EQ(q.boundary_vertices_off_region, 1);  // (2, 1); (2, 0) and (2, 2) lie on its edges
  EXPECT_TRUE(has_problem(q, "off the region boundary"));
  EXPECT_TRUE(has_problem(q, "area differs"));
}

TEST(Quality, OneLoopPerRegionRing) {
  Region r = rectangle(2, 2);
  r.begin_ring(true);  // a hole the mesh does not have
  for (Point p : {Point{0.5, 0.5}, Point{0.5, 0.6}, Point{0.6, 0.6}}) r.add_point(p);
  r.end_ring();
  r.ring_parent = {-1, 0};
  const auto q = assess_quality(grid(2), &r);
  EXPECT_TRUE(has_problem(q, "1 boundary loops for 2 region rings"));
}

TEST(Quality, EdgeSharedByThreeQuadsAndUnusedVertex) {
  auto m = grid(1);
  m.coords.push_back({1, -1});
  m.coords.push_back({0, -1});
  m.coords.push_back({5, 5});       // used by no quad
  m.quads.push_back({0, 1, 4, 5});  // folds under the first quad's edge 0-1... twice
  m.quads.push_back({0, 1, 4, 5});
  const auto q = assess_quality(m, nullptr);
  EXPECT_FALSE(q.valid);
  EXPECT_TRUE(has_problem(q, "more than two quads"));
  EXPECT_TRUE(has_problem(q, "used by no quad"));
}

TEST(Quality, NonQuadElementsAndEmptyMesh) {
  auto m = grid(1);
  m.n_non_quad_elements = 2;
  EXPECT_TRUE(has_problem(assess_quality(m, nullptr), "2 elements are not quads"));
  EXPECT_TRUE(has_problem(assess_quality(QuadMesh{}, nullptr), "no quads"));
}

}  // namespace
}  // namespace paraquad
