// paraquad — open (ocean) boundaries from a vector file of lines (--open-boundary): the
// region's boundary segments that lie along the lines get the open boundary tag, which the
// model grids write as open segments (io/mesh_sections.hpp, ModelGridOptions::open_tag).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "region/region.hpp"

namespace paraquad {

/// What mark_open_boundary did, for the report and the log.
struct OpenBoundaryMarking {
  std::int64_t lines = 0;     ///< line strings read
  std::int64_t segments = 0;  ///< boundary segments tagged open
  double length = 0.0;        ///< their total length
  std::vector<std::string> notes;  ///< the reader's, for the log
};

/// Tags `tag` on every boundary segment of `region` whose two ends and midpoint all lie
/// within `tolerance` (region units; 0: 1e-9 of the region's bounding-box diagonal) of a
/// line of `lines_path` (any vector file GDAL reads; LineString / MultiLineString features,
/// transformed to region.crs when the file has a CRS; with `attribute`, only the features
/// whose attribute of that name is set and true). Throws InputError naming the file
/// when it cannot be read, has no line, or no boundary segment lies along its lines.
OpenBoundaryMarking mark_open_boundary(Region& region, const std::string& lines_path,
                                       double tolerance, std::int32_t tag,
                                       const std::string& attribute = "");

}  // namespace paraquad
