// paraquad — reading and writing regions: any OGR polygon layer, Triangle .poly,
// built-in shapes.
#pragma once

#include <filesystem>
#include <string>

#include "core/context.hpp"
#include "region/region.hpp"

namespace paraquad {

struct RegionReadOptions {
  std::string layer;       ///< OGR layer name; "" for the first layer
  std::string target_crs;  ///< "EPSG:NNNN" (any GDAL user input) to project to; "" for auto
};

/// Reads a region from `input`: "builtin:NAME[:N]", a Triangle .poly (also .poly.gz), or
/// any vector file GDAL/OGR reads (Polygon and MultiPolygon features of one layer merged
/// into one region). Lon/lat input is projected to a local Lambert azimuthal equal-area
/// CRS centred on the region (or to options.target_crs). Closes unclosed rings, with a
/// note through ctx.log. Does not validate: call validate_region next.
/// Throws InputError naming the file (and line, for .poly) on unreadable input.
Region read_region(const std::string& input, const RegionReadOptions& options, const Context& ctx);

/// Triangle .poly reader (see read_region). Segments must form closed rings; segment
/// markers become segment tags; the ring roles (outer, hole) come from nesting depth.
Region read_poly(const std::filesystem::path& path, const Context& ctx);

/// OGR reader (see read_region).
Region read_ogr(const std::string& path, const RegionReadOptions& options, const Context& ctx);

/// Writes the region as GeoJSON (one MultiPolygon feature, RFC 7946 ring orientation,
/// the CRS as a "crs" property and, for EPSG codes, the legacy crs member) or as Triangle
/// .poly (segment markers = tags, one hole point per hole), by extension. Atomic.
/// Throws InputError for another extension.
void write_region(const Region& region, const std::filesystem::path& path);

}  // namespace paraquad
