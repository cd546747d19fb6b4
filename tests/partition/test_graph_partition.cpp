// Graph partitioners (partition/graph_partition.hpp) on synthetic dual graphs: grids of
// squares, with holes, a dumbbell, several components, huge and tiny weights.
#include <gtest/gtest.h>
#include <metis.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <numeric>
#include <set>
#include <string>
#include <string_view>

#include "core/error.hpp"
#include "tessellation/dual_graph.hpp"
#include "tessellation/tessellation.hpp"
#include "partition/connectivity.hpp"
#include "partition/graph_partition.hpp"
#include "partition/graph_partition_detail.hpp"

namespace paraquad {
namespace {

/// A deterministic hash → [0, 1), independent of the standard library's distributions.
double unit_hash(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  x ^= x >> 31;
  return static_cast<double>(x >> 11) / 9007199254740992.0;
}

using CellFn = std::function<bool(int, int)>;
using AreaFn = std::function<double(int, int)>;
using LengthFn = std::function<double(std::int64_t, std::int64_t)>;  // (lower id, higher id)

/// The dual graph of the cells (i, j), 0 ≤ i < nx, 0 ≤ j < ny, for which keep(i, j) holds:
/// one node per kept unit square, one arc per pair of kept squares sharing a side.
DualGraph grid_graph(int nx, int ny, const CellFn& keep = nullptr, const AreaFn& area = nullptr,
                     const LengthFn& length = nullptr) {
  std::vector<std::int64_t> id(static_cast<std::size_t>(nx) * ny, -1);
  DualGraph g;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      if (!keep || keep(i, j)) {
        id[static_cast<std::size_t>(j) * nx + i] = g.n_nodes();
        g.node_weight.push_back(area ? area(i, j) : 1.0);
      }
  g.node_boundary_length.assign(g.node_weight.size(), 0.0);
  g.arc_start.push_back(0);
  const auto at = [&](int i, int j) -> std::int64_t {
    return i < 0 || j < 0 || i >= nx || j >= ny ? -1 : id[static_cast<std::size_t>(j) * nx + i];
  };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::int64_t u = at(i, j);
      if (u < 0) continue;
      std::vector<std::int64_t> nb;
      for (const auto& [di, dj] : {std::pair{0, -1}, {-1, 0}, {1, 0}, {0, 1}})
        if (const std::int64_t v = at(i + di, j + dj); v >= 0) nb.push_back(v);
      std::sort(nb.begin(), nb.end());
      for (const std::int64_t v : nb) {
        g.adjacency.push_back(v);
        g.arc_weight.push_back(length ? length(std::min(u, v), std::max(u, v)) : 1.0);
      }
      g.arc_start.push_back(g.n_arcs());
    }
  g.arc_edge_start.assign(g.adjacency.size() + 1, 0);
  return g;
}

/// The test's own check: every part non-empty and connected (plain BFS).
bool parts_connected(const DualGraph& g, const Partition& p) {
  std::vector<char> seen(g.n_nodes(), 0), part_seen(p.k, 0);
  for (std::int64_t s = 0; s < g.n_nodes(); ++s) {
    if (seen[s]) continue;
    if (part_seen[p.part[s]]) return false;  // a second piece of this part
    part_seen[p.part[s]] = 1;
    std::vector<std::int64_t> stack{s};
    seen[s] = 1;
    while (!stack.empty()) {
      const std::int64_t u = stack.back();
      stack.pop_back();
      for (std::int64_t a = g.arc_start[u]; a < g.arc_start[u + 1]; ++a) {
        const std::int64_t v = g.adjacency[a];
        if (!seen[v] && p.part[v] == p.part[u]) {
          seen[v] = 1;
          stack.push_back(v);
        }
      }
    }
  }
  return std::all_of(part_seen.begin(), part_seen.end(), [](char c) { return c != 0; });
}

std::vector<double> weights(const DualGraph& g, const Partition& p) {
  std::vector<double> w(p.k, 0.0);
  for (std::int64_t v = 0; v < g.n_nodes(); ++v) w[p.part[v]] += g.node_weight[v];
  return w;
}

double cut(const DualGraph& g, const Partition& p) {
  double c = 0.0;
  for (std::int64_t u = 0; u < g.n_nodes(); ++u)
    for (std::int64_t a = g.arc_start[u]; a < g.arc_start[u + 1]; ++a)
      if (g.adjacency[a] > u && p.part[g.adjacency[a]] != p.part[u]) c += g.arc_weight[a];
  return c;
}

/// Max |A_i / (A/k) − 1| over parts.
double max_deviation(const DualGraph& g, const Partition& p) {
  const std::vector<double> w = weights(g, p);
  const double ideal = std::accumulate(w.begin(), w.end(), 0.0) / p.k;
  double d = 0.0;
  for (const double x : w) d = std::max(d, std::abs(x / ideal - 1.0));
  return d;
}

/// 64 × 64 cells with areas in [0.5, 1.5] and side lengths in [0.5, 1.5].
DualGraph random_grid(int nx = 64, int ny = 64, std::uint64_t salt = 0) {
  return grid_graph(
      nx, ny, nullptr, [&](int i, int j) { return 0.5 + unit_hash(salt + i * 7919 + j * 104729); },
      [&](std::int64_t u, std::int64_t v) { return 0.5 + unit_hash(salt + 31 * u + 1000003 * v); });
}

TEST(RecursiveBisection, EveryPartConnectedAndBalancedForManyK) {
  const DualGraph g = random_grid();
  for (const int k : {2, 3, 7, 16, 32, 128}) {
    SCOPED_TRACE(k);
    PartitionReport rep;
    const Partition p = partition_recursive_bisection(g, k, 0.10, Context{}, &rep);
    ASSERT_EQ(p.k, k);
    ASSERT_EQ(p.part.size(), static_cast<std::size_t>(g.n_nodes()));
    EXPECT_TRUE(parts_connected(g, p));
    EXPECT_LE(max_deviation(g, p), 0.10 + 1e-12);
    const std::vector<double> w = weights(g, p);
    EXPECT_LE(*std::max_element(w.begin(), w.end()) / *std::min_element(w.begin(), w.end()),
              1.1 / 0.9);
    EXPECT_TRUE(rep.connected);
    EXPECT_TRUE(rep.balanced);
    EXPECT_EQ(rep.late_repairs, 0);  // refinement itself kept the parts connected
    EXPECT_NEAR(rep.cut, cut(g, p), 1e-9 * rep.cut);
    EXPECT_NEAR(rep.max_imbalance, max_deviation(g, p), 1e-12);
    EXPECT_GT(rep.metis_calls, 0);
  }
}

TEST(RecursiveBisection, GridWithHoles) {
  // 60 × 40 with a row of 4 × 4 holes and a long slot: parts must route around them.
  const auto keep = [](int i, int j) {
    if (j >= 10 && j < 14 && i % 10 >= 3 && i % 10 < 7) return false;
    if (i == 30 && j >= 18 && j < 38) return false;
    return true;
  };
  const DualGraph g =
      grid_graph(60, 40, keep, [](int i, int j) { return 1.0 + 0.3 * ((i + j) % 3); });
  for (const int k : {5, 16, 33}) {
    SCOPED_TRACE(k);
    PartitionReport rep;
    const Partition p = partition_recursive_bisection(g, k, 0.10, Context{}, &rep);
    EXPECT_TRUE(parts_connected(g, p));
    EXPECT_LE(max_deviation(g, p), 0.10 + 1e-12);
    EXPECT_EQ(rep.late_repairs, 0);
  }
}

TEST(RecursiveBisection, Deterministic) {
  const DualGraph g = random_grid(50, 47, 99);
  Context one, four;
  four.threads = 4;
  for (const int k : {7, 64}) {
    const Partition a = partition_recursive_bisection(g, k, 0.10, one, nullptr);
    const Partition b = partition_recursive_bisection(g, k, 0.10, one, nullptr);
    const Partition c = partition_recursive_bisection(g, k, 0.10, four, nullptr);
    EXPECT_EQ(a.part, b.part);
    EXPECT_EQ(a.part, c.part);
    EXPECT_EQ(partition_metis_kway(g, k, 0.10, nullptr).part,
              partition_metis_kway(g, k, 0.10, nullptr).part);
  }
}

TEST(RecursiveBisection, SquareGridInFourHasOptimalCut) {
  // 16 × 16 unit squares into 4 equal parts: the optimum is two straight cuts, length 32.
  const DualGraph g = grid_graph(16, 16);
  PartitionReport rep;
  const Partition p = partition_recursive_bisection(g, 4, 0.10, Context{}, &rep);
  EXPECT_TRUE(parts_connected(g, p));
  EXPECT_LE(max_deviation(g, p), 0.10);
  EXPECT_EQ(cut(g, p), 32.0);
}

TEST(RecursiveBisection, SquareGridBisectedStraight) {
  // 32 × 20: the only balanced bisection of length 20 is the straight vertical cut.
  const DualGraph g = grid_graph(32, 20);
  const Partition p = partition_recursive_bisection(g, 2, 0.10, Context{}, nullptr);
  EXPECT_EQ(cut(g, p), 20.0);
}

TEST(RecursiveBisection, DumbbellIsCutAtTheBridge) {
  // Two 12 × 12 blocks joined by a 1-cell-wide bridge of 8 cells: a balanced cut of a
  // block would cost ≥ 12, the bridge costs 1.
  const auto keep = [](int i, int j) { return i < 12 || i >= 20 || j == 5; };
  const DualGraph g = grid_graph(32, 12, keep);
  PartitionReport rep;
  const Partition p = partition_recursive_bisection(g, 2, 0.10, Context{}, &rep);
  EXPECT_EQ(cut(g, p), 1.0);
  EXPECT_TRUE(parts_connected(g, p));
  EXPECT_LE(max_deviation(g, p), 0.10);
}

TEST(RecursiveBisection, ComponentsGetTheirOwnParts) {
  // 20 × 20 and 20 × 10 blocks separated by an empty column: k = 3 gives 2 + 1 parts.
  const auto keep = [](int i, int j) { return i < 20 || (i > 20 && j < 10); };
  const DualGraph g = grid_graph(41, 20, keep);
  std::vector<std::int32_t> comp;
  ASSERT_EQ(graph_components(g, &comp), 2);
  PartitionReport rep;
  const Partition p = partition_recursive_bisection(g, 3, 0.10, Context{}, &rep);
  EXPECT_TRUE(parts_connected(g, p));
  EXPECT_LE(max_deviation(g, p), 0.10);
  for (std::int64_t a = 0; a < g.n_nodes(); ++a)
    for (std::int64_t b = 0; b < g.n_nodes(); ++b)
      if (p.part[a] == p.part[b]) {
        ASSERT_EQ(comp[a], comp[b]);
      }
  EXPECT_FALSE(rep.notes.empty());
  // More components than parts: no crash, every part non-empty, connected within components.
  const auto stripes = [](int i, int) { return i % 3 != 2; };  // 10 separate 2-wide stripes
  const DualGraph h = grid_graph(30, 20, stripes);
  const Partition q = partition_recursive_bisection(h, 4, 0.10, Context{}, nullptr);
  const std::vector<double> w = weights(h, q);
  for (const double x : w) EXPECT_GT(x, 0.0);
  for (const std::int32_t pieces : graph_part_pieces(h, q)) EXPECT_LE(pieces, 10);
}

TEST(RecursiveBisection, HeavyCellIsReportedNotLoopedOn) {
  // One cell weighs as much as 4 ideal parts: balance is impossible, the call must return
  // connected parts and say so.
  const DualGraph g =
      grid_graph(40, 40, nullptr, [](int i, int j) { return i == 17 && j == 23 ? 400.0 : 1.0; });
  PartitionReport rep;
  Context ctx;
  std::vector<std::string> logged;
  ctx.log = [&](std::string_view s) { logged.emplace_back(s); };
  const Partition p = partition_recursive_bisection(g, 16, 0.10, ctx, &rep);
  EXPECT_TRUE(parts_connected(g, p));
  EXPECT_FALSE(rep.balanced);
  EXPECT_GT(rep.max_imbalance, 1.0);
  ASSERT_FALSE(rep.notes.empty());
  EXPECT_EQ(logged, rep.notes);
  // The other parts are still balanced among themselves: only the heavy cell's part is off.
  std::vector<double> w = weights(g, p);
  std::sort(w.begin(), w.end());
  const double ideal = (1600 - 1 + 400) / 16.0;
  for (std::size_t i = 0; i + 1 < w.size(); ++i) EXPECT_LT(w[i], 1.1 * ideal);
  for (const auto& n : rep.notes) std::printf("note: %s\n", n.c_str());
}

// Regression (graded Gulf of Mexico, 500 m to 20 km, k = 256: "part 94: the region has no
// ring", exit 3): cells that weigh far more than a part (coastal cells under a graded size
// field) left a bisection side empty or with fewer cells than parts, and parts empty. The
// four cases below each left one to three parts empty before the fix.
TEST(RecursiveBisection, HeavyCoastalCellsLeaveNoPartEmpty) {
  struct Case {
    int n, pattern, k;
  };
  for (const Case c : {Case{16, 0, 64}, Case{20, 0, 128}, Case{20, 2, 64}, Case{32, 2, 128}}) {
    const int n = c.n;
    const DualGraph g = grid_graph(n, n, nullptr, [&](int i, int j) {
      const double u = unit_hash(static_cast<std::uint64_t>(i * 977 + j * 131 + c.pattern * 7));
      if (c.pattern == 0)  // a heavy coast all round
        return (i == 0 || j == 0 || i == n - 1 || j == n - 1) ? 300.0 + 100 * u : 1.0;
      return i + j < n / 2 ? 2000.0 * u : 1.0 + u;  // a heavy corner
    });
    PartitionReport rep;
    const Partition p = partition_recursive_bisection(g, c.k, 0.10, Context{}, &rep);
    std::vector<std::int64_t> cells(c.k, 0);
    for (const auto q : p.part) ++cells.at(q);
    EXPECT_EQ(std::count(cells.begin(), cells.end(), 0), 0) << "n " << n << ", k " << c.k;
    EXPECT_TRUE(parts_connected(g, p)) << "n " << n << ", k " << c.k;
  }
}

TEST(RecursiveBisection, CoarseCellsAndEdgeCases) {
  const DualGraph g = grid_graph(6, 5);
  // k = n: one cell per part.
  const Partition all = partition_recursive_bisection(g, 30, 0.10, Context{}, nullptr);
  EXPECT_TRUE(parts_connected(g, all));
  // k = 1: everything in part 0.
  const Partition one = partition_recursive_bisection(g, 1, 0.10, Context{}, nullptr);
  EXPECT_EQ(std::count(one.part.begin(), one.part.end(), 0), 30);
  // 30 cells in 7 parts cannot be within ±10 % (4.29 per part): connected, best effort.
  PartitionReport rep;
  const Partition seven = partition_recursive_bisection(g, 7, 0.10, Context{}, &rep);
  EXPECT_TRUE(parts_connected(g, seven));
  const std::vector<double> w = weights(g, seven);
  EXPECT_GE(*std::min_element(w.begin(), w.end()), 4.0);
  EXPECT_LE(*std::max_element(w.begin(), w.end()), 5.0);
  EXPECT_THROW(partition_recursive_bisection(g, 0, 0.10, Context{}, nullptr), InternalError);
}

TEST(GraphPartition, AsymmetricGraphRejected) {
  DualGraph g = grid_graph(4, 4);
  g.arc_weight[0] = -1.0;
  EXPECT_THROW(partition_recursive_bisection(g, 2, 0.1, Context{}, nullptr), InternalError);
  g = grid_graph(4, 4);
  g.adjacency[0] = 5;  // node 0's neighbour 1 replaced by 5, which does not list 0
  EXPECT_THROW(metis_scaled_weights(g), InternalError);
}

/// Checks METIS weights: ≥ 1, symmetric, totals far below 2^31, proportional to the input.
void expect_sane_metis_weights(const DualGraph& g) {
  const MetisWeights mw = metis_scaled_weights(g);
  ASSERT_EQ(mw.node_weight.size(), g.node_weight.size());
  ASSERT_EQ(mw.arc_weight.size(), g.arc_weight.size());
  std::int64_t nsum = 0, asum = 0;
  for (const std::int32_t w : mw.node_weight) {
    EXPECT_GE(w, 1);
    nsum += w;
  }
  for (const std::int32_t w : mw.arc_weight) {
    EXPECT_GE(w, 1);
    asum += w;
  }
  EXPECT_LT(nsum, std::int64_t{1} << 28);
  EXPECT_LT(asum, std::int64_t{1} << 28);
  for (std::int64_t u = 0; u < g.n_nodes(); ++u)
    for (std::int64_t a = g.arc_start[u]; a < g.arc_start[u + 1]; ++a) {
      const std::int64_t v = g.adjacency[a];
      const auto b = std::lower_bound(g.adjacency.begin() + g.arc_start[v],
                                      g.adjacency.begin() + g.arc_start[v + 1], u) -
                     g.adjacency.begin();
      EXPECT_EQ(mw.arc_weight[a], mw.arc_weight[b]);
    }
  // Proportionality: the integer weight ratio follows the real ratio closely.
  const double nscale = mw.node_weight[0] / g.node_weight[0];
  for (std::size_t i = 0; i < g.node_weight.size(); ++i)
    EXPECT_NEAR(mw.node_weight[i] / (nscale * g.node_weight[i]), 1.0, 1e-3);
}

TEST(GraphPartition, MetisWeightsScaleWithoutOverflow) {
  // The Gulf of Mexico in metres: cells of ~1e12 m², edges of ~1e5 m, 40 000 cells.
  const DualGraph huge = grid_graph(
      200, 200, nullptr, [](int i, int j) { return 1e12 * (0.5 + unit_hash(i * 977 + j)); },
      [](std::int64_t u, std::int64_t v) { return 1e5 * (0.5 + unit_hash(u * 31 + v)); });
  expect_sane_metis_weights(huge);
  const DualGraph tiny = grid_graph(
      60, 60, nullptr, [](int i, int j) { return 1e-12 * (0.5 + unit_hash(i * 977 + j)); },
      [](std::int64_t u, std::int64_t v) { return 1e-7 * (0.5 + unit_hash(u * 31 + v)); });
  expect_sane_metis_weights(tiny);
  for (const DualGraph* g : {&huge, &tiny}) {
    PartitionReport rep;
    const Partition p = partition_recursive_bisection(*g, 32, 0.10, Context{}, &rep);
    EXPECT_TRUE(parts_connected(*g, p));
    EXPECT_LE(max_deviation(*g, p), 0.10);
    PartitionReport mrep;
    const Partition m = partition_metis_kway(*g, 32, 0.10, &mrep);
    EXPECT_TRUE(parts_connected(*g, m));
    EXPECT_TRUE(mrep.connected);
  }
}

TEST(MetisKway, ConnectedParts) {
  const DualGraph g = random_grid(60, 60, 5);
  for (const int k : {2, 16, 128}) {
    SCOPED_TRACE(k);
    PartitionReport rep;
    const Partition p = partition_metis_kway(g, k, 0.10, &rep);
    EXPECT_TRUE(parts_connected(g, p));
    EXPECT_EQ(rep.metis_calls, 1);
    EXPECT_NEAR(rep.cut, cut(g, p), 1e-9 * rep.cut);
  }
  // Two components: one METIS call each, parts never span them.
  const auto keep = [](int i, int j) { return i < 20 || (i > 20 && j < 10); };
  const DualGraph h = grid_graph(41, 20, keep);
  PartitionReport rep;
  const Partition p = partition_metis_kway(h, 6, 0.10, &rep);
  EXPECT_TRUE(parts_connected(h, p));
  EXPECT_EQ(rep.metis_calls, 2);
}

TEST(Repair, StrayPiecesJoinTheirBestNeighbour) {
  // 8 × 8: part 0 the left half, part 2 the top row of the right half, part 1 the rest;
  // then two strays: cell (6, 3) of part 0 and cell (5, 0) of part 2, both inside part 1.
  const DualGraph g = grid_graph(8, 8);
  Partition p{3, std::vector<std::int32_t>(64)};
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i) p.part[j * 8 + i] = i < 4 ? 0 : (j == 7 ? 2 : 1);
  p.part[3 * 8 + 6] = 0;
  p.part[0 * 8 + 5] = 2;
  ASSERT_FALSE(parts_connected(g, p));
  PartitionReport rep;
  EXPECT_EQ(repair_part_connectivity(g, p, &rep), 2);
  EXPECT_TRUE(parts_connected(g, p));
  EXPECT_EQ(p.part[3 * 8 + 6], 1);
  EXPECT_EQ(p.part[0 * 8 + 5], 1);
  EXPECT_EQ(rep.repaired_pieces, 2);
  // A stray touching two parts goes to the one it shares more length with: cell (4, 0) of
  // part 2 touches part 0 (left, weight 5) and part 1 (right and up, weight 1 each).
  const DualGraph h = grid_graph(8, 8, nullptr, nullptr, [](std::int64_t u, std::int64_t v) {
    return u == 3 && v == 4 ? 5.0 : 1.0;
  });
  Partition q{3, std::vector<std::int32_t>(64)};
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i) q.part[j * 8 + i] = i < 4 ? 0 : (j == 7 ? 2 : 1);
  q.part[4] = 2;
  repair_part_connectivity(h, q, nullptr);
  EXPECT_EQ(q.part[4], 0);
  EXPECT_TRUE(parts_connected(h, q));
}

TEST(Repair, RawMetisWithoutContiguityRepaired) {
  // METIS k-way without CONTIG on a holey, unevenly weighted grid leaves parts in pieces;
  // the region-growing repair makes them connected.
  const auto keep = [](int i, int j) { return !((i % 7 == 3) && (j % 9 != 4)); };
  const DualGraph g = grid_graph(
      70, 45, keep, [](int i, int j) { return 0.2 + 3.0 * unit_hash(i * 131 + j * 71); });
  int disconnected_seen = 0;
  for (const idx_t k : {24, 48, 96}) {
    std::vector<idx_t> xadj(g.arc_start.begin(), g.arc_start.end());
    std::vector<idx_t> adj(g.adjacency.begin(), g.adjacency.end());
    const MetisWeights mw = metis_scaled_weights(g);
    std::vector<idx_t> vw(mw.node_weight.begin(), mw.node_weight.end());
    std::vector<idx_t> aw(mw.arc_weight.begin(), mw.arc_weight.end());
    idx_t n = static_cast<idx_t>(g.n_nodes()), ncon = 1, nparts = k, obj = 0;
    idx_t options[METIS_NOPTIONS];
    METIS_SetDefaultOptions(options);
    options[METIS_OPTION_SEED] = 1;
    std::vector<idx_t> out(n);
    ASSERT_EQ(METIS_PartGraphKway(&n, &ncon, xadj.data(), adj.data(), vw.data(), nullptr, aw.data(),
                                  &nparts, nullptr, nullptr, options, &obj, out.data()),
              METIS_OK);
    Partition p{k, std::vector<std::int32_t>(out.begin(), out.end())};
    if (parts_connected(g, p)) continue;
    ++disconnected_seen;
    PartitionReport rep;
    EXPECT_GT(repair_part_connectivity(g, p, &rep), 0);
    EXPECT_TRUE(parts_connected(g, p));
  }
  EXPECT_GT(disconnected_seen, 0) << "METIS gave connected parts: the test exercises nothing";
}

/// A jittered brick wall: rows of hexagonal bricks (6 vertices, 3 on each long side), odd
/// rows offset by half a brick; every interior vertex joins three cells, as in a Voronoi
/// diagram. nx bricks per row (plus halves on odd rows), ny rows.
Tessellation brick_wall(int nx, int ny, std::uint64_t salt) {
  Tessellation t;
  const int nv = 2 * nx + 1;
  const auto vid = [&](int i, int j) { return static_cast<std::int64_t>(j) * nv + i; };
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i < nv; ++i) {
      double x = 0.5 * i, y = 0.6 * j;
      if (i > 0 && i < nv - 1) x += 0.3 * (unit_hash(salt + vid(i, j) * 2) - 0.5);
      if (j > 0 && j < ny) y += 0.3 * (unit_hash(salt + vid(i, j) * 2 + 1) - 0.5);
      t.vertices.push_back({x, y});
    }
  t.cell_ring_start.push_back(0);
  t.ring_start.push_back(0);
  const auto add_cell = [&](std::vector<std::int64_t> ring) {
    double a = 0.0;
    for (std::size_t r = 0; r < ring.size(); ++r)
      a += cross(t.vertices[ring[r]], t.vertices[ring[(r + 1) % ring.size()]]);
    t.cell_area.push_back(0.5 * a);
    t.cell_site.push_back(-1);
    t.ring_vertex.insert(t.ring_vertex.end(), ring.begin(), ring.end());
    t.ring_start.push_back(static_cast<std::int64_t>(t.ring_vertex.size()));
    t.cell_ring_start.push_back(static_cast<std::int64_t>(t.ring_start.size()) - 1);
  };
  for (int j = 0; j < ny; ++j) {
    int i = 0;
    if (j % 2 == 1) {  // half brick on the left
      add_cell({vid(0, j), vid(1, j), vid(1, j + 1), vid(0, j + 1)});
      i = 1;
    }
    for (; i + 2 < nv; i += 2)
      add_cell({vid(i, j), vid(i + 1, j), vid(i + 2, j), vid(i + 2, j + 1), vid(i + 1, j + 1),
                vid(i, j + 1)});
    if (i + 1 < nv) add_cell({vid(i, j), vid(i + 1, j), vid(i + 1, j + 1), vid(i, j + 1)});
  }
  build_tessellation_edges(t);
  return t;
}

/// The test's own D_θ: δ summed over pairs of separator edges at every vertex (SPEC §2).
double angle_sum(const Tessellation& t, const Partition& p, std::int64_t* pairs = nullptr) {
  std::vector<std::vector<std::int64_t>> at(t.n_vertices());
  for (std::int64_t e = 0; e < t.n_edges(); ++e) {
    const auto [l, r] = t.edge_cells[e];
    if (l >= 0 && r >= 0 && p.part[l] != p.part[r])
      for (const std::int64_t v : t.edge_vertices[e]) at[v].push_back(e);
  }
  double sum = 0.0;
  std::int64_t count = 0;
  for (std::int64_t v = 0; v < t.n_vertices(); ++v)
    for (std::size_t i = 0; i < at[v].size(); ++i)
      for (std::size_t j = i + 1; j < at[v].size(); ++j) {
        const auto other = [&](std::int64_t e) {
          const auto& ev = t.edge_vertices[e];
          return t.vertices[ev[0] == v ? ev[1] : ev[0]] - t.vertices[v];
        };
        const Point a = other(at[v][i]), b = other(at[v][j]);
        const double theta = std::acos(std::clamp(dot(a, b) / (norm(a) * norm(b)), -1.0, 1.0));
        double d = 10.0;
        for (int q = 0; q < 4; ++q) d = std::min(d, std::abs(theta - q * M_PI / 2));
        sum += d;
        ++count;
      }
  if (pairs) *pairs = count;
  return sum;
}

TEST(AngleTerm, ZeroWeightIsThePlainPartition) {
  const Tessellation t = brick_wall(20, 30, 7);
  const DualGraph g = build_dual_graph(t);
  for (const int k : {3, 16}) {
    PartitionReport rep;
    const Partition a = partition_recursive_bisection_angle(g, t, k, 0.10, 0.0, Context{}, &rep);
    const Partition b = partition_recursive_bisection(g, k, 0.10, Context{}, nullptr);
    EXPECT_EQ(a.part, b.part);
    std::int64_t pairs = 0;
    EXPECT_NEAR(rep.angle_penalty, angle_sum(t, a, &pairs), 1e-9);
    EXPECT_EQ(rep.angle_pairs, pairs);
  }
}

TEST(AngleTerm, LowersAngleDeviationKeepingPartsConnectedAndBalanced) {
  // Brick walls: separators through them zigzag; the angle term prefers the vertices
  // where the zigzag is closer to straight or square.
  double plain_d = 0, angle_d = 0, plain_cut = 0, angle_cut = 0;
  std::int64_t plain_n = 0, angle_n = 0;
  for (const std::uint64_t salt : {1u, 2u, 3u})
    for (const int k : {4, 16, 32}) {
      SCOPED_TRACE(k);
      const Tessellation t = brick_wall(30, 40, salt);
      const DualGraph g = build_dual_graph(t);
      const Partition p = partition_recursive_bisection(g, k, 0.10, Context{}, nullptr);
      PartitionReport rep;
      const Partition q = partition_recursive_bisection_angle(g, t, k, 0.10, 1.0, Context{}, &rep);
      EXPECT_TRUE(parts_connected(g, q));
      EXPECT_LE(max_deviation(g, q), 0.10 + 1e-12);
      EXPECT_EQ(rep.late_repairs, 0);
      std::int64_t np = 0, nq = 0;
      plain_d += angle_sum(t, p, &np);
      angle_d += angle_sum(t, q, &nq);
      plain_n += np;
      angle_n += nq;
      plain_cut += cut(g, p);
      angle_cut += cut(g, q);
      EXPECT_NEAR(rep.angle_penalty, angle_sum(t, q), 1e-9);
    }
  std::printf("brick walls: mean delta %.4f -> %.4f, D %.2f -> %.2f, cut %.2f -> %.2f\n",
              plain_d / plain_n, angle_d / angle_n, plain_d, angle_d, plain_cut, angle_cut);
  EXPECT_LT(angle_d, 0.9 * plain_d);
  EXPECT_LT(angle_d / angle_n, plain_d / plain_n);
  EXPECT_LT(angle_cut, 1.10 * plain_cut);
}

TEST(RecursiveBisection, RefinementNeverDisconnectsOnRoughWeights) {
  // Arc weights spread over four decades and random holes give FM and the k-way
  // refinement every incentive to cut a part's neck; the region-growing safety net
  // (late_repairs) must never be needed.
  std::int64_t late = 0, moves = 0;
  for (std::uint64_t salt = 0; salt < 12; ++salt) {
    const auto keep = [&](int i, int j) { return unit_hash(salt * 7777 + i * 53 + j) > 0.12; };
    const DualGraph g = grid_graph(
        36, 30, keep, [&](int i, int j) { return 0.3 + unit_hash(salt + i * 3 + j * 1001); },
        [&](std::int64_t u, std::int64_t v) {
          return std::pow(10.0, 4.0 * unit_hash(salt * 31 + u * 7 + v * 13) - 2.0);
        });
    for (const int k : {2, 5, 12, 40}) {
      PartitionReport rep;
      const Partition p = partition_recursive_bisection(g, k, 0.10, Context{}, &rep);
      std::vector<std::int32_t> comp;
      if (graph_components(g, &comp) <= k) {
        EXPECT_TRUE(parts_connected(g, p)) << salt << " " << k;
      }
      late += rep.late_repairs;
      moves += rep.refine_moves + rep.kway_moves;
    }
  }
  EXPECT_EQ(late, 0);
  EXPECT_GT(moves, 0);
}

TEST(RemovalCheck, DetectsNodesThatHoldTheirPartTogether) {
  using gp_detail::local_graph;
  using gp_detail::RemovalCheck;
  // A path of 5: the ends may leave, the middle may not.
  const auto path = local_graph(grid_graph(5, 1));
  std::vector<std::int32_t> same(5, 0);
  RemovalCheck check(64);
  EXPECT_TRUE(check.safe(path, same.data(), 0));
  EXPECT_FALSE(check.safe(path, same.data(), 2));
  // 3 × 3 block: any node may leave; with column 1 its own part, its middle may not.
  const auto block = local_graph(grid_graph(3, 3));
  std::vector<std::int32_t> label(9, 0);
  EXPECT_TRUE(check.safe(block, label.data(), 4));
  EXPECT_TRUE(check.safe(block, label.data(), 1));
  for (int j = 0; j < 3; ++j) label[j * 3 + 1] = 1;
  EXPECT_FALSE(check.safe(block, label.data(), 4));
  EXPECT_TRUE(check.safe(block, label.data(), 1));
  EXPECT_FALSE(check.safe(block, label.data(), 3));  // (0, 1) holds (0, 0) and (0, 2)
  // A ring (a 12 × 12 frame): its two neighbours meet only the long way round — found
  // within the budget here, given up (conservatively "unsafe") for a small budget.
  const auto ring = local_graph(
      grid_graph(12, 12, [](int i, int j) { return i == 0 || j == 0 || i == 11 || j == 11; }));
  std::vector<std::int32_t> zero(ring.n(), 0);
  EXPECT_TRUE(check.safe(ring, zero.data(), 5));
  RemovalCheck small(ring.n(), 10);
  EXPECT_FALSE(small.safe(ring, zero.data(), 5));
}

// Connected parts at scale, against METIS k-way's cut for reference (printed). The time of
// the same partitions is measured by bench/bench_partition.cpp (BM_RecursiveBisection at
// 4000 and 40 000 nodes), not asserted here.
TEST(RecursiveBisection, ConnectedAtScale) {
  const DualGraph small = random_grid(64, 63, 3);  // 4032 nodes
  for (const int k : {16, 128, 1024}) {
    PartitionReport rep;
    const Partition p = partition_recursive_bisection(small, k, 0.10, Context{}, &rep);
    PartitionReport mrep;
    partition_metis_kway(small, k, 0.10, &mrep);
    std::printf(
        "4032 nodes, k = %4d: cut %.1f  R_W %.3f  max dev %.3f   (METIS k-way: cut %.1f  R_W "
        "%.3f)\n",
        k, rep.cut, rep.R_W, rep.max_imbalance, mrep.cut, mrep.R_W);
    EXPECT_TRUE(parts_connected(small, p));
  }
  const DualGraph big = random_grid(200, 200, 4);
  PartitionReport rep;
  const Partition p = partition_recursive_bisection(big, 128, 0.10, Context{}, &rep);
  std::printf("40000 nodes, k = 128: cut %.1f  R_W %.3f\n", rep.cut, rep.R_W);
  EXPECT_TRUE(parts_connected(big, p));
  EXPECT_LE(max_deviation(big, p), 0.10);
}

}  // namespace
}  // namespace paraquad
