// paraquad — the water to mesh from shoreline data (--domain): modellers start from land
// polygons (GSHHG, OpenStreetMap land polygons, a national shoreline) and the area they
// model, not from a ready water polygon. The water is the domain minus the land, computed
// exactly (CGAL's Boolean set operations on an exact-constructions kernel); the domain's
// edges become open boundary, the shorelines land.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/geometry.hpp"
#include "region/region.hpp"

namespace paraquad {

/// The boundary tag of the water region's segments on the domain's edges (the open sea; the
/// Gulf of Mexico .poly's marker for its artificial boundary too).
inline constexpr std::int32_t kDomainEdgeTag = 2;

/// What water_region kept and dropped.
struct WaterRegion {
  Region region;                       ///< the kept water piece (not validated yet)
  std::int64_t land_polygons = 0;      ///< land polygons (outer rings) read
  std::int64_t pieces = 0;             ///< water pieces the domain minus the land has
  std::int64_t pieces_dropped = 0;     ///< not connected to the kept one
  double area_kept = 0.0, area_dropped = 0.0;
  std::int64_t open_segments = 0;      ///< segments on the domain's edges (tag kDomainEdgeTag)
  std::vector<std::string> notes;      ///< for the log, in order
};

/// The domain `box` (xmin, ymin, xmax, ymax) as a region of one counter-clockwise ring.
Region box_region(const Box& box, const std::string& crs);

/// The water inside `domain` (its outer rings minus its holes) and outside every polygon of
/// `land` (each outer ring with the holes that follow it: lakes are land's holes), as one
/// connected piece: the one containing `seed`, else the largest; the others are dropped and
/// said in the notes. Segments on the domain's edges get kDomainEdgeTag, shorelines 1. The
/// region keeps land's CRS and is named after it. Throws InputError naming the ring when a
/// land or domain ring is not simple, when the domain does not meet the water, or when no
/// piece contains `seed`.
WaterRegion water_region(const Region& land, const Region& domain,
                         std::optional<Point> seed = std::nullopt);

}  // namespace paraquad
