// The raster half of the OGR reader module (libparaquad_ogr.so, see ogr_module.hpp): band 1
// of a raster read whole into memory for the size rules (io/size_raster.hpp), and points
// transformed between two CRSs. Linked against GDAL; loaded by size_raster on demand.
#include <cpl_error.h>
#include <fmt/format.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "io/ogr_module.hpp"
#include "io/ogr_module_detail.hpp"

namespace paraquad::ogr_module {

namespace {

struct RasterError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// GDAL's messages go to CPLGetLastErrorMsg rather than stderr while one of these lives
/// (GDAL's error handler stack is per thread).
struct QuietErrors {
  QuietErrors() {
    CPLErrorReset();
    CPLPushErrorHandler(CPLQuietErrorHandler);
  }
  ~QuietErrors() { CPLPopErrorHandler(); }
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;
};

std::string last_gdal_error() {
  const std::string why = CPLGetLastErrorMsg();
  return why.empty() ? std::string() : ": " + why;
}

/// A CRS from user input or WKT, in GIS axis order (x = longitude or easting): false when
/// GDAL does not know it.
bool parse_crs(const char* text, OGRSpatialReference& srs) {
  if (srs.SetFromUserInput(text) != OGRERR_NONE) return false;
  srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return true;
}

std::unique_ptr<OGRCoordinateTransformation> make_transformation(const OGRSpatialReference& from,
                                                                 const OGRSpatialReference& to) {
  return std::unique_ptr<OGRCoordinateTransformation>(
      OGRCreateCoordinateTransformation(&from, &to));
}

void read_raster(const std::string& path, const std::string& region_crs, std::int64_t max_cells,
                 Raster& out) {
  GDALAllRegister();
  QuietErrors quiet;
  std::unique_ptr<GDALDataset, DatasetCloser> ds(GDALDataset::FromHandle(
      GDALOpenEx(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, nullptr, nullptr, nullptr)));
  if (!ds)
    throw RasterError(
        fmt::format("{}: GDAL cannot read it as a raster{}", path, last_gdal_error()));
  if (ds->GetRasterCount() < 1) throw RasterError(fmt::format("{}: the raster has no band", path));
  GDALRasterBand* band = ds->GetRasterBand(1);
  const std::int64_t nx = ds->GetRasterXSize(), ny = ds->GetRasterYSize();
  if (nx <= 0 || ny <= 0) throw RasterError(fmt::format("{}: the raster has no cell", path));
  if (nx > max_cells / ny)
    throw RasterError(fmt::format(
        "{}: the raster has {} x {} = {} cells, more than the {} paraquad reads into memory; "
        "resample it (gdalwarp -tr) or cut it to the region (gdal_translate -projwin)",
        path, nx, ny, nx * ny, max_cells));
  if (ds->GetGeoTransform(out.geotransform.data()) != CE_None)
    throw RasterError(
        fmt::format("{}: the raster has no geotransform (it is not georeferenced)", path));
  int has_nodata = 0;
  const double nodata = band->GetNoDataValue(&has_nodata);

  // Read in blocks of rows as doubles (the nodata value compares exactly in the band's
  // own precision), stored as floats.
  out.values.resize(static_cast<std::size_t>(nx * ny));
  const std::int64_t rows_per_block = std::max<std::int64_t>(1, (std::int64_t{1} << 20) / nx);
  std::vector<double> buf(static_cast<std::size_t>(rows_per_block * nx));
  for (std::int64_t r0 = 0; r0 < ny; r0 += rows_per_block) {
    const std::int64_t rows = std::min(rows_per_block, ny - r0);
    if (band->RasterIO(GF_Read, 0, static_cast<int>(r0), static_cast<int>(nx),
                       static_cast<int>(rows), buf.data(), static_cast<int>(nx),
                       static_cast<int>(rows), GDT_Float64, 0, 0, nullptr) != CE_None)
      throw RasterError(fmt::format("{}: cannot read rows {} to {} of band 1{}", path, r0,
                                    r0 + rows - 1, last_gdal_error()));
    float* dst = out.values.data() + r0 * nx;
    for (std::int64_t i = 0; i < rows * nx; ++i) {
      const double v = buf[i];
      dst[i] = (!std::isfinite(v) || (has_nodata && v == nodata))
                   ? std::numeric_limits<float>::quiet_NaN()
                   : static_cast<float>(v);
    }
  }
  out.nx = nx;
  out.ny = ny;

  // The CRSs. A raster without one, or a region in model units, is sampled as it is.
  const OGRSpatialReference* srs = ds->GetSpatialRef();
  if (!srs || srs->IsEmpty()) return;
  OGRSpatialReference raster_srs(*srs);
  raster_srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  out.crs_name = crs_name(raster_srs);
  char* wkt = nullptr;
  const char* options[] = {"FORMAT=WKT2_2019", nullptr};
  if (raster_srs.exportToWkt(&wkt, options) != OGRERR_NONE || !wkt) {
    CPLFree(wkt);
    wkt = nullptr;
    if (raster_srs.exportToWkt(&wkt) != OGRERR_NONE) {  // WKT1, for a CRS WKT2 cannot say
      CPLFree(wkt);
      wkt = nullptr;
    }
  }
  if (!wkt) {
    throw RasterError(
        fmt::format("{}: cannot write its CRS {} as WKT{}", path, out.crs_name, last_gdal_error()));
  }
  out.crs_wkt = wkt;
  CPLFree(wkt);
  if (region_crs.empty()) return;
  OGRSpatialReference region_srs;
  if (!parse_crs(region_crs.c_str(), region_srs))
    throw RasterError(
        fmt::format("{}: the region's CRS {} is not a CRS GDAL knows", path, region_crs));
  // Checked on the CRS as the sampler will see it: read back from the WKT.
  OGRSpatialReference sampled_srs;
  if (!parse_crs(out.crs_wkt.c_str(), sampled_srs))
    throw RasterError(fmt::format("{}: its CRS {} cannot be read back from WKT{}", path,
                                  out.crs_name, last_gdal_error()));
  if (region_srs.IsSame(&sampled_srs)) return;
  if (!make_transformation(region_srs, sampled_srs))
    throw RasterError(fmt::format("{}: no CRS transformation from {} to {}{}", path, region_crs,
                                  out.crs_name, last_gdal_error()));
  out.transform = true;
}

}  // namespace

}  // namespace paraquad::ogr_module

extern "C" __attribute__((visibility("default"))) void paraquad_raster_read_v1(
    const char* path, const char* region_crs, std::int64_t max_cells,
    paraquad::ogr_module::Raster* out) {
  using namespace paraquad::ogr_module;
  *out = Raster{};
  try {
    read_raster(path, region_crs, max_cells, *out);
  } catch (const std::exception& e) {
    *out = Raster{};
    out->error = e.what();
  }
}

extern "C" __attribute__((visibility("default"))) void paraquad_transform_points_v1(
    const char* from, const char* to, std::int64_t n, double* x, double* y, std::string* error) {
  using namespace paraquad::ogr_module;
  try {
    QuietErrors quiet;
    OGRSpatialReference from_srs, to_srs;
    if (!parse_crs(from, from_srs)) {
      *error = fmt::format("not a CRS GDAL knows: {}", from);
      return;
    }
    if (!parse_crs(to, to_srs)) {
      *error = fmt::format("not a CRS GDAL knows: {}", to);
      return;
    }
    const auto ct = make_transformation(from_srs, to_srs);
    if (!ct) {
      *error = fmt::format("no CRS transformation from {} to {}{}", crs_name(from_srs),
                           crs_name(to_srs), last_gdal_error());
      return;
    }
    if (n <= 0) return;
    std::vector<int> ok(static_cast<std::size_t>(n), 0);
    ct->Transform(static_cast<std::size_t>(n), x, y, nullptr, ok.data());
    for (std::int64_t i = 0; i < n; ++i)
      if (!ok[i]) x[i] = y[i] = std::numeric_limits<double>::quiet_NaN();
  } catch (const std::exception& e) {
    *error = e.what();
  }
}
