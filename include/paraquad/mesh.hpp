/// @file paraquad/mesh.hpp
/// Meshing a region into quadrilaterals (the command line's `paraquad mesh`), the mesh, its
/// quality figures, and its files.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "paraquad/error.hpp"
#include "paraquad/region.hpp"

namespace paraquad {
namespace detail {
struct MeshData;
}
inline namespace api {

/// The options of `paraquad mesh`. The common ones are fields; any other option of the
/// command line (docs/OPTIONS.md) goes into `arguments` as it would be typed, e.g.
/// {"--grade", "0.1", "--keep-features"}. The same options give the same mesh, bitwise, as
/// the command line, whatever the number of threads.
struct MeshOptions {
  std::string method = "cvt-gp";       ///< none (one front), cvt-gp, cvt, metis, madd, exact
  int k = 16;                          ///< parts (partitioned methods)
  double size = 0.0;                   ///< target edge length; 0: the command line's default
  double size_min = 0.0;               ///< graded: size at the boundary (with size_max)
  double size_max = 0.0;               ///< graded: largest size
  int threads = 0;                     ///< 0: every core
  std::uint64_t seed = 0;              ///< the CVT's seed
  std::string output;                  ///< a file to write as `-o` does ("" for none)
  std::string report;                  ///< a report file to write as `--report` does
  std::vector<std::string> arguments;  ///< any further command-line options
};

/// An all-quadrilateral mesh. Arrays are contiguous and live as long as the Mesh (or a copy
/// of it: the data is shared).
class PARAQUAD_API Mesh {
 public:
  /// The number of points.
  std::int64_t n_points() const;
  /// The number of quads.
  std::int64_t n_quads() const;
  /// n_points() × 2 coordinates: x0, y0, x1, y1, ...
  const double* points() const;
  /// n_quads() × 4 vertex indices (0-based), each quad counter-clockwise.
  const std::int64_t* quads() const;
  /// Per quad: the part that meshed it (0 for --method none).
  const std::int32_t* part() const;
  /// Per point: 0 inside, else the boundary tag of the region segment it lies on.
  const std::int32_t* point_tag() const;
  /// The command line's --report (SPEC §4) as JSON text; "" for a mesh read from a file.
  const std::string& report_json() const;
  /// The CRS of the coordinates, "" for model units.
  const std::string& crs() const;
  /// Writes the mesh; the format follows the extension as for `-o` (.msh, .vtu, .gr3, .14,
  /// .2dm, .nc; see docs/FORMATS.md). Throws InvalidInput for an unknown extension or a
  /// path that cannot be written (no partial file is left).
  void write(const std::string& path) const;

  /// For the library's implementation: a mesh holding `data`.
  explicit Mesh(std::shared_ptr<detail::MeshData> data);
  /// For the library's implementation: what the mesh holds.
  const detail::MeshData& data() const { return *data_; }

 private:
  std::shared_ptr<detail::MeshData> data_;
};

/// Meshes `region` as `paraquad mesh` does with `options`. The call runs on the caller's
/// thread and `options.threads` workers. Throws InvalidInput for options that do not go
/// together, InvalidRegion when the region cannot be meshed as given (--keep-features), and
/// Error for an internal failure (an invalid mesh is never returned).
PARAQUAD_API Mesh mesh(const Region& region, const MeshOptions& options = {});

/// Reads a quad mesh from a Gmsh .msh file (2.2 or 4.1, ASCII or binary). Throws
/// InvalidInput naming the file and what is wrong.
PARAQUAD_API Mesh read_mesh(const std::string& path);

/// The validity and quality figures of a mesh (SPEC §2), as the report's "mesh" block.
struct Quality {
  std::int64_t n_points = 0;                ///< points of the mesh
  std::int64_t n_quads = 0;                 ///< quads of the mesh
  bool valid = false;                       ///< valid as SPEC §2 defines it
  std::vector<std::string> problems;        ///< why not valid, one line each
  std::int64_t inverted = 0;                ///< quads with a corner of non-positive area
  double sj_mean = 0.0;                     ///< mean scaled Jacobian
  double sj_std = 0.0;                      ///< its standard deviation
  double sj_min = 0.0;                      ///< the worst quad's scaled Jacobian
  std::int64_t singularities = 0;           ///< interior vertices of valence other than 4
  std::int64_t singularities_boundary = 0;  ///< boundary vertices off their ideal valence
  std::string json;                         ///< the whole "mesh" block, as JSON text
};

/// Quality of `n_quads` quads (4 indices each, 0-based, into `n_points` x, y pairs).
/// Throws InvalidInput for an index out of range.
PARAQUAD_API Quality quality(const double* points, std::int64_t n_points, const std::int64_t* quads,
                             std::int64_t n_quads);

}  // namespace api
}  // namespace paraquad
