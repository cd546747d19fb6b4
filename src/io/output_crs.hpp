// paraquad — mesh files written in another CRS than the mesh's (--output-crs): SCHISM's
// hgrid.ll and ADCIRC runs want lon/lat, paraquad meshes in metres. Points go through PROJ
// (the GDAL module's transform), and back, to measure what the round trip loses.
#pragma once

#include <span>
#include <string>

#include "core/geometry.hpp"

namespace paraquad {

/// Transforms `points` in place from CRS `from` to CRS `to` (user input: "EPSG:4326", PROJ,
/// WKT; GIS axis order, x = longitude/easting), in batches; returns the largest distance,
/// in `from`'s units, between a point and its image transformed back to `from` (the round
/// trip error). Throws InputError naming `option` and the CRSs when `from` is empty (model
/// units), either is unknown, there is no transformation, or a point cannot be transformed
/// (naming it).
double transform_for_output(const std::string& from, const std::string& to,
                            std::span<Point> points, const std::string& option = "--output-crs");

}  // namespace paraquad
