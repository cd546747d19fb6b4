// Tests of the L_p-CVT (cvt/cvt.hpp, cvt/clipped_voronoi.hpp): the clipped cells tile the
// region, the energy's gradient matches central finite differences, L-BFGS finds the known
// optimum on a square and decreases the energy monotonically, and the tessellation of
// builtin:key is near-square.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cvt/clipped_voronoi.hpp"
#include "cvt/cvt.hpp"
#include "region/builtin.hpp"
#include "region/validate.hpp"

namespace paraquad {
namespace {

using cvt_detail::lp_cvt_energy;
using cvt_detail::RegionClipper;

// An axis-aligned rectangle ring (counter-clockwise for an outer ring, clockwise for a
// hole), `per_side` points per side.
void add_rect(Region& r, Box b, bool hole, int per_side = 1) {
  std::vector<Point> pts;
  const Point c[4] = {{b.xmin, b.ymin}, {b.xmax, b.ymin}, {b.xmax, b.ymax}, {b.xmin, b.ymax}};
  for (int s = 0; s < 4; ++s)
    for (int k = 0; k < per_side; ++k) {
      const double t = static_cast<double>(k) / per_side;
      pts.push_back(c[s] + t * (c[(s + 1) % 4] - c[s]));
    }
  if (hole) std::reverse(pts.begin(), pts.end());
  r.begin_ring(hole);
  for (const Point& p : pts) r.add_point(p);
  r.end_ring();
}

Region square(double side, int per_side = 1) {
  Region r;
  r.source = "square";
  add_rect(r, {0, 0, side, side}, false, per_side);
  return r;
}

// A region with holes and islands smaller than a cell: the square [0,6]² minus two holes,
// one of them holding an island, and a hole so thin that cells are cut in two by it.
Region holed_region() {
  Region r;
  r.source = "holed";
  add_rect(r, {0, 0, 6, 6}, false, 3);
  add_rect(r, {1.2, 1.3, 2.9, 2.7}, true, 2);
  add_rect(r, {3.4, 0.6, 3.55, 5.1}, true);  // a thin wall: cuts cells in two
  add_rect(r, {1.8, 1.8, 2.2, 2.1}, false);  // island inside the hole, < one cell
  validate_region(r, Context{});
  return r;
}

std::vector<Point> random_sites(const Region& region, int n, std::uint64_t seed) {
  RegionClipper clipper(region);
  std::mt19937_64 rng(seed);
  auto u = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  const Box b = region_bounds(region);
  std::vector<Point> s;
  while (static_cast<int>(s.size()) < n) {
    const Point p{b.xmin + u() * b.width(), b.ymin + u() * b.height()};
    if (clipper.inside(p)) s.push_back(p);
  }
  return s;
}

double sum(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s;
}

TEST(ClippedVoronoi, CellsTileTheRegionWithHolesAndIslands) {
  const Region region = holed_region();
  const RegionClipper clipper(region);
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const auto sites = random_sites(region, 30, seed);
    std::vector<double> areas;
    lp_cvt_energy(clipper, sites, 8, Context{}, nullptr, &areas);
    EXPECT_NEAR(sum(areas), region_area(region), 1e-12 * region_area(region)) << "seed " << seed;
    const Tessellation t = clipped_voronoi_tessellation(region, sites, 0.0, Context{});
    EXPECT_NEAR(tessellation_area(t), region_area(region), 1e-12 * region_area(region));
    // The wall and the holes cut some cells into several pieces.
    if (seed == 1) {
      EXPECT_GT(t.n_cells(), 30);
    }
  }
}

// Bug cvt_clip_exit_rounded_to_the_segment_end: the 100 x 100 square sampled every 10
// (paraquad mesh square.poly --size 10 -k 4 exited 3, "CVT clipping: cell of site 2000: a
// boundary path breaks off inside the cell"). A segment leaving a cell by a hair (its end
// f > 0 tiny, its start f < 0 large) had its exit parameter rounded to 1 and was taken as
// ending inside the cell; the next segment then entered it. Now such an exit is kept, at
// the segment's end, keyed as that region vertex (as the neighbour cell keys its entry).
TEST(ClippedVoronoi, ExitRoundedOntoASegmentEndIsKept) {
  const Region region = square(100.0, 10);
  CvtOptions options;
  for (const std::int64_t n : {100, 400, 4000}) {
    options.cells = n;
    options.iterations = 0;  // the initial sites: the clipping failed on them already
    const CvtResult cvt = compute_cvt(region, options, Context{});
    const Tessellation t = clipped_voronoi_tessellation(region, cvt.sites, 0.0, Context{});
    EXPECT_NEAR(tessellation_area(t), 1e4, 1e-9) << n << " cells";
    options.iterations = 20;
    const CvtResult optimized = compute_cvt(region, options, Context{});
    const Tessellation u = clipped_voronoi_tessellation(region, optimized.sites, 0.0, Context{});
    EXPECT_NEAR(tessellation_area(u), 1e4, 1e-9) << n << " cells, optimized";
  }
}

TEST(ClippedVoronoi, PointLocation) {
  const Region region = holed_region();
  const RegionClipper c(region);
  EXPECT_TRUE(c.inside({0.5, 0.5}));
  EXPECT_FALSE(c.inside({1.5, 1.5}));  // in the hole
  EXPECT_TRUE(c.inside({2.0, 1.9}));   // on the island
  EXPECT_FALSE(c.inside({3.5, 3.0}));  // in the wall
  EXPECT_FALSE(c.inside({-0.1, 3.0}));
  EXPECT_FALSE(c.inside({7, 7}));
  EXPECT_TRUE(c.inside({1.2 - 1e-9, 1.3 - 1e-9}));  // near a hole's corner, outside the hole
  EXPECT_FALSE(c.inside({1.2 + 1e-9, 1.3 + 1e-9}));
}

// Central differences of F against the analytic gradient, every coordinate of every site.
void expect_gradient_matches(const Region& region, const std::vector<Point>& sites, int p,
                             const std::string& what) {
  const RegionClipper clipper(region);
  std::vector<Point> g;
  lp_cvt_energy(clipper, sites, p, Context{}, &g);
  double gmax = 0;
  for (const Point& v : g) gmax = std::max({gmax, std::fabs(v.x), std::fabs(v.y)});
  const double h = 1e-6 * std::sqrt(region_area(region) / sites.size());
  for (std::size_t i = 0; i < sites.size(); ++i)
    for (int c = 0; c < 2; ++c) {
      auto moved = [&](double d) {
        auto s = sites;
        (c == 0 ? s[i].x : s[i].y) += d;
        return lp_cvt_energy(clipper, s, p, Context{}, nullptr);
      };
      const double fd = (moved(h) - moved(-h)) / (2 * h);
      const double an = c == 0 ? g[i].x : g[i].y;
      EXPECT_NEAR(an, fd, 1e-6 * gmax) << what << ": site " << i << " coordinate " << c;
    }
}

TEST(LpEnergy, GradientMatchesFiniteDifferencesOnASquare) {
  const Region region = square(4.0);
  for (std::uint64_t seed = 1; seed <= 5; ++seed)
    expect_gradient_matches(region, random_sites(region, 16, seed), 8,
                            "seed " + std::to_string(seed));
}

TEST(LpEnergy, GradientMatchesFiniteDifferencesWithHolesIslandsAndCutCells) {
  const Region region = holed_region();
  for (std::uint64_t seed = 1; seed <= 5; ++seed)
    expect_gradient_matches(region, random_sites(region, 36, seed), 8,
                            "seed " + std::to_string(seed));
}

TEST(LpEnergy, GradientMatchesFiniteDifferencesOnTheKey) {
  const Region key = make_builtin("builtin:key:300");
  // Sites on the key's scale; include some outside-ish positions near the boundary.
  expect_gradient_matches(key, random_sites(key, 40, 7), 8, "key");
  expect_gradient_matches(key, random_sites(key, 40, 8), 4, "key p=4");
}

TEST(LpEnergy, ForPEqualTwoTheGradientIsTwiceMassTimesOffsetFromCentroid) {
  const Region region = holed_region();
  const RegionClipper clipper(region);
  const auto sites = random_sites(region, 25, 3);
  std::vector<Point> g, centroids;
  std::vector<double> areas;
  lp_cvt_energy(clipper, sites, 2, Context{}, &g, &areas, &centroids);
  for (std::size_t i = 0; i < sites.size(); ++i) {
    const Point expect = (2.0 * areas[i]) * (sites[i] - centroids[i]);
    EXPECT_NEAR(g[i].x, expect.x, 1e-10) << i;
    EXPECT_NEAR(g[i].y, expect.y, 1e-10) << i;
  }
}

TEST(LpEnergy, EnergyOfOneSquareCellIsExact) {
  // One site at the centre of [0,2]²: ∫∫ (x−1)^8 + (y−1)^8 = 2 · 2 · ∫_{-1}^{1} t^8 dt = 8/9.
  const Region region = square(2.0);
  const RegionClipper clipper(region);
  EXPECT_NEAR(lp_cvt_energy(clipper, {{1.0, 1.0}}, 8, Context{}, nullptr), 8.0 / 9.0, 1e-14);
  // Off-centre site (0.5, 1): ∫_{-0.5}^{1.5} t^8 dt · 2 + 2 · 2/9.
  const double ix = (std::pow(1.5, 9) + std::pow(0.5, 9)) / 9.0;
  EXPECT_NEAR(lp_cvt_energy(clipper, {{0.5, 1.0}}, 8, Context{}, nullptr), 2 * ix + 4.0 / 9.0,
              1e-12);
}

TEST(Cvt, PerturbedGridOnASquareConvergesToTheRegularGrid) {
  const int m = 6;
  const Region region = square(1.0, 3);
  std::mt19937_64 rng(11);
  auto u = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53 - 0.5; };
  std::vector<Point> sites;
  for (int iy = 0; iy < m; ++iy)
    for (int ix = 0; ix < m; ++ix)
      sites.push_back({(ix + 0.5 + 0.3 * u()) / m, (iy + 0.5 + 0.3 * u()) / m});
  CvtOptions opt;
  opt.iterations = 500;
  opt.lloyd_iterations = 0;
  opt.gradient_drop = 1e-9;
  const CvtResult r = optimize_cvt(region, sites, opt, Context{});
  ASSERT_EQ(r.sites.size(), sites.size());
  // Each site at the centre of the grid cell it started in.
  for (int iy = 0; iy < m; ++iy)
    for (int ix = 0; ix < m; ++ix) {
      const Point s = r.sites[iy * m + ix];
      EXPECT_NEAR(s.x, (ix + 0.5) / m, 1e-6) << ix << "," << iy << " " << r.stop_reason;
      EXPECT_NEAR(s.y, (iy + 0.5) / m, 1e-6) << ix << "," << iy;
    }
  // Every cell a square of side 1/m.
  ASSERT_EQ(r.tessellation.n_cells(), m * m);
  for (std::int64_t c = 0; c < r.tessellation.n_cells(); ++c) {
    EXPECT_NEAR(r.tessellation.cell_area[c], 1.0 / (m * m), 1e-9);
    const auto b0 = r.tessellation.ring_start[r.tessellation.cell_ring_start[c]];
    const auto b1 = r.tessellation.ring_start[r.tessellation.cell_ring_start[c] + 1];
    Box box;
    for (auto k = b0; k < b1; ++k) box.add(r.tessellation.vertices[r.tessellation.ring_vertex[k]]);
    EXPECT_NEAR(box.width(), 1.0 / m, 1e-6);
    EXPECT_NEAR(box.height(), 1.0 / m, 1e-6);
  }
  EXPECT_GT(r.squareness, 0.999);
}

bool ring_convex(const Tessellation& t, std::int64_t ring) {
  const auto b0 = t.ring_start[ring], len = t.ring_start[ring + 1] - b0;
  for (std::int64_t k = 0; k < len; ++k) {
    const Point a = t.vertices[t.ring_vertex[b0 + k]];
    const Point b = t.vertices[t.ring_vertex[b0 + (k + 1) % len]];
    const Point c = t.vertices[t.ring_vertex[b0 + (k + 2) % len]];
    if (cross(b - a, c - b) < -1e-9 * distance(a, b) * distance(b, c)) return false;
  }
  return true;
}

TEST(Cvt, KeyWith4000CellsTilesIsNearSquareAndEnergyFallsMonotonically) {
  const Region key = make_builtin("builtin:key");
  Context ctx;
  ctx.threads = 2;
  const CvtResult r = compute_cvt(key, CvtOptions{}, ctx);
  const Tessellation& t = r.tessellation;
  EXPECT_NEAR(tessellation_area(t), region_area(key), 1e-9 * region_area(key));
  EXPECT_GE(t.n_cells(), 4000);
  std::int64_t uncut = 0;
  for (std::int64_t c = 0; c < t.n_cells(); ++c) {
    const std::int64_t ring = t.cell_ring_start[c];
    bool cut = false;
    for (auto k = t.ring_start[ring]; k < t.ring_start[ring + 1]; ++k)
      cut = cut || t.vertex_on_boundary[t.ring_vertex[k]];
    if (cut) continue;
    ++uncut;
    EXPECT_TRUE(ring_convex(t, ring)) << "cell " << c;
    EXPECT_EQ(t.cell_ring_start[c + 1] - ring, 1) << "an uncut cell has no holes";
  }
  EXPECT_GT(uncut, 3000);
  EXPECT_GE(r.squareness, 0.8);
  EXPECT_LT(r.energy_final, r.energy_initial);
  ASSERT_GE(r.energy_history.size(), 2u);
  for (std::size_t k = 1; k < r.energy_history.size(); ++k)
    EXPECT_LE(r.energy_history[k], r.energy_history[k - 1]) << "iteration " << k;
  EXPECT_EQ(r.empty_cells, 0);
}

TEST(Cvt, ResultDoesNotDependOnTheThreadCount) {
  const Region key = make_builtin("builtin:key:1000");
  CvtOptions opt;
  opt.cells = 500;
  opt.iterations = 20;
  Context one, two;
  two.threads = 2;
  const CvtResult a = compute_cvt(key, opt, one), b = compute_cvt(key, opt, two);
  ASSERT_EQ(a.sites.size(), b.sites.size());
  for (std::size_t i = 0; i < a.sites.size(); ++i) EXPECT_EQ(a.sites[i], b.sites[i]);
  EXPECT_EQ(a.tessellation.vertices, b.tessellation.vertices);
  EXPECT_EQ(a.tessellation.ring_vertex, b.tessellation.ring_vertex);
}

TEST(Cvt, InitialSitesAreOnAGridInsideAndExactlyN) {
  const Region region = holed_region();
  const RegionClipper clipper(region);
  for (std::int64_t n : {1, 7, 100, 1000}) {
    const auto s = initial_sites(region, n, 0.0, 0);
    ASSERT_EQ(static_cast<std::int64_t>(s.size()), n);
    for (const Point& p : s) EXPECT_TRUE(clipper.inside(p));
  }
  EXPECT_EQ(initial_sites(region, 100, 0.5, 3), initial_sites(region, 100, 0.5, 3));
  EXPECT_NE(initial_sites(region, 100, 0.5, 3), initial_sites(region, 100, 0.5, 4));
}

}  // namespace
}  // namespace paraquad
