// Tests of step 7, the local re-meshing (detail::mend_quads), and of the closure's merge of
// a stuck facing pair that feeds it (detail::close_triangles with merge_stuck_pairs), on
// hand-made meshes whose defects are known: an inverted spot of a grid is meshed again and
// everything else is kept bit for bit; a patch that cannot be bettered, or that would be
// half the mesh, is left alone; two spots make two patches, deterministically; a strip of
// quads one cell wide with a non-convex pair of triangles in it cannot be closed without
// the merge and is closed with it. And on a real region: a Gulf of Mexico part that took
// whole-region rounds is meshed in one round and mended.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "core/context.hpp"
#include "grid_mesh.hpp"
#include "poly_reader.hpp"
#include "quadmesh/mesher.hpp"
#include "quadmesh/mesher_detail.hpp"
#include "quadmesh/quality.hpp"
#include "region/validate.hpp"

namespace paraquad {
namespace {

using testing::grid;

/// The region of grid(n): its 4n boundary vertices, the first of the mesh, as one ring.
Region grid_region(const QuadMesh& m, int n) {
  Region r;
  r.source = "grid";
  r.begin_ring(false);
  for (int i = 0; i < 4 * n; ++i) r.add_point(m.coords[i], 1);
  r.end_ring();
  validate_region(r, Context{});
  return r;
}

std::int64_t vertex_at(const QuadMesh& m, double x, double y) {
  for (std::int64_t v = 0; v < m.n_vertices(); ++v)
    if (m.coords[v].x == x && m.coords[v].y == y) return v;
  ADD_FAILURE() << "no vertex at " << x << ", " << y;
  return -1;
}

std::vector<std::int64_t> quads_below(const QuadMesh& m, double below) {
  std::vector<std::int64_t> out;
  const auto sj = scaled_jacobians(m);
  for (std::size_t q = 0; q < sj.size(); ++q)
    if (!(sj[q] > below)) out.push_back(static_cast<std::int64_t>(q));
  return out;
}

MeshOptions unit_size() {
  MeshOptions o;
  o.size = 1.0;
  return o;
}

std::set<std::pair<double, double>> positions(const QuadMesh& m) {
  std::set<std::pair<double, double>> s;
  for (const auto& p : m.coords) s.insert({p.x, p.y});
  return s;
}

TEST(MendQuads, InvertedSpotIsMeshedAgainAndTheRestKept) {
  constexpr int n = 14;
  QuadMesh m = grid(n);
  const Region region = grid_region(m, n);
  const QuadMesh before = m;
  // (7, 7) moved past (8, 8): the quad between them is inverted, its neighbours bad.
  m.coords[vertex_at(m, 7, 7)] = {8.6, 8.6};
  const auto seeds = quads_below(m, 0.0);
  ASSERT_FALSE(seeds.empty());
  const auto f = detail::mend_quads(m, seeds, 2, "grid", Sizing{1.0, nullptr}, unit_size());
  EXPECT_EQ(f.patches, 1);
  EXPECT_EQ(f.replaced, 1);
  const auto q = assess_quality(m, &region);
  EXPECT_TRUE(q.valid) << (q.problems.empty() ? "" : q.problems[0]);
  EXPECT_GT(q.sj_min, 0.4);
  // Outside the patch (two vertex rings around the bad quads, which reach (7..9, 7..9)
  // and their neighbours) every vertex is where it was, bit for bit.
  const auto now = positions(m);
  int kept = 0;
  for (const auto& p : before.coords) {
    if (std::max(std::abs(p.x - 8), std::abs(p.y - 8)) < 5) continue;
    EXPECT_TRUE(now.count({p.x, p.y})) << p.x << ", " << p.y;
    ++kept;
  }
  EXPECT_GT(kept, 100);
  // The boundary: the same vertices (ids and positions) and edges.
  EXPECT_EQ(m.boundary_edges, before.boundary_edges);
  for (int i = 0; i < 4 * n; ++i) EXPECT_EQ(m.coords[i], before.coords[i]);
}

TEST(MendQuads, PatchThatCannotBeBetteredIsLeftAsItWas) {
  QuadMesh m = grid(14);
  const QuadMesh before = m;
  // Every quad is a unit square (SJ 1): no re-meshing beats it.
  const auto f = detail::mend_quads(m, {7 * 14 + 7}, 2, "grid", Sizing{1.0, nullptr}, unit_size());
  EXPECT_EQ(f.patches, 1);
  EXPECT_EQ(f.replaced, 0);
  EXPECT_EQ(m.quads, before.quads);
  EXPECT_EQ(m.coords, before.coords);
}

TEST(MendQuads, PatchOfHalfTheMeshIsLeftToAWholeRound) {
  QuadMesh m = grid(4);
  m.coords[vertex_at(m, 2, 2)] = {3.5, 3.5};
  const QuadMesh before = m;
  const auto f = detail::mend_quads(m, quads_below(m, 0.0), 2, "grid", Sizing{1.0, nullptr}, unit_size());
  EXPECT_EQ(f.patches, 0);
  EXPECT_EQ(f.replaced, 0);
  EXPECT_EQ(m.quads, before.quads);
}

TEST(MendQuads, TwoSpotsTwoPatchesDeterministic) {
  constexpr int n = 30;
  QuadMesh m = grid(n);
  const Region region = grid_region(m, n);
  m.coords[vertex_at(m, 6, 6)] = {7.6, 7.6};
  m.coords[vertex_at(m, 22, 20)] = {20.5, 21.4};
  QuadMesh again = m;
  const auto seeds = quads_below(m, 0.0);
  const auto f = detail::mend_quads(m, seeds, 2, "grid", Sizing{1.0, nullptr}, unit_size());
  EXPECT_EQ(f.patches, 2);
  EXPECT_EQ(f.replaced, 2);
  const auto q = assess_quality(m, &region);
  EXPECT_TRUE(q.valid) << (q.problems.empty() ? "" : q.problems[0]);
  EXPECT_GT(q.sj_min, 0.4);
  detail::mend_quads(again, seeds, 2, "grid", Sizing{1.0, nullptr}, unit_size());
  EXPECT_EQ(again.quads, m.quads);
  EXPECT_EQ(again.coords, m.coords);
}

/// The links of a mixed mesh from its cells (edge k of a cell joins v[k] to v[k+1]).
void link_cells(detail::MixedMesh& mesh) {
  std::map<std::pair<std::int64_t, std::int64_t>, std::pair<std::int64_t, int>> edge;
  mesh.link.assign(mesh.cells.size(), {});
  for (std::size_t c = 0; c < mesh.cells.size(); ++c) {
    const auto& v = mesh.cells[c];
    const int s = v[3] < 0 ? 3 : 4;
    for (int k = 0; k < s; ++k) edge[{v[k], v[(k + 1) % s]}] = {static_cast<std::int64_t>(c), k};
  }
  for (std::size_t c = 0; c < mesh.cells.size(); ++c) {
    const auto& v = mesh.cells[c];
    const int s = v[3] < 0 ? 3 : 4;
    for (int k = 0; k < s; ++k)
      if (const auto it = edge.find({v[(k + 1) % s], v[k]}); it != edge.end())
        mesh.link[c][k] = {it->second.first, it->second.second};
  }
}

/// A strip of `n` cells one wide, (i, 0)-(i+1, 0)-(i+1, 1)-(i, 1), whose cell m is two
/// triangles (A, B, C) and (A, C, D) with D moved to (m + 1.5, 2): their union is not
/// convex (reflex at C), and no path joins them except across their shared edge.
detail::MixedMesh strip_with_stuck_pair(int n, int m) {
  detail::MixedMesh mesh;
  for (int i = 0; i <= n; ++i) mesh.xy.push_back({double(i), 0.0});
  for (int i = 0; i <= n; ++i)
    mesh.xy.push_back({i == m ? m + 1.5 : double(i), i == m ? 2.0 : 1.0});
  const auto bottom = [](int i) { return std::int64_t{i}; };
  const auto top = [&](int i) { return std::int64_t{n + 1 + i}; };
  for (int i = 0; i < n; ++i) {
    if (i != m) {
      mesh.cells.push_back({bottom(i), bottom(i + 1), top(i + 1), top(i)});
      continue;
    }
    mesh.cells.push_back({bottom(i), bottom(i + 1), top(i + 1), -1});
    mesh.cells.push_back({bottom(i), top(i + 1), top(i), -1});
  }
  // The union (A, B, C, D), as the merge makes it, is not convex: that is the point.
  const Point A = mesh.xy[bottom(m)], B = mesh.xy[bottom(m + 1)], C = mesh.xy[top(m + 1)],
              D = mesh.xy[top(m)];
  EXPECT_LE(scaled_jacobian(A, B, C, D), 0.0);
  link_cells(mesh);
  return mesh;
}

/// The closure of strip_with_stuck_pair(12, 5), with or without the merge of stuck pairs.
struct Closed {
  detail::MixedMesh mesh = strip_with_stuck_pair(12, 5);
  std::vector<std::array<std::int64_t, 4>> quads;
  std::vector<Point> trouble;
  bool ok = false;
  explicit Closed(bool merge_stuck_pairs) {
    std::int64_t closures = 0;
    ok = detail::close_triangles(mesh, quads, closures, trouble, merge_stuck_pairs);
  }
};

TEST(CloseTriangles, StuckFacingPairFailsWithoutTheMerge) {
  const Closed c(false);
  EXPECT_FALSE(c.ok);
  EXPECT_FALSE(c.trouble.empty());
}

TEST(CloseTriangles, StuckFacingPairIsMergedForStep7) {
  const Closed c(true);
  ASSERT_TRUE(c.ok);
  EXPECT_TRUE(c.trouble.empty());
  const auto& quads = c.quads;
  const auto& mesh = c.mesh;
  // Every cell a quad of four distinct vertices; the pair became one (non-convex) quad.
  ASSERT_EQ(quads.size(), 12u);
  int not_convex = 0;
  for (const auto& q : quads) {
    EXPECT_EQ(std::set<std::int64_t>(q.begin(), q.end()).size(), 4u);
    not_convex += scaled_jacobian(mesh.xy[q[0]], mesh.xy[q[1]], mesh.xy[q[2]], mesh.xy[q[3]]) <= 0;
  }
  EXPECT_EQ(not_convex, 1);
}

// A cvt-gp part of the Gulf of Mexico (k = 64, part 3) at 2 km: its quads below SJ 0.2 took
// soft whole-region rounds (0.193, 0.189, 0.190, 0.209); mended in patches it is one round.
TEST(MesherMend, GulfPartMeshedInOneRound) {
  Region region =
      testing::read_rings_file(std::string(PARAQUAD_TEST_DIR) + "/data/gulf64_part3.rings");
  validate_region(region, Context{});
  MeshOptions options;
  options.size = 2000;
  MeshStats stats;
  const auto prepared = prepare_boundary(region, options, stats);
  const auto mesh = mesh_prepared_region(prepared, options, Context{}, stats);
  const auto q = assess_quality(mesh, &prepared.region);
  EXPECT_TRUE(q.valid);
  EXPECT_GE(q.sj_min, 0.2);
  EXPECT_EQ(stats.refinements, 0);
  EXPECT_GE(stats.mended_patches, 1);
  // Without step 7 the same region takes whole rounds.
  options.mend_patches = false;
  MeshStats unmended;
  const auto plain = mesh_prepared_region(prepared, options, Context{}, unmended);
  EXPECT_GE(unmended.refinements, 1);
  EXPECT_EQ(unmended.mended_patches, 0);
  EXPECT_TRUE(assess_quality(plain, &prepared.region).valid);
}

}  // namespace
}  // namespace paraquad
