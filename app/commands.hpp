// paraquad CLI — the subcommands. Each returns the process exit status (SPEC §3) and
// throws InputError / InternalError for main() to turn into a message and a status.
#pragma once

#include <optional>
#include <vector>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/context.hpp"
#include "cvt/cvt.hpp"
#include "options.hpp"
#include "partition/partition.hpp"
#include "pipeline/exchange.hpp"
#include "progress.hpp"
#include "quadmesh/mesher.hpp"
#include "quadmesh/quad_mesh.hpp"
#include "quadmesh/fidelity.hpp"
#include "quadmesh/quality.hpp"
#include "region/region.hpp"
#include "region/validate.hpp"
#include "sizing/size_field.hpp"

namespace paraquad::cli {

/// What a library call (src/api) takes back from a command instead of its printed summary:
/// the command's report and, for `mesh`, the whole mesh (gathered from its parts).
struct JobCapture {
  nlohmann::json report;
  QuadMesh mesh;
  std::int32_t open_tag = 0;  ///< the model grids' open-boundary tag the run used
  /// `partition`: per polygon of a part {"part": p, "rings": [[[x, y], ...], ...]}, outer
  /// ring first.
  nlohmann::json parts;
};

/// What every command shares: the stage context, the progress display, the notes the
/// stages left (printed on stderr, and kept in the report).
struct Session {
  Context ctx;
  ProgressDisplay progress;
  std::vector<std::string> notes;
  /// The processes of the job: one (InProcessExchange), or the ranks of mpirun.
  Exchange* exchange = nullptr;
  /// A region given in memory (the library's): load_region takes it instead of reading.
  const Region* given_region = nullptr;
  /// Set by the library: the command fills it and prints nothing on stdout.
  JobCapture* capture = nullptr;
  /// `quiet`: the notes are kept (in the report) but not printed, and no progress is shown.
  explicit Session(bool quiet = false);
};

int run_info(const Options& options, Session& session);
int run_quality(const Options& options, Session& session);
int run_mesh(const Options& options, Session& session);
int run_partition(const Options& options, Session& session);

/// Reads `input` (a file or builtin:NAME, with the --layer and --crs options) and
/// validates it, recording timing["read"] and timing["validate"] (and their CPU seconds in
/// `cpu`, when given). Throws InputError.
Region load_region(const std::string& input, const Options& options, Session& session,
                   nlohmann::json& timing, ValidationSummary* summary = nullptr,
                   nlohmann::json* cpu = nullptr);

/// "A,B,..." as exactly `n` finite numbers, or nothing (for --domain, --seed-point, --zoom).
std::optional<std::vector<double>> parse_numbers(const std::string& text, std::size_t n);

/// --zoom X0,Y0,X1,Y1 as a window (empty text: none). Throws InputError unless it is four
/// numbers with X0 < X1 and Y0 < Y1.
std::optional<Box> zoom_window(const std::string& text);

/// The report's "input" block for a validated region.
nlohmann::json input_json(const Region& region);
/// The report's "mesh" block (SPEC §4 keys, then validity).
nlohmann::json mesh_json(const MeshQuality& quality);
/// The report's "partition" block (SPEC §2 figures; R_W null when infinite).
nlohmann::json partition_json(const PartitionFigures& figures);
/// The report's "cvt" block; `pieces` = cells of the tessellation.
nlohmann::json cvt_json(const CvtResult& cvt, std::int64_t pieces);
/// --max-quads 0: physical memory / this (bytes per quad at peak, with a margin).
inline constexpr double kBytesPerQuadBudget = 200.0;
/// The graded size field the options ask for (--size-min/--size-max and the rules), or
/// none (uniform). Throws InputError for options that do not go together.
struct CliSizing {
  std::shared_ptr<const GridSizeField> field;
  SizeFieldStats stats;
};
CliSizing build_cli_sizing(const Options& options, const Region& region, Session& session);
/// The report's "sizing" block: the settled sizing, the quad estimate, the edge/size
/// ratios of the mesh, the field's figures.
nlohmann::json sizing_json(const CliSizing& sizing, const Sizing& settled,
                           const QuadEstimate& estimate, const EdgeSizeRatios& ratios);

/// The report's "fidelity" block (SPEC §4): the mesh boundary against the input region.
nlohmann::json fidelity_json(const Fidelity& fidelity);
/// Writes the report atomically (or to stdout for "-").
void write_report(const std::string& path, const nlohmann::json& report);

}  // namespace paraquad::cli
