// write_parts_geojson: the parts' polygons as a GeoJSON FeatureCollection.
#include <fmt/format.h>

#include <cmath>
#include <iterator>
#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/parts_io.hpp"
#include "partition/figures.hpp"

namespace paraquad {

namespace {

void append_ring(std::string& out, const Tessellation& t, const PartPolygons& polygons,
                 std::int64_t r) {
  const auto b = polygons.ring_start[r], e = polygons.ring_start[r + 1];
  out += '[';
  for (auto i = b; i < e; ++i) {
    const Point p = t.vertices[polygons.ring_vertex[i]];
    fmt::format_to(std::back_inserter(out), "[{},{}],", p.x, p.y);
  }
  const Point p0 = t.vertices[polygons.ring_vertex[b]];
  fmt::format_to(std::back_inserter(out), "[{},{}]]", p0.x, p0.y);
}

void append_polygon(std::string& out, const Tessellation& t, const PartPolygons& polygons,
                    std::int64_t q) {
  out += '[';
  for (auto r = polygons.polygon_ring_start[q]; r < polygons.polygon_ring_start[q + 1]; ++r) {
    if (r > polygons.polygon_ring_start[q]) out += ',';
    append_ring(out, t, polygons, r);
  }
  out += ']';
}

}  // namespace

// Input: tessellation, partition, its polygons (part_polygons), CRS name ("" for model
// units), output path. Output: the GeoJSON file (see parts_io.hpp); nothing on failure.
void write_parts_geojson(const Tessellation& t, const Partition& partition,
                         const PartPolygons& polygons, const std::string& crs,
                         const std::filesystem::path& path) {
  require_valid_partition(t, partition);
  if (polygons.n_parts() != partition.k)
    throw InternalError(fmt::format("{}: polygons of {} parts for a partition into {}",
                                    path.string(), polygons.n_parts(), partition.k));
  for (const auto v : polygons.ring_vertex)
    if (v < 0 || v >= t.n_vertices() || !std::isfinite(t.vertices[v].x) ||
        !std::isfinite(t.vertices[v].y))
      throw InternalError(
          fmt::format("{}: part ring vertex {} is out of range or not finite", path.string(), v));

  // Per part: area (compensated, as partition_figures sums it) and cell count.
  const auto k = static_cast<std::size_t>(partition.k);
  std::vector<double> area(k, 0.0), comp(k, 0.0);
  std::vector<std::int64_t> n_cells(k, 0);
  for (std::int64_t c = 0; c < t.n_cells(); ++c) {
    const auto p = static_cast<std::size_t>(partition.part[c]);
    const double a = t.cell_area[c], s = area[p] + a;
    comp[p] += std::fabs(area[p]) >= std::fabs(a) ? (area[p] - s) + a : (a - s) + area[p];
    area[p] = s;
    ++n_cells[p];
  }

  std::string out;
  out.reserve(polygons.ring_vertex.size() * 44 + k * 128 + 1024);
  out += "{\"type\":\"FeatureCollection\",";
  if (crs.rfind("EPSG:", 0) == 0)
    fmt::format_to(
        std::back_inserter(out),
        "\"crs\":{{\"type\":\"name\",\"properties\":{{\"name\":\"urn:ogc:def:crs:EPSG::{}\"}}}},",
        crs.substr(5));
  out += "\"features\":[";
  const std::string crs_json = nlohmann::json(crs).dump();
  for (std::int32_t p = 0; p < partition.k; ++p) {
    const auto q0 = polygons.part_polygon_start[p], q1 = polygons.part_polygon_start[p + 1];
    fmt::format_to(std::back_inserter(out),
                   "{}\n{{\"type\":\"Feature\",\"properties\":{{\"part\":{},\"area\":{},"
                   "\"n_cells\":{},\"crs\":{}}},\"geometry\":",
                   p == 0 ? "" : ",", p, area[p] + comp[p], n_cells[p], crs_json);
    if (q1 - q0 == 1) {
      out += "{\"type\":\"Polygon\",\"coordinates\":";
      append_polygon(out, t, polygons, q0);
    } else {
      out += "{\"type\":\"MultiPolygon\",\"coordinates\":[";
      for (auto q = q0; q < q1; ++q) {
        if (q > q0) out += ',';
        append_polygon(out, t, polygons, q);
      }
      out += ']';
    }
    out += "}}";
  }
  out += "\n]}\n";
  write_file_atomically(path, [&](std::ostream& os) {
    os.write(out.data(), static_cast<std::streamsize>(out.size()));
  });
}

}  // namespace paraquad
