// paraquad — writing the parts of a partition (SPEC §3 `paraquad partition -o PARTS.geojson`).
#pragma once

#include <filesystem>
#include <string>

#include "tessellation/tessellation.hpp"
#include "partition/part_geometry.hpp"
#include "partition/partition.hpp"

namespace paraquad {

/// Writes the parts as a GeoJSON FeatureCollection: one Feature per part, in part order,
/// with properties {"part", "area" (sum of its cells' areas), "n_cells", "crs"} and as
/// geometry a Polygon (one piece) or a MultiPolygon (several pieces, or none for an empty
/// part) of `polygons` (partition/part_geometry.hpp): outer rings counter-clockwise, holes
/// clockwise, first point repeated (RFC 7946). Coordinates are written in their shortest
/// round-trip form, so reading them back gives the tessellation's doubles bitwise and
/// neighbouring parts share exactly equal separator vertices. The CRS is written as
/// write_region writes it (the "crs" property; for "EPSG:N" also the legacy crs member).
/// Atomic: on failure no file is left. Throws InternalError when `polygons` does not belong
/// to `partition` (a different number of parts) or the file cannot be written, and as
/// require_valid_partition.
void write_parts_geojson(const Tessellation& tessellation, const Partition& partition,
                         const PartPolygons& polygons, const std::string& crs,
                         const std::filesystem::path& path);

}  // namespace paraquad
