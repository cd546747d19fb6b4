// The exact partitioner (partition/exact_partition.hpp) against brute-force enumeration of
// every labelling of small hand-made tessellations (grids, jittered grids, hexagons, random
// Voronoi diagrams), with and without the angle term; connectivity, refusal, determinism,
// recursive bisection, and 100-cell inputs against cvt-gp.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "cvt/cvt.hpp"
#include "tessellation/dual_graph.hpp"
#include "partition/exact_partition.hpp"
#include "partition/figures.hpp"
#include "partition/graph_partition.hpp"
#include "region/validate.hpp"
#include "support/tessellations.hpp"

namespace paraquad {
namespace {

using test::CellRings;
using test::make_tessellation;

/// A deterministic hash → [0, 1).
double unit_hash(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  x ^= x >> 31;
  return static_cast<double>(x >> 11) / 9007199254740992.0;
}

/// The objective, from SPEC §2's figures: L_S + λ·D_θ, D_θ = N_C × mean δ.
double objective(const Tessellation& t, const Partition& p, double lambda) {
  const PartitionFigures f = partition_figures(t, p);
  return f.L_S + lambda * static_cast<double>(f.N_C) * f.delta_theta;
}

/// Both sides' weights within [1 − ε, 1 + ε] × W/2, to 1e-12·W (the model's tolerance).
bool balanced(const Tessellation& t, const Partition& p, double eps) {
  double w[2] = {0, 0};
  for (std::int64_t c = 0; c < t.n_cells(); ++c) w[p.part[c]] += t.cell_area[c];
  const double total = w[0] + w[1], tol = 1e-12 * total;
  for (const double x : w)
    if (x < total / 2 * (1 - eps) - tol || x > total / 2 * (1 + eps) + tol) return false;
  return true;
}

struct BruteForce {
  double best = std::numeric_limits<double>::infinity();
  std::int64_t feasible = 0;  ///< labellings meeting balance (and connectivity if asked)
};

/// The optimum over all 2^n labellings (cell 0 on side 0: the objective, balance and
/// connectivity are symmetric under swapping the sides).
BruteForce brute_force(const Tessellation& t, double eps, double lambda, bool connected = true) {
  const int n = static_cast<int>(t.n_cells());
  EXPECT_LE(n, 20);
  BruteForce r;
  Partition p{2, std::vector<std::int32_t>(n, 0)};
  for (std::uint32_t mask = 0; mask < (1u << (n - 1)); ++mask) {
    for (int c = 1; c < n; ++c) p.part[c] = (mask >> (c - 1)) & 1;
    if (!balanced(t, p, eps)) continue;
    const auto pieces = part_components(t, p);
    if (pieces[0] == 0 || pieces[1] == 0) continue;
    if (connected && (pieces[0] != 1 || pieces[1] != 1)) continue;
    ++r.feasible;
    r.best = std::min(r.best, objective(t, p, lambda));
  }
  return r;
}

/// Runs the exact bisection and checks it against brute force.
void expect_optimal(const Tessellation& t, double eps, double lambda, const std::string& what) {
  SCOPED_TRACE(what + ", λ = " + std::to_string(lambda) + ", ε = " + std::to_string(eps));
  const DualGraph g = build_dual_graph(t);
  PartitionReport report;
  const Partition p = partition_exact(g, t, 2, eps, lambda, &report);
  ASSERT_EQ(p.k, 2);
  const PartitionFigures f = partition_figures(t, p);
  EXPECT_TRUE(f.connected);
  EXPECT_TRUE(balanced(t, p, eps));
  EXPECT_TRUE(report.connected);
  const BruteForce bf = brute_force(t, eps, lambda);
  ASSERT_GT(bf.feasible, 0);
  const double got = objective(t, p, lambda);
  EXPECT_NEAR(got, bf.best, 1e-9 * std::max(1.0, bf.best)) << "feasible labellings " << bf.feasible;
  EXPECT_NEAR(report.cut + lambda * report.angle_penalty, got, 1e-9 * std::max(1.0, got));
  EXPECT_EQ(report.angle_pairs, f.N_C);
}

/// nx × ny quads on a grid whose interior vertices are moved by up to ±jitter: vertices of
/// four cells with angles away from π/2.
Tessellation jittered_grid(int nx, int ny, double jitter, std::uint64_t seed) {
  const auto at = [&](int i, int j) {
    Point p{static_cast<double>(i), static_cast<double>(j)};
    if (i > 0 && j > 0 && i < nx && j < ny) {
      const std::uint64_t h = seed * 100003 + static_cast<std::uint64_t>(j * (nx + 1) + i) * 2;
      p.x += jitter * (2 * unit_hash(h) - 1);
      p.y += jitter * (2 * unit_hash(h + 1) - 1);
    }
    return p;
  };
  std::vector<CellRings> cells;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      cells.push_back({{at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)}});
  return make_tessellation(cells);
}

/// A patch of nx × ny pointy-top hexagons (odd rows shifted by half a cell): vertices of
/// three cells at 120°. Corners are integer lattice points scaled once, so shared corners
/// are bitwise equal.
Tessellation hex_patch(int nx, int ny) {
  const double sx = std::sqrt(3.0) / 2, sy = 0.5;
  std::vector<CellRings> cells;
  for (int row = 0; row < ny; ++row)
    for (int col = 0; col < nx; ++col) {
      const int cx = 2 * col + (row & 1), cy = 3 * row;
      const int corner[6][2] = {{0, -2}, {1, -1}, {1, 1}, {0, 2}, {-1, 1}, {-1, -1}};
      std::vector<Point> ring;
      for (const auto& c : corner) ring.push_back({(cx + c[0]) * sx, (cy + c[1]) * sy});
      cells.push_back({ring});
    }
  return make_tessellation(cells);
}

Region square_region(double side) {
  Region r;
  r.source = "square";
  r.begin_ring(false);
  for (const Point p : {Point{0, 0}, Point{side, 0}, Point{side, side}, Point{0, side}})
    r.add_point(p);
  r.end_ring();
  validate_region(r, Context{});
  return r;
}

/// The Voronoi diagram of n random sites clipped to a square: cells of every shape, cells
/// cut by the boundary, vertices of three cells at random angles.
Tessellation random_voronoi(int n, std::uint64_t seed) {
  const Region region = square_region(10.0);
  std::vector<Point> sites;
  for (int i = 0; i < n; ++i)
    sites.push_back({0.2 + 9.6 * unit_hash(seed * 7919 + 2 * i),
                     0.2 + 9.6 * unit_hash(seed * 7919 + 2 * i + 1)});
  return clipped_voronoi_tessellation(region, sites, 0.0, Context{});
}

TEST(ExactPartition, GridMatchesBruteForce) {
  expect_optimal(test::grid_tessellation(4, 4), 0.1, 0.0, "grid 4x4");
  expect_optimal(test::grid_tessellation(4, 4), 0.1, 1.0, "grid 4x4");
  expect_optimal(test::grid_tessellation(5, 3), 0.2, 0.0, "grid 5x3");
  expect_optimal(test::grid_tessellation(3, 4, 2.5, {1, -3}), 0.0, 0.0, "grid 3x4, ε = 0");
}

TEST(ExactPartition, JitteredGridMatchesBruteForce) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const Tessellation t = jittered_grid(4, 4, 0.3, seed);
    for (const double lambda : {0.0, 0.5, 2.0})
      expect_optimal(t, 0.1, lambda, "jittered grid, seed " + std::to_string(seed));
  }
}

TEST(ExactPartition, HexagonsMatchBruteForce) {
  const Tessellation t = hex_patch(4, 4);
  ASSERT_EQ(t.n_cells(), 16);
  for (const double lambda : {0.0, 1.0, 4.0}) expect_optimal(t, 0.1, lambda, "hex 4x4");
  expect_optimal(hex_patch(5, 3), 0.25, 1.0, "hex 5x3");
}

TEST(ExactPartition, RandomVoronoiMatchesBruteForce) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const Tessellation t = random_voronoi(12 + static_cast<int>(seed), seed);
    for (const double lambda : {0.0, 1.0, 3.0})
      expect_optimal(t, 0.1, lambda, "voronoi, seed " + std::to_string(seed));
  }
}

// Two light wings hang off a heavy middle by short necks: the cheapest balanced labelling
// takes both wings against the middle (two necks, length 2) but leaves a side in two
// pieces; the best connected one cuts through the middle (length 3).
Tessellation wings() {
  std::vector<CellRings> cells;
  for (int i = 0; i < 6; ++i) {  // left wing: unit squares at y ∈ [1, 2]
    const double x = -2.0 + i;
    cells.push_back({{{x, 1}, {x + 1, 1}, {x + 1, 2}, {x, 2}}});
  }
  for (int i = 0; i < 4; ++i) {  // middle: four 1 × 3 columns, the wings' ends on their sides
    const double x = 4.0 + i;
    std::vector<Point> ring{{x, 0}, {x + 1, 0}};
    if (i == 3) ring.insert(ring.end(), {{x + 1, 1}, {x + 1, 2}});
    ring.insert(ring.end(), {{x + 1, 3}, {x, 3}});
    if (i == 0) ring.insert(ring.end(), {{x, 2}, {x, 1}});
    cells.push_back({ring});
  }
  for (int i = 0; i < 6; ++i) {  // right wing
    const double x = 8.0 + i;
    cells.push_back({{{x, 1}, {x + 1, 1}, {x + 1, 2}, {x, 2}}});
  }
  return make_tessellation(cells);
}

TEST(ExactPartition, ConnectivityEnforced) {
  const Tessellation t = wings();
  ASSERT_EQ(t.n_cells(), 16);
  const BruteForce loose = brute_force(t, 0.1, 0.0, false);
  const BruteForce strict = brute_force(t, 0.1, 0.0, true);
  EXPECT_NEAR(loose.best, 2.0, 1e-12);   // both wings: disconnected
  EXPECT_NEAR(strict.best, 3.0, 1e-12);  // through the middle
  const DualGraph g = build_dual_graph(t);
  PartitionReport report;
  const Partition p = partition_exact(g, t, 2, 0.1, 0.0, &report);
  EXPECT_TRUE(partition_figures(t, p).connected);
  EXPECT_NEAR(objective(t, p, 0.0), 3.0, 1e-12);
  // The lazily added node-cut constraints did the work.
  bool cuts = false;
  for (const std::string& note : report.notes)
    if (note.find("connectivity cuts") != std::string::npos &&
        note.find(" 0 connectivity cuts") == std::string::npos)
      cuts = true;
  EXPECT_TRUE(cuts);
  expect_optimal(t, 0.1, 0.0, "wings");
}

TEST(ExactPartition, RefusesWhatItCannotSolve) {
  const auto message = [](const auto& f) {
    try {
      f();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no InputError");
  };
  const Tessellation big = test::grid_tessellation(201, 1);
  const DualGraph gbig = build_dual_graph(big);
  EXPECT_NE(message([&] { partition_exact(gbig, big, 2, 0.1, 0.0, nullptr); }).find("201 cells"),
            std::string::npos);
  const Tessellation big2 = test::grid_tessellation(15, 14);
  EXPECT_NE(message([&] {
              partition_exact(build_dual_graph(big2), big2, 2, 0.1, 0.0, nullptr);
            }).find("up to 200"),
            std::string::npos);
  const Tessellation t = test::grid_tessellation(4, 4);
  const DualGraph g = build_dual_graph(t);
  EXPECT_NE(message([&] { partition_exact(g, t, 0, 0.1, 0.0, nullptr); }).find("k = 0"),
            std::string::npos);
  EXPECT_NE(message([&] { partition_exact(g, t, 17, 0.1, 0.0, nullptr); }).find("k = 17"),
            std::string::npos);
  EXPECT_NE(message([&] { partition_exact(g, t, 2, 1.5, 0.0, nullptr); }).find("imbalance"),
            std::string::npos);
  EXPECT_NE(message([&] { partition_exact(g, t, 2, 0.1, -1.0, nullptr); }).find("angle weight"),
            std::string::npos);
  // Two separate squares: no connected parts across them.
  auto cells = test::grid_cells(2, 2);
  const auto far = test::grid_cells(2, 2, 1.0, {10, 0});
  cells.insert(cells.end(), far.begin(), far.end());
  const Tessellation two = make_tessellation(cells);
  EXPECT_NE(message([&] {
              partition_exact(build_dual_graph(two), two, 2, 0.1, 0.0, nullptr);
            }).find("2 components"),
            std::string::npos);
  // No connected bisection of a 1 × 3 strip puts 1.5 cells on each side.
  const Tessellation strip = test::grid_tessellation(3, 1);
  EXPECT_NE(message([&] {
              partition_exact(build_dual_graph(strip), strip, 2, 0.1, 0.0, nullptr);
            }).find("no bisection"),
            std::string::npos);
  // k = 1 and k = n are fine.
  EXPECT_EQ(partition_exact(g, t, 1, 0.1, 0.0, nullptr).part, std::vector<std::int32_t>(16, 0));
}

TEST(ExactPartition, Deterministic) {
  const Tessellation t = random_voronoi(30, 11);
  const DualGraph g = build_dual_graph(t);
  for (const int k : {2, 3}) {
    PartitionReport r1, r2;
    const Partition a = partition_exact(g, t, k, 0.1, 1.0, &r1);
    const Partition b = partition_exact(g, t, k, 0.1, 1.0, &r2);
    EXPECT_EQ(a.part, b.part);
    ASSERT_FALSE(r1.notes.empty());
    EXPECT_EQ(r1.notes.front(), r2.notes.front());
    EXPECT_EQ(r1.cut, r2.cut);
    EXPECT_EQ(r1.angle_penalty, r2.angle_penalty);
  }
}

TEST(ExactPartition, RecursiveBisectionKWay) {
  const Tessellation t = test::grid_tessellation(6, 6);
  const DualGraph g = build_dual_graph(t);
  for (const int k : {3, 4, 6}) {
    SCOPED_TRACE("k = " + std::to_string(k));
    PartitionReport report;
    const Partition p = partition_exact(g, t, k, 0.1, 0.0, &report);
    const PartitionFigures f = partition_figures(t, p);
    EXPECT_TRUE(f.connected);
    EXPECT_TRUE(report.balanced) << report.max_imbalance;
    for (const double a : f.areas) EXPECT_GT(a, 0.0);
  }
  // k = 4 on a 6 × 6 grid: the 3 × 3 quadrants are optimal at every level.
  const Partition p = partition_exact(g, t, 4, 0.1, 0.0, nullptr);
  EXPECT_NEAR(partition_figures(t, p).L_S, 12.0, 1e-12);
  // Angle terms across levels: a jittered grid, λ > 0.
  const Tessellation j = jittered_grid(6, 5, 0.25, 7);
  PartitionReport report;
  const Partition q = partition_exact(build_dual_graph(j), j, 3, 0.15, 1.0, &report);
  EXPECT_TRUE(partition_figures(j, q).connected);
  EXPECT_TRUE(report.balanced);
}

// An n-cell L_p-CVT of a square (what --method exact sees) or a random Voronoi diagram:
// solved, connected, balanced, and no worse than cvt-gp's angle-aware bisection on the same
// objective (λ scale-free as cvt-gp's: μ = λ × mean arc weight). Prints the solve time.
void solve_and_compare(const Tessellation& t, double lambda, const std::string& what) {
  SCOPED_TRACE(what);
  const DualGraph g = build_dual_graph(t);
  double mean_arc = 0.0;
  for (const double w : g.arc_weight) mean_arc += w;
  mean_arc /= static_cast<double>(g.arc_weight.size());
  PartitionReport report;
  const auto t0 = std::chrono::steady_clock::now();
  const Partition p = partition_exact(g, t, 2, 0.1, lambda * mean_arc, &report);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (const std::string& note : report.notes) std::printf("  %s\n", note.c_str());
  std::printf("%s: %lld cells, λ = %g: %.2f s\n", what.c_str(), static_cast<long long>(t.n_cells()),
              lambda, s);
  EXPECT_TRUE(partition_figures(t, p).connected);
  EXPECT_TRUE(balanced(t, p, 0.1));
  PartitionReport heuristic;
  const Partition h =
      partition_recursive_bisection_angle(g, t, 2, 0.1, lambda, Context{}, &heuristic);
  if (partition_figures(t, h).connected && balanced(t, h, 0.1)) {
    EXPECT_LE(objective(t, p, lambda * mean_arc), objective(t, h, lambda * mean_arc) * (1 + 1e-9));
  }
}

Tessellation square_cvt(int cells) {
  CvtOptions options;
  options.cells = cells;
  options.iterations = 30;
  return compute_cvt(square_region(1000.0), options, Context{}).tessellation;
}

TEST(ExactPartition, HundredCells) {
  solve_and_compare(square_cvt(100), 0.5, "CVT of a square");
  solve_and_compare(random_voronoi(100, 5), 0.5, "random Voronoi");
}

// The size limit (slow: about a minute each; run with --gtest_also_run_disabled_tests).
TEST(ExactPartition, DISABLED_TwoHundredCells) {
  solve_and_compare(square_cvt(200), 0.5, "CVT of a square");
  solve_and_compare(random_voronoi(200, 5), 0.0, "random Voronoi");
  solve_and_compare(random_voronoi(200, 5), 0.5, "random Voronoi");
}

// More of the same as the brute-force tests above: 40 random Voronoi diagrams and jittered
// grids, three λ, three ε (about 15 s).
TEST(ExactPartition, ManySeedsMatchBruteForce) {
  for (std::uint64_t seed = 10; seed < 50; ++seed) {
    const Tessellation t = random_voronoi(13 + static_cast<int>(seed % 4), seed);
    for (const double lambda : {0.0, 1.0, 3.0})
      for (const double eps : {0.05, 0.1, 0.3})
        expect_optimal(t, eps, lambda, "voronoi, seed " + std::to_string(seed));
    const Tessellation j = jittered_grid(4, 4, 0.35, seed);
    for (const double lambda : {0.0, 1.0, 3.0})
      expect_optimal(j, 0.1, lambda, "jittered 4x4, seed " + std::to_string(seed));
    expect_optimal(jittered_grid(5, 3, 0.35, seed), 0.2, 2.0,
                   "jittered 5x3, seed " + std::to_string(seed));
  }
}

}  // namespace
}  // namespace paraquad
