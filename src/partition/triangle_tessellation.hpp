// paraquad — the tessellation the METIS baseline partitions (SPEC §1, `metis`): a
// boundary-conforming Delaunay triangulation of the region at size h, one cell per triangle.
#pragma once

#include "tessellation/tessellation.hpp"
#include "region/region.hpp"
#include "region/sizing.hpp"

namespace paraquad {

/// Triangulates the validated region with boundary spacing and interior point spacing
/// ≈ h (the quad mesher's boundary preparation and interior points, then CGAL's
/// constrained Delaunay triangulation): cells are the triangles (counter-clockwise), their
/// vertices shared. h <= 0: the mean boundary segment length.
Tessellation triangle_tessellation(const Region& region, const Sizing& sizing);

}  // namespace paraquad
