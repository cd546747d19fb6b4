// paraquad — sampled size rules read from rasters (issue 20): a size raster in metres, and
// the tidal-wavelength rule on a depth raster. Any raster GDAL reads; the region's points
// are transformed to the raster's CRS with PROJ (through OGR) when the two differ.
//
// GDAL is reached through the OGR reader module (io/ogr_module.hpp), as read_ogr does, so
// that paraquad itself does not link it. Band 1 is read whole into memory (single
// precision) when the rule is made; rasters of more than kMaxRasterCells cells are
// refused. The sampler then only reads that copy, and makes its own coordinate
// transformation for every batch, so several threads may call it at once. Making one
// costs about 0.2 ms (both CRSs parsed, the PROJ operation looked up): give the sampler
// batches of many points (a row of the background grid), not one point at a time.
//
// Sampling at p: p (transformed to the raster's CRS) is taken to pixel coordinates by the
// inverse of the raster's affine geotransform (rotated rasters included). Outside the
// raster, or in a cell that has no value, the rule sets no bound (+inf). Elsewhere the
// value is bilinear between the centres of the four cells around p; a neighbour that has
// no value, or lies beyond the raster's edge, is left out and the others' weights are
// rescaled to sum to 1 (the cell that holds p always has weight >= 1/4). So the field is
// exact bilinear interpolation at interior points, and extends the edge cells' values
// (constant across the edge, linear along it) over the outer half cells.
//
// CRSs: region_crs "" (model units), or a raster that declares no CRS, means the points
// are taken in the raster's coordinates as they are; when both are set and not the same,
// each batch of points is transformed from region_crs to the raster's CRS (GIS axis
// order: x = longitude or easting). Longitudes are not wrapped (a raster over 0..360°
// sees -90° as outside).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>

#include "sizing/size_field.hpp"

namespace paraquad {

/// The largest raster read: 2^28 cells (1 GiB of floats).
inline constexpr std::int64_t kMaxRasterCells = std::int64_t{1} << 28;

/// --size-field RASTER: h = the raster's value (metres) at p, bilinear between cell
/// centres; +inf on nodata and outside the raster. Cells whose value is <= 0 count as
/// having no value (so that an undeclared nodata of 0 or -9999 does not bleed into its
/// neighbours). `region_crs` is the CRS of the points the sampler will be given ("" for
/// model units: the raster's own coordinates are taken as they are). Throws InputError
/// naming the file when GDAL cannot read it, it is too large, it has no geotransform, or
/// a transformation between the CRSs cannot be made.
SampledRule raster_size_rule(const std::string& path, const std::string& region_crs);

/// --depth DEM --wavelength N: h = T·sqrt(g·depth)/N with T = 12.42 h (the M2 tide) and
/// g = 9.81 m/s², depth = sign · the raster's value (sign +1: depth positive down, -1: the
/// DEM stores elevations); where the depth is <= 0 (land, a tidal flat) the rule sets no
/// bound (+inf), as on nodata and outside the raster. The depth is interpolated first
/// (land cells included), so h falls towards the shoreline. Throws as raster_size_rule,
/// and InputError for wavelength <= 0 (or not finite) and a sign other than ±1.
SampledRule wavelength_size_rule(const std::string& dem_path, const std::string& region_crs,
                                 double wavelength, double depth_sign);

/// The wavelength rule's h for one depth (metres): T·sqrt(g·depth)/N, +inf for depth <= 0.
double wavelength_size(double depth, double wavelength);

/// Node depths for the model grids (--depth DEM): writes depth_sign × the raster's value
/// (bilinear, as above) at every point into out[i] and returns how many points took a
/// searched value: a point outside the raster or on nodata takes the value of the nearest
/// probe that has one, the probes lying on circles around it at radii R/8, 2R/8, ..., R
/// (R = search_radius, region units), 16 on each; the first probe with a value (circles
/// outward, each counter-clockwise from +x) wins, a search with a resolution of R/8. With no
/// value within R (or R = 0), throws InputError naming the DEM, the point and R. Throws as
/// raster_size_rule when the DEM cannot be read. Safe to call from several threads.
std::function<std::int64_t(std::span<const Point>, std::span<double>)> node_depth_sampler(
    const std::string& dem_path, const std::string& region_crs, double depth_sign,
    double search_radius);

}  // namespace paraquad
