// paraquad — issue 21's measured input defects, through the command line: corrupt counts in
// a .poly or an MSH file, an out-of-range --picture-size and a missing input are exit 2
// with a message naming the file (and the line), and leave no output file behind.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "support/run.hpp"

namespace paraquad::test {
namespace {

const std::string kBinary = PARAQUAD_BINARY;


/// A unit square as .poly, its vertex and segment header lines given.
std::string square_poly(const std::string& vertex_header, const std::string& segment_header) {
  return vertex_header + "\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n" + segment_header +
         "\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n0\n";
}

/// Meshes `poly` to OUT.msh and expects exit 2, `needle` in the message and no OUT.msh.
void expect_refused(const std::string& poly, const std::string& needle) {
  TempDir dir;
  const auto input = dir / "region.poly", out = dir / "OUT.msh";
  write_text(input, poly);
  const auto r = run(kBinary + " mesh " + quoted(input) + " --method none -o " + quoted(out));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(input.string() + ": " + needle), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out)) << "no output file on invalid input";
}

TEST(PolyCountsCli, VertexCountOfTwoBillionIsExitTwoNamingTheLine) {
  expect_refused("2000000000 2 0 1\n1 0 0 1\n",
                 "line 1: vertex count 2000000000 is larger than the file allows");
}

TEST(PolyCountsCli, SegmentCountOf999999999999IsExitTwoNamingTheLine) {
  expect_refused(square_poly("4 2 0 0", "999999999999 0"),
                 "line 6: segment count 999999999999 is larger than the file allows");
}

TEST(PolyCountsCli, AttributeCountOfIntMaxIsExitTwoNamingTheLine) {
  expect_refused(square_poly("4 2 2147483647 1", "4 0"),
                 "line 1: attribute count 2147483647 is larger than the file allows");
}

TEST(MshCountsCli, QualityOfAnMshWithAHugeNodeCountIsExitTwoNamingTheLine) {
  TempDir dir;
  const auto mesh = dir / "m.msh", report = dir / "r.json";
  write_text(mesh,
             "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n999999999999\n1 0 0 0\n$EndNodes\n");
  const auto r = run(kBinary + " quality " + quoted(mesh) + " --report " + quoted(report));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(
      r.err.find(mesh.string() + ": line 5: number of nodes 999999999999 is larger than the file"),
      std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(report));
}

// Was: refused only when drawing, after OUT.msh had been written.
TEST(PictureSizeCli, OutOfRangeIsRefusedBeforeAnyOutput) {
  for (const std::string size : {"15", "16385", "-1"}) {
    TempDir dir;
    const auto out = dir / "OUT.msh", picture = dir / "p.png";
    const auto r = run(kBinary + " mesh builtin:key:200 --method none -o " + quoted(out) +
                       " --picture " + quoted(picture) + " --picture-size=" + size);
    EXPECT_EQ(r.status, 2) << size << ": " << r.err;
    EXPECT_NE(r.err.find("--picture-size"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("16384"), std::string::npos) << "names the range: " << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << size << ": no mesh file left behind";
    EXPECT_FALSE(std::filesystem::exists(picture));
  }
  for (const std::string command : {"info builtin:key", "partition builtin:key"}) {
    TempDir dir;
    const auto out = dir / "OUT.geojson";
    const auto r = run(kBinary + " " + command + " -o " + quoted(out) +
                       " --picture p.png --picture-size 99999");
    EXPECT_EQ(r.status, 2) << command << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << command;
  }
}

TEST(PictureSizeCli, TheBoundsAreAccepted) {
  TempDir dir;
  const auto picture = dir / "p.svg";
  EXPECT_EQ(
      run(kBinary + " info builtin:key:200 --picture " + quoted(picture) + " --picture-size 16")
          .status,
      0);
  EXPECT_TRUE(std::filesystem::exists(picture));
}

// A mesh file extension no writer takes is refused before any work (was: after meshing).
TEST(MissingInputCli, BadMeshExtensionIsRefusedBeforeMeshing) {
  TempDir dir;
  const auto r = run(kBinary + " mesh builtin:key -o " + quoted(dir / "out.obj"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("out.obj: unsupported mesh file extension '.obj' (use .msh, .vtu, .gr3"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("meshing"), std::string::npos) << "meshed first: " << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out.obj"));
}

// --output-crs needs a CRS to transform from, and hgrid.ll needs --output-crs (lon/lat):
// both refused before meshing (exit 2, no file), as is an unknown CRS (after meshing, but
// before any byte of the file).
TEST(MissingInputCli, OutputCrsNeedsACrsAndHgridLlNeedsOutputCrs) {
  TempDir dir;
  auto r = run(kBinary + " mesh builtin:key --output-crs EPSG:4326 -o " + quoted(dir / "k.gr3"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--output-crs EPSG:4326: builtin:key has no CRS (model units)"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("meshing"), std::string::npos) << "meshed first: " << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "k.gr3"));
  r = run(kBinary + " mesh builtin:key -o " + quoted(dir / "hgrid.ll"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("hgrid.ll holds lon/lat coordinates: give --output-crs"), std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "hgrid.ll"));
  const std::filesystem::path bay = std::string(PARAQUAD_TESTS_ROOT) + "/io/data/bay_epsg6372.geojson";
  r = run(kBinary + " mesh " + quoted(bay) + " --size 2000 --method none --output-crs EPSG:999999 -o " +
          quoted(dir / "b.gr3"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--output-crs EPSG:999999"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "b.gr3"));
}

// Was: "cannot read as vector data" (GDAL's answer) for a missing GeoJSON, open(2)'s words
// for a missing mesh.
TEST(MissingInputCli, EveryCommandSaysNoSuchFile) {
  TempDir dir;
  const auto geojson = dir / "absent.geojson", poly = dir / "absent.poly", msh = dir / "absent.msh";
  for (const std::string command : {"info", "mesh", "partition"})
    for (const auto& input : {geojson, poly}) {
      const auto out = dir / (command == "mesh" ? "out.msh" : "out.geojson");
      const auto r = run(kBinary + " " + command + " " + quoted(input) + " -o " + quoted(out));
      EXPECT_EQ(r.status, 2) << command << " " << input;
      EXPECT_NE(r.err.find(input.string() + ": no such file"), std::string::npos)
          << command << ": " << r.err;
      EXPECT_EQ(r.err.find("vector data"), std::string::npos) << r.err;
    }
  const auto q = run(kBinary + " quality " + quoted(msh));
  EXPECT_EQ(q.status, 2);
  EXPECT_NE(q.err.find(msh.string() + ": no such file"), std::string::npos) << q.err;

  const auto mesh = dir / "m.msh";
  write_text(mesh,
             "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 1 1 0\n"
             "4 0 1 0\n$EndNodes\n$Elements\n1\n1 3 2 1 1 1 2 3 4\n$EndElements\n");
  const auto g = run(kBinary + " quality " + quoted(mesh) + " --region " + quoted(geojson));
  EXPECT_EQ(g.status, 2);
  EXPECT_NE(g.err.find(geojson.string() + ": no such file"), std::string::npos) << g.err;
}

TEST(MissingInputCli, DirectoryInputSaysSo) {
  TempDir dir;
  std::filesystem::create_directories(dir / "d.msh");
  const auto d = run(kBinary + " quality " + quoted(dir / "d.msh"));
  EXPECT_EQ(d.status, 2);
  EXPECT_NE(d.err.find("d.msh: is a directory, not a file"), std::string::npos) << d.err;
  std::filesystem::create_directories(dir / "d.poly");
  const auto p = run(kBinary + " info " + quoted(dir / "d.poly"));
  EXPECT_EQ(p.status, 2);
  EXPECT_NE(p.err.find("d.poly: is a directory, not a file"), std::string::npos) << p.err;
}

TEST(MissingInputCli, UnreadableFileSaysSo) {
  if (::geteuid() == 0) GTEST_SKIP() << "root reads any file";
  TempDir dir;
  const auto poly = dir / "u.poly";
  write_text(poly, square_poly("4 2 0 0", "4 0"));
  std::filesystem::permissions(poly, std::filesystem::perms::none);
  const auto u = run(kBinary + " info " + quoted(poly));
  EXPECT_EQ(u.status, 2);
  EXPECT_NE(u.err.find(poly.string() + ": cannot be read"), std::string::npos) << u.err;
}

}  // namespace
}  // namespace paraquad::test
