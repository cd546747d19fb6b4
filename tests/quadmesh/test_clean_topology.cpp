// Tests of the topological clean-up (clean_topology, quadmesh/mesher.hpp) on hand-made
// grids whose defects are known: an edge rotated out of a grid comes back (4 singular
// vertices → 0, the same quads), a vertex split into a quad is collapsed (4 → 0, one quad
// fewer), a grid with many random defects and jittered points keeps its boundary bitwise,
// its minimum SJ and its validity while its singularities fall; and on the built-in shapes
// the mesher's own figures: fewer interior singularities than Gmsh 4.8's all-quad mesh of
// the same boundary (bench/RESULTS.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <vector>

#include "core/context.hpp"
#include "grid_mesh.hpp"
#include "quadmesh/mesher.hpp"
#include "quadmesh/quality.hpp"
#include "region/builtin.hpp"
#include "region/validate.hpp"

namespace paraquad {
namespace {

using Quad = std::array<std::int64_t, 4>;
using testing::grid;

std::int64_t vertex_at(const QuadMesh& m, double x, double y) {
  for (std::int64_t v = 0; v < m.n_vertices(); ++v)
    if (m.coords[v].x == x && m.coords[v].y == y) return v;
  ADD_FAILURE() << "no vertex at " << x << ", " << y;
  return -1;
}
std::int64_t quad_with(const QuadMesh& m, std::int64_t a, std::int64_t b) {
  for (std::int64_t q = 0; q < m.n_quads(); ++q) {
    const auto& v = m.quads[q];
    for (int k = 0; k < 4; ++k)
      if (v[k] == a && v[(k + 1) % 4] == b) return q;
  }
  return -1;
}
/// The quads as sets of corner positions (ids change with a collapse).
std::set<std::set<std::pair<double, double>>> shape(const QuadMesh& m) {
  std::set<std::set<std::pair<double, double>>> s;
  for (const auto& q : m.quads) {
    std::set<std::pair<double, double>> c;
    for (auto v : q) c.insert({m.coords[v].x, m.coords[v].y});
    s.insert(c);
  }
  return s;
}
/// Rotates the edge (u, v) of quads A = (u, v, x, y) and B = (v, u, z, w) to the diagonal
/// x–z of their hexagon: u and v lose a quad, x and z gain one.
void rotate(QuadMesh& m, std::int64_t u, std::int64_t v) {
  const auto qa = quad_with(m, u, v), qb = quad_with(m, v, u);
  ASSERT_GE(qa, 0);
  ASSERT_GE(qb, 0);
  Quad A = m.quads[qa], B = m.quads[qb];
  std::rotate(A.begin(), std::find(A.begin(), A.end(), u), A.end());
  std::rotate(B.begin(), std::find(B.begin(), B.end(), v), B.end());
  const auto x = A[2], y = A[3], z = B[2], w = B[3];
  m.quads[qa] = {x, y, u, z};
  m.quads[qb] = {z, w, v, x};
}
/// Splits interior vertex v (of four quads, edge neighbours W, S, E, N) into a left and a
/// right copy with a new quad (left, S, right, N) between them: both copies of valence 3,
/// N and S of valence 5.
void split(QuadMesh& m, std::int64_t v) {
  const Point p = m.coords[v];
  const auto left = m.n_vertices();
  m.coords.push_back({p.x - 0.3, p.y});
  m.vertex_tag.push_back(0);
  m.coords[v] = {p.x + 0.3, p.y};  // v is the right copy
  for (auto& q : m.quads)
    for (auto& c : q)
      if (c == v) {
        Point centre{};
        for (auto k : q) centre = centre + 0.25 * m.coords[k];
        if (centre.x < p.x) c = left;
      }
  const auto n = vertex_at(m, p.x, p.y + 1), s = vertex_at(m, p.x, p.y - 1);
  m.quads.push_back({left, s, v, n});
  m.quad_part.push_back(0);
}

MeshQuality measure(const QuadMesh& m) { return assess_quality(m, nullptr); }

TEST(CleanTopology, RotatedEdgeIsRotatedBack) {
  const QuadMesh square = grid(8);
  QuadMesh m = square;
  rotate(m, vertex_at(m, 4, 3), vertex_at(m, 4, 4));
  const auto before = measure(m);
  ASSERT_EQ(before.singularities, 4);
  EXPECT_GE(clean_topology(m, 4), 1);
  const auto after = measure(m);
  EXPECT_TRUE(after.valid);
  EXPECT_EQ(after.singularities, 0);
  EXPECT_EQ(m.n_quads(), 64);
  EXPECT_EQ(shape(m), shape(square));
}

TEST(CleanTopology, SplitVertexIsCollapsed) {
  QuadMesh m = grid(8);
  split(m, vertex_at(m, 4, 4));
  const auto before = measure(m);
  ASSERT_TRUE(before.valid);
  ASSERT_EQ(before.singularities, 4);
  ASSERT_EQ(m.n_quads(), 65);
  EXPECT_EQ(clean_topology(m, 4), 1);
  const auto after = measure(m);
  EXPECT_TRUE(after.valid);
  EXPECT_EQ(after.singularities, 0);
  EXPECT_EQ(m.n_quads(), 64);
  EXPECT_EQ(m.n_vertices(), 81);
  // The merged vertex goes back to the middle: the grid again, after the local relaxation.
  for (const auto& p : m.coords) {
    EXPECT_NEAR(p.x, std::round(p.x), 1e-9);
    EXPECT_NEAR(p.y, std::round(p.y), 1e-9);
  }
}

/// grid(n) with up to `tries` random defects (rotated edges, split vertices) more than
/// `apart` cells apart (2: each is as made), and every interior vertex jittered.
QuadMesh defected_grid(unsigned seed, int n, int tries, int apart = 2) {
  QuadMesh m = grid(n);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> cell(3, n - 4);
  std::set<std::pair<int, int>> used;
  for (int k = 0; k < tries; ++k) {
    const int i = cell(rng), j = cell(rng);
    bool near = false;
    for (auto [a, b] : used) near = near || (std::abs(a - i) <= apart && std::abs(b - j) <= apart);
    if (near) continue;
    // Every vertex the defect moves or reads still at its grid point (a defect next to
    // another may have moved it).
    bool in_place = true;
    for (auto [di, dj] : {std::pair{0, 0}, {1, 0}, {0, 1}, {0, -1}, {-1, 0}})
      in_place = in_place && std::any_of(m.coords.begin(), m.coords.end(),
                                         [&](Point p) { return p.x == i + di && p.y == j + dj; });
    if (!in_place) continue;
    used.insert({i, j});
    if (rng() % 2) {
      // A rotated edge leaves u and v between collinear neighbours: each is moved away
      // from the other, which makes all quads there convex again.
      const bool across = rng() % 2;
      const auto u = vertex_at(m, i, j), v = vertex_at(m, i + (across ? 1 : 0), j + !across);
      rotate(m, u, v);
      const Point d = 0.3 * (m.coords[v] - m.coords[u]);
      m.coords[u] = m.coords[u] - d;
      m.coords[v] = m.coords[v] + d;
    } else {
      split(m, vertex_at(m, i, j));
    }
  }
  std::uniform_real_distribution<double> jitter(-0.08, 0.08);
  for (std::int64_t v = 0; v < m.n_vertices(); ++v)
    if (m.vertex_tag[v] == 0) m.coords[v] = m.coords[v] + Point{jitter(rng), jitter(rng)};
  return m;
}

TEST(CleanTopology, BoundaryAndMinimumKeptUnderRandomDefects) {
  for (const unsigned seed : {1u, 2u, 3u, 4u, 5u}) {
    QuadMesh m = defected_grid(seed, 24, 12);
    const auto before = measure(m);
    ASSERT_TRUE(before.valid) << "seed " << seed;
    const std::vector<Point> boundary(m.coords.begin(), m.coords.begin() + 96);
    clean_topology(m, 4);
    const auto after = measure(m);
    EXPECT_TRUE(after.valid) << "seed " << seed;
    EXPECT_LT(after.singularities, before.singularities) << "seed " << seed;
    EXPECT_GE(after.sj_min, before.sj_min) << "seed " << seed;
    EXPECT_EQ(after.n_boundary_edges, 96);
    for (std::size_t i = 0; i < boundary.size(); ++i) {
      EXPECT_EQ(m.coords[i].x, boundary[i].x);
      EXPECT_EQ(m.coords[i].y, boundary[i].y);
      EXPECT_EQ(m.vertex_tag[i], 1);
    }
    for (const auto& e : m.boundary_edges) {
      EXPECT_LT(e[0], 96);
      EXPECT_LT(e[1], 96);
    }
  }
}

// A sweep searches again only near the changes kept since a vertex's last search: the same
// result, bit for bit, as searching around every irregular vertex in every sweep. Dense
// defects (a 60 x 60 grid, up to 1 500 tries, next to each other) so that later sweeps have
// work: with a radius of 3 instead of 6 the results differ.
TEST(CleanTopology, SkippedSearchesChangeNothing) {
  for (const unsigned seed : {7u, 8u, 9u}) {
    QuadMesh skipping = defected_grid(seed, 60, 1500, 1);
    QuadMesh every = skipping;
    ASSERT_TRUE(measure(skipping).valid) << "seed " << seed;
    const auto kept = clean_topology(skipping, 4);
    EXPECT_EQ(clean_topology(every, 4, true), kept) << "seed " << seed;
    EXPECT_GT(kept, 20) << "seed " << seed;
    EXPECT_EQ(skipping.quads, every.quads) << "seed " << seed;
    EXPECT_EQ(skipping.coords, every.coords) << "seed " << seed;
  }
}

// Gmsh 4.8, Frontal-Delaunay for quads + blossom full-quad, on the same prepared boundary
// (bench/RESULTS.md, `bash bench/mesh_vs_gmsh.sh`): 5 245 interior singular vertices on
// builtin:key:4000, 2 184 on builtin:pipe:4000. Before this clean-up the mesher had 3 506
// and 2 707.
TEST(CleanTopology, FewerInteriorSingularitiesThanGmshOnKeyAndPipe) {
  const Context ctx;
  for (const auto& [name, gmsh] :
       {std::pair{"builtin:key:4000", 5245}, std::pair{"builtin:pipe:4000", 2184}}) {
    Region region = make_builtin(name);
    validate_region(region, ctx);
    const MeshOptions options;
    MeshStats stats;
    const QuadMesh mesh = mesh_region(region, options, ctx, stats);
    const auto q = measure(mesh);
    EXPECT_TRUE(q.valid) << name;
    EXPECT_LT(q.singularities, gmsh) << name;
    EXPECT_GE(q.sj_min, 0.4) << name;
    EXPECT_GE(q.sj_mean, 0.97) << name;
  }
}

}  // namespace
}  // namespace paraquad
