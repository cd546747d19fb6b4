// The library API (issue 23): regions from rings and files, meshing with the command
// line's options and bytes, errors with its messages, quality and partition figures.
#include <gtest/gtest.h>

#include <cmath>
#include <paraquad/paraquad.hpp>

#include "support/run.hpp"

namespace {

using paraquad::test::quoted;
using paraquad::test::run;
using paraquad::test::slurp;
using paraquad::test::TempDir;

const paraquad::Ring kPlate{{0, 0}, {100, 0}, {100, 60}, {0, 60}};
const paraquad::Ring kHole{{40, 20}, {40, 40}, {60, 40}, {60, 20}};  // given clockwise

double twice_signed_area(const paraquad::Mesh& m, std::int64_t q) {
  double a = 0;
  for (int c = 0; c < 4; ++c) {
    const auto i = m.quads()[4 * q + c], j = m.quads()[4 * q + (c + 1) % 4];
    a += m.points()[2 * i] * m.points()[2 * j + 1] - m.points()[2 * j] * m.points()[2 * i + 1];
  }
  return a;
}

TEST(Api, PlateWithAHoleFromRingsMeshesValidCounterClockwiseAndCoversIt) {
  const auto region = paraquad::region_from_rings({kHole, kPlate}, "plate");  // any order
  EXPECT_EQ(region.n_rings(), 2);
  EXPECT_EQ(region.n_segments(), 8);
  EXPECT_DOUBLE_EQ(region.area(), 5600.0);
  EXPECT_TRUE(region.is_hole(0));
  EXPECT_FALSE(region.is_hole(1));
  EXPECT_EQ(region.source(), "plate");
  for (const std::string method : {"none", "cvt-gp"}) {
    paraquad::MeshOptions o;
    o.method = method;
    o.size = 4;
    o.k = 4;
    const auto mesh = paraquad::mesh(region, o);
    ASSERT_GT(mesh.n_quads(), 100) << method;
    double area = 0;
    for (std::int64_t q = 0; q < mesh.n_quads(); ++q) {
      const double a = twice_signed_area(mesh, q);
      ASSERT_GT(a, 0) << method << " quad " << q;
      area += a / 2;
      ASSERT_GE(mesh.part()[q], 0);
      ASSERT_LT(mesh.part()[q], method == "none" ? 1 : 4);
    }
    EXPECT_NEAR(area, 5600.0, 1e-7) << method;
    const auto q = paraquad::quality(mesh.points(), mesh.n_points(), mesh.quads(), mesh.n_quads());
    EXPECT_TRUE(q.valid) << method;
    EXPECT_NE(mesh.report_json().find("\"command\": \"mesh\""), std::string::npos);
  }
}

TEST(Api, SameBytesAsTheCommandLine) {
  TempDir dir;
  const auto cli = dir / "cli.msh", lib = dir / "lib.msh", written = dir / "written.msh";
  ASSERT_EQ(
      run(std::string(PARAQUAD_BINARY) + " mesh builtin:key:2000 -k 8 -o " + quoted(cli)).status,
      0);
  paraquad::MeshOptions o;
  o.k = 8;
  o.output = lib.string();
  const auto mesh = paraquad::mesh(paraquad::read_region("builtin:key:2000"), o);
  mesh.write(written.string());
  EXPECT_EQ(slurp(lib), slurp(cli));
  EXPECT_EQ(slurp(written), slurp(cli));
  const auto back = paraquad::read_mesh(cli.string());
  ASSERT_EQ(back.n_quads(), mesh.n_quads());
  for (std::int64_t i = 0; i < 4 * mesh.n_quads(); ++i) ASSERT_EQ(back.quads()[i], mesh.quads()[i]);
}

// --seamless through the library (MeshOptions::arguments): the command line's bytes.
TEST(Api, SeamlessThroughArgumentsGivesTheCommandLinesMesh) {
  TempDir dir;
  const auto cli = dir / "cli.msh";
  ASSERT_EQ(
      run(std::string(PARAQUAD_BINARY) + " mesh builtin:key:2000 -k 8 --seamless -o " + quoted(cli))
          .status,
      0);
  paraquad::MeshOptions o;
  o.k = 8;
  o.arguments = {"--seamless"};
  const auto mesh = paraquad::mesh(paraquad::read_region("builtin:key:2000"), o);
  const auto written = dir / "lib.msh";
  mesh.write(written.string());
  EXPECT_EQ(slurp(written), slurp(cli));
  EXPECT_NE(mesh.report_json().find("lattice_separator_curves"), std::string::npos);
}

TEST(Api, BadRegionsAndOptionsThrowTheCommandLinesMessages) {
  try {
    (void)paraquad::region_from_rings({{{0, 0}, {10, 10}, {10, 0}, {0, 10}}}, "bow");
    FAIL() << "a self-intersecting ring was accepted";
  } catch (const paraquad::InvalidRegion& e) {
    EXPECT_STREQ(e.what(),
                 "bow: ring 0: vertex 0 (0, 0): the ring intersects or touches itself (segment "
                 "from vertex 0 meets segment from vertex 2)");
  }
  EXPECT_THROW((void)paraquad::region_from_rings({{{0, 0}, {1, 0}}}), paraquad::InvalidRegion);
  EXPECT_THROW((void)paraquad::region_from_rings({{{0, 0}, {1, NAN}, {0, 1}}}),
               paraquad::InvalidRegion);
  EXPECT_THROW((void)paraquad::read_region("/nonexistent/coast.poly"), paraquad::InvalidRegion);
  const auto region = paraquad::region_from_rings({kPlate});
  paraquad::MeshOptions o;
  o.method = "bogus";
  try {
    (void)paraquad::mesh(region, o);
    FAIL() << "--method bogus was accepted";
  } catch (const paraquad::InvalidRegion&) {
    FAIL() << "a bad option is not a bad region";
  } catch (const paraquad::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("--method"), std::string::npos) << e.what();
  }
  o = {};
  o.arguments = {"--no-such-option"};
  EXPECT_THROW((void)paraquad::mesh(region, o), paraquad::InvalidInput);
}

TEST(Api, QualityOfHandMadeQuadsIsExact) {
  const double points[] = {0, 0, 1, 0, 2, 0, 0, 1, 1, 1, 2, 1};
  const std::int64_t quads[] = {0, 1, 4, 3, 1, 2, 5, 4};
  auto q = paraquad::quality(points, 6, quads, 2);
  EXPECT_TRUE(q.valid);
  EXPECT_EQ(q.n_quads, 2);
  EXPECT_DOUBLE_EQ(q.sj_min, 1.0);
  EXPECT_EQ(q.singularities, 0);
  const std::int64_t flipped[] = {0, 1, 4, 3, 1, 4, 5, 2};
  q = paraquad::quality(points, 6, flipped, 2);
  EXPECT_FALSE(q.valid);
  EXPECT_EQ(q.inverted, 1);
  const std::int64_t out_of_range[] = {0, 1, 4, 3, 1, 2, 9, 4};
  EXPECT_THROW((void)paraquad::quality(points, 6, out_of_range, 2), paraquad::InvalidInput);
}

TEST(Api, PartitionGivesKPartsCoveringTheRegion) {
  paraquad::PartitionOptions o;
  o.k = 4;
  const auto region = paraquad::read_region("builtin:key");
  const auto p = paraquad::partition(region, o);
  double area = 0;
  std::vector<int> seen(4, 0);
  for (const auto& polygon : p.polygons) {
    ASSERT_GE(polygon.part, 0);
    ASSERT_LT(polygon.part, 4);
    seen[polygon.part] = 1;
    for (const auto& ring : polygon.rings)
      for (std::size_t i = 0; i < ring.size(); ++i) {
        const auto& a = ring[i];
        const auto& b = ring[(i + 1) % ring.size()];
        area += 0.5 * (a[0] * b[1] - b[0] * a[1]);
      }
  }
  EXPECT_EQ(seen, std::vector<int>(4, 1));
  EXPECT_NEAR(area, region.area(), 1e-9 * region.area());
  EXPECT_NE(p.report_json.find("\"connected\": true"), std::string::npos);
}

}  // namespace
