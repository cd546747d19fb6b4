// paraquad — the interface between the OGR reader module and the rest of paraquad.
//
// GDAL and its ~130 dependent shared libraries cost every process about 31 MB of resident
// memory at start (relocations and static constructors), whether or not it reads a GIS
// file: more than the whole mesh of a 10^5-quad region. So the OGR reader is a loadable
// module (libparaquad_ogr.so, built beside the binary) that read_ogr opens with dlopen only
// when an input is neither built-in nor Triangle .poly. The module knows nothing of
// paraquad's libraries: it hands back plain rings, and read_ogr builds the Region.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace paraquad::ogr_module {

/// One ring as read (closing point dropped), already projected.
struct Ring {
  std::int64_t feature = -1;  ///< OGR feature id
  std::int32_t polygon = 0;   ///< polygon index within a MultiPolygon feature
  std::int32_t ring = 0;      ///< ring index within its polygon (0 = its outer ring)
  bool is_hole = false;
  std::vector<double> xy;  ///< x0, y0, x1, y1, …
};

/// What the module returns: rings, the CRS name, notes for the user, or an error.
struct Result {
  std::vector<Ring> rings;
  std::string crs;                 ///< as Region::crs
  std::vector<std::string> notes;  ///< for Context::log, in order
  std::string error;               ///< non-empty: the input cannot be read (an InputError)
};

/// The module's one entry point (extern "C", so that dlsym finds it by this name): reads
/// `path` (layer "" = the first; target_crs "" = automatic) into `out`. Never throws.
using ReadFunction = void (*)(const char* path, const char* layer, const char* target_crs,
                              Result* out);
inline constexpr const char* kReadSymbol = "paraquad_ogr_read_v1";

}  // namespace paraquad::ogr_module
