// paraquad info on real and built-in inputs: figures, reports, written regions, pictures.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "support/run.hpp"

namespace paraquad::test {
namespace {

const std::string kBinary = PARAQUAD_BINARY;
const std::string kData = PARAQUAD_DATA_DIR;

nlohmann::json info_report(const std::string& input, const std::string& extra = "") {
  const auto r = run(kBinary + " info '" + input + "' --report - " + extra);
  EXPECT_EQ(r.status, 0) << r.err;
  return nlohmann::json::parse(r.out);
}

// The Gulf of Mexico as GeoJSON and as .poly agree with the figures its GeoJSON states.
TEST(InfoCli, GulfOfMexicoGeoJsonAndPolyAgreeWithTheFileProperties) {
  const auto geo = info_report(kData + "/gulf_of_mexico.geojson.gz");
  const auto poly = info_report(kData + "/gulf_of_mexico.poly.gz");
  // The properties of the GeoJSON feature (n_vertices, n_rings, area_m2), read from the file.
  const auto text = run("gzip -dc '" + kData + "/gulf_of_mexico.geojson.gz'").out;
  const auto props = nlohmann::json::parse(text)["features"][0]["properties"];
  for (const auto* rep : {&geo, &poly}) {
    const auto& in = (*rep)["input"];
    EXPECT_EQ(in["n_rings"].get<std::int64_t>(), props["n_rings"].get<std::int64_t>());
    EXPECT_EQ(in["n_boundary_segments"].get<std::int64_t>(),
              props["n_vertices"].get<std::int64_t>());
    EXPECT_EQ(in["n_holes"].get<std::int64_t>(), 2840);
    const double area = props["area_m2"].get<double>();
    EXPECT_NEAR(in["area"].get<double>() / area, 1.0, 1e-9);
    EXPECT_NEAR(in["mean_segment_length"].get<double>(),
                props["mean_segment_length_m"].get<double>(), 1e-3);
  }
  EXPECT_EQ(geo["input"]["crs"], "EPSG:6372");
}

// GDAL and its dependencies (~31 MB resident) are loaded only for a GIS input, through the
// OGR reader module; a built-in or .poly input never maps them (LD_DEBUG=files lists every
// object the loader opens, dlopen included).
TEST(InfoCli, GdalIsLoadedOnlyForAGisInput) {
  EXPECT_EQ(run("ldd " + kBinary).out.find("libgdal"), std::string::npos);
  const auto poly =
      run("LD_DEBUG=files " + kBinary + " info '" + kData + "/gulf_of_mexico.poly.gz'");
  ASSERT_EQ(poly.status, 0) << poly.err;
  EXPECT_EQ(poly.err.find("libgdal"), std::string::npos);
  EXPECT_EQ(poly.err.find("libparaquad_ogr"), std::string::npos);
  const auto geo =
      run("LD_DEBUG=files " + kBinary + " info '" + kData + "/gulf_of_mexico.geojson.gz'");
  ASSERT_EQ(geo.status, 0) << geo.err;
  EXPECT_NE(geo.err.find("libparaquad_ogr.so"), std::string::npos);
  EXPECT_NE(geo.err.find("libgdal"), std::string::npos);
}

TEST(InfoCli, BuiltinKeySummaryAndPicture) {
  TempDir dir;
  const auto png = dir / "key.png";
  const auto r = run(kBinary + " info builtin:key --picture '" + png.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("2 (1 outer, 1 holes)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("boundary segments    4000"), std::string::npos) << r.out;
  const auto bytes = slurp(png);
  ASSERT_GT(bytes.size(), 1000u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
}

// -o writes the normalised region; reading it back gives the same figures (both formats).
TEST(InfoCli, WrittenRegionsReadBackIdentically) {
  TempDir dir;
  for (const std::string& input :
       {std::string("builtin:pipe"), kData + "/gulf_of_mexico.poly.gz"}) {
    const auto original = info_report(input);
    for (const std::string& ext : {std::string(".geojson"), std::string(".poly")}) {
      const auto file = (dir / ("region" + ext)).string();
      ASSERT_EQ(run(kBinary + " info '" + input + "' -o '" + file + "'").status, 0);
      const auto back = info_report(file);
      for (const char* key : {"n_rings", "n_holes", "n_boundary_segments"})
        EXPECT_EQ(back["input"][key], original["input"][key]) << input << ext << " " << key;
      EXPECT_NEAR(back["input"]["area"].get<double>() / original["input"]["area"].get<double>(),
                  1.0, 1e-12);
      // .poly hole points must fall in the holes: no note about misplaced hole points.
      const auto r = run(kBinary + " info '" + file + "'");
      EXPECT_EQ(r.err.find("hole points"), std::string::npos) << r.err;
    }
  }
}

// Lon/lat input is projected to a local equal-area CRS: a 1°×1° cell at the equator covers
// about 12 308 km² of the WGS 84 ellipsoid; --crs projects to the CRS asked for instead.
TEST(InfoCli, LonLatInputIsProjected) {
  TempDir dir;
  const auto file = dir / "cell.geojson";
  // A densified 1° square so that the projected straight edges follow the true edges.
  std::string ring;
  auto add = [&](double lon, double lat) {
    // (appended piece by piece: GCC 12 warns falsely (-Wrestrict) on a chain of operator+)
    ring.append("[")
        .append(std::to_string(lon))
        .append(",")
        .append(std::to_string(lat))
        .append("],");
  };
  for (int i = 0; i < 100; ++i) add(3 + i / 100.0, 0);
  for (int i = 0; i < 100; ++i) add(4, i / 100.0);
  for (int i = 0; i < 100; ++i) add(4 - i / 100.0, 1);
  for (int i = 0; i < 100; ++i) add(3, 1 - i / 100.0);
  ring += "[3,0]";
  write_text(file, R"({"type":"FeatureCollection","features":[{"type":"Feature","properties":{},)"
                   R"("geometry":{"type":"Polygon","coordinates":[[)" +
                       ring + "]]}}]}");
  const auto laea = info_report(file.string());
  EXPECT_NE(laea["input"]["crs"].get<std::string>().find("+proj=laea"), std::string::npos);
  EXPECT_NEAR(laea["input"]["area"].get<double>() / 12308.778e6, 1.0, 1e-4);
  const auto utm = info_report(file.string(), "--crs EPSG:32631");
  EXPECT_EQ(utm["input"]["crs"], "EPSG:32631");
  EXPECT_NEAR(utm["input"]["area"].get<double>() / 12308.778e6, 1.0,
              2e-3);  // UTM is not equal-area
}

TEST(InfoCli, ReportHasTheSpecKeys) {
  const auto rep = info_report("builtin:key:1000");
  for (const char* key :
       {"source", "n_rings", "n_boundary_segments", "area", "mean_segment_length"})
    EXPECT_TRUE(rep["input"].contains(key)) << key;
  for (const char* key : {"read", "write", "total"})
    EXPECT_TRUE(rep["timing_s"].contains(key)) << key;
  EXPECT_GT(rep["peak_rss_mb"].get<double>(), 0.0);
  EXPECT_EQ(rep["input"]["n_boundary_segments"], 1000);
}

// docs/OPTIONS.md is generated from the options table: they must not drift apart.
TEST(InfoCli, OptionsDocumentIsTheTable) {
  const auto r = run(kBinary + " --options-markdown");
  ASSERT_EQ(r.status, 0);
  EXPECT_EQ(r.out, slurp(std::string(PARAQUAD_TESTS_ROOT) + "/../docs/OPTIONS.md"))
      << "regenerate with: build/release/paraquad --options-markdown > docs/OPTIONS.md";
}

}  // namespace
}  // namespace paraquad::test

namespace paraquad::test {
namespace {

// Any OGR format: the same region through GeoPackage (two layers, --layer) and Shapefile
// gives the same figures as the GeoJSON it was converted from.
TEST(InfoCliFormats, GeoPackageLayersAndShapefile) {
  TempDir dir;
  const auto pipe = (dir / "pipe.geojson").string(), key = (dir / "key.geojson").string();
  ASSERT_EQ(run(kBinary + " info builtin:pipe -o '" + pipe + "'").status, 0);
  ASSERT_EQ(run(kBinary + " info builtin:key -o '" + key + "'").status, 0);
  const auto gpkg = (dir / "shapes.gpkg").string(), shp = (dir / "pipe.shp").string();
  ASSERT_EQ(run("ogr2ogr -f GPKG '" + gpkg + "' '" + pipe + "' -nln pipe").status, 0);
  ASSERT_EQ(run("ogr2ogr -f GPKG -update '" + gpkg + "' '" + key + "' -nln key").status, 0);
  ASSERT_EQ(run("ogr2ogr -f 'ESRI Shapefile' '" + shp + "' '" + pipe + "'").status, 0);
  const auto want_pipe = info_report(pipe)["input"], want_key = info_report(key)["input"];
  const auto first = info_report(gpkg)["input"];                 // the first layer: pipe
  const auto named = info_report(gpkg, "--layer key")["input"];  // the layer asked for
  const auto from_shp = info_report(shp)["input"];
  for (const auto* got : {&first, &from_shp}) {
    EXPECT_EQ((*got)["n_rings"], want_pipe["n_rings"]);
    EXPECT_EQ((*got)["n_boundary_segments"], want_pipe["n_boundary_segments"]);
    EXPECT_NEAR((*got)["area"].get<double>() / want_pipe["area"].get<double>(), 1.0, 1e-12);
  }
  EXPECT_EQ(named["n_rings"], want_key["n_rings"]);
  EXPECT_NEAR(named["area"].get<double>() / want_key["area"].get<double>(), 1.0, 1e-12);
  const auto missing = run(kBinary + " info '" + gpkg + "' --layer nope");
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("no layer named 'nope'"), std::string::npos) << missing.err;
}

// Long stages show progress on stderr when it is a terminal (here a pseudo-terminal made
// by script(1)), and nothing when it is not.
TEST(InfoCliProgress, ShownOnATerminalOnly) {
  if (run("command -v script").status != 0) GTEST_SKIP() << "script(1) is not installed";
  TempDir dir;
  const std::string job =
      kBinary + " mesh builtin:key:6000 --method none --report '" + (dir / "r.json").string() + "'";
  // Every stage shown at once (not after a second): a fast machine meshes each stage of
  // this job in less (the test failed so once the mesher got faster).
  const auto tty = run("PARAQUAD_PROGRESS_DELAY=0 script -qefc \"" + job + "\" /dev/null");
  ASSERT_EQ(tty.status, 0) << tty.out << tty.err;
  EXPECT_NE(tty.out.find("meshing"), std::string::npos) << "no progress line on the terminal";
  const auto plain = run(job);
  ASSERT_EQ(plain.status, 0);
  EXPECT_EQ(plain.err, "") << "progress must not reach a non-terminal stderr";
}

}  // namespace
}  // namespace paraquad::test
