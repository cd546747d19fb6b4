// OGR reader: every Polygon and MultiPolygon feature of one layer, merged into one region,
// with lon/lat input projected to a local equal-area CRS.
#include <cpl_error.h>
#include <fmt/format.h>
#include <gdal_priv.h>
#include <ogr_geometry.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <cmath>
#include <memory>

#include "core/error.hpp"
#include "io/region_io.hpp"

namespace paraquad {

namespace {

struct DatasetCloser {
  void operator()(GDALDataset* ds) const { GDALClose(ds); }
};

/// Appends one OGR ring. The closing point (equal to the first) is dropped; an unclosed
/// ring is closed with a note.
void add_ring(Region& region, const OGRLinearRing& ring, bool is_hole, RingSource src,
              const std::string& file, const Context& ctx) {
  const int n = ring.getNumPoints();
  int count = n;
  if (n >= 2 && ring.getX(0) == ring.getX(n - 1) && ring.getY(0) == ring.getY(n - 1))
    --count;
  else if (n >= 2)
    ctx.log(fmt::format("{}: feature {} polygon {} ring {} was not closed: closed it", file,
                        src.feature, src.polygon, src.ring));
  region.begin_ring(is_hole, src);
  for (int i = 0; i < count; ++i) region.add_point({ring.getX(i), ring.getY(i)}, 1, i);
  region.end_ring();
}

void add_polygon(Region& region, const OGRPolygon& poly, std::int64_t fid, int polygon_index,
                 const std::string& file, const Context& ctx) {
  if (poly.IsEmpty()) return;
  add_ring(region, *poly.getExteriorRing(), false, {fid, polygon_index, 0}, file, ctx);
  for (int h = 0; h < poly.getNumInteriorRings(); ++h)
    add_ring(region, *poly.getInteriorRing(h), true, {fid, polygon_index, h + 1}, file, ctx);
}

std::string crs_name(const OGRSpatialReference& srs) {
  const char* auth = srs.GetAuthorityName(nullptr);
  const char* code = srs.GetAuthorityCode(nullptr);
  if (auth && code) return fmt::format("{}:{}", auth, code);
  char* proj4 = nullptr;
  std::string name;
  if (srs.exportToProj4(&proj4) == OGRERR_NONE && proj4) name = proj4;
  CPLFree(proj4);
  while (!name.empty() && name.back() == ' ') name.pop_back();
  return name;
}

void transform_points(Region& region, const OGRSpatialReference& from,
                      const OGRSpatialReference& to, const std::string& file) {
  std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&from, &to));
  if (!ct)
    throw InputError(fmt::format("{}: cannot transform from {} to {}: {}", file, crs_name(from),
                                 crs_name(to), CPLGetLastErrorMsg()));
  std::vector<double> xs(region.points.size()), ys(region.points.size());
  for (std::size_t i = 0; i < xs.size(); ++i) {
    xs[i] = region.points[i].x;
    ys[i] = region.points[i].y;
  }
  std::vector<int> ok(xs.size(), 0);
  ct->Transform(xs.size(), xs.data(), ys.data(), nullptr, ok.data());
  for (std::size_t i = 0; i < xs.size(); ++i) {
    if (!ok[i])
      throw InputError(fmt::format("{}: vertex {} ({}, {}) cannot be projected to {}", file,
                                   region.vertex_source[i], region.points[i].x, region.points[i].y,
                                   crs_name(to)));
    region.points[i] = {xs[i], ys[i]};
  }
}

}  // namespace

Region read_ogr(const std::string& path, const RegionReadOptions& options, const Context& ctx) {
  GDALAllRegister();
  CPLErrorReset();
  CPLPushErrorHandler(CPLQuietErrorHandler);  // errors become our messages, not stderr noise
  // A compressed file is read through GDAL's /vsigzip/; messages keep the name as given.
  const bool gz = path.size() > 3 && path.compare(path.size() - 3, 3, ".gz") == 0;
  const std::string open_path = gz ? "/vsigzip/" + path : path;
  std::unique_ptr<GDALDataset, DatasetCloser> ds(GDALDataset::FromHandle(
      GDALOpenEx(open_path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, nullptr, nullptr, nullptr)));
  CPLPopErrorHandler();
  if (!ds) {
    const std::string why = CPLGetLastErrorMsg();
    throw InputError(
        fmt::format("{}: cannot read as vector data{}{}", path, why.empty() ? "" : ": ", why));
  }
  if (ds->GetLayerCount() == 0) throw InputError(fmt::format("{}: the file has no layer", path));
  OGRLayer* layer =
      options.layer.empty() ? ds->GetLayer(0) : ds->GetLayerByName(options.layer.c_str());
  if (!layer) throw InputError(fmt::format("{}: no layer named '{}'", path, options.layer));

  Region region;
  region.source = path;
  std::int64_t skipped = 0, n_features = 0;
  layer->ResetReading();
  for (auto& feature : *layer) {
    ++n_features;
    const OGRGeometry* g = feature->GetGeometryRef();
    if (!g) {
      ++skipped;
      continue;
    }
    const auto fid = feature->GetFID();
    switch (wkbFlatten(g->getGeometryType())) {
      case wkbPolygon:
        add_polygon(region, *g->toPolygon(), fid, 0, path, ctx);
        break;
      case wkbMultiPolygon: {
        int i = 0;
        for (const auto* poly : *g->toMultiPolygon())
          add_polygon(region, *poly, fid, i++, path, ctx);
        break;
      }
      default:
        ++skipped;
    }
  }
  if (skipped)
    ctx.log(fmt::format("{}: {} of {} features are not polygons and were ignored", path, skipped,
                        n_features));
  if (region.n_rings() <= 0)
    throw InputError(fmt::format("{}: layer '{}' has no Polygon or MultiPolygon feature", path,
                                 layer->GetName()));

  // The CRS. GeoJSON (RFC 7946) declares WGS 84 even for files in projected metres; when
  // the coordinates cannot be lon/lat, trust them as metric and take the CRS name from a
  // "crs" property if the file has one.
  const OGRSpatialReference* file_srs = layer->GetSpatialRef();
  const Box box = region_bounds(region);
  const bool lonlat_range = box.xmin >= -180.0 - 1e-9 && box.xmax <= 360.0 + 1e-9 &&
                            box.ymin >= -90.0 - 1e-9 && box.ymax <= 90.0 + 1e-9;
  OGRSpatialReference source;
  bool have_source = false;
  if (file_srs && !(file_srs->IsGeographic() && !lonlat_range)) {
    source = *file_srs;
    have_source = true;
  } else {
    layer->ResetReading();
    std::unique_ptr<OGRFeature> first(layer->GetNextFeature());
    const int field = first ? first->GetFieldIndex("crs") : -1;
    if (field >= 0 && first->IsFieldSetAndNotNull(field)) {
      CPLPushErrorHandler(CPLQuietErrorHandler);
      have_source = source.SetFromUserInput(first->GetFieldAsString(field)) == OGRERR_NONE;
      CPLPopErrorHandler();
    }
    if (file_srs && file_srs->IsGeographic())
      ctx.log(
          fmt::format("{}: the file declares {} but its coordinates are not lon/lat; "
                      "they are taken as metric{}",
                      path, crs_name(*file_srs), have_source ? " in " + crs_name(source) : ""));
  }
  source.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);

  if (!options.target_crs.empty()) {
    if (!have_source)
      throw InputError(fmt::format("{}: the file has no CRS, so it cannot be projected to {}", path,
                                   options.target_crs));
    OGRSpatialReference target;
    if (target.SetFromUserInput(options.target_crs.c_str()) != OGRERR_NONE)
      throw InputError(fmt::format("--crs {}: not a CRS GDAL knows", options.target_crs));
    target.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    if (target.IsGeographic())
      throw InputError(fmt::format("--crs {}: a geographic CRS; paraquad needs metric coordinates",
                                   options.target_crs));
    transform_points(region, source, target, path);
    region.crs = crs_name(target);
  } else if (have_source && source.IsGeographic()) {
    // Local Lambert azimuthal equal-area, centred on the region: areas are exact and
    // shapes are little distorted over a region of a few thousand kilometres.
    const double lon0 = 0.5 * (box.xmin + box.xmax), lat0 = 0.5 * (box.ymin + box.ymax);
    OGRSpatialReference target;
    const std::string proj = fmt::format(
        "+proj=laea +lat_0={:.6f} +lon_0={:.6f} +x_0=0 +y_0=0 +datum=WGS84 "
        "+units=m +no_defs",
        lat0, lon0);
    target.importFromProj4(proj.c_str());
    target.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    transform_points(region, source, target, path);
    region.crs = proj;
    ctx.log(fmt::format("{}: lon/lat input projected to {}", path, proj));
  } else if (have_source) {
    region.crs = crs_name(source);
  }
  return region;
}

}  // namespace paraquad
