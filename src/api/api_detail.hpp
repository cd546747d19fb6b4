// paraquad library — what the public handles (include/paraquad) hold, and the one way the
// library runs a command: the command line's own code (app/), given its options as typed,
// in a quiet session of one process.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "quadmesh/quad_mesh.hpp"
#include "region/region.hpp"

namespace paraquad::detail {

// The public API (include/paraquad) declares paraquad::Region too, in an inline namespace:
// once its headers are included, `paraquad::Region` names both. The library's sources
// include them last and name the stages' types by these aliases.
using InternalRegion = ::paraquad::Region;

/// A validated region.
struct RegionData {
  InternalRegion region;
};

/// A mesh and the report of the run that made it.
struct MeshData {
  paraquad::QuadMesh mesh;
  std::string report_json;
  std::int32_t open_tag = 0;  ///< the model grids' open-boundary tag (Mesh::write)
};

/// What a command gave back.
struct CommandResult {
  nlohmann::json report;
  paraquad::QuadMesh mesh;
  std::int32_t open_tag = 0;
  nlohmann::json parts;
};

/// Runs `command` ("mesh" or "partition") on `region` with `arguments` as typed after the
/// input on the command line, through the options table (so every check and default is the
/// command line's). Throws api::InvalidInput / api::InvalidRegion / api::Error.
CommandResult run_command(const std::string& command, const InternalRegion& region,
                          const std::vector<std::string>& arguments);

/// Runs `body`, turning the stages' exceptions into the API's: InputError into
/// InvalidInput (or InvalidRegion when `region_errors`), anything else into Error.
void translate_errors(bool region_errors, const std::function<void()>& body);

/// "%.17g" of a number, as an argument (exact round trip through the options parser).
std::string number_argument(double value);

/// The arguments mesh() and partition() share: --method, -k, then --size, --threads,
/// --seed and -o when set (non-zero, non-empty).
std::vector<std::string> common_arguments(const std::string& method, int k, double size,
                                          int threads, std::uint64_t seed,
                                          const std::string& output);

}  // namespace paraquad::detail
