// The OGR reader module (libparaquad_ogr.so, see ogr_module.hpp): every Polygon and
// MultiPolygon feature of one layer, merged into one set of rings, with lon/lat input
// projected to a local equal-area CRS. Linked against GDAL; loaded by read_ogr on demand.
#include "io/ogr_module.hpp"

#include <cpl_error.h>
#include <fmt/format.h>
#include <gdal_priv.h>
#include <ogr_geometry.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "io/ogr_module_detail.hpp"

namespace paraquad::ogr_module {

namespace {

/// An input that cannot be read; becomes Result::error.
struct ReadError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Reader {
  std::string file;
  Result& out;
};

/// Appends one OGR ring. The closing point (equal to the first) is dropped; an unclosed
/// ring is closed with a note.
void add_ring(Reader& r, const OGRLinearRing& ring, bool is_hole, std::int64_t feature, int polygon,
              int index) {
  const int n = ring.getNumPoints();
  int count = n;
  if (n >= 2 && ring.getX(0) == ring.getX(n - 1) && ring.getY(0) == ring.getY(n - 1))
    --count;
  else if (n >= 2)
    r.out.notes.push_back(fmt::format("{}: feature {} polygon {} ring {} was not closed: closed it",
                                      r.file, feature, polygon, index));
  Ring out{feature, polygon, index, is_hole, {}};
  out.xy.reserve(2 * static_cast<std::size_t>(std::max(count, 0)));
  for (int i = 0; i < count; ++i) {
    out.xy.push_back(ring.getX(i));
    out.xy.push_back(ring.getY(i));
  }
  r.out.rings.push_back(std::move(out));
}

void add_polygon(Reader& r, const OGRPolygon& poly, std::int64_t fid, int polygon_index) {
  if (poly.IsEmpty()) return;
  add_ring(r, *poly.getExteriorRing(), false, fid, polygon_index, 0);
  for (int h = 0; h < poly.getNumInteriorRings(); ++h)
    add_ring(r, *poly.getInteriorRing(h), true, fid, polygon_index, h + 1);
}

void transform_points(Reader& r, const OGRSpatialReference& from, const OGRSpatialReference& to) {
  std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&from, &to));
  if (!ct)
    throw ReadError(fmt::format("{}: cannot transform from {} to {}: {}", r.file, crs_name(from),
                                crs_name(to), CPLGetLastErrorMsg()));
  for (auto& ring : r.out.rings) {
    const std::size_t n = ring.xy.size() / 2;
    std::vector<double> xs(n), ys(n);
    for (std::size_t i = 0; i < n; ++i) {
      xs[i] = ring.xy[2 * i];
      ys[i] = ring.xy[2 * i + 1];
    }
    std::vector<int> ok(n, 0);
    ct->Transform(n, xs.data(), ys.data(), nullptr, ok.data());
    for (std::size_t i = 0; i < n; ++i) {
      if (!ok[i])
        throw ReadError(fmt::format("{}: vertex {} ({}, {}) cannot be projected to {}", r.file, i,
                                    ring.xy[2 * i], ring.xy[2 * i + 1], crs_name(to)));
      ring.xy[2 * i] = xs[i];
      ring.xy[2 * i + 1] = ys[i];
    }
  }
}

struct Bounds {
  double xmin = std::numeric_limits<double>::infinity(), ymin = xmin, xmax = -xmin, ymax = -xmin;
};

Bounds bounds(const std::vector<Ring>& rings) {
  Bounds b;
  for (const auto& ring : rings)
    for (std::size_t i = 0; i + 1 < ring.xy.size(); i += 2) {
      b.xmin = std::min(b.xmin, ring.xy[i]);
      b.xmax = std::max(b.xmax, ring.xy[i]);
      b.ymin = std::min(b.ymin, ring.xy[i + 1]);
      b.ymax = std::max(b.ymax, ring.xy[i + 1]);
    }
  return b;
}

/// Appends one OGR line string (as an open Ring: `ring` is its index in its feature).
void add_line(Reader& r, const OGRLineString& line, std::int64_t feature, int index) {
  Ring out{feature, 0, index, false, {}};
  for (int i = 0; i < line.getNumPoints(); ++i) {
    out.xy.push_back(line.getX(i));
    out.xy.push_back(line.getY(i));
  }
  if (out.xy.size() >= 4) r.out.rings.push_back(std::move(out));
}

/// Reads the polygons of the layer (`lines`: its line strings instead, for
/// --open-boundary) and projects them: polygons to `target_crs` (--crs) or, from lon/lat, to
/// a local equal-area CRS; lines to `target_crs` (the region's CRS) when the file has a CRS.
/// Whether `feature`'s field `attribute` marks it: set, and not 0, "0", "false", "no" or
/// "" (any case). An empty `attribute` marks every feature.
bool marked(const OGRFeature& feature, const std::string& attribute) {
  if (attribute.empty()) return true;
  const int field = feature.GetFieldIndex(attribute.c_str());
  if (field < 0 || !feature.IsFieldSetAndNotNull(field)) return false;
  std::string v = feature.GetFieldAsString(field);
  for (auto& c : v) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return !(v.empty() || v == "0" || v == "false" || v == "no");
}

void read(Reader& r, const std::string& layer_name, const std::string& target_crs, bool lines,
          const std::string& attribute = "") {
  const std::string& path = r.file;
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
    throw ReadError(
        fmt::format("{}: cannot read as vector data{}{}", path, why.empty() ? "" : ": ", why));
  }
  if (ds->GetLayerCount() == 0) throw ReadError(fmt::format("{}: the file has no layer", path));
  OGRLayer* layer = layer_name.empty() ? ds->GetLayer(0) : ds->GetLayerByName(layer_name.c_str());
  if (!layer) throw ReadError(fmt::format("{}: no layer named '{}'", path, layer_name));

  std::int64_t skipped = 0, n_features = 0, unmarked = 0;
  layer->ResetReading();
  for (auto& feature : *layer) {
    ++n_features;
    const OGRGeometry* g = feature->GetGeometryRef();
    if (!g) {
      ++skipped;
      continue;
    }
    const auto fid = feature->GetFID();
    const auto type = wkbFlatten(g->getGeometryType());
    if (lines) {
      if (!attribute.empty() && n_features == 1 &&
          feature->GetFieldIndex(attribute.c_str()) < 0)
        throw ReadError(fmt::format("{}: the features have no attribute '{}'", path, attribute));
      if (!marked(*feature, attribute)) {
        ++unmarked;
        continue;
      }
      if (type == wkbLineString) {
        add_line(r, *g->toLineString(), fid, 0);
      } else if (type == wkbMultiLineString) {
        int i = 0;
        for (const auto* line : *g->toMultiLineString()) add_line(r, *line, fid, i++);
      } else {
        ++skipped;
      }
      continue;
    }
    switch (type) {
      case wkbPolygon:
        add_polygon(r, *g->toPolygon(), fid, 0);
        break;
      case wkbMultiPolygon: {
        int i = 0;
        for (const auto* poly : *g->toMultiPolygon()) add_polygon(r, *poly, fid, i++);
        break;
      }
      default:
        ++skipped;
    }
  }
  const char* kind = lines ? "lines" : "polygons";
  if (unmarked)
    r.out.notes.push_back(fmt::format("{}: {} of {} features not marked by '{}' were left out",
                                      path, unmarked, n_features, attribute));
  if (skipped)
    r.out.notes.push_back(fmt::format("{}: {} of {} features are not {} and were ignored", path,
                                      skipped, n_features, kind));
  if (r.out.rings.empty())
    throw ReadError(fmt::format("{}: layer '{}' has no {} feature", path, layer->GetName(),
                                lines ? "LineString or MultiLineString" : "Polygon or MultiPolygon"));

  // The CRS. GeoJSON (RFC 7946) declares WGS 84 even for files in projected metres; when
  // the coordinates cannot be lon/lat, trust them as metric and take the CRS name from a
  // "crs" property if the file has one.
  const OGRSpatialReference* file_srs = layer->GetSpatialRef();
  const Bounds box = bounds(r.out.rings);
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
      r.out.notes.push_back(
          fmt::format("{}: the file declares {} but its coordinates are not lon/lat; "
                      "they are taken as metric{}",
                      path, crs_name(*file_srs), have_source ? " in " + crs_name(source) : ""));
  }
  source.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);

  if (lines) {
    // Lines without a CRS are taken to be in the region's; with one, transformed to it.
    if (target_crs.empty() || !have_source) return;
    OGRSpatialReference target;
    if (target.SetFromUserInput(target_crs.c_str()) != OGRERR_NONE)
      throw ReadError(fmt::format("{}: the region's CRS {} is not one GDAL knows", path, target_crs));
    target.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    if (!source.IsSame(&target)) transform_points(r, source, target);
    r.out.crs = target_crs;
    return;
  }
  if (!target_crs.empty()) {
    if (!have_source)
      throw ReadError(fmt::format("{}: the file has no CRS, so it cannot be projected to {}", path,
                                  target_crs));
    OGRSpatialReference target;
    if (target.SetFromUserInput(target_crs.c_str()) != OGRERR_NONE)
      throw ReadError(fmt::format("--crs {}: not a CRS GDAL knows", target_crs));
    target.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    if (target.IsGeographic())
      throw ReadError(
          fmt::format("--crs {}: a geographic CRS; paraquad needs metric coordinates", target_crs));
    transform_points(r, source, target);
    r.out.crs = crs_name(target);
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
    transform_points(r, source, target);
    r.out.crs = proj;
    r.out.notes.push_back(fmt::format("{}: lon/lat input projected to {}", path, proj));
  } else if (have_source) {
    r.out.crs = crs_name(source);
  }
}

}  // namespace

}  // namespace paraquad::ogr_module

extern "C" __attribute__((visibility("default"))) void paraquad_ogr_read_v1(
    const char* path, const char* layer, const char* target_crs,
    paraquad::ogr_module::Result* out) {
  using namespace paraquad::ogr_module;
  *out = Result{};
  Reader r{path, *out};
  try {
    read(r, layer, target_crs, false);
  } catch (const std::exception& e) {
    out->rings.clear();  // the notes written before the error are kept
    out->crs.clear();
    out->error = e.what();
  }
}

extern "C" __attribute__((visibility("default"))) void paraquad_ogr_read_lines_v2(
    const char* path, const char* region_crs, const char* attribute,
    paraquad::ogr_module::Result* out) {
  using namespace paraquad::ogr_module;
  *out = Result{};
  Reader r{path, *out};
  try {
    read(r, "", region_crs, true, attribute);
  } catch (const std::exception& e) {
    out->rings.clear();
    out->crs.clear();
    out->error = e.what();
  }
}
