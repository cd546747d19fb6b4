/// @file paraquad/region.hpp
/// Regions: read from a file (Triangle .poly, GeoJSON, any OGR format, `builtin:NAME`) or
/// made from rings of coordinates, and validated (SPEC §1.1).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "paraquad/error.hpp"

namespace paraquad {
namespace detail {
struct RegionData;
}
inline namespace api {

/// A ring: its vertices in order, closed implicitly (the last joins the first).
using Ring = std::vector<std::array<double, 2>>;

/// A validated region: outer rings counter-clockwise, holes clockwise, no two rings
/// crossing or touching. Cheap to copy (the data is shared and never changes).
class PARAQUAD_API Region {
 public:
  /// The number of rings.
  std::int64_t n_rings() const;
  /// The number of boundary segments (= vertices) over every ring.
  std::int64_t n_segments() const;
  /// Ring `r` (0 <= r < n_rings()), oriented as validation left it.
  Ring ring(std::int64_t r) const;
  /// True when ring `r` is a hole (an island of a coast, a bolt hole of a plate).
  bool is_hole(std::int64_t r) const;
  /// The region's area (outer rings minus holes).
  double area() const;
  /// The file name, `builtin:NAME`, or the name given to region_from_rings.
  std::string source() const;
  /// The CRS of the coordinates (e.g. "EPSG:6372"), or "" for model units.
  std::string crs() const;

  /// For the library's implementation: a region holding `data`.
  explicit Region(std::shared_ptr<const detail::RegionData> data);
  /// For the library's implementation: what the region holds.
  const detail::RegionData& data() const { return *data_; }

 private:
  std::shared_ptr<const detail::RegionData> data_;
};

/// How a region file is read: the command line's --layer and --crs (--domain and
/// --seed-point go into mesh()'s and partition()'s `arguments`).
struct ReadOptions {
  std::string layer;  ///< OGR layer (a GeoPackage's), "" for the first
  std::string crs;    ///< the CRS to project a lon/lat input to, "" for the default
};

/// Reads and validates the region in `path` (a file or `builtin:NAME`, e.g.
/// `builtin:key:20000`). Throws InvalidRegion naming the file, ring and vertex.
PARAQUAD_API Region read_region(const std::string& path, const ReadOptions& options = {});

/// Makes and validates a region from `rings` (any order: which rings are holes follows from
/// their nesting, an outer ring's holes inside it, islands in those holes outer again).
/// `name` stands for the file in messages and reports; `crs` as Region::crs. Throws
/// InvalidRegion naming `name`, the ring (0-based, in the order given) and the vertex.
PARAQUAD_API Region region_from_rings(const std::vector<Ring>& rings,
                                      const std::string& name = "rings",
                                      const std::string& crs = "");

}  // namespace api
}  // namespace paraquad
