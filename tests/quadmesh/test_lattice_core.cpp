// Tests of the lattice core (step 3b, lattice_core.cpp): the cells of the interior lattice
// that nothing else touches become quads without the triangulation, which meshes only the
// band around them. Shown on hand-made regions: the mesh is valid and conforming where the
// core meets the band (quality's edge check), the triangulation is a small fraction of
// what it was, the boundary is the prepared one; a hole ring of odd length that the core
// would cut off (a band component with an odd number of triangles: no all-quad mesh) is
// joined to another by a corridor through the core; with full_triangulation the mesher
// triangulates everything as before and is valid too.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "../support/random_regions.hpp"
#include "core/context.hpp"
#include "quadmesh/mesher.hpp"
#include "quadmesh/mesher_detail.hpp"
#include "quadmesh/quality.hpp"

namespace paraquad {
namespace {

struct Meshed {
  QuadMesh mesh;
  MeshStats stats;
  MeshQuality q;
};

Meshed mesh_of(const Region& region, double h, bool full = false) {
  MeshOptions o;
  o.size = h;
  Meshed m;
  m.mesh = detail::mesh_prepared_region_with(region, settle_sizing(region, o.size), o,
                                             {.full_triangulation = full}, Context{}, m.stats);
  m.q = assess_quality(m.mesh, &region);
  return m;
}

// A square of 40 × 40 cells: most of it is core, a band of a few cells is triangulated.
TEST(LatticeCore, SquareIsMostlyCoreAndValid) {
  testing::Shape s{"square", {}};
  std::vector<Point> sq;
  for (int i = 0; i < 40; ++i) sq.push_back({double(i), 0});
  for (int i = 0; i < 40; ++i) sq.push_back({40, double(i)});
  for (int i = 40; i > 0; --i) sq.push_back({double(i), 40});
  for (int i = 40; i > 0; --i) sq.push_back({0, double(i)});
  s.rings.push_back({sq, false, 0});
  const Region region = testing::validated(s);
  const auto with_core = mesh_of(region, 1.0);
  const auto full = mesh_of(region, 1.0, true);
  for (const auto* m : {&with_core, &full}) {
    EXPECT_TRUE(m->q.valid) << (m->q.problems.empty() ? "" : m->q.problems[0]);
    EXPECT_EQ(m->q.n_boundary_edges, 160);
    EXPECT_GE(m->q.sj_min, 0.5);
  }
  // Two triangles per quad when everything is triangulated; with the core, the band only.
  EXPECT_GT(full.stats.triangles, 2 * full.mesh.n_quads() * 9 / 10);
  EXPECT_LT(with_core.stats.triangles, full.stats.triangles / 2);
  EXPECT_NEAR(static_cast<double>(with_core.mesh.n_quads()), 1600.0, 80.0);
}

// A disc with three holes of odd vertex counts (5, 7 and 9: with the outer ring's 61 the
// total is even) far from each other and from the outer ring: the core cuts each hole's
// band off, so corridors must join them in pairs (and the odd outer band to the third).
TEST(LatticeCore, OddHolesAreJoinedByCorridors) {
  const Region region = testing::disc_with_odd_holes();
  std::int64_t total = region.n_points();
  ASSERT_EQ(total % 2, 0);
  for (std::int64_t r = 0; r < region.n_rings(); ++r) EXPECT_EQ(region.ring_size(r) % 2, 1);
  const auto with_core = mesh_of(region, 1.0);
  EXPECT_TRUE(with_core.q.valid) << (with_core.q.problems.empty() ? "" : with_core.q.problems[0]);
  EXPECT_EQ(with_core.q.n_boundary_edges, total);
  EXPECT_GE(with_core.q.sj_min, 0.3);
  const auto full = mesh_of(region, 1.0, true);
  EXPECT_TRUE(full.q.valid);
  // The core was used (not given up for a full triangulation).
  EXPECT_LT(with_core.stats.triangles, full.stats.triangles / 2);
}

// Corridors: the cells around every point of the L path, and nothing else.
TEST(LatticeCore, CorridorCutsTheCellsAroundItsPath) {
  std::vector<std::int64_t> cells;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) cells.push_back(detail::lattice_cell_key(i, j));
  std::sort(cells.begin(), cells.end());
  detail::cut_lattice_corridor(cells, {2, 2}, {5, 7});
  auto has = [&](int i, int j) {
    return std::binary_search(cells.begin(), cells.end(), detail::lattice_cell_key(i, j));
  };
  // Along j = 2 from i = 2 to 5, then along i = 5 from j = 2 to 7: cells (i-1..i, j-1..j).
  EXPECT_FALSE(has(1, 1));
  EXPECT_FALSE(has(5, 2));
  EXPECT_FALSE(has(4, 6));
  EXPECT_FALSE(has(5, 7));
  EXPECT_TRUE(has(0, 0));
  EXPECT_TRUE(has(6, 5));
  EXPECT_TRUE(has(3, 5));
  EXPECT_TRUE(has(2, 3));
  EXPECT_EQ(cells.size(), 80u);  // 10 cells along j = 2, 14 along i = 5, 4 of them both
}

}  // namespace
}  // namespace paraquad
