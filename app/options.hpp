// paraquad CLI — the one options table. It registers every option with CLI11, fills the
// report's "params" block, and prints the options reference (docs/OPTIONS.md).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace paraquad::cli {

/// Every option's value, whatever the command.
struct Options {
  std::string input;
  std::string output;
  std::string report;
  std::string picture;
  int picture_size = 1600;
  std::string zoom;  ///< --zoom X0,Y0,X1,Y1: the mesh picture's window
  std::string layer;
  std::string crs;
  std::string domain;      ///< --domain W,S,E,N | AREA: the input is land, mesh the water
  std::string seed_point;  ///< --seed-point X,Y: the water piece to keep
  std::string region;
  double area_rtol = 1e-9;  ///< quality --region: the area difference still valid
  std::string method;       ///< "" until parsed: then the command's default (default_method)
  int k = 16;
  std::int64_t cells = 4000;
  int cvt_iterations = 100;
  double imbalance = 0.045;
  double angle_weight = 0.2;
  std::uint64_t seed = 0;
  int threads = 0;  ///< 0: every core
  double size = 0.0;
  double size_min = 0.0;  ///< graded: --size-min and --size-max
  double size_max = 0.0;
  double grade = 0.2;
  int cells_across = -1;  ///< -1: 3 when graded
  bool no_boundary_grading = false;
  std::string size_field;  ///< a raster of sizes (metres)
  std::string depth;       ///< a DEM for --wavelength
  double wavelength = 0.0;
  double depth_sign = 1.0;
  double depth_search = 0.0;
  std::string output_crs;  ///< --output-crs: the CRS of the mesh file's coordinates
  std::string open_boundary;  ///< --open-boundary LINES: open boundaries along these lines
  double open_tolerance = 0.0;  ///< --open-tolerance D (0: 1e-9 of the region's diagonal)
  std::string open_attribute;   ///< --open-attribute NAME: the lines' field marking them
  int open_marker = 0;  ///< --open-marker M: boundary tag of the open (ocean) boundary  ///< --depth-search R: the search for a node without a depth
  std::string picture_size_field;
  double max_quads = 0.0;  ///< 0: what fits in memory (kBytesPerQuadBudget)
  bool resample = false;
  double feature_angle = 20.0;
  bool keep_features = false;  ///< mesh: refuse a region whose features the mesh would close
  std::string msh_version = "4.1";
  bool binary = false;
  bool split = false;
  bool seamless = false;  ///< mesh: separators along the parts' shared lattice (issue 25)
};

/// One row of the table.
struct OptionSpec {
  std::string flags;                  ///< CLI11 flag names, e.g. "-o,--output"
  std::string value_name;             ///< "FILE", or "" for a flag
  std::string help;                   ///< one sentence
  std::string default_text;           ///< "" when there is no default
  std::vector<std::string> commands;  ///< the subcommands that take it
  std::string report_key;             ///< key in the report's params, or "" if not reported
  bool positional = false;
  std::function<CLI::Option*(CLI::App&, Options&, const OptionSpec&)> add;
  std::function<nlohmann::json(const Options&)> value;
};

/// The --method a command uses when none is given: cvt-gp (SPEC §1).
std::string default_method(const std::string& command);

/// The --method values a command accepts.
std::vector<std::string> accepted_methods(const std::string& command);

/// The table, in the order --help lists the options.
const std::vector<OptionSpec>& option_table();

/// Registers the table's options that `command` takes on `app`.
void add_options(CLI::App& app, const std::string& command, Options& options);

/// The report's "params" block for `command`: every reported option it takes.
nlohmann::json params_json(const std::string& command, const Options& options);

/// The options reference in Markdown (the content of docs/OPTIONS.md).
std::string options_markdown();

}  // namespace paraquad::cli
