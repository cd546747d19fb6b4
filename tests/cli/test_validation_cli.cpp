// Every validation case of issue 2, through the command line: exit status 2, one message
// that names the file, the ring and the vertex, and no output file left behind.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "support/run.hpp"

namespace paraquad::test {
namespace {

const std::string kBinary = PARAQUAD_BINARY;

struct Case {
  std::string name;
  std::string file;  // file name (its extension decides the reader)
  std::string content;
  std::string expect;  // regex the message must match
};

// Test regions in model units: a legacy crs member (a projected CRS) keeps GDAL from
// taking the small coordinates as lon/lat, as RFC 7946 would.
std::string geojson(const std::string& geometry) {
  return R"({"type":"FeatureCollection","crs":{"type":"name","properties":{"name":"urn:ogc:def:crs:EPSG::3857"}},)"
         R"("features":[{"type":"Feature","properties":{},"geometry":)" +
         geometry + "}]}";
}

std::string polygon(const std::string& rings) {
  return geojson(R"({"type":"Polygon","coordinates":)" + rings + "}");
}

std::string multipolygon(const std::string& polygons) {
  return geojson(R"({"type":"MultiPolygon","coordinates":)" + polygons + "}");
}

std::vector<Case> cases() {
  const std::string nan_poly =
      "4 2 0 0\n1 0 0\n2 1 0\n3 nan 1\n4 0 1\n4 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n0\n";
  const std::string inf_poly =
      "4 2 0 0\n1 0 0\n2 1 0\n3 inf 1\n4 0 1\n4 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n0\n";
  return {
      {"TooFewPoints", "few.geojson", polygon("[[[0,0],[1,0],[1,0],[0,0]]]"),
       "ring 0 .*vertex 0 .*2 distinct points"},
      {"NotFinite", "nan.poly", nan_poly,
       "ring 0: vertex 3 \\(nan, 1\\): the coordinates are not finite"},
      {"Infinite", "inf.poly", inf_poly, "vertex 3 \\(inf, 1\\): the coordinates are not finite"},
      {"SelfIntersecting", "bowtie.geojson", polygon("[[[0,0],[2,2],[2,0],[0,2],[0,0]]]"),
       "ring 0 .*intersects or touches itself"},
      // Vertex 3 (1,0) lies on the segment from vertex 0 to vertex 1.
      {"SelfTouching", "touch.geojson", polygon("[[[0,0],[2,0],[2,2],[1,0],[0,2],[0,0]]]"),
       "ring 0 .*vertex 3 \\(1, 0\\).*intersects or touches itself"},
      {"Spike", "spike.geojson", polygon("[[[0,0],[1,0],[2,0],[1,0],[1,1],[0,1],[0,0]]]"),
       "vertex 2 \\(2, 0\\).*folds back"},
      {"RingsCross", "cross.geojson",
       multipolygon("[[[[0,0],[2,0],[2,2],[0,2],[0,0]]],[[[1,1],[3,1],[3,3],[1,3],[1,1]]]]"),
       "ring [01] .*crosses or touches ring [01]"},
      {"RingsTouch", "holetouch.geojson",
       polygon("[[[0,0],[4,0],[4,4],[0,4],[0,0]],[[0,2],[2,3],[2,1],[0,2]]]"),
       "ring 1 \\(feature 0, polygon 0, hole 1\\): vertex 0 \\(0, 2\\): it crosses or touches ring "
       "0"},
      {"HoleOutside", "holeout.geojson",
       polygon("[[[0,0],[4,0],[4,4],[0,4],[0,0]],[[5,1],[5,2],[6,2],[5,1]]]"),
       "ring 1 \\(feature 0, polygon 0, hole 1\\): vertex 0 .*outside every outer ring"},
      {"HoleInAnotherPolygon", "holeother.geojson",
       multipolygon("[[[[0,0],[4,0],[4,4],[0,4],[0,0]]],"
                    "[[[10,0],[14,0],[14,4],[10,4],[10,0]],[[1,1],[1,2],[2,2],[1,1]]]]"),
       "ring 2 .*hole 1.*outside its own exterior ring"},
      {"NestedOuter", "nested.geojson",
       multipolygon("[[[[0,0],[4,0],[4,4],[0,4],[0,0]]],[[[1,1],[2,1],[2,2],[1,2],[1,1]]]]"),
       "ring 1 \\(feature 0, polygon 1, exterior ring\\).*nested outer rings"},
      {"ZeroArea", "flat.geojson", polygon("[[[0,0],[1,0],[2,0],[3,0],[0,0]]]"),
       "ring 0 .*zero area"},
  };
}

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class ValidationCli : public ::testing::TestWithParam<Case> {};

TEST_P(ValidationCli, RefusedWithExitTwoAndANamedRingAndVertex) {
  const Case& c = GetParam();
  TempDir dir;
  const auto input = dir / c.file;
  write_text(input, c.content);
  const auto out = dir / "out.geojson";
  const auto r = run(kBinary + " info '" + input.string() + "' -o '" + out.string() + "'");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(input.string()), std::string::npos) << "message names the file: " << r.err;
  EXPECT_TRUE(std::regex_search(r.err, std::regex("ring [0-9]+"))) << r.err;
  EXPECT_TRUE(std::regex_search(r.err, std::regex("vertex [0-9]+ \\(")))
      << "message names the vertex and its coordinates: " << r.err;
  EXPECT_TRUE(std::regex_search(r.err, std::regex(c.expect))) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out)) << "no output file on invalid input";
  // Exactly one error message (notes may precede it).
  EXPECT_TRUE(std::regex_search(r.err, std::regex("^paraquad: [^\n]*\n$|\nparaquad: [^\n]*\n$")))
      << r.err;
  EXPECT_EQ(r.err.find("paraquad: "), r.err.rfind("paraquad: ")) << r.err;
}

INSTANTIATE_TEST_SUITE_P(Issue2, ValidationCli, ::testing::ValuesIn(cases()),
                         [](const auto& info) { return info.param.name; });

TEST(RepairCli, RepeatedPointsAndUnclosedRingsAreRepairedWithANote) {
  TempDir dir;
  const auto input = dir / "repair.geojson";
  // Outer ring clockwise, unclosed, with a repeated point: all three are repaired.
  write_text(input,
             geojson(R"({"type":"Polygon","coordinates":[[[0,0],[0,1],[0,1],[1,1],[1,0]]]})"));
  const auto out = dir / "fixed.geojson";
  const auto r = run(kBinary + " info '" + input.string() + "' -o '" + out.string() +
                     "' --report '" + (dir / "r.json").string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("was not closed: closed it"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("removed 1 repeated consecutive points"), std::string::npos) << r.err;
  const auto report = slurp(dir / "r.json");
  EXPECT_NE(report.find("\"rings_reversed\": 1"), std::string::npos) << report;
  EXPECT_NE(report.find("\"area\": 1.0"), std::string::npos) << report;
  // The normalised ring is counter-clockwise and closed.
  const auto text = slurp(out);
  EXPECT_NE(text.find("[[[[0,0],[1,0],[1,1],[0,1],[0,0]]]]"), std::string::npos) << text;
}

TEST(UsageCli, UnknownOptionIsExitTwo) {
  const auto r = run(kBinary + " info builtin:key --no-such-option");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no-such-option"), std::string::npos) << r.err;
}

TEST(UsageCli, MissingFileIsExitTwoAndNamesIt) {
  const auto r = run(kBinary + " info /nonexistent/region.geojson");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("/nonexistent/region.geojson"), std::string::npos) << r.err;
}

TEST(UsageCli, MalformedPolyNamesTheLine) {
  TempDir dir;
  const auto input = dir / "bad.poly";
  write_text(input, "3 2 0 0\n1 0 0\n2 1 zero\n3 0 1\n");
  const auto r = run(kBinary + " info '" + input.string() + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("line 3: 'zero' is not a valid y coordinate"), std::string::npos) << r.err;
}

TEST(UsageCli, HelpAndVersionExitZero) {
  EXPECT_EQ(run(kBinary + " --help").status, 0);
  const auto v = run(kBinary + " --version");
  EXPECT_EQ(v.status, 0);
  EXPECT_NE(v.out.find("paraquad"), std::string::npos);
  // Methods of later stages are refused, not stubbed.
  EXPECT_EQ(run(kBinary + " partition builtin:key --method nonsense").status, 2);
  EXPECT_EQ(run(kBinary + " mesh builtin:key:200 --method exact").status, 2);  // 4000 cells
}

}  // namespace
}  // namespace paraquad::test
