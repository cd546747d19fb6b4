// Seamless partitions (issue 25, PipelineOptions::seamless): separators through open water
// laid along the lattice every part lays, so that the parts' meshes join there without a
// seam of irregular vertices.
//  - every deep separator node is bitwise a node of the shared lattice, and every part's
//    rings have an even segment count;
//  - a part whose boundary runs along the lattice is meshed as the lattice itself (the
//    scanline regression: a vertex exactly on a lattice line rounded above its row and
//    emptied the rest of it);
//  - a square cut into 4 parts meshes as its sequential grid (no singular vertex), and in 16
//    parts has no interior singular vertex far from the boundary;
//  - the key at k = 64: far fewer singular vertices than without, the worst quad as good;
//  - the Gulf of Mexico at 2 km, k = 256, valid. Its first run failed (two parts' rings
//    needed repair: 32 nodes of one curve at one point): the chord repair had sampled a
//    laid curve by its nodes' projections onto its polyline. Laid curves now go back on
//    their polyline as turned ends do, and a laid curve is checked against the boundary
//    nodes it could sweep; with the second alone this test passes too, so it guards the
//    pair, not the first.
#include <gtest/gtest.h>

#include <cmath>

#include "../support/gulf.hpp"
#include "pipeline/mesh_partitioned.hpp"
#include "quadmesh/boundary_index.hpp"
#include "quadmesh/lattice_frame.hpp"
#include "quadmesh/mesher.hpp"
#include "quadmesh/quality.hpp"
#include "region/builtin.hpp"
#include "region/validate.hpp"

namespace paraquad {
namespace {

Region square(double side, int per_side) {
  Region r;
  r.source = "square";
  r.begin_ring(false, RingSource{0, 0, 0});
  const Point c[4] = {{0, 0}, {side, 0}, {side, side}, {0, side}};
  for (int s = 0; s < 4; ++s)
    for (int k = 0; k < per_side; ++k)
      r.add_point(c[s] + (static_cast<double>(k) / per_side) * (c[(s + 1) % 4] - c[s]));
  r.end_ring();
  validate_region(r, Context{});
  return r;
}

PipelineOptions seamless_options(int k, bool seamless = true) {
  PipelineOptions o;
  o.partition.k = k;
  o.seamless = seamless;
  return o;
}

/// Interior vertices (on no boundary edge) whose quad count is not 4, and of those the ones
/// farther than `far` from every boundary vertex.
std::pair<std::int64_t, std::int64_t> interior_singular(const QuadMesh& mesh, double far) {
  std::vector<int> valence(mesh.coords.size(), 0);
  for (const auto& q : mesh.quads)
    for (const auto v : q) ++valence[v];
  std::vector<std::uint8_t> on_boundary(mesh.coords.size(), 0);
  for (const auto& e : mesh.boundary_edges) on_boundary[e[0]] = on_boundary[e[1]] = 1;
  std::vector<Point> boundary;
  for (std::size_t v = 0; v < mesh.coords.size(); ++v)
    if (on_boundary[v]) boundary.push_back(mesh.coords[v]);
  std::int64_t all = 0, far_ones = 0;
  for (std::size_t v = 0; v < mesh.coords.size(); ++v) {
    if (on_boundary[v] || valence[v] == 4) continue;
    ++all;
    double d = INFINITY;
    for (const Point b : boundary) d = std::min(d, distance(b, mesh.coords[v]));
    if (d > far) ++far_ones;
  }
  return {all, far_ones};
}

TEST(Seamless, DeepSeparatorNodesAreLatticeNodesAndPartsStayEven) {
  Region region = make_builtin("builtin:key:2000");
  validate_region(region, Context{});
  Context ctx;
  ctx.threads = 2;
  const PipelineResult plan = plan_partitioned(region, seamless_options(64), ctx);
  ASSERT_TRUE(plan.lattice.has_value());
  const LatticeFrame& f = *plan.lattice;
  EXPECT_EQ(f.h, plan.sizing.h);
  const Subregions& sub = plan.subregions;
  EXPECT_GE(sub.lattice_curves, sub.n_curves * 9 / 10) << "of " << sub.n_curves;
  EXPECT_GT(sub.lattice_junctions, 0);
  const BoundaryIndex boundary(plan.prepared);
  std::int64_t deep = 0, on_lattice = 0;
  for (std::size_t id = 0; id < sub.node.size(); ++id) {
    if (!sub.node_on_separator[id] || sub.node_tag[id] != 0) continue;
    if (!boundary.clear_of(sub.node[id], 4 * f.h)) continue;
    ++deep;
    std::int64_t i = 0, j = 0;
    if (f.is_node(sub.node[id], i, j)) ++on_lattice;
  }
  ASSERT_GT(deep, 1000);
  EXPECT_GE(on_lattice, deep * 99 / 100) << deep << " deep separator nodes";
  // Every part's rings have an even number of segments (a curve is odd only between two
  // parts with a region segment, which the parity split evens).
  for (std::size_t p = 0; p < sub.part_region.size(); ++p)
    EXPECT_EQ(sub.part_region[p].n_points() % 2, 0) << "part " << p;
}

// A square on the lattice (its boundary every lattice node of its sides, spacing h; h and
// the frame's origin not exact in binary) meshed with that lattice: the lattice itself,
// n × n quads, every interior vertex regular. The scanline test lost rows when a boundary
// vertex exactly on a lattice line rounded above its row (odd crossings: the rest of that
// line outside), and a part there was meshed with quads half again as tall.
TEST(Seamless, PartOnTheLatticeIsMeshedAsTheLattice) {
  LatticeFrame f;
  f.h = 0.1;
  f.u0 = 0.05;
  f.v0 = -0.35;
  const int n = 30;
  Region r;
  r.source = "lattice square";
  r.begin_ring(false, RingSource{0, 0, 0});
  const std::int64_t i0 = 3, j0 = 7;
  for (int k = 0; k < n; ++k) r.add_point(f.node(i0 + k, j0));
  for (int k = 0; k < n; ++k) r.add_point(f.node(i0 + n, j0 + k));
  for (int k = 0; k < n; ++k) r.add_point(f.node(i0 + n - k, j0 + n));
  for (int k = 0; k < n; ++k) r.add_point(f.node(i0, j0 + n - k));
  r.end_ring();
  validate_region(r, Context{});
  MeshOptions o;
  o.size = f.h;
  o.lattice_frame = f;
  o.rowless_vertices.assign(static_cast<std::size_t>(r.n_points()), 1);
  MeshStats stats;
  PreparedRegion prepared = prepare_boundary(r, o, stats);
  ASSERT_EQ(prepared.region.n_points(), r.n_points());  // kept as given
  ASSERT_EQ(prepared.sizing.h, f.h);
  const QuadMesh mesh = mesh_prepared_region(prepared, o, Context{}, stats);
  EXPECT_EQ(mesh.n_quads(), n * n);
  EXPECT_EQ(interior_singular(mesh, 0).first, 0);
  EXPECT_GT(assess_quality(mesh, &prepared.region).sj_min, 0.999);
}

// The square (100 × 100, 50 segments a side, h = 2) cut into 4 parts meshes as the
// sequential mesh does, as its 50 × 50 grid: 2 500 square quads, no singular vertex. Before
// the lattice followed the square's sides (quadmesh/lattice_frame.hpp) and curves between
// two coastal parts could be odd, each separator end ran to the side in 4 chords of 2.5
// (every curve was kept even: 25 steps do not fit) and each part was evened by a parity
// split: 2 626 quads, 23 interior singular vertices (38 before the phase).
TEST(Seamless, SquareInFourPartsIsTheSequentialGrid) {
  const Region region = square(100, 50);
  Context ctx;
  ctx.threads = 2;
  const PipelineResult r = mesh_partitioned(region, seamless_options(4), ctx);
  const MeshQuality q = assess_quality(r.mesh, &r.prepared);
  ASSERT_TRUE(q.valid) << (q.problems.empty() ? "" : q.problems.front());
  EXPECT_EQ(r.subregions.lattice_curves, r.subregions.n_curves);
  EXPECT_EQ(r.subregions.parity_splits, 0);
  // The separators run on x = 48 and y = 50, meeting in two junctions a step apart: two
  // curves of 25 steps (odd), the others even.
  EXPECT_EQ(r.subregions.lattice_odd_curves, 2);
  EXPECT_EQ(r.subregions.lattice_even_fallback, 0);
  EXPECT_EQ(r.mesh.n_quads(), 2500);
  EXPECT_EQ(q.singularities, 0);
  EXPECT_EQ(q.singularities_boundary, 0);
  EXPECT_GT(q.sj_min, 0.999);
}

// The same square cut into 16 parts: no interior singular vertex farther than 5 h from the
// boundary (without --seamless every separator leaves a seam of them), and at most 12 in
// all (the command line on the same square as GeoJSON: 8; 74 before curves between coastal
// parts could be odd; the issue asks for none: those left are at separator ends on the
// sides, where a curve meets a side a lattice step off the line it runs along, and at the
// parity splits that leaves).
TEST(Seamless, SquareInSixteenPartsHasNoSeamInItsCore) {
  const Region region = square(100, 50);
  Context ctx;
  ctx.threads = 2;
  const PipelineResult with = mesh_partitioned(region, seamless_options(16), ctx);
  const PipelineResult without = mesh_partitioned(region, seamless_options(16, false), ctx);
  const MeshQuality q = assess_quality(with.mesh, &with.prepared);
  ASSERT_TRUE(q.valid) << (q.problems.empty() ? "" : q.problems.front());
  EXPECT_EQ(with.subregions.lattice_curves, with.subregions.n_curves);
  const double h = with.sizing.h;
  const auto [all_with, far_with] = interior_singular(with.mesh, 5 * h);
  const auto [all_without, far_without] = interior_singular(without.mesh, 5 * h);
  EXPECT_EQ(far_with, 0) << all_with << " interior singular vertices";
  EXPECT_LE(q.singularities, 12) << all_with << " interior vertices not of 4 quads";
  EXPECT_GT(far_without, 20);
  EXPECT_LT(all_with, all_without);
}

// builtin:key at k = 64 (its default size): without --seamless 3 102 interior singular
// vertices against 1 110 sequential (×2.79); with it 1 357 (×1.22) when written, 1 423 (×1.29)
// before curves between coastal parts could be odd (the target is ×1.2: this bound
// is what is achieved, so that a regression fails).
TEST(Seamless, KeyAtK64HasFewerSingularVerticesAndAsGoodAWorstQuad) {
  Region region = make_builtin("builtin:key");
  validate_region(region, Context{});
  Context ctx;
  ctx.threads = 2;
  MeshStats stats;
  const QuadMesh sequential = mesh_region(region, MeshOptions{}, ctx, stats);
  const MeshQuality s = assess_quality(sequential, nullptr);
  const PipelineResult r = mesh_partitioned(region, seamless_options(64), ctx);
  const MeshQuality q = assess_quality(r.mesh, &r.prepared);
  ASSERT_TRUE(q.valid) << (q.problems.empty() ? "" : q.problems.front());
  EXPECT_LE(static_cast<double>(q.singularities), 1.25 * static_cast<double>(s.singularities))
      << q.singularities << " against " << s.singularities << " sequential";
  EXPECT_GE(q.sj_min, s.sj_min - 0.05);
  EXPECT_GE(q.sj_mean, s.sj_mean - 0.01);
}

TEST(SeamlessGulf, K256AtTwoKilometresIsValid) {
  Region region = test::gulf_region();
  Context ctx;
  ctx.threads = 2;
  PipelineOptions o = seamless_options(256);
  o.mesh.size = 2000;
  const PipelineResult r = mesh_partitioned(region, o, ctx);
  for (const auto& p : r.per_part)
    ASSERT_TRUE(p.error.empty()) << "part " << p.part << ": " << p.error;
  const MeshQuality q = assess_quality(r.mesh, &r.prepared);
  EXPECT_TRUE(q.valid) << (q.problems.empty() ? "" : q.problems.front());
  EXPECT_GT(r.subregions.lattice_curves, r.subregions.n_curves / 2);
  EXPECT_GE(q.sj_min, 0.2 - 0.05);
}

}  // namespace
}  // namespace paraquad
