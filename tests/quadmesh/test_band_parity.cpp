// Tests of step 3b's parity test (band_parity.cpp): the odd components of the band between
// the region's rings and the lattice core's loops, foreseen from the rings' nesting
// (odd_band_components), are exactly those counted on the band's triangulation
// (odd_components) — the same loop points, in the same order — before and after corridors
// are cut, on regions whose odd rings the core cuts off: a disc with three odd holes,
// random star polygons with holes, and the Gulf of Mexico at 2 km (whose first core leaves
// an island of odd length alone in a hole of the core).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "../support/random_regions.hpp"
#include "core/context.hpp"
#include "io/region_io.hpp"
#include "quadmesh/mesher.hpp"
#include "quadmesh/mesher_detail.hpp"
#include "region/validate.hpp"

namespace paraquad {
namespace {

/// Runs step 3b's attempts on `prepared` at size h as the mesher does (core, parity,
/// corridor between the first two odd components' first loop points), comparing the
/// foreseen odd components with the counted ones at each attempt. Returns how many
/// attempts had odd components.
int attempts_with_odd_components(const Region& prepared, double h) {
  const detail::BoundaryIndex index(prepared);
  const detail::SizeField size(prepared, h);
  detail::LatticeOut lattice;
  auto interior = detail::place_interior_points(prepared, h, 2, index, size, &lattice);
  lattice.index.resize(interior.size(), detail::kNotLattice);
  auto cells =
      detail::lattice_core_cells(interior, lattice, detail::LatticePoints(lattice), index, size);
  int odd_attempts = 0;
  for (int attempt = 0; attempt < 4 && !cells.empty(); ++attempt) {
    const detail::LatticePoints point_at(lattice);
    auto core = detail::lattice_core(cells, interior, point_at);
    if (core.quads.empty()) break;
    const auto foreseen = detail::odd_band_components(prepared, core.loops, interior);
    // The band's triangulation as settle_core makes it: the loops as rings after the
    // region's, then every point neither on a loop nor inside the core.
    Region with_loops = prepared;
    std::vector<std::int8_t> role(interior.size(), 0);  // 1 loop, 2 inside
    std::vector<std::int64_t> loop_point;
    for (const auto& loop : core.loops) {
      with_loops.begin_ring(true,
                            RingSource{-1, 0, static_cast<std::int32_t>(with_loops.n_rings())});
      for (auto v : loop)
        with_loops.add_point(interior[v], 0), role[v] = 1, loop_point.push_back(v);
      with_loops.end_ring();
    }
    for (auto v : core.inside) role[v] = 2;
    std::vector<Point> band;
    for (std::size_t v = 0; v < interior.size(); ++v)
      if (role[v] == 0) band.push_back(interior[v]);
    const auto t = detail::triangulate(with_loops, band);
    const auto counted = detail::odd_components(t, prepared.n_points(),
                                                static_cast<std::int64_t>(loop_point.size()));
    EXPECT_EQ(foreseen, counted) << prepared.source << " attempt " << attempt;
    if (counted.size() < 2) break;
    ++odd_attempts;
    const auto& a = lattice.index[loop_point[counted[0][0] - prepared.n_points()]];
    const auto& b = lattice.index[loop_point[counted[1][0] - prepared.n_points()]];
    detail::cut_lattice_corridor(cells, a, b);
  }
  return odd_attempts;
}

TEST(BandParity, DiscWithThreeOddHolesForeseenAsCounted) {
  const Region region = testing::disc_with_odd_holes();
  // Odd components there: the core cuts every hole's band off.
  EXPECT_GE(attempts_with_odd_components(region, 1.0), 1);
}

TEST(BandParity, RandomStarPolygonsForeseenAsCounted) {
  std::mt19937_64 rng(2026);
  int with_odd = 0;
  for (int k = 0; k < 30; ++k) {
    const Region region = testing::validated(
        testing::random_star_shape(rng, "star" + std::to_string(k), 10.0, 40, 200, 6));
    MeshOptions options;
    options.size = 0.25;
    MeshStats stats;
    const Region prepared = prepare_boundary(region, options, stats).region;
    with_odd += attempts_with_odd_components(prepared, 0.25) > 0;
  }
  EXPECT_GE(with_odd, 3);  // the foresight was tested where it matters
}

TEST(BandParity, GulfOfMexicoForeseenAsCounted) {
  Context ctx;
  Region region = read_region(std::string(PARAQUAD_DATA_DIR) + "/gulf_of_mexico.poly.gz", {}, ctx);
  validate_region(region, ctx);
  MeshOptions options;
  options.size = 2000;
  MeshStats stats;
  const Region prepared = prepare_boundary(region, options, stats).region;
  EXPECT_EQ(attempts_with_odd_components(prepared, 2000), 1);
}

}  // namespace
}  // namespace paraquad
