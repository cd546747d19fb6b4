// paraquad — the clipped Voronoi cells as a Tessellation (details of cvt/).
#pragma once

#include "cvt/clipped_voronoi.hpp"
#include "tessellation/tessellation.hpp"

namespace paraquad::cvt_detail {

/// The tessellation of the region by the clipped Voronoi cells of `sites`, given in the
/// clipper's (normalised) coordinates: y_physical = origin + scale · y. Region vertices take
/// their coordinates from `original` (bitwise); Voronoi edges shorter than
/// collapse_tolerance (normalised units) are collapsed.
Tessellation build_cvt_tessellation(const RegionClipper& clipper, const std::vector<Point>& sites,
                                    Point origin, double scale, const Region& original,
                                    double collapse_tolerance, const Context& ctx);

}  // namespace paraquad::cvt_detail
