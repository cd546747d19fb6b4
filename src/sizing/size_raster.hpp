// paraquad — sampled size rules read from rasters (issue 20): a size raster in metres, and
// the tidal-wavelength rule on a depth raster. Any raster GDAL reads; the region's points
// are transformed to the raster's CRS with PROJ (through OGR) when the two differ.
#pragma once

#include <string>

#include "sizing/size_field.hpp"

namespace paraquad {

/// --size-field RASTER: h = the raster's value (metres) at p, bilinear between cell
/// centres; +inf on nodata and outside the raster. `region_crs` is the CRS of the points
/// the sampler will be given ("" for model units: the raster's own coordinates are taken
/// as they are). Throws InputError naming the file when GDAL cannot read it or a
/// transformation between the CRSs cannot be made.
SampledRule raster_size_rule(const std::string& path, const std::string& region_crs);

/// --depth DEM --wavelength N: h = T·sqrt(g·depth)/N with T = 12.42 h (the M2 tide) and
/// g = 9.81 m/s², depth = sign · the raster's value (sign +1: depth positive down, -1: the
/// DEM stores elevations); where the depth is <= 0 (land, a tidal flat) the rule sets no
/// bound (+inf), as on nodata and outside the raster.
SampledRule wavelength_size_rule(const std::string& dem_path, const std::string& region_crs,
                                 double wavelength, double depth_sign);

}  // namespace paraquad
