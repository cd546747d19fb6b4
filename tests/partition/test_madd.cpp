// The MADD baseline (partition/madd.hpp) on a rectangle, a plate with holes and builtin:key:
// the tessellation covers the region exactly, every part is non-empty and connected, the
// result is deterministic, and the balance is reasonable; plus the key-model figures at
// h = mean segment length for k = 16, 32, 128 (printed).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <numeric>
#include <set>
#include <string>

#include "core/context.hpp"
#include "core/error.hpp"
#include "tessellation/dual_graph.hpp"
#include "partition/figures.hpp"
#include "partition/madd.hpp"
#include "partition/part_geometry.hpp"
#include "region/builtin.hpp"
#include "region/region.hpp"
#include "region/validate.hpp"

namespace paraquad {
namespace {

constexpr double kPi = std::numbers::pi;

Region rectangle(double w, double hgt) {
  Region r;
  r.source = "rectangle";
  r.begin_ring(false);
  r.add_point({0, 0});
  r.add_point({w, 0});
  r.add_point({w, hgt});
  r.add_point({0, hgt});
  r.end_ring();
  validate_region(r, Context{});
  return r;
}

/// A 4 x 3 plate with a square hole, a round hole (48 sides) and a triangular hole, its
/// boundary sampled at about 0.05.
Region plate_with_holes() {
  Region r;
  r.source = "plate";
  const auto polyline = [&](std::vector<Point> corners, bool hole) {
    r.begin_ring(hole);
    for (std::size_t i = 0; i < corners.size(); ++i) {
      const Point a = corners[i], b = corners[(i + 1) % corners.size()];
      const int n = std::max(1, static_cast<int>(std::lround(distance(a, b) / 0.05)));
      for (int j = 0; j < n; ++j) r.add_point(a + (static_cast<double>(j) / n) * (b - a));
    }
    r.end_ring();
  };
  polyline({{0, 0}, {4, 0}, {4, 3}, {0, 3}}, false);
  polyline({{0.5, 0.5}, {0.5, 1.3}, {1.3, 1.3}, {1.3, 0.5}}, true);
  std::vector<Point> circle;
  for (int i = 0; i < 48; ++i)
    circle.push_back(
        {2.6 + 0.6 * std::cos(-2 * kPi * i / 48), 1.8 + 0.6 * std::sin(-2 * kPi * i / 48)});
  polyline(circle, true);
  polyline({{0.8, 2.0}, {1.2, 2.7}, {1.6, 2.0}}, true);
  validate_region(r, Context{});
  return r;
}

Region key() {
  Region r = make_builtin("builtin:key");
  validate_region(r, Context{});
  return r;
}

/// The structural checks every MADD result must pass; returns its figures.
PartitionFigures check_result(const Region& region, const MaddResult& res, int k) {
  const Tessellation& t = res.tessellation;
  EXPECT_EQ(res.partition.k, k);
  EXPECT_EQ(static_cast<std::int64_t>(res.partition.part.size()), t.n_cells());
  const double a = region_area(region);
  EXPECT_NEAR(tessellation_area(t), a, 1e-9 * a);
  for (const double c : t.cell_area) EXPECT_GT(c, 0.0);
  // Every cell is one edge-connected polygon (one polygon per cell).
  Partition own{static_cast<std::int32_t>(t.n_cells()), {}};
  for (std::int64_t c = 0; c < t.n_cells(); ++c) own.part.push_back(static_cast<std::int32_t>(c));
  const PartPolygons cells = part_polygons(t, own);
  EXPECT_EQ(cells.n_polygons(), t.n_cells());
  // Edges: every boundary edge lies on the region boundary (both ends flagged), every
  // interior edge has two different cells.
  for (std::int64_t e = 0; e < t.n_edges(); ++e) {
    const auto [l, r] = t.edge_cells[e];
    if (l < 0 || r < 0) {
      EXPECT_TRUE(t.vertex_on_boundary[t.edge_vertices[e][0]] &&
                  t.vertex_on_boundary[t.edge_vertices[e][1]])
          << "edge " << e;
    } else {
      EXPECT_NE(l, r);
    }
  }
  const PartitionFigures f = partition_figures(t, res.partition);
  EXPECT_TRUE(f.connected);
  EXPECT_TRUE(res.report.connected);
  EXPECT_EQ(static_cast<int>(f.areas.size()), k);
  for (const double x : f.areas) EXPECT_GT(x, 0.0);
  EXPECT_NEAR(std::accumulate(f.areas.begin(), f.areas.end(), 0.0), a, 1e-9 * a);
  return f;
}

/// δθ over the separator pairs that are not a separator running straight through a vertex
/// (two separator edges at 180°: the separator samples), for comparison with methods whose
/// separators have no such vertices.
double delta_theta_without_straight(const Tessellation& t, const Partition& p,
                                    std::int64_t* pairs) {
  std::vector<std::vector<std::int64_t>> at(t.n_vertices());
  for (std::int64_t e = 0; e < t.n_edges(); ++e) {
    const auto [l, r] = t.edge_cells[e];
    if (l < 0 || r < 0 || p.part[l] == p.part[r]) continue;
    at[t.edge_vertices[e][0]].push_back(e);
    at[t.edge_vertices[e][1]].push_back(e);
  }
  double sum = 0.0;
  *pairs = 0;
  for (std::int64_t v = 0; v < t.n_vertices(); ++v)
    for (std::size_t i = 0; i < at[v].size(); ++i)
      for (std::size_t j = i + 1; j < at[v].size(); ++j) {
        const auto other = [&](std::int64_t e) {
          return t.vertices[t.edge_vertices[e][0] == v ? t.edge_vertices[e][1]
                                                       : t.edge_vertices[e][0]] -
                 t.vertices[v];
        };
        const Point a = other(at[v][i]), b = other(at[v][j]);
        const double theta = std::atan2(std::fabs(cross(a, b)), dot(a, b));
        if (at[v].size() == 2 && std::fabs(theta - kPi) < 1e-6) continue;
        double d = kPi;
        for (int q = 0; q < 4; ++q) d = std::min(d, std::fabs(theta - q * kPi / 2));
        sum += d;
        ++*pairs;
      }
  return *pairs ? sum / *pairs : 0.0;
}

void print(const char* name, int k, const MaddResult& res, const PartitionFigures& f, double s) {
  std::printf(
      "[madd] %-10s k=%-4d cells=%-6lld R_W=%.3f R_C=%.4g L_S=%.4g dtheta=%.3f/%.3f "
      "N_C=%lld metis=%lld repaired=%lld time=%.3fs\n",
      name, k, static_cast<long long>(res.tessellation.n_cells()), f.R_W, f.R_C, f.L_S,
      f.delta_theta, f.delta_theta_std, static_cast<long long>(f.N_C),
      static_cast<long long>(res.report.metis_calls),
      static_cast<long long>(res.report.repaired_nodes), s);
  std::int64_t pairs = 0;
  const double d = delta_theta_without_straight(res.tessellation, res.partition, &pairs);
  std::printf("[madd]   dtheta without straight-through sample vertices: %.3f over %lld pairs\n", d,
              static_cast<long long>(pairs));
  for (const auto& n : res.report.notes) std::printf("[madd]   note: %s\n", n.c_str());
}

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void run_case(const char* name, const Region& region, double h, int k, double max_rw) {
  const auto t0 = std::chrono::steady_clock::now();
  const MaddResult res = partition_madd(region, k, settle_sizing(region, h), 0.10, Context{});
  const double s = seconds(t0);
  const PartitionFigures f = check_result(region, res, k);
  print(name, k, res, f, s);
  EXPECT_LE(f.R_W, max_rw) << name << " k = " << k;
  ::testing::Test::RecordProperty(std::string(name) + "_k" + std::to_string(k) + "_R_W",
                                  std::to_string(f.R_W));
}

TEST(Madd, Rectangle) {
  const Region r = rectangle(3.0, 1.0);
  for (const int k : {1, 2, 5, 16, 32}) run_case("rectangle", r, 0.02, k, 1.35);
}

TEST(Madd, PlateWithHoles) {
  const Region r = plate_with_holes();
  for (const int k : {2, 5, 16, 32}) run_case("plate", r, 0.05, k, 1.35);
}

TEST(Madd, Key) {
  const Region r = key();
  for (const int k : {2, 5, 16, 32}) run_case("key", r, 0.0, k, 1.35);
}

TEST(Madd, SeveralComponents) {
  // Three separate squares (areas 4, 1, 1): with k ≥ 3 every component gets its own parts
  // (4 : 1 : 1 for k = 6) and all parts are connected; with k = 2 parts hold several.
  Region r;
  r.source = "three squares";
  const auto square = [&](double x0, double s) {
    r.begin_ring(false);
    for (const Point p : {Point{x0, 0}, Point{x0 + s, 0}, Point{x0 + s, s}, Point{x0, s}})
      r.add_point(p);
    r.end_ring();
  };
  square(0, 2);
  square(3, 1);
  square(5, 1);
  validate_region(r, Context{});
  run_case("squares", r, 0.05, 3, 4.0 + 1e-9);  // one part per component
  for (const int k : {6, 11}) run_case("squares", r, 0.05, k, 1.35);
  const MaddResult res = partition_madd(r, 2, Sizing{0.05, nullptr}, 0.10, Context{});
  const PartitionFigures f = partition_figures(res.tessellation, res.partition);
  EXPECT_FALSE(f.connected);
  ASSERT_EQ(f.areas.size(), 2u);
  EXPECT_NEAR(f.areas[0] + f.areas[1], 6.0, 1e-9);
  EXPECT_NEAR(std::max(f.areas[0], f.areas[1]), 4.0, 1e-9);
  EXPECT_FALSE(res.report.notes.empty());
}

TEST(Madd, Deterministic) {
  const Region r = key();
  for (const int k : {5, 32}) {
    const MaddResult a = partition_madd(r, k, settle_sizing(r, 0.0), 0.10, Context{});
    const MaddResult b = partition_madd(r, k, settle_sizing(r, 0.0), 0.10, Context{});
    EXPECT_EQ(a.partition.part, b.partition.part);
    EXPECT_EQ(a.tessellation.ring_vertex, b.tessellation.ring_vertex);
    EXPECT_EQ(a.tessellation.ring_start, b.tessellation.ring_start);
    ASSERT_EQ(a.tessellation.vertices.size(), b.tessellation.vertices.size());
    for (std::size_t v = 0; v < a.tessellation.vertices.size(); ++v)
      ASSERT_EQ(a.tessellation.vertices[v], b.tessellation.vertices[v]);
  }
}

TEST(Madd, SeparatorsMeetTheBoundaryAtLargeAngles) {
  // Where a separator edge ends on the region boundary, its angle with the boundary edges
  // there is at least Φ = 0.9·π/3 (the merging rule), up to samples of separators.
  const Region r = rectangle(3.0, 1.0);
  const MaddResult res = partition_madd(r, 8, Sizing{0.02, nullptr}, 0.10, Context{});
  const Tessellation& t = res.tessellation;
  std::vector<std::vector<std::int64_t>> boundary_nbr(t.n_vertices());
  for (std::int64_t e = 0; e < t.n_edges(); ++e)
    if (t.edge_cells[e][0] < 0 || t.edge_cells[e][1] < 0) {
      boundary_nbr[t.edge_vertices[e][0]].push_back(t.edge_vertices[e][1]);
      boundary_nbr[t.edge_vertices[e][1]].push_back(t.edge_vertices[e][0]);
    }
  int checked = 0;
  for (std::int64_t e = 0; e < t.n_edges(); ++e) {
    const auto [l, rr] = t.edge_cells[e];
    if (l < 0 || rr < 0 || res.partition.part[l] == res.partition.part[rr]) continue;
    for (int end = 0; end < 2; ++end) {
      const auto v = t.edge_vertices[e][end], w = t.edge_vertices[e][1 - end];
      for (const auto b : boundary_nbr[v]) {
        const Point d = t.vertices[w] - t.vertices[v], c = t.vertices[b] - t.vertices[v];
        EXPECT_GE(std::atan2(std::fabs(cross(d, c)), dot(d, c)), 0.9 * kPi / 3 - 1e-9);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 0);
}

TEST(Madd, KeyFigures) {
  // builtin:key at h = mean segment length; the figures go to stdout.
  const Region r = key();
  const double h = mean_segment_length(r);
  for (const int k : {16, 32, 128}) {
    const auto t0 = std::chrono::steady_clock::now();
    const MaddResult res = partition_madd(r, k, settle_sizing(r, h), 0.10, Context{});
    const double s = seconds(t0);
    const PartitionFigures f = check_result(r, res, k);
    print("key-fig", k, res, f, s);
    RecordProperty("key_k" + std::to_string(k),
                   "R_W=" + std::to_string(f.R_W) + " R_C=" + std::to_string(f.R_C) +
                       " dtheta=" + std::to_string(f.delta_theta) + " time=" + std::to_string(s));
  }
}

TEST(Madd, RejectsBadArguments) {
  const Region r = rectangle(1.0, 1.0);
  EXPECT_THROW(partition_madd(r, 0, Sizing{0.1, nullptr}, 0.1, Context{}), InputError);
  EXPECT_THROW(partition_madd(r, -3, Sizing{0.1, nullptr}, 0.1, Context{}), InputError);
}

TEST(Madd, CoarseBoundaryManyParts) {
  // 8 boundary vertices, 64 parts: the interior refinement gives the nodes.
  const Region r = rectangle(1.0, 1.0);
  const MaddResult res = partition_madd(r, 64, Sizing{0.5, nullptr}, 0.1, Context{});
  const PartitionFigures f = check_result(r, res, 64);
  print("coarse", 64, res, f, 0.0);
  EXPECT_LE(f.R_W, 1.6);
}

}  // namespace
}  // namespace paraquad
