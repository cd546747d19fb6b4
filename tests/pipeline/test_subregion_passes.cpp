// Tests of the passes of build_subregions (pipeline/subregions_detail.hpp), each on a small
// hand-made tessellation with exact expectations; and of the snapping policy, a case where
// each rule refuses a snap and one where it allows it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "../support/tessellations.hpp"
#include "core/error.hpp"
#include "pipeline/subregions_detail.hpp"

namespace paraquad {
namespace {

using namespace subregions_detail;

// A tessellation of the given cells with vertex_on_boundary set (the vertices of the edges
// with the outside on one side).
Tessellation tessellation_of(const std::vector<test::CellRings>& cells) {
  Tessellation t = test::make_tessellation(cells);
  t.vertex_on_boundary.assign(t.n_vertices(), 0);
  for (std::int64_t e = 0; e < t.n_edges(); ++e)
    if (t.edge_cells[e][0] < 0 || t.edge_cells[e][1] < 0)
      t.vertex_on_boundary[t.edge_vertices[e][0]] = t.vertex_on_boundary[t.edge_vertices[e][1]] = 1;
  return t;
}

// A region of the given rings: the first the outer one (counter-clockwise), then holes
// (clockwise).
Region region_of(const std::vector<std::vector<Point>>& rings) {
  Region region;
  region.source = "test";
  for (std::size_t r = 0; r < rings.size(); ++r) {
    region.begin_ring(r > 0, RingSource{0, 0, static_cast<std::int32_t>(r)});
    for (const Point p : rings[r]) region.add_point(p);
    region.end_ring();
  }
  return region;
}

// The id of the tessellation vertex at p (exactly), or -1.
std::int64_t vertex_at(const Tessellation& t, Point p) {
  for (std::int64_t v = 0; v < t.n_vertices(); ++v)
    if (t.vertices[v].x == p.x && t.vertices[v].y == p.y) return v;
  return -1;
}

// The coordinates of a curve's vertices.
std::vector<Point> curve_points(const Tessellation& t, const std::vector<std::int64_t>& vs) {
  std::vector<Point> pts;
  for (const auto v : vs) pts.push_back(t.vertices[v]);
  return pts;
}

void expect_points(const std::vector<Point>& got, const std::vector<Point>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].x, want[i].x) << "point " << i;
    EXPECT_EQ(got[i].y, want[i].y) << "point " << i;
  }
}

Partition partition_of(std::vector<std::int32_t> part) {
  Partition p;
  p.part = std::move(part);
  p.k = *std::max_element(p.part.begin(), p.part.end()) + 1;
  return p;
}

// ---- separator curves ---------------------------------------------------------------------

// 2 × 2 squares, bottom row part 0, top row part 1: one curve along y = 1 through the centre
// (two separators of the same pair there: no break), none between cells of one part.
TEST(SubregionCurves, OneCurveThroughAVertexOfTwoSeparators) {
  const Tessellation t = tessellation_of(test::grid_cells(2, 2));
  const SeparatorCurves c = separator_curves(t, partition_of({0, 0, 1, 1}));
  ASSERT_EQ(c.curve_vertices.size(), 1u);
  expect_points(curve_points(t, c.curve_vertices[0]), {{0, 1}, {1, 1}, {2, 1}});
  EXPECT_EQ(c.is_break[vertex_at(t, {1, 1})], 0);
  EXPECT_EQ(c.sep_at[vertex_at(t, {1, 0})].size(), 0u);
  EXPECT_EQ(c.sep_at[vertex_at(t, {1, 1})].size(), 2u);
}

// Parts 0 | 1 below, 2 above: the centre has three separators, so three curves end there.
TEST(SubregionCurves, CurvesBreakWhereThreePartsMeet) {
  const Tessellation t = tessellation_of(test::grid_cells(2, 2));
  const SeparatorCurves c = separator_curves(t, partition_of({0, 1, 2, 2}));
  ASSERT_EQ(c.curve_vertices.size(), 3u);
  expect_points(curve_points(t, c.curve_vertices[0]), {{1, 0}, {1, 1}});
  expect_points(curve_points(t, c.curve_vertices[1]), {{1, 1}, {0, 1}});
  expect_points(curve_points(t, c.curve_vertices[2]), {{1, 1}, {2, 1}});
  EXPECT_EQ(c.is_break[vertex_at(t, {1, 1})], 1);
}

// The centre square of 3 × 3 as its own part: one closed curve from its smallest vertex,
// which becomes a break.
TEST(SubregionCurves, ClosedCurveStartsAtItsSmallestVertex) {
  const Tessellation t = tessellation_of(test::grid_cells(3, 3));
  const SeparatorCurves c = separator_curves(t, partition_of({0, 0, 0, 0, 1, 0, 0, 0, 0}));
  ASSERT_EQ(c.curve_vertices.size(), 1u);
  expect_points(curve_points(t, c.curve_vertices[0]), {{1, 1}, {2, 1}, {2, 2}, {1, 2}, {1, 1}});
  EXPECT_EQ(c.is_break[vertex_at(t, {1, 1})], 1);
  EXPECT_EQ(c.is_break[vertex_at(t, {2, 2})], 0);
}

// ---- boundary links ----------------------------------------------------------------------

TEST(SubregionCurves, BoundaryLinksFollowTheBoundaryRegionOnTheLeft) {
  const Tessellation t = tessellation_of(test::grid_cells(2, 2));
  const Region region = region_of({{{0, 0}, {2, 0}, {2, 2}, {0, 2}}});
  const BoundaryLinks l = boundary_links(region, t);
  EXPECT_EQ(l.vertex_region_point[vertex_at(t, {0, 0})], 0);
  EXPECT_EQ(l.vertex_region_point[vertex_at(t, {2, 2})], 2);
  EXPECT_EQ(l.vertex_region_point[vertex_at(t, {1, 0})], -1);  // a crossing
  EXPECT_EQ(l.next[vertex_at(t, {0, 0})], vertex_at(t, {1, 0}));
  EXPECT_EQ(l.prev[vertex_at(t, {0, 0})], vertex_at(t, {0, 1}));
  EXPECT_EQ(l.next[vertex_at(t, {2, 1})], vertex_at(t, {2, 2}));
  EXPECT_EQ(l.next[vertex_at(t, {1, 1})], -1);  // inside
}

// ---- nodes and sampling ------------------------------------------------------------------

// A 10 × 4 rectangle in three cells, cut at x = 2 (inside part 0) and along (6, 0)–(5, 4).
std::vector<test::CellRings> three_cells() {
  return {{{{0, 0}, {2, 0}, {2, 4}, {0, 4}}},
          {{{2, 0}, {6, 0}, {5, 4}, {2, 4}}},
          {{{6, 0}, {10, 0}, {10, 4}, {5, 4}}}};
}
const std::vector<Point> kRectangle{{0, 0}, {10, 0}, {10, 4}, {0, 4}};

// Region vertices and the separator's ends are nodes (in vertex order); the crossings of
// the edge inside part 0 are not.
TEST(SubregionNodes, CrossingsInsideOnePartAreNoNodes) {
  const Tessellation t = tessellation_of(three_cells());
  Region region = region_of({kRectangle});
  region.segment_tag = {3, 4, 5, 6};
  const SeparatorCurves c = separator_curves(t, partition_of({0, 0, 1}));
  const BoundaryLinks l = boundary_links(region, t);
  Subregions out;
  const std::vector<std::int64_t> no_snap(t.n_vertices(), -1);
  const auto vn = place_nodes(t, region, c, l, no_snap, out);
  EXPECT_EQ(vn[vertex_at(t, {2, 0})], -1);
  EXPECT_EQ(vn[vertex_at(t, {2, 4})], -1);
  expect_points(out.node, {{0, 0}, {0, 4}, {6, 0}, {5, 4}, {10, 0}, {10, 4}});
  // The separator's ends take the tag of the segment they lie on ((6, 0) on the bottom, 3;
  // (5, 4) on the top, 5), not 1: the regression "separator end lost its tag".
  EXPECT_EQ(out.node_tag, (std::vector<std::int32_t>{3, 6, 3, 5, 4, 5}));
  EXPECT_EQ(out.node_on_separator, (std::vector<std::uint8_t>{0, 0, 1, 1, 0, 0}));
  // A snapped end takes its vertex's node, which is then on a separator.
  std::vector<std::int64_t> snap(t.n_vertices(), -1);
  snap[vertex_at(t, {6, 0})] = vertex_at(t, {10, 0});
  Subregions out2;
  const auto vn2 = place_nodes(t, region, c, l, snap, out2);
  EXPECT_EQ(vn2[vertex_at(t, {6, 0})], vn2[vertex_at(t, {10, 0})]);
  EXPECT_EQ(out2.node.size(), 5u);
  EXPECT_EQ(out2.node_on_separator[vn2[vertex_at(t, {10, 0})]], 1);
}

// A straight curve of length 4: 2·⌈4 / (2h)⌉ equal segments.
TEST(SubregionSamples, CurveGetsTwiceTheCeilingOfHalfItsLengthOverH) {
  const Tessellation t =
      tessellation_of({{{{0, 0}, {5, 0}, {5, 4}, {0, 4}}}, {{{5, 0}, {10, 0}, {10, 4}, {5, 4}}}});
  const Region region = region_of({kRectangle});
  const SeparatorCurves c = separator_curves(t, partition_of({0, 1}));
  const BoundaryLinks l = boundary_links(region, t);
  const std::vector<std::int64_t> no_snap(t.n_vertices(), -1);
  for (const auto& [h, segments] : std::vector<std::pair<double, std::size_t>>{
           {4.0, 2}, {2.0, 2}, {1.9, 4}, {1.5, 4}, {1.0, 4}, {0.9, 6}}) {
    Subregions out;
    const auto vn = place_nodes(t, region, c, l, no_snap, out);
    const auto nodes_before = out.node.size();
    const auto cn = sample_curves(t, c, no_snap, vn, h, out);
    ASSERT_EQ(cn.size(), 1u);
    EXPECT_EQ(cn[0].size(), segments + 1) << "h " << h;
    EXPECT_EQ(out.node.size(), nodes_before + segments - 1) << "h " << h;
    EXPECT_EQ(cn[0].front(), vn[vertex_at(t, {5, 0})]);
    EXPECT_EQ(cn[0].back(), vn[vertex_at(t, {5, 4})]);
  }
  Subregions out;
  const auto vn = place_nodes(t, region, c, l, no_snap, out);
  const auto cn = sample_curves(t, c, no_snap, vn, 1.5, out);
  expect_points({out.node[cn[0][1]], out.node[cn[0][2]], out.node[cn[0][3]]},
                {{5, 1}, {5, 2}, {5, 3}});
  EXPECT_EQ(out.node_on_separator[cn[0][2]], 1);
  EXPECT_EQ(out.node_tag[cn[0][2]], 0);
}

// A curve (5, 0) → (5, 4) whose bottom end lies on a region segment 0.2 long (h = 2): its
// samples start at that spacing and grow by 0.3 of the distance — n = ∫ ds / (0.2 + 0.3 s)
// over [0, 4] = ln(7) / 0.3 = 6.49, so 8 segments, the first 0.184 long — where the
// uniform rule gives 2 (and does, without the boundary links).
TEST(SubregionSamples, AnEndAmongShortRegionSegmentsStartsAtTheirSpacing) {
  const Tessellation t = tessellation_of({{{{0, 0}, {4.9, 0}, {5, 0}, {5, 4}, {0, 4}}},
                                          {{{5, 0}, {5.1, 0}, {10, 0}, {10, 4}, {5, 4}}}});
  const Region region = region_of({{{0, 0}, {4.9, 0}, {5.1, 0}, {10, 0}, {10, 4}, {0, 4}}});
  const SeparatorCurves c = separator_curves(t, partition_of({0, 1}));
  const BoundaryLinks l = boundary_links(region, t);
  const std::vector<std::int64_t> no_snap(t.n_vertices(), -1);
  {
    Subregions out;
    const auto vn = place_nodes(t, region, c, l, no_snap, out);
    EXPECT_EQ(sample_curves(t, c, no_snap, vn, 2.0, out)[0].size(), 3u);
  }
  Subregions out;
  const auto vn = place_nodes(t, region, c, l, no_snap, out);
  const auto cn = sample_curves(t, c, no_snap, vn, 2.0, out, nullptr, &l);
  ASSERT_EQ(cn.size(), 1u);
  ASSERT_EQ(cn[0].size(), 9u);
  std::vector<Point> pts;
  for (const auto id : cn[0]) pts.push_back(out.node[id]);
  if (pts.front().y > pts.back().y) std::reverse(pts.begin(), pts.end());
  EXPECT_NEAR(pts[1].y, 0.184, 0.01);
  for (std::size_t j = 1; j + 1 < pts.size(); ++j) {
    EXPECT_EQ(pts[j].x, 5.0);
    EXPECT_GT(pts[j + 1].y - pts[j].y, pts[j].y - pts[j - 1].y) << "segment " << j;
  }
}

// ---- ends at the boundary ----------------------------------------------------------------

// A curve (4, 0) → (6, 10) in a 10 × 10 square, h = 1: 12 segments of L/12 (L = √104).
// At each end the samples within 3h are pulled toward the inward normal: the first fully
// (onto it, at its arc length), the next two partly, the fourth (beyond 3h) not at all.
struct SlantedCurve {
  Tessellation t;
  Region region;
  SeparatorCurves curves;
  BoundaryLinks links;
  std::vector<std::int64_t> no_snap;
  Subregions out;
  std::vector<std::int64_t> vertex_node;
  std::vector<std::vector<std::int64_t>> curve_nodes;
  explicit SlantedCurve(std::vector<std::vector<Point>> islets = {}) {
    test::CellRings left{{{0, 0}, {4, 0}, {6, 10}, {0, 10}}};
    for (const auto& islet : islets) left.push_back(islet);
    t = tessellation_of({left, {{{4, 0}, {10, 0}, {10, 10}, {6, 10}}}});
    std::vector<std::vector<Point>> rings{{{0, 0}, {10, 0}, {10, 10}, {0, 10}}};
    rings.insert(rings.end(), islets.begin(), islets.end());
    region = region_of(rings);
    curves = separator_curves(t, partition_of({0, 1}));
    links = boundary_links(region, t);
    no_snap.assign(t.n_vertices(), -1);
    vertex_node = place_nodes(t, region, curves, links, no_snap, out);
    curve_nodes = sample_curves(t, curves, no_snap, vertex_node, 1.0, out);
  }
};

TEST(SubregionEnds, SamplesNearTheBoundaryArePulledOntoTheNormal) {
  SlantedCurve s;
  const auto& cn = s.curve_nodes[0];
  ASSERT_EQ(cn.size(), 13u);
  const std::vector<Point> before = s.out.node;
  const auto turned =
      orthogonalise_curve_ends(s.t, s.curves, s.links, s.no_snap, s.curve_nodes, 1.0, s.out);
  EXPECT_EQ(turned, (std::vector<std::uint8_t>{1}));
  EXPECT_EQ(s.out.orthogonalised_ends, 2);
  const double step = std::sqrt(104.0) / 12;
  // Bottom end: normal (0, 1) at (4, 0).
  EXPECT_NEAR(s.out.node[cn[1]].x, 4.0, 1e-12);
  EXPECT_NEAR(s.out.node[cn[1]].y, step, 1e-12);
  for (const int j : {2, 3}) {
    const Point p = s.out.node[cn[j]], b = before[cn[j]];
    const double w = (3 - j * step) / 2;  // the pull's weight, in (0, 1)
    EXPECT_NEAR(p.x, (1 - w) * b.x + w * 4.0, 1e-12) << j;
    EXPECT_NEAR(p.y, (1 - w) * b.y + w * j * step, 1e-12) << j;
  }
  for (int j = 4; j <= 8; ++j) EXPECT_EQ(s.out.node[cn[j]], before[cn[j]]) << j;
  // Top end: normal (0, -1) at (6, 10).
  EXPECT_NEAR(s.out.node[cn[11]].x, 6.0, 1e-12);
  EXPECT_NEAR(s.out.node[cn[11]].y, 10.0 - step, 1e-12);
}

// An islet vertex within h/2 of where the first sample would go: that end stays.
TEST(SubregionEnds, NoPullWithinHalfHOfAnotherNode) {
  SlantedCurve s({{{3.7, 0.7}, {3.8, 0.95}, {3.9, 0.8}}});
  const std::vector<Point> before = s.out.node;
  const auto turned =
      orthogonalise_curve_ends(s.t, s.curves, s.links, s.no_snap, s.curve_nodes, 1.0, s.out);
  EXPECT_EQ(turned, (std::vector<std::uint8_t>{1}));
  EXPECT_EQ(s.out.orthogonalised_ends, 1);  // the top end only
  const auto& cn = s.curve_nodes[0];
  for (int j = 1; j <= 3; ++j) EXPECT_EQ(s.out.node[cn[j]], before[cn[j]]) << j;
  EXPECT_NEAR(s.out.node[cn[11]].x, 6.0, 1e-12);
}

// A curve (2, 0) → (10, 1.5) leaving the bottom side at 10.6 degrees, h = 1: 10 segments of
// L/10 (L = √66.25). The part below it is a needle; its bottom end is turned onto the
// normal (0, 1) like any other, so the needle's corner opens to 90 degrees (it was left
// alone while a first chord under 14.5 degrees to the boundary counted as running along it:
// skerry_separator_runs_along_the_coast).
TEST(SubregionEnds, AShallowEndIsTurnedOntoTheNormalToo) {
  const Tessellation t = tessellation_of(
      {{{{0, 0}, {2, 0}, {10, 1.5}, {10, 10}, {0, 10}}}, {{{2, 0}, {10, 0}, {10, 1.5}}}});
  const Region region = region_of({{{0, 0}, {10, 0}, {10, 10}, {0, 10}}});
  const SeparatorCurves c = separator_curves(t, partition_of({0, 1}));
  const BoundaryLinks l = boundary_links(region, t);
  const std::vector<std::int64_t> no_snap(t.n_vertices(), -1);
  Subregions out;
  const auto vn = place_nodes(t, region, c, l, no_snap, out);
  const auto cn = sample_curves(t, c, no_snap, vn, 1.0, out);
  ASSERT_EQ(cn.size(), 1u);
  ASSERT_EQ(cn[0].size(), 11u);
  const auto turned = orthogonalise_curve_ends(t, c, l, no_snap, cn, 1.0, out);
  EXPECT_EQ(turned, (std::vector<std::uint8_t>{1}));
  EXPECT_EQ(out.orthogonalised_ends, 2);
  const double step = std::sqrt(66.25) / 10;
  const bool from_bottom = out.node[cn[0].front()].x == 2.0;
  const auto first = from_bottom ? cn[0][1] : cn[0][9];
  EXPECT_NEAR(out.node[first].x, 2.0, 1e-12);
  EXPECT_NEAR(out.node[first].y, step, 1e-12);
}

// ---- chord repair ------------------------------------------------------------------------

// A curve (5, 0) → (7, 1) → (5, 4), h = 3: two segments, the sample on the second leg; the
// chord from (5, 0) to it cuts an islet in the bend. One round cuts the pair in four
// (samples at L/4, L/2, 3L/4 along the polyline), whose chords all clear the islet.
TEST(SubregionChords, ChordAcrossAnIsletIsCutInFour) {
  const std::vector<Point> islet{{5.95, 0.85}, {5.95, 1.05}, {6.05, 0.95}};  // clockwise
  const Tessellation t = tessellation_of({{{{0, 0}, {5, 0}, {7, 1}, {5, 4}, {0, 4}}, islet},
                                          {{{5, 0}, {10, 0}, {10, 4}, {5, 4}, {7, 1}}}});
  const Region region = region_of({kRectangle, islet});
  const SeparatorCurves c = separator_curves(t, partition_of({0, 1}));
  const BoundaryLinks l = boundary_links(region, t);
  const std::vector<std::int64_t> no_snap(t.n_vertices(), -1);
  Subregions out;
  auto vn = place_nodes(t, region, c, l, no_snap, out);
  auto cn = sample_curves(t, c, no_snap, vn, 3.0, out);
  ASSERT_EQ(cn[0].size(), 3u);
  const auto nodes_before = out.node.size();
  EXPECT_EQ(repair_crossing_chords(t, c, no_snap, l, vn, {0}, out, cn), 1);
  ASSERT_EQ(cn[0].size(), 5u);
  EXPECT_EQ(out.node.size(), nodes_before + 2);  // one sample dropped, three added
  const double l1 = std::sqrt(5.0), l2 = std::sqrt(13.0), length = l1 + l2;
  auto along = [&](double s) {
    return s <= l1 ? Point{5, 0} + (s / l1) * Point{2, 1}
                   : Point{7, 1} + ((s - l1) / l2) * Point{-2, 3};
  };
  for (int j = 1; j <= 3; ++j) {
    EXPECT_NEAR(out.node[cn[0][j]].x, along(length * j / 4).x, 1e-12) << j;
    EXPECT_NEAR(out.node[cn[0][j]].y, along(length * j / 4).y, 1e-12) << j;
  }
  // Both ends kept their nodes, and no node is left unused.
  EXPECT_EQ(cn[0].front(), vn[vertex_at(t, {5, 0})]);
  EXPECT_EQ(cn[0].back(), vn[vertex_at(t, {5, 4})]);
  std::vector<int> used(out.node.size(), 0);
  for (const auto id : vn)
    if (id >= 0) used[id] = 1;
  for (const auto id : cn[0]) used[id] = 1;
  EXPECT_EQ(std::count(used.begin(), used.end(), 0), 0);
}

// No chord crosses: nothing changes.
TEST(SubregionChords, CleanCurvesAreLeftAlone) {
  SlantedCurve s;
  const auto nodes = s.out.node;
  const auto cn = s.curve_nodes;
  const auto vn = s.vertex_node;
  EXPECT_EQ(repair_crossing_chords(s.t, s.curves, s.no_snap, s.links, s.vertex_node, {0}, s.out,
                                   s.curve_nodes),
            0);
  EXPECT_EQ(s.curve_nodes, cn);
  EXPECT_EQ(s.vertex_node, vn);
  EXPECT_EQ(s.out.node, nodes);
}

// ---- part rings and parity ---------------------------------------------------------------

// The points of ring r of `region`, rotated to start at `first`.
std::vector<Point> ring_from(const Region& region, std::int64_t r, Point first) {
  std::vector<Point> ring(region.points.begin() + region.ring_start[r],
                          region.points.begin() + region.ring_start[r + 1]);
  const auto it = std::find_if(ring.begin(), ring.end(),
                               [&](Point p) { return p.x == first.x && p.y == first.y; });
  EXPECT_NE(it, ring.end());
  std::rotate(ring.begin(), it, ring.end());
  return ring;
}

// three_cells at h = 2: the separator (6, 0)–(5, 4) gets 4 segments, so both parts' rings
// have 7 segments; each is split at the midpoint of its longest region segment. Part 0's
// ring keeps (0, 0)–(6, 0) whole over the crossing at (2, 0), then splits it at (3, 0).
TEST(SubregionRings, PartRingsWithTheirParitySplits) {
  const Tessellation t = tessellation_of(three_cells());
  const Region region = region_of({kRectangle});
  const Partition partition = partition_of({0, 0, 1});
  const SeparatorCurves c = separator_curves(t, partition);
  const BoundaryLinks l = boundary_links(region, t);
  const std::vector<std::int64_t> no_snap(t.n_vertices(), -1);
  Subregions out;
  const auto vn = place_nodes(t, region, c, l, no_snap, out);
  const auto cn = sample_curves(t, c, no_snap, vn, 2.0, out);
  ASSERT_EQ(cn[0].size(), 5u);
  const Point s1 = out.node[cn[0][1]], s2 = out.node[cn[0][2]], s3 = out.node[cn[0][3]];
  build_part_rings(region, t, partition, c, l, vn, cn, nullptr, 0.0, out);
  EXPECT_EQ(out.parity_splits, 2);
  ASSERT_EQ(out.part_region.size(), 2u);
  ASSERT_EQ(out.part_region[0].n_rings(), 1);
  ASSERT_EQ(out.part_region[1].n_rings(), 1);
  const bool forward = s1.y < s3.y;                                  // the curve's direction
  const Point a = forward ? s1 : s3, b = s2, d = forward ? s3 : s1;  // bottom to top
  expect_points(ring_from(out.part_region[0], 0, {0, 0}),
                {{0, 0}, {3, 0}, {6, 0}, a, b, d, {5, 4}, {0, 4}});
  expect_points(ring_from(out.part_region[1], 0, {6, 0}),
                {{6, 0}, {10, 0}, {10, 4}, {7.5, 4}, {5, 4}, d, b, a});
  // Per point: on the boundary or not, and the region ring (0) of boundary segments.
  for (int p = 0; p < 2; ++p) {
    const auto& sub = out.part_region[p];
    for (std::int64_t i = 0; i < sub.n_points(); ++i) {
      const Point q = sub.points[i], r = sub.points[sub.next_in_ring(0, i)];
      const bool on_separator =
          std::abs(q.x - 5 - (4 - q.y) / 4) < 1e-12 && std::abs(r.x - 5 - (4 - r.y) / 4) < 1e-12;
      EXPECT_EQ(out.part_segment_on_boundary[p][i], on_separator ? 0 : 1) << p << " " << i;
      EXPECT_EQ(out.part_segment_ring[p][i], on_separator ? -1 : 0) << p << " " << i;
      EXPECT_EQ(out.node[out.part_node[p][i]], q);
    }
  }
}

// One part, ring (0, 0) (4, 0) (4, 1) (1, 3) (0, 3) with (4, 1)–(1, 3) a separator: odd, so
// its longest boundary segment (0, 0)–(4, 0) is split; but when the input boundary is given
// and that segment's midpoint is not on it, the longest one whose midpoint is.
Subregions one_odd_ring() {
  Subregions out;
  out.part_region.resize(1);
  out.part_node.resize(1);
  out.part_segment_on_boundary.resize(1);
  out.part_segment_ring.resize(1);
  Region& sub = out.part_region[0];
  sub.begin_ring(false, RingSource{0, 0, 0});
  const std::vector<Point> pts{{0, 0}, {4, 0}, {4, 1}, {1, 3}, {0, 3}};
  for (std::size_t i = 0; i < pts.size(); ++i) {
    sub.add_point(pts[i], 1);
    out.part_node[0].push_back(add_node(out, pts[i], i == 3 ? 0 : 2, i == 2 || i == 3));
    out.part_segment_on_boundary[0].push_back(i == 2 ? 0 : 1);
    out.part_segment_ring[0].push_back(i == 2 ? -1 : 0);
  }
  sub.end_ring();
  return out;
}

TEST(SubregionParity, OddPolygonSplitsItsLongestBoundarySegment) {
  Subregions out = one_odd_ring();
  EXPECT_TRUE(split_for_parity(out, 0, 0, nullptr, 0.0));
  expect_points(out.part_region[0].points, {{0, 0}, {2, 0}, {4, 0}, {4, 1}, {1, 3}, {0, 3}});
  EXPECT_EQ(out.part_node[0][1], 5);
  expect_points({out.node[5]}, {{2, 0}});
  EXPECT_EQ(out.node_tag[5], 2);
  EXPECT_EQ(out.part_segment_on_boundary[0], (std::vector<std::uint8_t>{1, 1, 1, 0, 1, 1}));
  EXPECT_EQ(out.parity_splits, 1);
  // Even now: nothing more to split.
  EXPECT_FALSE(split_for_parity(out, 0, 0, nullptr, 0.0));
}

TEST(SubregionParity, SplitPrefersAMidpointOnTheInputBoundary) {
  Subregions out = one_odd_ring();
  // The input boundary bends below (2, 0) (the prepared one cut the corner): of the
  // boundary segments only (0, 3)–(0, 0) has its midpoint on it.
  const Region input = region_of({{{0, 0}, {2, -1}, {4, 0}, {4, 1}, {1, 3}, {0, 3}}});
  const BoundaryIndex index(input);
  EXPECT_TRUE(split_for_parity(out, 0, 0, &index, 1e-9));
  expect_points(out.part_region[0].points, {{0, 0}, {4, 0}, {4, 1}, {1, 3}, {0, 3}, {0, 1.5}});
}

// An odd polygon without any region-boundary segment cannot be made even.
TEST(SubregionParity, OddPolygonWithoutBoundarySegmentThrows) {
  Subregions out = one_odd_ring();
  out.part_segment_on_boundary[0].assign(5, 0);
  EXPECT_THROW(split_for_parity(out, 0, 0, nullptr, 0.0), InternalError);
}

// ---- snapping ----------------------------------------------------------------------------

// A tessellation of `cells` (parts `parts`) of the region of `rings`, with its curves and
// links, for the snapping rules at h = 3: snap radius 1, graze radius 0.15, clearance cap
// 0.375, boundary ends shortened by at most 0.75.
struct SnapCase {
  Tessellation t;
  Region region;
  SeparatorCurves curves;
  BoundaryLinks links;
  std::vector<std::int64_t> no_snap;
  static constexpr double h = 3.0;
  SnapCase(const std::vector<test::CellRings>& cells, const std::vector<std::vector<Point>>& rings,
           std::vector<std::int32_t> parts)
      : t(tessellation_of(cells)), region(region_of(rings)) {
    curves = separator_curves(t, partition_of(std::move(parts)));
    links = boundary_links(region, t);
    no_snap.assign(t.n_vertices(), -1);
  }
  std::int64_t at(Point p) const { return vertex_at(t, p); }
  // The snaps of snap_curve_ends under `policy`, and their count.
  std::pair<std::vector<std::int64_t>, std::int64_t> snaps(const SnapPolicy& policy = {},
                                                           const Partition* partition = {}) const {
    std::int64_t n = 0;
    auto s = snap_curve_ends(t, region, curves, links, h, policy, n, nullptr, partition);
    return {s, n};
  }
  SnapRules rules(const SnapPolicy& policy = {}) const {
    return SnapRules(t, region, curves, links, no_snap, h, policy);
  }
};

// The 10 × 4 rectangle cut by a separator from (x0, 0) to (5, 4).
SnapCase slanted_cut(double x0) {
  return SnapCase({{{{0, 0}, {x0, 0}, {5, 4}, {0, 4}}}, {{{x0, 0}, {10, 0}, {10, 4}, {5, 4}}}},
                  {kRectangle}, {0, 1});
}

// Snap radius h/3: an end 0.9 from a corner moves onto it, one 1.1 away does not — unless
// the policy's radius is h/2.
TEST(SubregionSnap, SnapRadiusIsAThirdOfH) {
  {
    const SnapCase c = slanted_cut(0.9);
    const auto [snap, n] = c.snaps();
    EXPECT_EQ(n, 1);
    EXPECT_EQ(snap[c.at({0.9, 0})], c.at({0, 0}));
    EXPECT_EQ(snap[c.at({5, 4})], -1);
  }
  const SnapCase c = slanted_cut(1.1);
  EXPECT_EQ(c.snaps().second, 0);
  SnapPolicy wide;
  wide.snap_radius = {1.0, 2.0};
  const auto [snap, n] = c.snaps(wide);
  EXPECT_EQ(n, 1);
  EXPECT_EQ(snap[c.at({1.1, 0})], c.at({0, 0}));
}

// Grazing (h/20): a headland (4, 0) where the coast turns away; an end 2.5 from it (beyond
// the snap radius) whose first edge passes 0.038 from it moves onto it; with the edge
// 0.38 from it, the end stays.
SnapCase headland(double y1) {
  const std::vector<Point> coast{{0, 0}, {4, 0}, {4, -3}, {10, -3}, {10, 4}, {0, 4}};
  return SnapCase({{{{0, 0}, {1.5, 0}, {8, y1}, {8, 4}, {0, 4}}},
                   {{{1.5, 0}, {4, 0}, {4, -3}, {10, -3}, {10, 4}, {8, 4}, {8, y1}}}},
                  {coast}, {0, 1});
}

TEST(SubregionSnap, AnEdgeGrazingAHeadlandEndsThereHoweverFar) {
  {
    const SnapCase c = headland(0.1);
    EXPECT_TRUE(c.rules().grazes(c.at({1.5, 0}), c.at({4, 0})));
    const auto [snap, n] = c.snaps();
    EXPECT_EQ(n, 1);
    EXPECT_EQ(snap[c.at({1.5, 0})], c.at({4, 0}));
  }
  const SnapCase c = headland(1.0);
  EXPECT_FALSE(c.rules().grazes(c.at({1.5, 0}), c.at({4, 0})));
  EXPECT_EQ(c.snaps().second, 0);
}

// A free vertex: none when a separator already ends at the region vertex (5, 0), or when
// another end took it first.
TEST(SubregionSnap, NoSnapOntoAVertexWithASeparator) {
  const std::vector<Point> rect5{{0, 0}, {5, 0}, {10, 0}, {10, 4}, {0, 4}};
  const std::vector<test::CellRings> cells{{{{0, 0}, {5, 0}, {5, 4}, {0, 4}}},
                                           {{{5, 0}, {5.5, 0}, {6, 4}, {5, 4}}},
                                           {{{5.5, 0}, {10, 0}, {10, 4}, {6, 4}}}};
  {
    const SnapCase c(cells, {rect5}, {0, 1, 2});
    EXPECT_EQ(c.snaps().second, 0);
  }
  const SnapCase c(cells, {rect5}, {0, 0, 1});  // (5, 0) has no separator now
  const auto [snap, n] = c.snaps();
  EXPECT_EQ(n, 1);
  EXPECT_EQ(snap[c.at({5.5, 0})], c.at({5, 0}));
}

TEST(SubregionSnap, AVertexTakesOneSnappedEnd) {
  const std::vector<Point> rect5{{0, 0}, {5, 0}, {10, 0}, {10, 4}, {0, 4}};
  const SnapCase c({{{{0, 0}, {4.6, 0}, {4.6, 4}, {0, 4}}},
                    {{{4.6, 0}, {5, 0}, {5.4, 0}, {5.4, 4}, {4.6, 4}}},
                    {{{5.4, 0}, {10, 0}, {10, 4}, {5.4, 4}}}},
                   {rect5}, {0, 1, 2});
  const auto [snap, n] = c.snaps();
  EXPECT_EQ(n, 1);
  EXPECT_EQ(snap[c.at({4.6, 0})], c.at({5, 0}));  // the first end, in vertex order
  EXPECT_EQ(snap[c.at({5.4, 0})], -1);
}

// A part (1) that touches the boundary only along (4.6, 0) – (5, 0) – (5.4, 0): once the
// end at (4.6, 0) has moved onto the region vertex (5, 0), the part touches it along 0.4
// only, a sliver between two ends; with the partition, the end at (5.4, 0) moves onto (5, 0)
// too, and part 1 touches the boundary at that vertex alone (sweep seed 1658, -k 64: two
// ends 3.7 cm apart, part 63 could not be closed). Without it, or when the two curves would
// share their far end, it stays.
TEST(SubregionSnap, APartLeftASliverOfCoastGivesItUp) {
  const std::vector<Point> rect5{{0, 0}, {5, 0}, {10, 0}, {10, 4}, {0, 4}};
  const std::vector<test::CellRings> cells{{{{0, 0}, {4.6, 0}, {4, 2}, {0, 2}}},
                                           {{{4.6, 0}, {5, 0}, {5.4, 0}, {6, 2}, {4, 2}}},
                                           {{{5.4, 0}, {10, 0}, {10, 2}, {6, 2}}},
                                           {{{0, 2}, {4, 2}, {6, 2}, {10, 2}, {10, 4}, {0, 4}}}};
  const SnapCase c(cells, {rect5}, {0, 1, 2, 3});
  EXPECT_EQ(c.snaps().second, 1);  // AVertexTakesOneSnappedEnd
  const Partition partition = partition_of({0, 1, 2, 3});
  const auto [snap, n] = c.snaps({}, &partition);
  EXPECT_EQ(n, 2);
  EXPECT_EQ(snap[c.at({4.6, 0})], c.at({5, 0}));
  EXPECT_EQ(snap[c.at({5.4, 0})], c.at({5, 0}));
  // Every part's ring is simple and positive; part 1's is a triangle of curves at (5, 0).
  const Subregions sub = build_subregions(c.region, c.t, partition, SnapCase::h);
  for (std::size_t p = 0; p < sub.part_region.size(); ++p)
    EXPECT_GT(region_area(sub.part_region[p]), 0.0) << "part " << p;
  const auto& ring1 = sub.part_region[1].points;
  EXPECT_EQ(std::count(ring1.begin(), ring1.end(), Point{5, 0}), 1);
  EXPECT_EQ(std::count_if(ring1.begin(), ring1.end(), [](Point q) { return q.y == 0.0; }), 1);
  // The same part but its two curves meeting at one junction (one cell): it stays.
  const SnapCase one_junction({{{{0, 0}, {4.6, 0}, {5, 1}, {5, 4}, {0, 4}}},
                               {{{4.6, 0}, {5, 0}, {5.4, 0}, {5, 1}}},
                               {{{5.4, 0}, {10, 0}, {10, 4}, {5, 4}, {5, 1}}}},
                              {rect5}, {0, 1, 2});
  const Partition three = partition_of({0, 1, 2});
  EXPECT_EQ(one_junction.snaps({}, &three).second, 1);
}

// First edges clear: the first edge from (0, 0) instead of (0.5, 0) would cut an islet.
SnapCase bent_cut(bool with_islet) {
  const std::vector<Point> islet{{0.2, 0.9}, {0.3, 1.1}, {0.35, 0.9}};  // clockwise
  test::CellRings left{{{0, 0}, {0.5, 0}, {0.5, 2}, {3, 4}, {0, 4}}};
  std::vector<std::vector<Point>> rings{kRectangle};
  if (with_islet) left.push_back(islet), rings.push_back(islet);
  return SnapCase({left, {{{0.5, 0}, {10, 0}, {10, 4}, {3, 4}, {0.5, 2}}}}, rings, {0, 1});
}

TEST(SubregionSnap, NoSnapWhenTheFirstEdgeWouldCutAnIslet) {
  {
    const SnapCase c = bent_cut(true);
    EXPECT_FALSE(c.rules().first_edges_clear(c.at({0.5, 0}), c.at({0, 0})));
    EXPECT_EQ(c.snaps().second, 0);
  }
  const SnapCase c = bent_cut(false);
  EXPECT_TRUE(c.rules().first_edges_clear(c.at({0.5, 0}), c.at({0, 0})));
  const auto [snap, n] = c.snaps();
  EXPECT_EQ(n, 1);
  EXPECT_EQ(snap[c.at({0.5, 0})], c.at({0, 0}));
}

// A straight cut (0.5, 0)–(0.5, 4) of a region whose top-left corner is far, with an islet
// either side of it (or none).
SnapCase straight_cut(int islet_side) {
  const std::vector<Point> region{{0, 0}, {10, 0}, {10, 4}, {-2, 4}};
  const double x = islet_side < 0 ? 0.1 : 0.8;
  const std::vector<Point> islet{{x, 1.9}, {x, 2.1}, {x + 0.1, 2.0}};  // clockwise
  test::CellRings left{{{0, 0}, {0.5, 0}, {0.5, 4}, {-2, 4}}};
  test::CellRings right{{{0.5, 0}, {10, 0}, {10, 4}, {0.5, 4}}};
  std::vector<std::vector<Point>> rings{region};
  if (islet_side != 0) {
    (islet_side < 0 ? left : right).push_back(islet);
    rings.push_back(islet);
  }
  return SnapCase({left, right}, rings, {0, 1});
}

// Touching: the first edge from (0, 0) ends on the top segment; tested short of that end by
// 1e-7 of its length it is clear, tested to its end it touches the boundary.
TEST(SubregionSnap, AFirstEdgeEndingOnTheBoundaryIsTestedShortOfIt) {
  const SnapCase c = straight_cut(0);
  const auto v = c.at({0.5, 0}), w = c.at({0, 0});
  EXPECT_TRUE(c.rules().first_edges_clear(v, w));
  SnapPolicy touching;
  touching.touch_offset = 0.0;
  EXPECT_FALSE(c.rules(touching).first_edges_clear(v, w));
  EXPECT_EQ(c.snaps().second, 1);
  EXPECT_EQ(c.snaps(touching).second, 0);
}

// Clearance kept: an islet 0.3 from the cut but 0.1 from the edge from (0, 0) (less than half)
// refuses the snap; on the other side of the cut (0.49 from that edge, capped at h/8) it does
// not.
TEST(SubregionSnap, NoSnapThatSwingsTheFirstEdgeOntoAnIslet) {
  {
    const SnapCase c = straight_cut(-1);
    const SnapRules rules = c.rules();
    EXPECT_TRUE(rules.first_edges_clear(c.at({0.5, 0}), c.at({0, 0})));
    EXPECT_FALSE(rules.keeps_clear(c.at({0.5, 0}), c.at({0, 0})));
    EXPECT_EQ(c.snaps().second, 0);
  }
  const SnapCase c = straight_cut(1);
  EXPECT_TRUE(c.rules().keeps_clear(c.at({0.5, 0}), c.at({0, 0})));
  const auto [snap, n] = c.snaps();
  EXPECT_EQ(n, 1);
  EXPECT_EQ(snap[c.at({0.5, 0})], c.at({0, 0}));
}

// The clearance is capped at h/8 and bisected below it.
TEST(SubregionSnap, ClearanceIsCappedAtAnEighthOfH) {
  const SnapCase c = straight_cut(1);  // islet from x = 0.8
  const SnapRules rules = c.rules();
  EXPECT_EQ(rules.clearance({5, 1}, {5, 3}, -1, SnapCase::h), 3.0 / 8);
  const double near = rules.clearance({0.5, 1}, {0.5, 3}, -1, SnapCase::h);  // 0.3 from the islet
  EXPECT_LE(near, 0.3);
  EXPECT_GT(near, 0.3 - 0.375 / 4096);
}

// Collapse: a corner cell cut off by (9.5, 0)–(10, 0.5): either end moving onto the corner
// would close the curve onto a segment; a cut to (9, 4) is free to snap.
TEST(SubregionSnap, NoSnapThatClosesACurveOntoASegment) {
  {
    const SnapCase c(
        {{{{0, 0}, {9.5, 0}, {10, 0.5}, {10, 4}, {0, 4}}}, {{{9.5, 0}, {10, 0}, {10, 0.5}}}},
        {kRectangle}, {0, 1});
    EXPECT_TRUE(c.rules().collapses(c.at({9.5, 0}), c.at({10, 0})));
    EXPECT_TRUE(c.rules().collapses(c.at({10, 0.5}), c.at({10, 0})));
    EXPECT_EQ(c.snaps().second, 0);
  }
  const SnapCase c({{{{0, 0}, {9.5, 0}, {9, 4}, {0, 4}}}, {{{9.5, 0}, {10, 0}, {10, 4}, {9, 4}}}},
                   {kRectangle}, {0, 1});
  EXPECT_FALSE(c.rules().collapses(c.at({9.5, 0}), c.at({10, 0})));
  const auto [snap, n] = c.snaps();
  EXPECT_EQ(n, 1);
  EXPECT_EQ(snap[c.at({9.5, 0})], c.at({10, 0}));
}

// Junctions next to the coast (sweep seed 960, -k 64): three cells meet at (5, 0.3), 0.3
// from the region vertex (5, 0) its fourth edge goes to (h = 3, snap radius 1). The
// junction moves onto (5, 0), where its curve to the boundary vanishes (both ends there);
// at (5, 1.5) it stays.
SnapCase junction_at(double y) {
  const std::vector<Point> rect5{{0, 0}, {5, 0}, {10, 0}, {10, 4}, {0, 4}};
  return SnapCase({{{{0, 0}, {5, 0}, {5, y}, {4, 4}, {0, 4}}},
                   {{{5, 0}, {10, 0}, {10, 4}, {6, 4}, {5, y}}},
                   {{{5, y}, {6, 4}, {4, 4}}}},
                  {rect5}, {0, 1, 2});
}

TEST(SubregionSnap, AJunctionNextToTheCoastMovesOntoIt) {
  {
    const SnapCase c = junction_at(0.3);
    const auto [snap, n] = c.snaps();
    EXPECT_EQ(n, 1);
    EXPECT_EQ(snap[c.at({5, 0.3})], c.at({5, 0}));
    // The vanished curve keeps its two (equal) ends and no sample; the others end at (5, 0).
    Subregions out;
    const auto vn = place_nodes(c.t, c.region, c.curves, c.links, snap, out);
    const auto cn = sample_curves(c.t, c.curves, snap, vn, SnapCase::h, out);
    int vanished = 0, at_corner = 0;
    for (const auto& nodes : cn) {
      if (nodes.front() == nodes.back()) {
        ++vanished;
        EXPECT_EQ(nodes.size(), 2u);
        continue;
      }
      at_corner += nodes.front() == vn[c.at({5, 0})] || nodes.back() == vn[c.at({5, 0})];
    }
    EXPECT_EQ(vanished, 1);
    EXPECT_EQ(at_corner, 2);
  }
  const SnapCase c = junction_at(1.5);
  EXPECT_EQ(c.snaps().second, 0);
}

// Needles at a separator end (sweep seed 768, -k 16). The curve (1.5, 0) → (8, 1) → (8, 4)
// off the headland (4, 0) (h = 3): no edge grazes the headland (no snap), but the first
// chord, to the sample at (3.87, 0.37), meets the coast at 8.8 degrees — the part between
// it and the coast a needle. The end moves onto the headland, where the smallest angle is
// 70 degrees; the end's node is gone. With the edge to (8, 3) the angle is 25 degrees: no
// needle, nothing moves.
TEST(SubregionEnds, ANeedleEndMovesOntoTheHeadlandItPasses) {
  for (const double y1 : {1.0, 3.0}) {
    const SnapCase c = headland(y1);
    auto [snap, n] = c.snaps();
    ASSERT_EQ(n, 0);
    Subregions out;
    auto vn = place_nodes(c.t, c.region, c.curves, c.links, snap, out);
    auto cn = sample_curves(c.t, c.curves, snap, vn, SnapCase::h, out);
    ASSERT_EQ(cn.size(), 1u);
    const auto nodes_before = out.node.size();
    const auto moved = snap_needle_ends(c.t, c.curves, c.links, snap, vn, cn, {}, out);
    if (y1 == 3.0) {
      EXPECT_EQ(moved, 0);
      EXPECT_EQ(out.node.size(), nodes_before);
      continue;
    }
    EXPECT_EQ(moved, 1);
    EXPECT_EQ(out.snapped_endpoints, 1);
    EXPECT_EQ(snap[c.at({1.5, 0})], c.at({4, 0}));
    EXPECT_EQ(vn[c.at({1.5, 0})], vn[c.at({4, 0})]);
    EXPECT_EQ(cn[0].front(), vn[c.at({4, 0})]);
    EXPECT_EQ(out.node_on_separator[vn[c.at({4, 0})]], 1);
    EXPECT_EQ(out.node.size(), nodes_before - 1);
    for (const Point p : out.node) EXPECT_FALSE(p.x == 1.5 && p.y == 0);
  }
}

}  // namespace
}  // namespace paraquad
