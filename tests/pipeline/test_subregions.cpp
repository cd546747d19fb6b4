// Tests of the subregions (pipeline/subregions.hpp) on a real coastline: every part's rings
// are simple and touch neither themselves nor each other, however close the separators pass
// to the islands.
#include <gtest/gtest.h>

#include <algorithm>

#include "../support/tessellations.hpp"
#include "io/region_io.hpp"
#include "pipeline/mesh_partitioned.hpp"
#include "pipeline/subregions.hpp"
#include "region/validate.hpp"

namespace paraquad {
namespace {

const std::string kData = PARAQUAD_DATA_DIR;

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
  Region region = read_region(kData + "/gulf_of_mexico.poly.gz", {}, ctx);
  validate_region(region, ctx);
  for (const int k : {32, 64}) {
    PipelineOptions o;
    o.partition.k = k;
    o.mesh.size = 480;
    const PipelineResult plan = plan_partitioned(region, o, ctx);
    ASSERT_EQ(plan.subregions.part_region.size(), static_cast<std::size_t>(k));
    EXPECT_GT(plan.subregions.snapped_endpoints, 0) << "k " << k;
    EXPECT_EQ(invalid_parts(plan.subregions), 0) << "k " << k;
  }
}

}  // namespace
}  // namespace paraquad
