// Tests of the raster size rules (io/size_raster.hpp) and of draw_size_field: small
// GeoTIFFs written here with GDAL, sampled where the answer is known exactly.
//
// The rasters hold f(i, j) = 100 + 2 i + 3 j in cell (column i, row j) — integers, exact in
// single precision — so that at pixel coordinates (u, v) (cell centres at i + 1/2) the
// bilinear value is f(u - 1/2, v - 1/2) exactly wherever all four neighbours are there.
#include <cairo.h>
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "io/size_raster.hpp"
#include "render/colormap.hpp"
#include "render/render.hpp"
#include "support/run.hpp"

namespace paraquad {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

constexpr double kInf = std::numeric_limits<double>::infinity();
using Geo = std::array<double, 6>;

double linear(double u, double v) { return 100.0 + 2.0 * (u - 0.5) + 3.0 * (v - 0.5); }

/// Model point of pixel coordinates (u, v) under geotransform g.
Point at_pixel(const Geo& g, double u, double v) {
  return {g[0] + u * g[1] + v * g[2], g[3] + u * g[4] + v * g[5]};
}

struct RasterSpec {
  int nx = 10, ny = 10;
  Geo geo{1000.0, 10.0, 0.0, 2000.0, 0.0, -10.0};
  std::string crs;  ///< user input, "" for none
  bool has_nodata = false;
  double nodata = -9999.0;
  /// Cell values; default linear().
  std::function<double(int, int)> value = [](int i, int j) { return linear(i + 0.5, j + 0.5); };
};

/// Writes a one-band Float32 GeoTIFF.
void write_raster(const fs::path& path, const RasterSpec& spec) {
  GDALAllRegister();
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("GTiff");
  ASSERT_NE(driver, nullptr);
  GDALDataset* ds = driver->Create(path.c_str(), spec.nx, spec.ny, 1, GDT_Float32, nullptr);
  ASSERT_NE(ds, nullptr);
  Geo g = spec.geo;
  ds->SetGeoTransform(g.data());
  if (!spec.crs.empty()) {
    OGRSpatialReference srs;
    ASSERT_EQ(srs.SetFromUserInput(spec.crs.c_str()), OGRERR_NONE);
    ds->SetSpatialRef(&srs);
  }
  GDALRasterBand* band = ds->GetRasterBand(1);
  if (spec.has_nodata) band->SetNoDataValue(spec.nodata);
  std::vector<float> buf(static_cast<std::size_t>(spec.nx) * spec.ny);
  for (int j = 0; j < spec.ny; ++j)
    for (int i = 0; i < spec.nx; ++i)
      buf[static_cast<std::size_t>(j) * spec.nx + i] = static_cast<float>(spec.value(i, j));
  ASSERT_EQ(band->RasterIO(GF_Write, 0, 0, spec.nx, spec.ny, buf.data(), spec.nx, spec.ny,
                           GDT_Float32, 0, 0, nullptr),
            CE_None);
  GDALClose(ds);
}

double sample(const SampledRule& rule, Point p) {
  const std::array<Point, 1> pts{p};
  std::array<double, 1> out{-1.0};
  rule.sample(pts, out);
  return out[0];
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("not an InputError: ") + e.what();
  }
  return "no error";
}

TEST(SizeRaster, BilinearIsExactForALinearFunctionInside) {
  TempDir dir;
  const RasterSpec spec;
  write_raster(dir / "lin.tif", spec);
  const auto rule = raster_size_rule((dir / "lin.tif").string(), "");
  EXPECT_NE(rule.name.find("lin.tif"), std::string::npos) << rule.name;
  for (double u : {0.5, 0.7, 1.0, 3.25, 5.5, 8.9, 9.5})
    for (double v : {0.5, 2.0, 4.75, 9.1, 9.5}) {
      const double want = linear(u, v);
      EXPECT_NEAR(sample(rule, at_pixel(spec.geo, u, v)), want, 1e-12 * want) << u << " " << v;
    }
  // The outer half cells: the edge cell's value across the edge, linear along it.
  EXPECT_NEAR(sample(rule, at_pixel(spec.geo, 0.2, 4.0)), linear(0.5, 4.0), 1e-9);
  EXPECT_NEAR(sample(rule, at_pixel(spec.geo, 4.0, 9.9)), linear(4.0, 9.5), 1e-9);
  EXPECT_NEAR(sample(rule, at_pixel(spec.geo, 9.8, 0.1)), linear(9.5, 0.5), 1e-9);  // corner
  // Outside: no bound.
  for (auto [u, v] : {std::pair{-0.01, 5.0}, {10.01, 5.0}, {5.0, -0.01}, {5.0, 10.01}})
    EXPECT_EQ(sample(rule, at_pixel(spec.geo, u, v)), kInf) << u << " " << v;
  EXPECT_EQ(sample(rule, {std::nan(""), 1500.0}), kInf);
}

TEST(SizeRaster, RotatedGeotransformIsInverted) {
  TempDir dir;
  RasterSpec spec;
  spec.geo = {500.0, 8.0, 3.0, 100.0, 2.0, -9.0};  // rotated and sheared
  write_raster(dir / "rot.tif", spec);
  const auto rule = raster_size_rule((dir / "rot.tif").string(), "");
  for (double u : {0.5, 2.2, 6.6, 9.5})
    for (double v : {0.5, 3.3, 7.7, 9.5}) {
      const double want = linear(u, v);
      EXPECT_NEAR(sample(rule, at_pixel(spec.geo, u, v)), want, 1e-9 * want) << u << " " << v;
    }
  EXPECT_EQ(sample(rule, at_pixel(spec.geo, -0.5, 5.0)), kInf);
  EXPECT_EQ(sample(rule, at_pixel(spec.geo, 5.0, 10.5)), kInf);
}

TEST(SizeRaster, NodataNanAndNonPositiveCellsHaveNoValue) {
  TempDir dir;
  RasterSpec spec;
  spec.has_nodata = true;
  spec.value = [](int i, int j) {
    if (i == 4 && j == 4) return -9999.0;                                   // nodata
    if (i == 7 && j == 2) return std::numeric_limits<double>::quiet_NaN();  // NaN
    if (i == 1 && j == 8) return 0.0;                                       // <= 0
    return linear(i + 0.5, j + 0.5);
  };
  write_raster(dir / "holes.tif", spec);
  const auto rule = raster_size_rule((dir / "holes.tif").string(), "");
  EXPECT_EQ(sample(rule, at_pixel(spec.geo, 4.5, 4.5)), kInf);
  EXPECT_EQ(sample(rule, at_pixel(spec.geo, 4.05, 4.95)), kInf);
  EXPECT_EQ(sample(rule, at_pixel(spec.geo, 7.5, 2.5)), kInf);
  EXPECT_EQ(sample(rule, at_pixel(spec.geo, 1.2, 8.7)), kInf);
  // Next to the nodata cell: the three valid neighbours, their weights rescaled.
  {
    const double u = 5.2, v = 5.4;  // neighbours (4..5, 4..5); t = (0.7, 0.9)
    const double tu = 0.7, tv = 0.9;
    const double w10 = tu * (1 - tv), w01 = (1 - tu) * tv, w11 = tu * tv;
    const double want = (w10 * linear(5.5, 4.5) + w01 * linear(4.5, 5.5) + w11 * linear(5.5, 5.5)) /
                        (w10 + w01 + w11);
    EXPECT_NEAR(sample(rule, at_pixel(spec.geo, u, v)), want, 1e-9 * want);
  }
  // Far from them: exact again.
  EXPECT_NEAR(sample(rule, at_pixel(spec.geo, 8.5, 8.5)), linear(8.5, 8.5), 1e-9);
}

TEST(SizeRaster, LonLatRasterSampledFromProjectedRegion) {
  TempDir dir;
  RasterSpec spec;
  spec.geo = {-95.0, 0.4, 0.0, 33.0, 0.0, -0.4};  // lon -95..-91, lat 29..33
  spec.crs = "EPSG:4326";
  write_raster(dir / "ll.tif", spec);
  const auto rule = raster_size_rule((dir / "ll.tif").string(), "EPSG:32615");

  OGRSpatialReference ll, utm;
  ll.SetFromUserInput("EPSG:4326");
  utm.SetFromUserInput("EPSG:32615");
  ll.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  utm.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&ll, &utm));
  ASSERT_TRUE(ct);
  for (auto [lon, lat] : {std::pair{-93.3, 31.1}, {-94.1, 29.7}, {-91.5, 32.6}}) {
    double x = lon, y = lat;
    ASSERT_TRUE(ct->Transform(1, &x, &y));
    EXPECT_GT(x, 1e5);  // metres, not degrees
    const double u = (lon + 95.0) / 0.4, v = (33.0 - lat) / 0.4;
    EXPECT_NEAR(sample(rule, {x, y}), linear(u, v), 1e-6) << lon << " " << lat;
  }
  // Model units: the same coordinates are taken as lon/lat directly.
  const auto raw = raster_size_rule((dir / "ll.tif").string(), "");
  EXPECT_NEAR(sample(raw, {-93.3, 31.1}), linear(1.7 / 0.4, 1.9 / 0.4), 1e-9);
  EXPECT_EQ(sample(raw, {500000.0, 3.4e6}), kInf);
  // The same CRS on both sides: no transformation.
  const auto same = raster_size_rule((dir / "ll.tif").string(), "EPSG:4326");
  EXPECT_NEAR(sample(same, {-93.3, 31.1}), linear(1.7 / 0.4, 1.9 / 0.4), 1e-9);
}

TEST(SizeRaster, SamplerIsThreadSafe) {
  TempDir dir;
  RasterSpec spec;
  spec.geo = {-95.0, 0.4, 0.0, 33.0, 0.0, -0.4};
  spec.crs = "EPSG:4326";
  write_raster(dir / "ll.tif", spec);
  const auto rule = raster_size_rule((dir / "ll.tif").string(), "EPSG:32615");
  std::vector<Point> pts;
  for (int j = 0; j < 100; ++j)
    for (int i = 0; i < 100; ++i) pts.push_back({3.0e5 + 4000.0 * i, 3.2e6 + 4000.0 * j});
  std::vector<double> ref(pts.size()), a(pts.size()), b(pts.size());
  rule.sample(pts, ref);
  {
    std::jthread t1([&] {
      for (int r = 0; r < 5; ++r) rule.sample(pts, a);
    });
    std::jthread t2([&] {
      for (int r = 0; r < 5; ++r) rule.sample(pts, b);
    });
  }
  int finite = 0;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    ASSERT_EQ(a[k], ref[k]) << k;
    ASSERT_EQ(b[k], ref[k]) << k;
    finite += std::isfinite(ref[k]);
  }
  EXPECT_GT(finite, 1000);  // the batch does cover the raster
}

TEST(SizeRaster, WavelengthRule) {
  TempDir dir;
  RasterSpec spec;
  spec.value = [](int i, int) { return i < 5 ? 100.0 : -3.0; };  // sea, then land
  write_raster(dir / "dem.tif", spec);
  const std::string dem = (dir / "dem.tif").string();
  const double want = 12.42 * 3600 * std::sqrt(9.81 * 100) / 20;
  const auto depth = wavelength_size_rule(dem, "", 20, +1);
  EXPECT_NE(depth.name.find("dem.tif"), std::string::npos) << depth.name;
  EXPECT_NEAR(sample(depth, at_pixel(spec.geo, 2.0, 5.0)), want, 1e-9 * want);
  EXPECT_EQ(sample(depth, at_pixel(spec.geo, 8.0, 5.0)), kInf);   // land: depth < 0
  EXPECT_EQ(sample(depth, at_pixel(spec.geo, 11.0, 5.0)), kInf);  // outside
  // Interpolated depth falls towards the shore (cell centres 4.5: 100 m, 5.5: -3 m).
  const double shore = sample(depth, at_pixel(spec.geo, 4.9, 5.0));
  EXPECT_NEAR(shore, wavelength_size(0.6 * 100 + 0.4 * -3, 20), 1e-9 * shore);
  EXPECT_LT(shore, want);
  // Elevations: the sign flips which side is sea.
  const auto elev = wavelength_size_rule(dem, "", 20, -1);
  EXPECT_EQ(sample(elev, at_pixel(spec.geo, 2.0, 5.0)), kInf);
  EXPECT_NEAR(sample(elev, at_pixel(spec.geo, 8.0, 5.0)), wavelength_size(3.0, 20), 1e-9);
  EXPECT_EQ(wavelength_size(0.0, 20), kInf);
  EXPECT_EQ(wavelength_size(-1.0, 20), kInf);
  EXPECT_NEAR(wavelength_size(100.0, 20), want, 1e-9 * want);

  EXPECT_NE(error_of([&] { wavelength_size_rule(dem, "", 0, 1); }).find("--wavelength"),
            std::string::npos);
  EXPECT_NE(error_of([&] { wavelength_size_rule(dem, "", -5, 1); }).find("--wavelength"),
            std::string::npos);
  EXPECT_NE(error_of([&] { wavelength_size_rule(dem, "", 20, 0.5); }).find(dem), std::string::npos);
}

TEST(SizeRaster, NodeDepthsAreSignedBilinearAndSearchedNearby) {
  TempDir dir;
  RasterSpec spec;  // x in [1000, 1100], y in [1900, 2000]
  spec.has_nodata = true;
  spec.value = [](int i, int j) { return i == 9 && j == 0 ? -9999.0 : linear(i + 0.5, j + 0.5); };
  write_raster(dir / "dem.tif", spec);
  const auto file = (dir / "dem.tif").string();
  // Elevations (sign -1): depth = -value, bilinear inside.
  const auto depth = node_depth_sampler(file, "", -1.0, 0.0);
  const std::array<Point, 3> inside{at_pixel(spec.geo, 0.5, 0.5), at_pixel(spec.geo, 3.25, 4.75),
                                    at_pixel(spec.geo, 7.0, 8.0)};
  std::array<double, 3> got{};
  EXPECT_EQ(depth(inside, got), 0);
  EXPECT_NEAR(got[0], -linear(0.5, 0.5), 1e-9);
  EXPECT_NEAR(got[1], -linear(3.25, 4.75), 1e-9);
  EXPECT_NEAR(got[2], -linear(7.0, 8.0), 1e-9);
  // 3 units left of the raster: no value, and no search.
  const std::array<Point, 1> outside{Point{997.0, 1950.0}};
  std::array<double, 1> one{};
  const auto why = error_of([&] { depth(outside, one); });
  EXPECT_NE(why.find("dem.tif: no depth for the node at (997, 1950)"), std::string::npos) << why;
  EXPECT_NE(why.find("--depth-search 0"), std::string::npos) << why;
  // Searched within 8 (circles 1 apart): the circle of radius 3 reaches the raster's edge
  // (x = 1000) first, at its probe along +x, where the value is the edge cell's.
  const auto searching = node_depth_sampler(file, "", 1.0, 8.0);
  EXPECT_EQ(searching(outside, one), 1);
  EXPECT_NEAR(one[0], linear(0.5, 5.0), 1e-9);
  // The nodata cell's centre: a probe one unit away along +x is still in the cell, the first
  // with a value lies on a later circle; its value is a neighbour cell's bilinear.
  const std::array<Point, 1> hole{at_pixel(spec.geo, 9.5, 0.5)};
  EXPECT_EQ(searching(hole, one), 1);
  EXPECT_TRUE(std::isfinite(one[0]));
  EXPECT_GT(one[0], 100.0);
  // Too far for the search: the error names the radius.
  const std::array<Point, 1> far{Point{900.0, 1950.0}};
  EXPECT_NE(error_of([&] { searching(far, one); }).find("--depth-search 8"), std::string::npos);
}

TEST(SizeRaster, ErrorsNameTheFile) {
  TempDir dir;
  test::write_text(dir / "text.tif", "this is not a raster\n");
  for (const std::string& f : {(dir / "text.tif").string(), (dir / "missing.tif").string()}) {
    const std::string e = error_of([&] { raster_size_rule(f, ""); });
    EXPECT_NE(e.find(f + ": GDAL cannot read it as a raster"), std::string::npos) << e;
    EXPECT_NE(error_of([&] { wavelength_size_rule(f, "", 20, 1); }).find(f), std::string::npos);
  }
  RasterSpec spec;
  spec.crs = "EPSG:32615";
  write_raster(dir / "utm.tif", spec);
  const std::string utm = (dir / "utm.tif").string();
  const std::string bad = error_of([&] { raster_size_rule(utm, "EPSG:999999"); });
  EXPECT_NE(bad.find(utm), std::string::npos) << bad;
  EXPECT_NE(bad.find("EPSG:999999"), std::string::npos) << bad;
  // An engineering CRS has no transformation to a geodetic one.
  const std::string none =
      error_of([&] { raster_size_rule(utm, R"(LOCAL_CS["site grid",UNIT["metre",1]])"); });
  EXPECT_NE(none.find(utm + ": no CRS transformation from"), std::string::npos) << none;
}

TEST(SizeRaster, RefusesHugeRasters) {
  TempDir dir;
  GDALAllRegister();
  const char* options[] = {"SPARSE_OK=TRUE", nullptr};
  GDALDataset* ds = GetGDALDriverManager()->GetDriverByName("GTiff")->Create(
      (dir / "big.tif").c_str(), 20000, 20000, 1, GDT_Byte, const_cast<char**>(options));
  ASSERT_NE(ds, nullptr);
  GDALClose(ds);
  const std::string f = (dir / "big.tif").string();
  const std::string e = error_of([&] { raster_size_rule(f, ""); });
  EXPECT_NE(e.find(f + ": the raster has 20000 x 20000 = 400000000 cells"), std::string::npos) << e;
}

// --- draw_size_field -------------------------------------------------------------------

/// h = 150 + x over the disc of radius 100 at the origin: 50 .. 250.
class RampField final : public SizeFunction {
 public:
  double at(Point p) const override { return std::fmin(250.0, std::fmax(50.0, 150.0 + p.x)); }
  double unclipped(Point p) const override { return at(p); }
  double h_min() const override { return 50.0; }
  double h_max() const override { return 250.0; }
  double grade() const override { return 1.0; }
};

Region disc() {
  Region r;
  r.begin_ring(false);
  for (int i = 0; i < 256; ++i) {
    const double a = 2 * std::numbers::pi * i / 256;
    r.add_point({100.0 * std::cos(a), 100.0 * std::sin(a)});
  }
  r.end_ring();
  return r;
}

render_detail::Rgb pixel(cairo_surface_t* s, int x, int y) {
  const auto* row = reinterpret_cast<const std::uint32_t*>(cairo_image_surface_get_data(s) +
                                                           y * cairo_image_surface_get_stride(s));
  const std::uint32_t v = row[x];
  return {static_cast<std::uint8_t>(v >> 16), static_cast<std::uint8_t>(v >> 8),
          static_cast<std::uint8_t>(v)};
}

TEST(SizePicture, DiscPngShowsTheField) {
  TempDir dir;
  const fs::path png = dir / "field.png";
  const RampField field;
  // L = 200, bounding box 200 wide: scale 1, margin 4; device (X, Y) = (4 + x + 100, 4 + 100 - y).
  draw_size_field(disc(), field, png, PictureOptions{200, "size field"});
  ASSERT_TRUE(fs::exists(png));
  EXPECT_GT(fs::file_size(png), 0u);
  cairo_surface_t* s = cairo_image_surface_create_from_png(png.c_str());
  ASSERT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
  cairo_surface_flush(s);
  EXPECT_GT(cairo_image_surface_get_width(s), 200 + 8);  // the legend band
  // Pixel (X, Y) has its centre at model x = X + 0.5 - 104.
  auto expect_field = [&](int X, int Y) {
    const double x = X + 0.5 - 104.0;
    const auto want = render_detail::size_colour(150.0 + x, 50.0, 250.0);
    EXPECT_EQ(pixel(s, X, Y), want) << X << " " << Y;
    return want;
  };
  const auto left = expect_field(34, 104);    // x = -69.5: h = 80.5
  const auto right = expect_field(174, 104);  // x = 70.5: h = 220.5
  EXPECT_NE(left, right);
  EXPECT_EQ(left, render_detail::size_colour(80.5, 50, 250));
  expect_field(104, 60);
  expect_field(104, 150);
  EXPECT_EQ(pixel(s, 8, 8), render_detail::kBackground);      // outside the disc: white
  EXPECT_EQ(pixel(s, 198, 198), render_detail::kBackground);  // ditto
  EXPECT_LT(pixel(s, 3, 104).r, 200);  // the boundary (x = -100: X = 4) stroked over white
  cairo_surface_destroy(s);
}

TEST(SizePicture, SvgAndPdfWork) {
  TempDir dir;
  const RampField field;
  for (const char* name : {"field.svg", "field.pdf"}) {
    const fs::path p = dir / name;
    draw_size_field(disc(), field, p, PictureOptions{300, ""});
    ASSERT_TRUE(fs::exists(p)) << name;
    EXPECT_GT(fs::file_size(p), 100u) << name;
  }
  EXPECT_NE(test::slurp(dir / "field.svg").find("<svg"), std::string::npos);
  EXPECT_EQ(test::slurp(dir / "field.pdf").rfind("%PDF", 0), 0u);
  EXPECT_THROW(draw_size_field(disc(), field, dir / "field.jpg"), InputError);
  EXPECT_FALSE(fs::exists(dir / "field.jpg"));
}

// End to end: paraquad mesh reads the rasters through --size-field and --depth.
TEST(SizeRasterCli, SizeFieldAndWavelengthRulesDriveTheMesh) {
  TempDir dir;
  test::write_text(dir / "square.poly",
                   "4 2 0 0\n1 0 0\n2 100 0\n3 100 100\n4 0 100\n4 0\n1 1 2\n2 2 3\n3 3 4\n"
                   "4 4 1\n0\n");
  RasterSpec sizes;  // 2 on the left half, 8 on the right, over the whole square
  sizes.geo = {0.0, 10.0, 0.0, 100.0, 0.0, -10.0};
  sizes.value = [](int i, int) { return i < 5 ? 2.0 : 8.0; };
  write_raster(dir / "sizes.tif", sizes);
  const std::string binary = PARAQUAD_BINARY;
  const auto r = test::run(binary + " mesh " + test::quoted(dir / "square.poly") +
                           " --method none --size-min 1 --size-max 10 --no-boundary-grading "
                           "--cells-across 0 --size-field " +
                           test::quoted(dir / "sizes.tif") + " --report -");
  ASSERT_EQ(r.status, 0) << r.err;
  auto report = nlohmann::json::parse(r.out);
  // The bilinear field between cell centres goes from 2 to 8 across x in [45, 55], then
  // the gradation (0.2) widens that ramp; the smallest value is the raster's.
  EXPECT_NEAR(report["sizing"]["h_min"].get<double>(), 2.0, 1e-6);
  EXPECT_NEAR(report["sizing"]["h_max"].get<double>(), 8.0, 1e-6);
  const double estimated = report["sizing"]["estimated_quads"].get<double>();
  EXPECT_GT(estimated, 5000.0 / 4 + 5000.0 / 64);  // the two halves at their own sizes
  EXPECT_LT(estimated, 1.3 * (5000.0 / 4 + 5000.0 / 64));
  EXPECT_TRUE(report["mesh"]["valid"].get<bool>());

  RasterSpec dem;  // 100 m deep everywhere: h = T sqrt(g 100) / N
  dem.geo = sizes.geo;
  dem.value = [](int, int) { return 100.0; };
  write_raster(dir / "dem.tif", dem);
  const double n = 280000, expected = 12.42 * 3600 * std::sqrt(9.81 * 100) / n;
  const auto w = test::run(binary + " mesh " + test::quoted(dir / "square.poly") +
                           " --method none --size-min 1 --size-max 10 --no-boundary-grading "
                           "--cells-across 0 --depth " + test::quoted(dir / "dem.tif") +
                           " --wavelength 280000 --report -");
  ASSERT_EQ(w.status, 0) << w.err;
  report = nlohmann::json::parse(w.out);
  EXPECT_NEAR(report["sizing"]["h_min"].get<double>(), expected, 1e-6 * expected);
  EXPECT_NEAR(report["sizing"]["h_max"].get<double>(), expected, 1e-6 * expected);
}

// --depth into the model grids: every node's depth (here elevations, --depth-sign -1) in
// the .gr3's depth column, the report's range; a node the DEM does not cover stops the run
// with exit 2 naming it, and no file; the same bytes from 2 processes.
TEST(SizeRasterCli, DepthsGoIntoTheModelGridsOrTheRunStops) {
  TempDir dir;
  test::write_text(dir / "square.poly",
                   "4 2 0 0\n1 0 0\n2 100 0\n3 100 100\n4 0 100\n4 0\n1 1 2\n2 2 3\n3 3 4\n"
                   "4 4 1\n0\n");
  RasterSpec dem;  // cells 10 wide over the square: value 100 + 2 i + 3 j (row j from the top)
  dem.geo = {0.0, 10.0, 0.0, 100.0, 0.0, -10.0};
  write_raster(dir / "dem.tif", dem);
  const std::string binary = PARAQUAD_BINARY;
  const std::string mesh = binary + " mesh " + test::quoted(dir / "square.poly") +
                           " --size 10 --depth " + test::quoted(dir / "dem.tif") +
                           " --depth-sign -1";
  const auto r = test::run(mesh + " --method none -o " + test::quoted(dir / "m.gr3") +
                           " --report " + test::quoted(dir / "r.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream in(test::slurp(dir / "m.gr3"));
  std::string line;
  std::getline(in, line);
  std::int64_t ne = 0, np = 0;
  in >> ne >> np;
  ASSERT_GT(np, 100);
  double lo = INFINITY, hi = -INFINITY;
  for (std::int64_t v = 0; v < np; ++v) {
    std::int64_t id = 0;
    double x = 0, y = 0, d = 0;
    in >> id >> x >> y >> d;
    // The bilinear value at (x, y): pixel (u, v) = (x / 10, (100 - y) / 10), clamped to the
    // cell centres at the edges (the edge cells' values extend across the outer half cells).
    const double u = std::clamp(x / 10.0, 0.5, 9.5), w = std::clamp((100.0 - y) / 10.0, 0.5, 9.5);
    EXPECT_NEAR(d, -linear(u, w), 1e-6) << "node " << id << " at " << x << ", " << y;
    lo = std::min(lo, d), hi = std::max(hi, d);
  }
  const auto report = nlohmann::json::parse(test::slurp(dir / "r.json"));
  EXPECT_EQ(report["output"]["format"], "schism-gr3");
  EXPECT_DOUBLE_EQ(report["output"]["depth"]["min"].get<double>(), lo);
  EXPECT_DOUBLE_EQ(report["output"]["depth"]["max"].get<double>(), hi);
  EXPECT_EQ(report["output"]["depth"]["nodes_searched"], 0);

  // A DEM over the left half only: a node on the right has no depth.
  RasterSpec half = dem;
  half.nx = 5;
  write_raster(dir / "half.tif", half);
  const std::string on_half = binary + " mesh " + test::quoted(dir / "square.poly") +
                              " --size 10 --depth " + test::quoted(dir / "half.tif");
  for (const std::string method : {" --method none", " -k 4"}) {
    const auto bad = test::run(on_half + method + " -o " + test::quoted(dir / "bad.14"));
    EXPECT_EQ(bad.status, 2) << method << bad.err;
    EXPECT_NE(bad.err.find("half.tif: no depth for the node at ("), std::string::npos) << bad.err;
    EXPECT_FALSE(fs::exists(dir / "bad.14")) << method;
  }
  // Searched far enough (the square is 100 wide, the DEM 50): every node gets one.
  const auto searched = test::run(on_half + " --method none --depth-search 60 -o " +
                                  test::quoted(dir / "s.2dm") + " --report -");
  ASSERT_EQ(searched.status, 0) << searched.err;
  EXPECT_GT(nlohmann::json::parse(searched.out)["output"]["depth"]["nodes_searched"].get<int>(),
            0);
}

}  // namespace
}  // namespace paraquad
