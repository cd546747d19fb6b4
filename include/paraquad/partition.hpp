/// @file paraquad/partition.hpp
/// Cutting a region into k parts (the command line's `paraquad partition`).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "paraquad/error.hpp"
#include "paraquad/region.hpp"

namespace paraquad {
inline namespace api {

/// The options of `paraquad partition`; others go into `arguments` as typed on the command
/// line (e.g. {"--cells", "8000"}).
struct PartitionOptions {
  std::string method = "cvt-gp";  ///< cvt-gp, cvt, metis, madd, exact
  int k = 16;                     ///< parts
  double size = 0.0;              ///< the mesh size the work is estimated for (0: the default)
  int threads = 0;                ///< 0: every core
  std::uint64_t seed = 0;         ///< the CVT's seed
  std::string output;             ///< a GeoJSON of the parts to write as `-o` does ("" for none)
  std::vector<std::string> arguments;  ///< any further command-line options
};

/// One polygon of a part: its outer ring first, then its holes.
struct PartPolygon {
  std::int32_t part = 0;    ///< the part (0 .. k - 1)
  std::vector<Ring> rings;  ///< outer ring (counter-clockwise), then its holes
};

/// The parts and the figures of SPEC §2.
struct PartitionResult {
  std::vector<PartPolygon> polygons;  ///< the parts' polygons, part by part
  std::string report_json;            ///< the command line's --report, as JSON text
};

/// Cuts `region` into `options.k` parts as `paraquad partition` does. Throws as mesh().
PARAQUAD_API PartitionResult partition(const Region& region, const PartitionOptions& options = {});

}  // namespace api
}  // namespace paraquad
