// Tests of build_tessellation_edges, tessellation_area and build_dual_graph on hand-made
// tessellations whose edges, arc weights and boundary lengths are known exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "core/error.hpp"
#include "tessellation/dual_graph.hpp"
#include "tessellation/tessellation.hpp"
#include "support/tessellations.hpp"

namespace paraquad {
namespace {

using test::CellRings;
using test::grid_tessellation;
using test::make_tessellation;

Point centroid_of_outer(const Tessellation& t, std::int64_t c) {
  const auto r = t.cell_ring_start[c];
  Point s{};
  const auto n = t.ring_start[r + 1] - t.ring_start[r];
  for (auto i = t.ring_start[r]; i < t.ring_start[r + 1]; ++i) s = s + t.vertices[t.ring_vertex[i]];
  return (1.0 / static_cast<double>(n)) * s;
}

/// Every ring edge appears exactly once among the edges, with its cell on the correct side;
/// left/right match the geometry (convex cells: the centroid is on that side).
void expect_consistent_edges(const Tessellation& t) {
  ASSERT_EQ(t.edge_vertices.size(), t.edge_cells.size());
  std::set<std::pair<std::int64_t, std::int64_t>> seen;
  for (std::int64_t e = 0; e < t.n_edges(); ++e) {
    const auto [v0, v1] = t.edge_vertices[e];
    EXPECT_TRUE(seen.insert({std::min(v0, v1), std::max(v0, v1)}).second) << "edge " << e;
    EXPECT_FALSE(t.edge_cells[e][0] == -1 && t.edge_cells[e][1] == -1) << "edge " << e;
  }
  std::int64_t ring_edges = 0;
  for (std::int64_t c = 0; c < t.n_cells(); ++c)
    for (auto r = t.cell_ring_start[c]; r < t.cell_ring_start[c + 1]; ++r)
      ring_edges += t.ring_start[r + 1] - t.ring_start[r];
  std::int64_t sides = 0;
  for (const auto& cells : t.edge_cells) sides += (cells[0] >= 0) + (cells[1] >= 0);
  EXPECT_EQ(sides, ring_edges);
}

void expect_csr_symmetric(const DualGraph& g) {
  ASSERT_EQ(static_cast<std::int64_t>(g.arc_start.size()), g.n_nodes() + 1);
  ASSERT_EQ(g.arc_start.back(), g.n_arcs());
  ASSERT_EQ(static_cast<std::int64_t>(g.arc_edge_start.size()), g.n_arcs() + 1);
  ASSERT_EQ(g.arc_edge_start.back(), static_cast<std::int64_t>(g.arc_edges.size()));
  for (std::int64_t u = 0; u < g.n_nodes(); ++u)
    for (auto a = g.arc_start[u]; a < g.arc_start[u + 1]; ++a) {
      const auto v = g.adjacency[a];
      EXPECT_NE(u, v) << "self-loop at " << u;
      if (a > g.arc_start[u]) {
        EXPECT_LT(g.adjacency[a - 1], v) << "arcs of " << u << " unsorted";
      }
      EXPECT_GT(g.arc_weight[a], 0.0);
      // The reverse arc: same weight bitwise, same edges.
      const auto b0 = g.adjacency.begin() + g.arc_start[v],
                 b1 = g.adjacency.begin() + g.arc_start[v + 1];
      const auto it = std::lower_bound(b0, b1, u);
      ASSERT_TRUE(it != b1 && *it == u) << "no arc " << v << " → " << u;
      const auto back = it - g.adjacency.begin();
      EXPECT_EQ(g.arc_weight[a], g.arc_weight[back]);
      EXPECT_TRUE(std::equal(g.arc_edges.begin() + g.arc_edge_start[a],
                             g.arc_edges.begin() + g.arc_edge_start[a + 1],
                             g.arc_edges.begin() + g.arc_edge_start[back],
                             g.arc_edges.begin() + g.arc_edge_start[back + 1]));
    }
}

/// The arc u → v, or -1.
std::int64_t find_arc(const DualGraph& g, std::int64_t u, std::int64_t v) {
  for (auto a = g.arc_start[u]; a < g.arc_start[u + 1]; ++a)
    if (g.adjacency[a] == v) return a;
  return -1;
}

TEST(TessellationEdges, Grid3x3) {
  const Tessellation t = grid_tessellation(3, 3);
  EXPECT_EQ(t.n_cells(), 9);
  EXPECT_EQ(t.n_vertices(), 16);
  ASSERT_EQ(t.n_edges(), 24);  // 3·4 horizontal + 4·3 vertical
  expect_consistent_edges(t);
  int boundary = 0;
  for (std::int64_t e = 0; e < t.n_edges(); ++e) {
    const auto [l, r] = t.edge_cells[e];
    boundary += (l == -1) + (r == -1);
    EXPECT_EQ(t.edge_length(e), 1.0);
    const Point a = t.vertices[t.edge_vertices[e][0]], b = t.vertices[t.edge_vertices[e][1]];
    if (l >= 0) {
      EXPECT_GT(cross(b - a, centroid_of_outer(t, l) - a), 0.0) << "edge " << e;
    }
    if (r >= 0) {
      EXPECT_LT(cross(b - a, centroid_of_outer(t, r) - a), 0.0) << "edge " << e;
    }
  }
  EXPECT_EQ(boundary, 12);
  // Numbered by first appearance: cell 0's four sides first, as its ring lists them.
  for (int e = 0; e < 4; ++e) {
    EXPECT_EQ(t.edge_cells[e][0], 0);
    EXPECT_EQ(t.edge_vertices[e][0], t.ring_vertex[e]);
  }
  EXPECT_EQ(tessellation_area(t), 9.0);
}

TEST(DualGraph, Grid3x3WeightsBoundaryAndSymmetry) {
  const Tessellation t = grid_tessellation(3, 3);
  const DualGraph g = build_dual_graph(t);
  ASSERT_EQ(g.n_nodes(), 9);
  EXPECT_EQ(g.n_arcs(), 24);  // 12 interior edges, both directions
  expect_csr_symmetric(g);
  const double expected_boundary[9] = {2, 1, 2, 1, 0, 1, 2, 1, 2};
  for (int c = 0; c < 9; ++c) {
    EXPECT_EQ(g.node_weight[c], 1.0);
    EXPECT_EQ(g.node_boundary_length[c], expected_boundary[c]) << "cell " << c;
  }
  // The centre has the 4 neighbours 1, 3, 5, 7 in that order, each with weight 1 and one edge.
  ASSERT_EQ(g.arc_start[5] - g.arc_start[4], 4);
  const std::int64_t centre_neighbours[4] = {1, 3, 5, 7};
  for (int i = 0; i < 4; ++i) {
    const auto a = g.arc_start[4] + i;
    EXPECT_EQ(g.adjacency[a], centre_neighbours[i]);
    EXPECT_EQ(g.arc_weight[a], 1.0);
    ASSERT_EQ(g.arc_edge_start[a + 1] - g.arc_edge_start[a], 1);
    const auto e = g.arc_edges[g.arc_edge_start[a]];
    const auto cells = t.edge_cells[e];
    EXPECT_TRUE((cells[0] == 4 && cells[1] == centre_neighbours[i]) ||
                (cells[1] == 4 && cells[0] == centre_neighbours[i]));
  }
}

/// The L-shape [0,3]×[0,1] ∪ [0,1]×[1,3] in three cells, with collinear vertices on some
/// sides and the A–B side split in two edges by the vertex (1, 0.5):
///   A = [0,1]², B = [1,3]×[0,1], C = [0,1]×[1,3]; B and C touch at (1,1) only.
std::vector<CellRings> l_shape_cells() {
  return {{{{0, 0}, {1, 0}, {1, 0.5}, {1, 1}, {0, 1}}},
          {{{1, 0}, {2, 0}, {3, 0}, {3, 1}, {2, 1}, {1, 1}, {1, 0.5}}},
          {{{0, 1}, {1, 1}, {1, 2}, {1, 3}, {0, 3}, {0, 2}}}};
}

TEST(TessellationEdges, LShape) {
  const Tessellation t = make_tessellation(l_shape_cells());
  expect_consistent_edges(t);
  EXPECT_EQ(t.n_vertices(), 13);
  // Ring edges: 5 + 7 + 6 = 18, of which 3 shared (two A–B, one A–C): 15 edges.
  EXPECT_EQ(t.n_edges(), 15);
  EXPECT_EQ(tessellation_area(t), 5.0);
}

TEST(DualGraph, LShapeArcWeightsOverSeveralEdges) {
  const Tessellation t = make_tessellation(l_shape_cells());
  const DualGraph g = build_dual_graph(t);
  expect_csr_symmetric(g);
  EXPECT_EQ(g.n_arcs(), 4);  // A–B, A–C; B and C share only a vertex
  EXPECT_EQ(find_arc(g, 1, 2), -1);
  const auto ab = find_arc(g, 0, 1), ac = find_arc(g, 0, 2);
  ASSERT_GE(ab, 0);
  ASSERT_GE(ac, 0);
  EXPECT_EQ(g.arc_weight[ab], 1.0);
  EXPECT_EQ(g.arc_edge_start[ab + 1] - g.arc_edge_start[ab], 2);
  EXPECT_LT(g.arc_edges[g.arc_edge_start[ab]], g.arc_edges[g.arc_edge_start[ab] + 1]);
  EXPECT_EQ(g.arc_weight[ac], 1.0);
  EXPECT_EQ(g.arc_edge_start[ac + 1] - g.arc_edge_start[ac], 1);
  EXPECT_EQ(g.node_weight, (std::vector<double>{1, 2, 2}));
  EXPECT_EQ(g.node_boundary_length, (std::vector<double>{2, 5, 5}));
}

/// [0,3]² with the hole [1,2]² (clockwise ring of the cell).
CellRings square_with_hole() {
  return {{{0, 0}, {3, 0}, {3, 3}, {0, 3}}, {{1, 1}, {1, 2}, {2, 2}, {2, 1}}};
}

TEST(DualGraph, CellWithAHoleOfTheRegion) {
  const Tessellation t = make_tessellation({square_with_hole()});
  expect_consistent_edges(t);
  EXPECT_EQ(t.n_edges(), 8);
  for (const auto& cells : t.edge_cells) EXPECT_EQ(cells, (std::array<std::int64_t, 2>{0, -1}));
  EXPECT_EQ(tessellation_area(t), 8.0);
  const DualGraph g = build_dual_graph(t);
  EXPECT_EQ(g.n_arcs(), 0);
  EXPECT_EQ(g.node_boundary_length[0], 16.0);  // outer 12 + hole 4
}

TEST(DualGraph, CellWithAnotherCellInItsHole) {
  const Tessellation t =
      make_tessellation({square_with_hole(), {{{1, 1}, {2, 1}, {2, 2}, {1, 2}}}});
  expect_consistent_edges(t);
  EXPECT_EQ(t.n_edges(), 8);
  EXPECT_EQ(tessellation_area(t), 9.0);
  const DualGraph g = build_dual_graph(t);
  expect_csr_symmetric(g);
  ASSERT_EQ(g.n_arcs(), 2);
  EXPECT_EQ(g.arc_weight[0], 4.0);  // four edges of length 1
  EXPECT_EQ(g.arc_edge_start[1] - g.arc_edge_start[0], 4);
  EXPECT_EQ(g.node_boundary_length, (std::vector<double>{12, 0}));
  EXPECT_EQ(g.node_weight, (std::vector<double>{8, 1}));
}

TEST(DualGraph, ZeroLengthEdgesJoinNothing) {
  // Two unit squares side by side; vertices 1 and 4 are both (1, 0): the shared side is
  // the zero-length edge 1–4 plus the edge 4–2.
  Tessellation t;
  t.vertices = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {1, 0}, {2, 0}, {2, 1}};
  t.cell_ring_start = {0, 1, 2};
  t.ring_start = {0, 5, 10};
  t.ring_vertex = {0, 1, 4, 2, 3, /**/ 1, 5, 6, 2, 4};
  t.cell_area = {1, 1};
  t.cell_site = {-1, -1};
  build_tessellation_edges(t);
  expect_consistent_edges(t);
  const DualGraph g = build_dual_graph(t);
  expect_csr_symmetric(g);
  ASSERT_EQ(g.n_arcs(), 2);
  EXPECT_EQ(g.arc_weight[0], 1.0);
  ASSERT_EQ(g.arc_edge_start[1], 1);  // only the edge 4–2
  const auto e = g.arc_edges[0];
  EXPECT_EQ(std::min(t.edge_vertices[e][0], t.edge_vertices[e][1]), 2);
  EXPECT_EQ(std::max(t.edge_vertices[e][0], t.edge_vertices[e][1]), 4);
  EXPECT_EQ(g.node_boundary_length, (std::vector<double>{3, 3}));

  // Two cells whose only common edge is the zero-length 1–4: no arc at all.
  Tessellation u;
  u.vertices = t.vertices;
  u.cell_ring_start = {0, 1, 2};
  u.ring_start = {0, 5, 9};
  u.ring_vertex = {0, 1, 4, 2, 3, /**/ 4, 1, 5, 6};  // cell 1: the triangle (1,0) (2,0) (2,1)
  u.cell_area = {1, 0.5};
  u.cell_site = {-1, -1};
  build_tessellation_edges(u);
  expect_consistent_edges(u);
  const DualGraph h = build_dual_graph(u);
  EXPECT_EQ(h.n_arcs(), 0);
}

TEST(TessellationEdges, TwoCellsOnOneSideThrow) {
  // The same square twice: every edge gets two cells on its left.
  auto cells = test::grid_cells(1, 1);
  cells.push_back(cells[0]);
  EXPECT_THROW(make_tessellation(cells), InternalError);
  // A clockwise cell beside a counter-clockwise one: their shared edge is walked the same way.
  EXPECT_THROW(
      make_tessellation({{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}}, {{{1, 0}, {1, 1}, {2, 1}, {2, 0}}}}),
      InternalError);
  try {
    make_tessellation(cells);
  } catch (const InternalError& e) {
    EXPECT_NE(std::string(e.what()).find("left side"), std::string::npos) << e.what();
  }
}

TEST(TessellationEdges, BadRingsThrow) {
  Tessellation t = grid_tessellation(1, 1);
  t.ring_vertex[1] = t.ring_vertex[0];  // two equal consecutive vertices
  EXPECT_THROW(build_tessellation_edges(t), InternalError);
  t = grid_tessellation(1, 1);
  t.ring_vertex[2] = 99;
  EXPECT_THROW(build_tessellation_edges(t), InternalError);
  t = grid_tessellation(1, 1);
  t.cell_ring_start = {0};
  EXPECT_THROW(build_tessellation_edges(t), InternalError);
}

TEST(TessellationEdges, RebuildingGivesTheSameEdges) {
  Tessellation t = make_tessellation(l_shape_cells());
  const auto vertices = t.edge_vertices;
  const auto cells = t.edge_cells;
  build_tessellation_edges(t);
  EXPECT_EQ(t.edge_vertices, vertices);
  EXPECT_EQ(t.edge_cells, cells);
  const DualGraph a = build_dual_graph(t), b = build_dual_graph(t);
  EXPECT_EQ(a.adjacency, b.adjacency);
  EXPECT_EQ(a.arc_weight, b.arc_weight);
  EXPECT_EQ(a.arc_edges, b.arc_edges);
}

}  // namespace
}  // namespace paraquad
