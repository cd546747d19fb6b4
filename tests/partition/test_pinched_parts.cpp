// Tests of repair_pinched_parts / pinched_part_vertices (partition/part_geometry.hpp): a part
// whose cells form two runs around one vertex touches itself there; the repair moves the
// fewest cells that undo it and keeps every part non-empty and one piece.
#include <gtest/gtest.h>

#include "../support/tessellations.hpp"
#include "tessellation/dual_graph.hpp"
#include "partition/figures.hpp"
#include "partition/part_geometry.hpp"

namespace paraquad {
namespace {

std::int64_t vertex_at(const Tessellation& t, Point p) {
  for (std::int64_t v = 0; v < t.n_vertices(); ++v)
    if (t.vertices[v].x == p.x && t.vertices[v].y == p.y) return v;
  return -1;
}

// A 4 × 4 grid; around the inner vertex (2, 2) the cells go part 0, 2, 0, 1: part 0 (an L
// round the right and bottom) touches itself at that corner, part 2 is one cell.
TEST(PinchedParts, PartTouchingItselfAtAnInnerCornerIsRepaired) {
  const Tessellation t = test::grid_tessellation(4, 4);
  Partition partition;
  partition.k = 3;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      const bool l = (j == 0 && i >= 1) || (i == 3 && j <= 2) || (i == 1 && j == 1) ||
                     (i == 2 && j == 2);
      partition.part.push_back(i == 2 && j == 1 ? 2 : l ? 0 : 1);
    }
  EXPECT_EQ(pinched_part_vertices(t, partition),
            (std::vector<std::int64_t>{vertex_at(t, {2, 2})}));
  EXPECT_EQ(part_components(t, partition), (std::vector<std::int64_t>{1, 1, 1}));
  const DualGraph graph = build_dual_graph(t);
  EXPECT_EQ(repair_pinched_parts(t, graph, partition), 1);
  EXPECT_TRUE(pinched_part_vertices(t, partition).empty());
  EXPECT_EQ(part_components(t, partition), (std::vector<std::int64_t>{1, 1, 1}));
  EXPECT_EQ(partition.part[1 * 4 + 2], 2);  // the one-cell part cannot give its cell
  // A repaired partition is left alone.
  EXPECT_EQ(repair_pinched_parts(t, graph, partition), 0);
}

// A fan of three triangles at a boundary vertex O, parts 0, 1, 0, part 0 joined above by a
// sixth-sided cell: part 0 touches itself at O (the outside is the other gap). Part 1's
// one triangle cannot go, so a triangle of part 0 goes to part 1.
TEST(PinchedParts, PartTouchingItselfAtABoundaryVertexIsRepaired) {
  const Tessellation t = test::make_tessellation({
      {{{0, 0}, {2, 0}, {1, 1}}},
      {{{0, 0}, {1, 1}, {-1, 1}}},
      {{{0, 0}, {-1, 1}, {-2, 0}}},
      {{{2, 0}, {2, 2}, {-2, 2}, {-2, 0}, {-1, 1}, {1, 1}}},
  });
  Partition partition;
  partition.k = 2;
  partition.part = {0, 1, 0, 0};
  EXPECT_EQ(pinched_part_vertices(t, partition),
            (std::vector<std::int64_t>{vertex_at(t, {0, 0})}));
  const DualGraph graph = build_dual_graph(t);
  EXPECT_EQ(repair_pinched_parts(t, graph, partition), 1);
  EXPECT_EQ(partition.part, (std::vector<std::int32_t>{1, 1, 0, 0}));
  EXPECT_TRUE(pinched_part_vertices(t, partition).empty());
}

// No pinch, nothing moves: parts meeting four at a grid corner are not pinched.
TEST(PinchedParts, QuartersOfAGridAreNotPinched) {
  const Tessellation t = test::grid_tessellation(4, 4);
  Partition partition;
  partition.k = 4;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) partition.part.push_back((i >= 2) + 2 * (j >= 2));
  EXPECT_TRUE(pinched_part_vertices(t, partition).empty());
  EXPECT_EQ(repair_pinched_parts(t, build_dual_graph(t), partition), 0);
}

}  // namespace
}  // namespace paraquad
