// paraquad — the interface between the OGR reader module and the rest of paraquad.
//
// GDAL and its ~130 dependent shared libraries cost every process about 31 MB of resident
// memory at start (relocations and static constructors), whether or not it reads a GIS
// file: more than the whole mesh of a 10^5-quad region. So the OGR reader is a loadable
// module (libparaquad_ogr.so, built beside the binary) that read_ogr opens with dlopen only
// when an input is neither built-in nor Triangle .poly. The module knows nothing of
// paraquad's libraries: it hands back plain rings, and read_ogr builds the Region.
// Size rasters (io/size_raster.hpp) go through it too: a band read whole into memory, and
// points transformed between two CRSs (raster_module.cpp).
#pragma once

#include <array>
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

/// Reads the LineString and MultiLineString features of `path`'s first layer into `out`
/// (each line string a Ring, open: no closing point dropped), transformed to `region_crs`
/// when both it and the file have a CRS (else taken as they are); with an `attribute`
/// (not ""), only the features whose field of that name is set and not 0/false/no/empty
/// (the file lacking the field is an error). Never throws.
using ReadLinesFunction = void (*)(const char* path, const char* region_crs,
                                   const char* attribute, Result* out);
inline constexpr const char* kReadLinesSymbol = "paraquad_ogr_read_lines_v2";

/// Band 1 of a raster, read whole.
struct Raster {
  std::int64_t nx = 0, ny = 0;  ///< columns, rows
  /// GDAL's affine geotransform: x = g0 + col·g1 + row·g2, y = g3 + col·g4 + row·g5, with
  /// (col, row) the pixel coordinates ((0, 0) the top-left corner of the first cell).
  std::array<double, 6> geotransform{};
  /// Row after row from the top: nx · ny values, NaN where the band has its nodata value
  /// or a non-finite one. Single precision: 1 GiB at the largest raster accepted.
  std::vector<float> values;
  std::string crs_wkt;   ///< the raster's CRS (WKT), or "" when it declares none
  std::string crs_name;  ///< the same for messages ("EPSG:4326"), or ""
  /// True when the region's points must be transformed to the raster's CRS (both CRSs set
  /// and not the same): with transform_points(region_crs, crs_wkt, …).
  bool transform = false;
  std::string error;  ///< non-empty: the raster cannot be used (an InputError)
};

/// Reads band 1 of the raster `path` into `out`, refusing one of more than `max_cells`
/// cells; `region_crs` (user input: "EPSG:6372", WKT, PROJ; "" for model units) decides
/// Raster::transform, and a transformation from it to the raster's CRS is made once to
/// check that there is one. Never throws.
using RasterReadFunction = void (*)(const char* path, const char* region_crs,
                                    std::int64_t max_cells, Raster* out);
inline constexpr const char* kRasterReadSymbol = "paraquad_raster_read_v1";

/// Transforms n points in place from CRS `from` to CRS `to` (user input or WKT; both in
/// GIS axis order, x = longitude/easting) with a transformation made for this call alone,
/// so that threads may call it at once. A point that cannot be transformed becomes NaN.
/// `error` gets a message (and the points are left as they are) when no transformation
/// between the two can be made. Never throws.
using TransformFunction = void (*)(const char* from, const char* to, std::int64_t n, double* x,
                                   double* y, std::string* error);
inline constexpr const char* kTransformSymbol = "paraquad_transform_points_v1";

/// A UGRID-1.0 netCDF file's content (io/mesh_ugrid.cpp fills it, ugrid_module.cpp writes
/// it): every id 0-based here, written 1-based (start_index 1, as the model grids).
struct UgridMesh {
  std::vector<double> node_x, node_y;
  std::vector<double> node_z;              ///< bed level, positive up: minus the node depth
  std::vector<std::int32_t> face_nodes;    ///< 4 per face, counter-clockwise
  std::vector<std::int32_t> edge_nodes;    ///< 2 per edge
  std::vector<double> face_x, face_y;      ///< each face's centroid
  std::vector<std::int32_t> boundary_nodes;     ///< 2 per boundary edge, segment by segment
  std::vector<std::int8_t> boundary_type;       ///< per boundary edge: 0 mainland, 1 island, 2 open
  std::vector<std::int32_t> boundary_segment;   ///< per boundary edge: its segment, from 1
  std::string crs;     ///< the coordinates' CRS (user input: "EPSG:6372", PROJ, WKT); "" none
  std::string source;  ///< the global attribute `source` ("paraquad VERSION")
};

/// Writes `mesh` into the netCDF file `path` (64-bit offset format: the same bytes for the
/// same mesh). `error` gets a message when it cannot (the file may then be partial: the
/// caller writes to a temporary name). Never throws.
using UgridWriteFunction = void (*)(const char* path, const UgridMesh* mesh, std::string* error);
inline constexpr const char* kUgridWriteSymbol = "paraquad_ugrid_write_v1";

}  // namespace paraquad::ogr_module
