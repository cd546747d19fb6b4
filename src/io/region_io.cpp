// Region input dispatch and the region writers (GeoJSON, Triangle .poly).
#include "io/region_io.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <iterator>
#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/read_text_file.hpp"
#include "region/builtin.hpp"

namespace paraquad {

namespace {

/// Whether GDAL takes `input` as something other than a local path: a virtual file system
/// path (/vsizip/..., /vsicurl/...) or a connection string or URL ("PG:...", "https://...":
/// a prefix before ':' without a '/'). Those are not checked as local files.
bool is_gdal_name(std::string_view input) {
  if (input.rfind("/vsi", 0) == 0) return true;
  const auto colon = input.find(':');
  return colon != std::string_view::npos && colon > 0 &&
         input.substr(0, colon).find('/') == std::string_view::npos;
}

bool ends_with(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

void append_ring_coordinates(std::string& out, const Region& region, std::int64_t r) {
  // RFC 7946: exterior rings counter-clockwise, holes clockwise, first point repeated.
  out += '[';
  for (auto i = region.ring_start[r]; i < region.ring_start[r + 1]; ++i)
    fmt::format_to(std::back_inserter(out), "[{},{}],", region.points[i].x, region.points[i].y);
  const Point p0 = region.points[region.ring_start[r]];
  fmt::format_to(std::back_inserter(out), "[{},{}]]", p0.x, p0.y);
}

void write_geojson(const Region& region, std::ostream& os) {
  std::string out;
  out.reserve(static_cast<std::size_t>(region.n_points()) * 40 + 1024);
  out += "{\"type\":\"FeatureCollection\",";
  if (region.crs.rfind("EPSG:", 0) == 0)
    fmt::format_to(
        std::back_inserter(out),
        "\"crs\":{{\"type\":\"name\",\"properties\":{{\"name\":\"urn:ogc:def:crs:EPSG::{}\"}}}},",
        region.crs.substr(5));
  fmt::format_to(std::back_inserter(out),
                 "\"features\":[{{\"type\":\"Feature\",\"properties\":{{\"source\":{},"
                 "\"crs\":{},\"n_rings\":{},\"n_vertices\":{},\"area\":{}}},"
                 "\"geometry\":{{\"type\":\"MultiPolygon\",\"coordinates\":[",
                 nlohmann::json(region.source).dump(), nlohmann::json(region.crs).dump(),
                 region.n_rings(), region.n_points(), region_area(region));
  bool first_polygon = true;
  for (std::int64_t r = 0; r < region.n_rings(); ++r) {
    if (region.ring_is_hole[r]) continue;
    out += first_polygon ? "[" : ",[";
    first_polygon = false;
    append_ring_coordinates(out, region, r);
    for (std::int64_t h = 0; h < region.n_rings(); ++h)
      if (region.ring_is_hole[h] && region.ring_parent[h] == r) {
        out += ',';
        append_ring_coordinates(out, region, h);
      }
    out += ']';
  }
  out += "]}}]}\n";
  os.write(out.data(), static_cast<std::streamsize>(out.size()));
}

void write_poly(const Region& region, std::ostream& os) {
  std::string out;
  out.reserve(static_cast<std::size_t>(region.n_points()) * 60 + 1024);
  fmt::format_to(std::back_inserter(out), "# {} ({})\n# vertices\n{} 2 0 1\n", region.source,
                 region.crs.empty() ? "model units" : region.crs, region.n_points());
  for (std::int64_t i = 0; i < region.n_points(); ++i)
    fmt::format_to(std::back_inserter(out), "{} {} {} {}\n", i + 1, region.points[i].x,
                   region.points[i].y, region.segment_tag[i]);
  fmt::format_to(std::back_inserter(out), "# segments (marker = boundary tag)\n{} 1\n",
                 region.n_points());
  for (std::int64_t r = 0; r < region.n_rings(); ++r)
    for (auto i = region.ring_start[r]; i < region.ring_start[r + 1]; ++i)
      fmt::format_to(std::back_inserter(out), "{} {} {} {}\n", i + 1, i + 1,
                     region.next_in_ring(r, i) + 1, region.segment_tag[i]);
  std::int64_t n_holes = 0;
  for (auto h : region.ring_is_hole) n_holes += h;
  fmt::format_to(std::back_inserter(out), "# holes\n{}\n", n_holes);
  std::int64_t k = 0;
  for (std::int64_t r = 0; r < region.n_rings(); ++r)
    if (region.ring_is_hole[r]) {
      const Point p = point_inside_hole(region, r);
      fmt::format_to(std::back_inserter(out), "{} {} {}\n", ++k, p.x, p.y);
    }
  os.write(out.data(), static_cast<std::streamsize>(out.size()));
}

}  // namespace

Region read_region(const std::string& input, const RegionReadOptions& options, const Context& ctx) {
  if (is_builtin(input)) return make_builtin(input);
  const std::string l = lower(input);
  if (ends_with(l, ".poly") || ends_with(l, ".poly.gz")) return read_poly(input, ctx);
  // Checked here, not left to GDAL, whose answer for a missing file is "cannot read as vector
  // data". A directory may be a dataset (a folder of shapefiles, a FileGDB).
  if (!is_gdal_name(input)) check_input_file(input, /*directory_ok=*/true);
  return read_ogr(input, options, ctx);
}

void write_region(const Region& region, const std::filesystem::path& path) {
  const std::string ext = lower(path.extension().string());
  if (ext == ".geojson" || ext == ".json")
    write_file_atomically(path, [&](std::ostream& os) { write_geojson(region, os); });
  else if (ext == ".poly")
    write_file_atomically(path, [&](std::ostream& os) { write_poly(region, os); });
  else
    throw InputError(fmt::format("{}: a region is written as .geojson or .poly", path.string()));
}

}  // namespace paraquad
