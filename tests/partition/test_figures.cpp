// Tests of partition_figures, part_pieces and part_polygons on hand-made tessellations with
// figures known exactly, and of write_parts_geojson against the independent checker
// (tests/tools/check.py partition), which recomputes every figure from the written file.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <set>

#include "core/error.hpp"
#include "io/parts_io.hpp"
#include "io/region_io.hpp"
#include "partition/figures.hpp"
#include "partition/part_geometry.hpp"
#include "support/run.hpp"
#include "support/tessellations.hpp"

namespace paraquad {
namespace {

namespace fs = std::filesystem;
using test::CellRings;
using test::grid_tessellation;
using test::make_tessellation;

constexpr double kPi = std::numbers::pi;

/// A partition of an nx-wide grid: part_of(i, j) for cell (i, j).
template <class F>
Partition grid_partition(int nx, int ny, std::int32_t k, F part_of) {
  Partition p;
  p.k = k;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) p.part.push_back(part_of(i, j));
  return p;
}

/// The structural guarantees of part_polygons: per part its polygons, each an outer ring
/// counter-clockwise then holes clockwise, no vertex twice in a ring, every ring edge a
/// boundary edge of its part walked with the part on its left, every boundary edge used
/// once, and the polygons' areas summing to the part's area.
void expect_valid_polygons(const Tessellation& t, const Partition& partition,
                           const PartPolygons& polys) {
  ASSERT_EQ(polys.n_parts(), partition.k);
  ASSERT_EQ(polys.part_polygon_start.back(), polys.n_polygons());
  ASSERT_EQ(polys.polygon_ring_start.back(), polys.n_rings());
  ASSERT_EQ(polys.ring_start.back(), static_cast<std::int64_t>(polys.ring_vertex.size()));
  // Directed boundary edges (from, to) → part on the left.
  std::map<std::pair<std::int64_t, std::int64_t>, std::int32_t> boundary;
  for (std::int64_t e = 0; e < t.n_edges(); ++e) {
    const auto [v0, v1] = t.edge_vertices[e];
    const auto [l, r] = t.edge_cells[e];
    const std::int32_t pl = l >= 0 ? partition.part[l] : -1, pr = r >= 0 ? partition.part[r] : -1;
    if (pl == pr) continue;
    if (pl >= 0) boundary[{v0, v1}] = pl;
    if (pr >= 0) boundary[{v1, v0}] = pr;
  }
  std::size_t used = 0;
  const auto figures = partition_figures(t, partition);
  for (std::int32_t p = 0; p < partition.k; ++p) {
    double area = 0.0;
    for (auto q = polys.part_polygon_start[p]; q < polys.part_polygon_start[p + 1]; ++q) {
      EXPECT_EQ(polys.polygon_part[q], p);
      ASSERT_GT(polys.polygon_ring_start[q + 1], polys.polygon_ring_start[q]);
      for (auto r = polys.polygon_ring_start[q]; r < polys.polygon_ring_start[q + 1]; ++r) {
        const double a = ring_signed_area(t, polys, r);
        if (r == polys.polygon_ring_start[q]) {
          EXPECT_GT(a, 0.0) << "outer ring " << r << " of part " << p << " not CCW";
        } else {
          EXPECT_LT(a, 0.0) << "hole " << r << " of part " << p << " not CW";
        }
        const auto b = polys.ring_start[r], e = polys.ring_start[r + 1];
        std::set<std::int64_t> seen;
        for (auto i = b; i < e; ++i) {
          const auto from = polys.ring_vertex[i], to = polys.ring_vertex[i + 1 == e ? b : i + 1];
          EXPECT_TRUE(seen.insert(from).second) << "vertex " << from << " twice in ring " << r;
          const auto it = boundary.find({from, to});
          ASSERT_TRUE(it != boundary.end()) << from << " → " << to << " not a boundary edge";
          EXPECT_EQ(it->second, p);
          ++used;
        }
      }
      area += polygon_area(t, polys, q);
    }
    EXPECT_NEAR(area, figures.areas[p], 1e-12 * (1 + figures.areas[p])) << "part " << p;
  }
  EXPECT_EQ(used, boundary.size());
}

/// The 4×4 grid of unit squares in its four 2×2 quadrants.
TEST(PartitionFigures, GridQuadrants) {
  const Tessellation t = grid_tessellation(4, 4);
  const Partition partition =
      grid_partition(4, 4, 4, [](int i, int j) { return (i >= 2) + 2 * (j >= 2); });
  const PartitionFigures f = partition_figures(t, partition);
  EXPECT_EQ(f.L_S, 8.0);
  EXPECT_EQ(f.R_W, 1.0);
  EXPECT_EQ(f.R_C, 8.0 / (4 * 16.0));
  EXPECT_EQ(f.areas, (std::vector<double>{4, 4, 4, 4}));
  // Pairs: 1 at each of (2,1), (2,3), (1,2), (3,2) (straight through), 6 at the centre.
  EXPECT_EQ(f.N_C, 10);
  EXPECT_EQ(f.delta_theta, 0.0);
  EXPECT_EQ(f.delta_theta_std, 0.0);
  EXPECT_TRUE(f.connected);
  EXPECT_EQ(part_components(t, partition), (std::vector<std::int64_t>{1, 1, 1, 1}));

  const PartPolygons polys = part_polygons(t, partition);
  expect_valid_polygons(t, partition, polys);
  ASSERT_EQ(polys.n_polygons(), 4);
  for (std::int64_t q = 0; q < 4; ++q) {
    EXPECT_EQ(polys.polygon_part[q], q);
    ASSERT_EQ(polys.polygon_ring_start[q + 1] - polys.polygon_ring_start[q], 1);
    const auto r = polys.polygon_ring_start[q];
    EXPECT_EQ(polys.ring_start[r + 1] - polys.ring_start[r], 8);  // collinear vertices kept
    EXPECT_EQ(ring_signed_area(t, polys, r), 4.0);
  }
}

/// [0,2]² in four unit squares, each cut by its "/" diagonal into a lower-right (LR) and an
/// upper-left (UL) triangle; cell 2·(2j + i) is the LR triangle of square (i, j).
std::vector<CellRings> split_squares() {
  std::vector<CellRings> cells;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) {
      const Point a{double(i), double(j)}, b{i + 1.0, double(j)}, c{i + 1.0, j + 1.0},
          d{double(i), j + 1.0};
      cells.push_back({{a, b, c}});
      cells.push_back({{a, c, d}});
    }
  return cells;
}

/// Square (0,0) is part 0; square (0,1) and the UL triangle of (1,1) part 1; square (1,0)
/// and the LR triangle of (1,1) part 2. The separators meet at (1,1): west (−1,0), south
/// (0,−1) and the diagonal (1,1): pairs at 135°, 90°, 135°, so δ = π/4, 0, π/4.
TEST(PartitionFigures, DiagonalSeparatorAnglesInClosedForm) {
  const Tessellation t = make_tessellation(split_squares());
  Partition partition{3, {0, 0, 2, 2, 1, 1, 2, 1}};
  const PartitionFigures f = partition_figures(t, partition);
  EXPECT_DOUBLE_EQ(f.L_S, 2.0 + std::sqrt(2.0));
  EXPECT_EQ(f.areas, (std::vector<double>{1, 1.5, 1.5}));
  EXPECT_EQ(f.R_W, 1.5);
  EXPECT_DOUBLE_EQ(f.R_C, (2.0 + std::sqrt(2.0)) / (3 * 4.0));
  EXPECT_EQ(f.N_C, 3);
  EXPECT_NEAR(f.delta_theta, kPi / 6, 1e-15);
  EXPECT_NEAR(f.delta_theta_std, kPi * std::sqrt(2.0) / 12, 1e-15);
  EXPECT_TRUE(f.connected);
  expect_valid_polygons(t, partition, part_polygons(t, partition));

  // Two parts: the separator (0,1) → (1,1) → (2,2) turns by 45° at (1,1).
  partition = {2, {0, 0, 0, 0, 1, 1, 0, 1}};
  const PartitionFigures g = partition_figures(t, partition);
  EXPECT_EQ(g.N_C, 1);
  EXPECT_NEAR(g.delta_theta, kPi / 4, 1e-15);
  EXPECT_EQ(g.delta_theta_std, 0.0);
  EXPECT_DOUBLE_EQ(g.L_S, 1.0 + std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(g.R_W, 2.5 / 1.5);
}

TEST(PartitionFigures, DisconnectedPart) {
  const Tessellation t = grid_tessellation(3, 1);
  const Partition partition{2, {0, 1, 0}};
  const PartitionFigures f = partition_figures(t, partition);
  EXPECT_FALSE(f.connected);
  EXPECT_EQ(f.L_S, 2.0);
  EXPECT_EQ(f.R_W, 2.0);
  EXPECT_EQ(f.N_C, 0);
  EXPECT_EQ(part_components(t, partition), (std::vector<std::int64_t>{2, 1}));
  const PartPieces pieces = part_pieces(t, partition);
  EXPECT_EQ(pieces.cell_piece, (std::vector<std::int64_t>{0, 1, 2}));
  EXPECT_EQ(pieces.piece_part, (std::vector<std::int32_t>{0, 1, 0}));
  const PartPolygons polys = part_polygons(t, partition);
  expect_valid_polygons(t, partition, polys);
  EXPECT_EQ(polys.part_polygon_start, (std::vector<std::int64_t>{0, 2, 3}));
}

TEST(PartitionFigures, EmptyPartGivesInfiniteRW) {
  const Tessellation t = grid_tessellation(2, 1);
  const Partition partition{3, {0, 2}};
  const PartitionFigures f = partition_figures(t, partition);
  EXPECT_EQ(f.R_W, std::numeric_limits<double>::infinity());
  EXPECT_FALSE(f.connected);
  EXPECT_EQ(f.R_C, 1.0 / (3 * 2.0));
  const PartPolygons polys = part_polygons(t, partition);
  EXPECT_EQ(polys.part_polygon_start, (std::vector<std::int64_t>{0, 1, 1, 2}));
}

TEST(PartitionFigures, PartWithAHole) {
  const Tessellation t = grid_tessellation(3, 3);
  const Partition partition =
      grid_partition(3, 3, 2, [](int i, int j) { return i == 1 && j == 1; });
  const PartitionFigures f = partition_figures(t, partition);
  EXPECT_EQ(f.L_S, 4.0);
  EXPECT_EQ(f.R_W, 8.0);
  EXPECT_EQ(f.N_C, 4);  // a right angle at each corner of the centre
  EXPECT_EQ(f.delta_theta, 0.0);
  EXPECT_TRUE(f.connected);
  const PartPolygons polys = part_polygons(t, partition);
  expect_valid_polygons(t, partition, polys);
  ASSERT_EQ(polys.n_polygons(), 2);
  ASSERT_EQ(polys.polygon_ring_start, (std::vector<std::int64_t>{0, 2, 3}));
  EXPECT_EQ(ring_signed_area(t, polys, 0), 9.0);
  EXPECT_EQ(ring_signed_area(t, polys, 1), -1.0);
  EXPECT_EQ(ring_signed_area(t, polys, 2), 1.0);
  EXPECT_EQ(polygon_area(t, polys, 0), 8.0);
}

TEST(PartitionFigures, PiecesTouchingAtAVertexAreTwoPolygons) {
  const Tessellation t = grid_tessellation(2, 2);
  const Partition partition = grid_partition(2, 2, 2, [](int i, int j) { return (i + j) % 2; });
  const PartitionFigures f = partition_figures(t, partition);
  EXPECT_FALSE(f.connected);
  EXPECT_EQ(f.L_S, 4.0);
  EXPECT_EQ(f.N_C, 6);  // four separators at the centre
  EXPECT_EQ(f.delta_theta, 0.0);
  EXPECT_EQ(part_components(t, partition), (std::vector<std::int64_t>{2, 2}));
  const PartPolygons polys = part_polygons(t, partition);
  expect_valid_polygons(t, partition, polys);
  EXPECT_EQ(polys.part_polygon_start, (std::vector<std::int64_t>{0, 2, 4}));
  for (std::int64_t r = 0; r < polys.n_rings(); ++r) {
    EXPECT_EQ(polys.ring_start[r + 1] - polys.ring_start[r], 4);
    EXPECT_EQ(ring_signed_area(t, polys, r), 1.0);
  }
}

/// The 3×3 grid: part 0 the seven cells of the ring but the top-right corner (a C whose hole,
/// the centre, touches its outer boundary at (2,2)); part 1 the centre and that corner (two
/// pieces touching at (2,2)).
Partition c_shape_partition() {
  return grid_partition(
      3, 3, 2, [](int i, int j) { return (i == 1 && j == 1) || (i == 2 && j == 2) ? 1 : 0; });
}

TEST(PartitionFigures, HoleTouchingTheOuterRingAtAVertex) {
  const Tessellation t = grid_tessellation(3, 3);
  const Partition partition = c_shape_partition();
  const PartitionFigures f = partition_figures(t, partition);
  EXPECT_FALSE(f.connected);  // part 1
  EXPECT_EQ(part_components(t, partition), (std::vector<std::int64_t>{1, 2}));
  EXPECT_EQ(f.L_S, 6.0);
  // (1,1), (1,2), (2,1): one right angle each; (2,2): four separators, six pairs.
  EXPECT_EQ(f.N_C, 9);
  const PartPolygons polys = part_polygons(t, partition);
  expect_valid_polygons(t, partition, polys);
  ASSERT_EQ(polys.part_polygon_start, (std::vector<std::int64_t>{0, 1, 3}));
  // Part 0: one polygon, outer ring of 12 vertices and the centre as a hole.
  ASSERT_EQ(polys.polygon_ring_start[1], 2);
  EXPECT_EQ(polys.ring_start[1] - polys.ring_start[0], 12);
  EXPECT_EQ(ring_signed_area(t, polys, 0), 8.0);
  EXPECT_EQ(ring_signed_area(t, polys, 1), -1.0);
  EXPECT_EQ(polygon_area(t, polys, 1), 1.0);
  EXPECT_EQ(polygon_area(t, polys, 2), 1.0);
}

const Point kOffset{500000.0, 4000000.0};  // projected-looking coordinates

/// [0,10]² minus the hole [4,6]² (offset by kOffset) as a region, for the checker.
Region holed_square_region() {
  Region r;
  r.begin_ring(false);
  for (Point p : {Point{0, 0}, Point{10, 0}, Point{10, 10}, Point{0, 10}}) r.add_point(p + kOffset);
  r.end_ring();
  r.begin_ring(true);
  for (Point p : {Point{4, 4}, Point{4, 6}, Point{6, 6}, Point{6, 4}}) r.add_point(p + kOffset);
  r.end_ring();
  r.ring_parent = {-1, 0};
  r.source = "test";
  r.crs = "EPSG:32615";
  return r;
}

/// The same region tessellated: unit squares with the interior vertices moved (smoothly,
/// up to 0.2) off the grid, every third square cut into two triangles; cells in the hole
/// left out.
std::vector<CellRings> jittered_cells() {
  auto vertex = [](int i, int j) {
    Point p{double(i), double(j)};
    const bool on_outer = i == 0 || i == 10 || j == 0 || j == 10;
    const bool on_hole = i >= 4 && i <= 6 && j >= 4 && j <= 6;
    if (!on_outer && !on_hole)
      p = p + Point{0.2 * std::sin(1.7 * i + 2.3 * j), 0.2 * std::cos(2.9 * i - 1.3 * j)};
    return p + kOffset;
  };
  std::vector<CellRings> cells;
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 10; ++i) {
      if (i >= 4 && i < 6 && j >= 4 && j < 6) continue;
      const Point a = vertex(i, j), b = vertex(i + 1, j), c = vertex(i + 1, j + 1),
                  d = vertex(i, j + 1);
      if ((i + 2 * j) % 3 == 0) {
        cells.push_back({{a, b, c}});
        cells.push_back({{a, c, d}});
      } else {
        cells.push_back({{a, b, c, d}});
      }
    }
  return cells;
}

/// Random partitions of a grid and of a triangulated jittered grid: pinches at vertices in
/// every configuration. Every piece must give exactly one polygon (so the checker's
/// "one polygon per part" and partition_figures' connected agree) and the rings stay valid.
TEST(PartitionFigures, RandomPartitionsGiveOnePolygonPerPiece) {
  const Tessellation grid = grid_tessellation(6, 6);
  const Tessellation jittered = make_tessellation(jittered_cells());
  std::mt19937 rng(12345);
  for (int trial = 0; trial < 300; ++trial) {
    const Tessellation& t = trial % 2 ? jittered : grid;
    Partition partition;
    partition.k = 2 + static_cast<std::int32_t>(rng() % 3);
    for (std::int64_t c = 0; c < t.n_cells(); ++c)
      partition.part.push_back(static_cast<std::int32_t>(rng() % partition.k));
    const PartPolygons polys = part_polygons(t, partition);
    expect_valid_polygons(t, partition, polys);
    const auto n_pieces = part_components(t, partition);
    for (std::int32_t p = 0; p < partition.k; ++p)
      ASSERT_EQ(polys.part_polygon_start[p + 1] - polys.part_polygon_start[p], n_pieces[p])
          << "trial " << trial << " part " << p;
    if (HasFailure()) break;
  }
}

TEST(PartitionFigures, InvalidPartitionsThrow) {
  const Tessellation t = grid_tessellation(2, 1);
  EXPECT_THROW(partition_figures(t, Partition{2, {0}}), InternalError);
  EXPECT_THROW(partition_figures(t, Partition{2, {0, 2}}), InternalError);
  EXPECT_THROW(partition_figures(t, Partition{0, {0, 0}}), InternalError);
  EXPECT_THROW(part_polygons(t, Partition{1, {0, -1}}), InternalError);
}

// ------------------------------------------------------------ against tests/tools/check.py

/// Five parts: four sectors around the hole, turned by 0.4 rad so the separators cross the
/// jittered grid obliquely, and a strip along the left side.
Partition sector_partition(const Tessellation& t) {
  Partition p;
  p.k = 5;
  for (std::int64_t c = 0; c < t.n_cells(); ++c) {
    const auto r = t.cell_ring_start[c];
    Point s{};
    const auto n = t.ring_start[r + 1] - t.ring_start[r];
    for (auto i = t.ring_start[r]; i < t.ring_start[r + 1]; ++i)
      s = s + (t.vertices[t.ring_vertex[i]] - kOffset);
    s = (1.0 / static_cast<double>(n)) * s;
    if (s.x < 1.7) {
      p.part.push_back(4);
      continue;
    }
    const double angle = std::atan2(s.y - 5.0, s.x - 5.0) + kPi + 0.4;  // (0.4, 2π + 0.4]
    p.part.push_back(static_cast<std::int32_t>(std::fmod(angle, 2 * kPi) / (kPi / 2)) % 4);
  }
  return p;
}

/// Runs the checker on parts and region files; returns its JSON.
nlohmann::json run_checker(const fs::path& parts, const fs::path& region, int expected_status) {
  const auto r = test::run(std::string(PARAQUAD_PYTHON) + " '" + PARAQUAD_TESTS_ROOT +
                           "/tools/check.py' partition '" + parts.string() + "' --region '" +
                           region.string() + "'");
  EXPECT_EQ(r.status, expected_status) << r.out << r.err;
  return nlohmann::json::parse(r.out);
}

void expect_rel_near(double ours, double theirs, const char* key) {
  EXPECT_NEAR(ours, theirs, 1e-12 * std::fabs(theirs)) << key;
}

void expect_figures_match_checker(const PartitionFigures& f, const nlohmann::json& c) {
  expect_rel_near(f.R_W, c["R_W"].get<double>(), "R_W");
  expect_rel_near(f.R_C, c["R_C"].get<double>(), "R_C");
  expect_rel_near(f.L_S, c["L_S"].get<double>(), "L_S");
  EXPECT_EQ(f.N_C, c["N_C"].get<std::int64_t>());
  expect_rel_near(f.delta_theta, c["delta_theta"].get<double>(), "delta_theta");
  expect_rel_near(f.delta_theta_std, c["delta_theta_std"].get<double>(), "delta_theta_std");
  EXPECT_EQ(f.connected, c["connected"].get<bool>());
  ASSERT_EQ(c["areas"].size(), f.areas.size());
  for (std::size_t p = 0; p < f.areas.size(); ++p)
    expect_rel_near(f.areas[p], c["areas"][p].get<double>(), "area");
}

TEST(PartsGeoJson, FiguresMatchTheIndependentChecker) {
  const Tessellation t = make_tessellation(jittered_cells());
  const Partition partition = sector_partition(t);
  const PartitionFigures f = partition_figures(t, partition);
  ASSERT_TRUE(f.connected);
  ASSERT_GT(f.N_C, 20);
  ASSERT_GT(f.delta_theta, 0.05);  // the jitter bends the separators
  const PartPolygons polys = part_polygons(t, partition);
  expect_valid_polygons(t, partition, polys);

  test::TempDir dir;
  write_region(holed_square_region(), dir / "region.geojson");
  write_parts_geojson(t, partition, polys, "EPSG:32615", dir / "parts.geojson");
  const auto c = run_checker(dir / "parts.geojson", dir / "region.geojson", 0);
  EXPECT_TRUE(c["valid"].get<bool>()) << c.dump();
  EXPECT_EQ(c["k"].get<int>(), 5);
  EXPECT_LT(c["area_rel_diff"].get<double>(), 1e-12);
  EXPECT_NEAR(c["unshared_edge_length"].get<double>(), 48.0, 1e-9);  // the region boundary
  expect_figures_match_checker(f, c);

  // What was written reads back bitwise, with the properties and the CRS.
  const auto gj = nlohmann::json::parse(test::slurp(dir / "parts.geojson"));
  EXPECT_EQ(gj["crs"]["properties"]["name"], "urn:ogc:def:crs:EPSG::32615");
  ASSERT_EQ(gj["features"].size(), 5u);
  for (std::int32_t p = 0; p < 5; ++p) {
    const auto& ft = gj["features"][p];
    EXPECT_EQ(ft["properties"]["part"], p);
    EXPECT_EQ(ft["properties"]["area"].get<double>(), f.areas[p]);
    EXPECT_EQ(ft["properties"]["crs"], "EPSG:32615");
    EXPECT_EQ(ft["geometry"]["type"], "Polygon");
    const auto q = polys.part_polygon_start[p];
    const auto r = polys.polygon_ring_start[q];
    const auto& ring = ft["geometry"]["coordinates"][0];
    ASSERT_EQ(ring.size(),
              static_cast<std::size_t>(polys.ring_start[r + 1] - polys.ring_start[r] + 1));
    for (std::size_t i = 0; i + 1 < ring.size(); ++i) {
      const Point v =
          t.vertices[polys.ring_vertex[polys.ring_start[r] + static_cast<std::int64_t>(i)]];
      EXPECT_EQ(ring[i][0].get<double>(), v.x);
      EXPECT_EQ(ring[i][1].get<double>(), v.y);
    }
    EXPECT_EQ(ring.front(), ring.back());
  }
}

TEST(PartsGeoJson, TouchingPiecesAndHolesMatchTheChecker) {
  const Tessellation t = grid_tessellation(3, 3, 1.0, kOffset);
  const Partition partition = c_shape_partition();
  const PartitionFigures f = partition_figures(t, partition);
  const PartPolygons polys = part_polygons(t, partition);
  Region region;
  region.begin_ring(false);
  for (Point p : {Point{0, 0}, Point{3, 0}, Point{3, 3}, Point{0, 3}})
    region.add_point(p + kOffset);
  region.end_ring();
  region.ring_parent = {-1};
  test::TempDir dir;
  write_region(region, dir / "region.geojson");
  write_parts_geojson(t, partition, polys, "", dir / "parts.geojson");
  // Part 1 has two polygons: not connected, which the checker reports as a problem (status 1).
  const auto c = run_checker(dir / "parts.geojson", dir / "region.geojson", 1);
  expect_figures_match_checker(f, c);
  const auto gj = nlohmann::json::parse(test::slurp(dir / "parts.geojson"));
  EXPECT_FALSE(gj.contains("crs"));
  EXPECT_EQ(gj["features"][0]["geometry"]["type"], "Polygon");
  EXPECT_EQ(gj["features"][0]["geometry"]["coordinates"].size(), 2u);  // outer + hole
  EXPECT_EQ(gj["features"][1]["geometry"]["type"], "MultiPolygon");
  EXPECT_EQ(gj["features"][1]["geometry"]["coordinates"].size(), 2u);
  EXPECT_EQ(gj["features"][1]["properties"]["n_cells"], 2);
}

TEST(PartsGeoJson, FailureLeavesNoFile) {
  const Tessellation t = grid_tessellation(2, 1);
  const Partition partition{2, {0, 1}};
  const PartPolygons polys = part_polygons(t, partition);
  test::TempDir dir;
  EXPECT_THROW(write_parts_geojson(t, partition, polys, "", dir / "missing" / "parts.geojson"),
               InternalError);
  EXPECT_FALSE(fs::exists(dir / "missing"));
  // Polygons of another partition.
  EXPECT_THROW(write_parts_geojson(t, Partition{3, {0, 1}}, polys, "", dir / "p.geojson"),
               InternalError);
  EXPECT_FALSE(fs::exists(dir / "p.geojson"));
}

}  // namespace
}  // namespace paraquad
