// Tests of the subregions (pipeline/subregions.hpp) on a real coastline: every part's rings
// are simple and touch neither themselves nor each other, however close the separators pass
// to the islands.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "../support/gulf.hpp"
#include "../support/tessellations.hpp"
#include "io/region_io.hpp"
#include "partition/part_geometry.hpp"
#include "pipeline/mesh_partitioned.hpp"
#include "pipeline/subregions.hpp"
#include "quadmesh/boundary_index.hpp"
#include "region/validate.hpp"

namespace paraquad {
namespace {

// Every part ring of `sub` passes validate_region unchanged; returns the failures.
int invalid_parts(const Subregions& sub) {
  int bad = 0;
  for (std::size_t p = 0; p < sub.part_region.size(); ++p) {
    Region r = sub.part_region[p];
    const auto n = r.n_points();
    Context quiet;
    try {
      const auto s = validate_region(r, quiet);
      EXPECT_EQ(r.n_points(), n) << "part " << p << ": repaired";
      EXPECT_EQ(s.rings_reversed, 0) << "part " << p;
    } catch (const std::exception& e) {
      ++bad;
      ADD_FAILURE() << "part " << p << ": " << e.what();
    }
  }
  return bad;
}

// A separator bends around an islet: its polyline (0 → bend → top) is inside the region,
// but the chord between the samples either side of the bend cuts the islet. The curve is
// sampled finer until no chord crosses; both parts keep the same nodes.
TEST(Subregions, ChordAcrossAnIsletIsSampledFiner) {
  const std::vector<Point> islet{{5.55, 2.45}, {5.55, 2.6}, {5.7, 2.5}};  // clockwise
  const std::vector<Point> left{{0, 0}, {5, 0}, {5.8, 2.5}, {5, 4}, {0, 4}};
  const std::vector<Point> right{{5, 0}, {10, 0}, {10, 4}, {5, 4}, {5.8, 2.5}};
  Tessellation t = test::make_tessellation({{left, islet}, {right}});
  t.vertex_on_boundary.assign(t.n_vertices(), 0);
  for (std::int64_t e = 0; e < t.n_edges(); ++e)
    if (t.edge_cells[e][0] < 0 || t.edge_cells[e][1] < 0)
      t.vertex_on_boundary[t.edge_vertices[e][0]] = t.vertex_on_boundary[t.edge_vertices[e][1]] = 1;
  Region region;
  region.source = "islet";
  region.begin_ring(false, RingSource{0, 0, 0});
  for (const Point p : std::vector<Point>{{0, 0}, {10, 0}, {10, 4}, {0, 4}}) region.add_point(p);
  region.end_ring();
  region.begin_ring(true, RingSource{0, 0, 1});
  for (const Point p : islet) region.add_point(p);
  region.end_ring();
  Partition partition;
  partition.k = 2;
  partition.part = {0, 1};
  const Subregions sub = build_subregions(region, t, partition, 2.0);
  EXPECT_GE(sub.repaired_curves, 1);
  EXPECT_EQ(invalid_parts(sub), 0);
  // The separator's nodes: every node on a separator is in both parts' rings.
  for (std::size_t id = 0; id < sub.node.size(); ++id) {
    if (!sub.node_on_separator[id]) continue;
    for (int p = 0; p < 2; ++p)
      EXPECT_NE(std::find(sub.part_node[p].begin(), sub.part_node[p].end(),
                          static_cast<std::int64_t>(id)),
                sub.part_node[p].end())
          << "node " << id << " part " << p;
  }
  // No node is left unused by the finer sampling.
  std::vector<int> used(sub.node.size(), 0);
  for (const auto& nodes : sub.part_node)
    for (const auto id : nodes) used[id] = 1;
  EXPECT_EQ(std::count(used.begin(), used.end(), 0), 0);
}

// Regression (gulf_1e7_part_ring_touches_itself): at h = 480 m the mesher refused parts of
// the Gulf of Mexico ("the ring intersects or touches itself"): k = 64, part 46 — two
// separator ends on either side of an islet's corner snapped to that corner, squeezing the
// neighbour's stretch of coast to a point; part 14 — a separator end snapped to an island
// vertex made the separator's straight edge cut the island's tip; k = 32, part 2.
TEST(SubregionsRegression, Gulf1e7PartRingTouchesItself) {
  Context ctx;
  const Region region = test::gulf_region();
  for (const int k : {32, 64}) {
    const PipelineResult plan = plan_partitioned(region, test::gulf_options("cvt-gp", k, 480), ctx);
    ASSERT_EQ(plan.subregions.part_region.size(), static_cast<std::size_t>(k));
    EXPECT_GT(plan.subregions.snapped_endpoints, 0) << "k " << k;
    EXPECT_EQ(invalid_parts(plan.subregions), 0) << "k " << k;
  }
}

// cvt-gp on the Gulf at h = 400 m, 64 parts: a 2 km Voronoi edge passed 3.4 m from a
// headland's vertex and ran within 3–45 m of the coast, leaving part 26 a crescent its mesh
// filled with slivers (SJ 0.003). A curve end now moves to the far end of its crossing's
// segment when the curve's first edge grazes it (within h/20), however far that is: no
// separator sample of the plan lies within h/20 of a region vertex it does not end at.
TEST(SubregionsRegression, GulfSeparatorGrazesAHeadland) {
  Context ctx;
  const Region region = test::gulf_region();
  const PipelineResult plan = plan_partitioned(region, test::gulf_options("cvt-gp", 64, 400), ctx);
  const Subregions& sub = plan.subregions;
  const BoundaryIndex index(plan.prepared);
  // Every chord between two separator samples of a part ring, against the headland vertex.
  const Point headland{4358381.415, 1313796.441};
  double nearest = INFINITY;
  for (std::size_t p = 0; p < sub.part_region.size(); ++p) {
    const Region& r = sub.part_region[p];
    for (std::int64_t ring = 0; ring < r.n_rings(); ++ring)
      for (auto i = r.ring_start[ring]; i < r.ring_start[ring + 1]; ++i) {
        if (sub.part_segment_on_boundary[p][i]) continue;
        const Point a = r.points[i], b = r.points[r.next_in_ring(ring, i)];
        if (distance(a, headland) < 1e-3 || distance(b, headland) < 1e-3) continue;
        nearest = std::min(nearest, point_segment_distance(headland, a, b));
      }
  }
  EXPECT_GT(nearest, 400.0 / 20);
  EXPECT_EQ(invalid_parts(sub), 0);
}

// The plan (partition and subregions) of the Gulf of Mexico at h = 2 km.
PipelineResult plan_gulf(const std::string& method, int k) {
  Context ctx;
  const Region region = test::gulf_region();
  return plan_partitioned(region, test::gulf_options(method, k, 2000), ctx);
}

// cvt-gp on the Gulf, 64 parts: an edge between two cells of one part that crosses the
// coast left its crossing on the part's ring as a boundary vertex, 2 cm from a region
// vertex (SJ min 0.014 where the sequential mesh has 0.201). Now every boundary node that
// no separator ends at is a vertex of the prepared region or a parity split.
TEST(SubregionsRegression, GulfCvtGpPartRingHasA2CmSegment) {
  const PipelineResult plan = plan_gulf("cvt-gp", 64);
  std::set<std::pair<double, double>> region_points;
  for (const Point& p : plan.prepared.points) region_points.insert({p.x, p.y});
  const Subregions& sub = plan.subregions;
  std::int64_t other = 0;
  for (std::size_t n = 0; n < sub.node.size(); ++n)
    if (!sub.node_on_separator[n] && !region_points.count({sub.node[n].x, sub.node[n].y})) ++other;
  // Nodes put on the input ring (separator ends, parity splits) are prepared points too.
  EXPECT_EQ(other, sub.boundary_points_added > 0 ? 0 : sub.parity_splits);
  EXPECT_EQ(invalid_parts(sub), 0);
}

// `--method cvt` on the Gulf at h = 2 km, 16 cells: a corner cell (a triangle cut off by one
// short Voronoi edge at region vertex V, its ends on the two segments at V) had both ends
// snapped, one to V and one to the far end W of the next segment: the curve became the
// chord V → W along the boundary segment V–W, and the part a zero-area ring A → B → C → B.
// A curve end no longer snaps within one region segment of the curve's other end.
TEST(SubregionsRegression, GulfCvtCellCollapsesOntoASegment) {
  const PipelineResult plan = plan_gulf("cvt", 16);
  EXPECT_GT(plan.subregions.snapped_endpoints, 0);
  EXPECT_EQ(invalid_parts(plan.subregions), 0);
  for (std::size_t p = 0; p < plan.subregions.part_region.size(); ++p)
    EXPECT_GT(region_area(plan.subregions.part_region[p]), 0.0) << "part " << p;
}

// `--method cvt` on the Gulf, 256 cells: collapsing a short Voronoi edge (0.1 cell sizes,
// ~8 km here) moved the ends of a 73 km edge and swung it ~650 m, through a 500 m island
// that clipping had put wholly inside one cell. Collapses that would move an edge within
// its displacement of the boundary are now undone: no edge between two cells meets the
// region's boundary except at its own ends.
TEST(SubregionsRegression, GulfCvtCollapseMovesAnEdgeAcrossAnIsland) {
  const PipelineResult plan = plan_gulf("cvt", 256);
  const Tessellation& t = plan.partition.tessellation;
  // The boundary the tessellation was built on (before separator ends moved onto the input).
  const BoundaryIndex index(plan.tessellated.n_rings() > 0 ? plan.tessellated : plan.prepared);
  std::int64_t crossing = 0;
  for (std::int64_t e = 0; e < t.n_edges(); ++e) {
    if (t.edge_cells[e][0] < 0 || t.edge_cells[e][1] < 0) continue;
    Point a = t.vertices[t.edge_vertices[e][0]], b = t.vertices[t.edge_vertices[e][1]];
    // An end on the boundary touches it: test the edge short of its ends.
    const Point a2 = a + 1e-7 * (b - a), b2 = b + 1e-7 * (a - b);
    if (index.crosses(a2, b2, -1)) ++crossing;
  }
  EXPECT_EQ(crossing, 0);
  EXPECT_EQ(invalid_parts(plan.subregions), 0);
}

// `--method cvt` on the Gulf at h = 2 km, 256 cells, with separator ends sampled at the
// coast's spacing: turning a curve's end onto the coast's normal moved its fine samples
// past a 300 m island (clear of each of them by h/2), which changed sides: part 299 had a
// hole outside every outer ring (exit 3). A turn is now refused when a boundary node lies
// between the turned samples and the old ones.
TEST(SubregionsRegression, GulfCvtTurnedEndCarriesAnIslandAcross) {
  const PipelineResult plan = plan_gulf("cvt", 256);
  EXPECT_GT(plan.subregions.orthogonalised_ends, 0);
  EXPECT_EQ(invalid_parts(plan.subregions), 0);
}

// `--method madd` on the Gulf, 16 parts: around an island vertex the triangles went part
// 15, 15, 14, 15 — part 14's one long triangle touched the island at that vertex, so part
// 15's outer ring touched its own hole there. Pinched parts are now repaired (a cell moved).
TEST(SubregionsRegression, GulfMaddIslandTouchedAtOneVertex) {
  const PipelineResult plan = plan_gulf("madd", 16);
  EXPECT_GT(plan.partition.report.pinch_moves, 0);
  EXPECT_TRUE(pinched_part_vertices(plan.partition.tessellation, plan.partition.partition).empty());
  EXPECT_TRUE(plan.partition.figures.connected);
  EXPECT_EQ(invalid_parts(plan.subregions), 0);
}

}  // namespace
}  // namespace paraquad
