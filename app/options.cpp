#include "options.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "pipeline/partition_region.hpp"
#include "render/render.hpp"

namespace paraquad::cli {

namespace {

/// A table row bound to one field of Options.
template <class T>
OptionSpec row(T Options::*field, std::string flags, std::string value_name, std::string help,
               std::string default_text, std::vector<std::string> commands,
               std::string report_key = "", bool positional = false) {
  OptionSpec spec{std::move(flags),
                  std::move(value_name),
                  std::move(help),
                  std::move(default_text),
                  std::move(commands),
                  std::move(report_key),
                  positional,
                  nullptr,
                  nullptr};
  spec.add = [field](CLI::App& app, Options& o, const OptionSpec& s) -> CLI::Option* {
    if constexpr (std::is_same_v<T, bool>) {
      return app.add_flag(s.flags, o.*field, s.help);
    } else {
      auto* opt = app.add_option(s.flags, o.*field, s.help);
      if (!s.value_name.empty()) opt->type_name(s.value_name);
      return opt;
    }
  };
  spec.value = [field](const Options& o) { return nlohmann::json(o.*field); };
  return spec;
}

}  // namespace

std::string default_method(const std::string&) { return "cvt-gp"; }

std::vector<std::string> accepted_methods(const std::string& command) {
  auto methods = partition_methods();
  if (command == "mesh") methods.push_back("none");
  return methods;
}

const std::vector<OptionSpec>& option_table() {
  static const std::vector<OptionSpec> table = [] {
    std::vector<OptionSpec> t;
    t.push_back(row(&Options::input, "INPUT", "INPUT",
                    "The region: a vector file GDAL reads (GeoJSON, Shapefile, GeoPackage, KML, "
                    "...), a Triangle .poly, or builtin:key[:N] / builtin:pipe[:N].",
                    "", {"info", "mesh", "partition"}, "", true));
    t.push_back(row(&Options::input, "MESH", "MESH",
                    "A quad mesh: Gmsh MSH 4.1 or 2.2, ASCII or binary.", "", {"quality"}, "",
                    true));
    t.push_back(row(&Options::output, "-o,--output", "FILE",
                    "info: write the validated, normalised region (.geojson or .poly); mesh: "
                    "write the mesh (.msh, .vtu, or a coastal model grid: .gr3 SCHISM, .14 "
                    "ADCIRC, .2dm SMS, .nc UGRID netCDF); partition: write the parts (.geojson, one feature per "
                    "part).",
                    "", {"info", "mesh", "partition"}));
    t.push_back(row(&Options::method, "--method", "M",
                    "Partition method: cvt-gp (the L_p-CVT's dual graph cut by recursive "
                    "bisection), cvt (k CVT cells, each a part), metis (a triangulation at size h "
                    "cut by METIS k-way), madd (medial-axis domain decomposition), exact (the "
                    "geometry-integrated model solved by CBC, --cells 200 at most); mesh also "
                    "takes none (the "
                    "whole region meshed by one front, the sequential algorithm).",
                    "cvt-gp", {"mesh", "partition"}, "method"));
    t.push_back(
        row(&Options::k, "-k,--parts", "K", "Number of parts.", "16", {"partition", "mesh"}, "k"));
    t.push_back(row(&Options::cells, "--cells", "N",
                    "CVT cells for cvt-gp (the dual graph's nodes).", "4000", {"partition", "mesh"},
                    "cells"));
    t.push_back(row(&Options::cvt_iterations, "--cvt-iterations", "N",
                    "L-BFGS iterations of the CVT at most (it stops earlier when the gradient "
                    "has fallen by 1e-6).",
                    "100", {"partition", "mesh"}, "cvt_iterations"));
    t.push_back(row(&Options::imbalance, "--imbalance", "E",
                    "Every part's area within (1 ± E) × its target. The default keeps R_W "
                    "below 1.10, well inside SPEC's ±10 % (E = 0.10 allows R_W up to 1.22).",
                    "0.045", {"partition", "mesh"}, "imbalance"));
    t.push_back(row(&Options::angle_weight, "--angle-weight", "L",
                    "cvt-gp and exact: weight of the separator-angle term (0: off), in units of "
                    "the mean shared edge length per radian. The default lowers δθ by 2-34 % on "
                    "the key, the pipe and the Gulf (k = 16-128) with R_W and R_C within 2 % "
                    "(bench/RESULTS.md).",
                    "0.2", {"partition", "mesh"}, "angle_weight"));
    t.push_back(row(&Options::seed, "--seed", "S",
                    "Seed of every random choice (the CVT grid's jitter, METIS).", "0",
                    {"partition", "mesh"}, "seed"));
    t.push_back(row(&Options::threads, "--threads", "T",
                    "Worker threads (0: every core). The output does not depend on it.", "0",
                    {"partition", "mesh"}, "threads"));
    t.push_back(row(&Options::size, "--size", "H",
                    "Target quad edge length h (default: the mean input boundary segment length); "
                    "partition --method metis: the triangles' size.",
                    "mean segment", {"mesh", "partition"}, "size"));
    t.push_back(row(&Options::size_min, "--size-min", "HMIN",
                    "Graded mesh: the smallest size, at the boundary (with --size-max; instead "
                    "of --size).",
                    "", {"mesh", "partition"}, "size_min"));
    t.push_back(row(&Options::size_max, "--size-max", "HMAX",
                    "Graded mesh: the largest size, offshore.", "", {"mesh", "partition"},
                    "size_max"));
    t.push_back(row(&Options::grade, "--grade", "G",
                    "Graded mesh: the bound on the size's growth |∇h| (the field is limited to "
                    "it by a sweep on a background grid).",
                    "0.2", {"mesh", "partition"}, "grade"));
    t.push_back(row(&Options::cells_across, "--cells-across", "N",
                    "Graded mesh: at least N quads across every channel, inlet and gap between "
                    "islands (h <= local width / N, the width from the medial axis); 0: off.",
                    "3 when graded", {"mesh", "partition"}, "cells_across"));
    t.push_back(row(&Options::no_boundary_grading, "--no-boundary-grading", "",
                    "Graded mesh: no distance rule (h = HMIN at the boundary growing at the "
                    "gradation rate); the size then comes from the other rules and HMAX.",
                    "off", {"mesh", "partition"}, "no_boundary_grading"));
    t.push_back(row(&Options::size_field, "--size-field", "RASTER",
                    "Graded mesh: sizes in metres from any raster GDAL reads (nodata: no bound "
                    "there), in the region's CRS or transformed to it.",
                    "", {"mesh", "partition"}, "size_field"));
    t.push_back(row(&Options::depth, "--depth", "DEM",
                    "A depth raster (any GDAL reads): the depth of every node in the mesh file "
                    "(bilinear, times --depth-sign: the model grids' depth column, .msh node "
                    "data and .vtu point data \"depth\"), and with --wavelength the tidal size "
                    "rule.",
                    "", {"mesh", "partition"}, "depth"));
    t.push_back(row(&Options::wavelength, "--wavelength", "N",
                    "Graded mesh, with --depth: h <= T·sqrt(g·depth)/N, T = 12.42 h (the M2 "
                    "tide).",
                    "", {"mesh", "partition"}, "wavelength"));
    t.push_back(row(&Options::depth_sign, "--depth-sign", "S",
                    "With --depth: 1 when the DEM stores depths positive down, -1 when it stores "
                    "elevations.",
                    "1", {"mesh", "partition"}, "depth_sign"));
    t.push_back(row(&Options::depth_search, "--depth-search", "R",
                    "With --depth: a node outside the raster or on nodata takes the value found "
                    "nearest to it within R (probes on circles R/8 apart); with none there the "
                    "run stops (exit 2, naming the node).",
                    "0", {"mesh"}, "depth_search"));
    t.push_back(row(&Options::output_crs, "--output-crs", "CRS",
                    "Write the mesh file's coordinates in this CRS (e.g. EPSG:4326: SCHISM's "
                    "hgrid.ll, ADCIRC in lon/lat), transformed with PROJ; the report gives the "
                    "round trip's largest error. The mesh is made and measured in the region's "
                    "CRS.",
                    "", {"mesh"}, "output_crs"));
    t.push_back(row(&Options::open_boundary, "--open-boundary", "LINES",
                    "A vector file of lines (any GDAL reads): the boundary segments along them "
                    "(both ends and the midpoint within --open-tolerance) are open (ocean) "
                    "boundaries of the model grids, tagged --open-marker (or a new tag).",
                    "", {"mesh"}, "open_boundary"));
    t.push_back(row(&Options::open_tolerance, "--open-tolerance", "D",
                    "With --open-boundary: how far from the lines a boundary segment may lie "
                    "(region units; 0: 1e-9 of the region's diagonal, for lines taken from the "
                    "boundary itself).",
                    "0", {"mesh"}, "open_tolerance"));
    t.push_back(row(&Options::open_attribute, "--open-attribute", "NAME",
                    "With --open-boundary: only the line features whose attribute NAME is set "
                    "and true (not 0, false, no or empty) are open boundary.",
                    "", {"mesh"}, "open_attribute"));
    t.push_back(row(&Options::open_marker, "--open-marker", "M",
                    "Model grids (.gr3, .14, .2dm): the boundary segments tagged M (a .poly "
                    "segment marker) are open (ocean) boundaries, the rest land (mainland on "
                    "the outer ring, island on a hole); 0: all land.",
                    "0", {"mesh"}, "open_marker"));
    t.push_back(row(&Options::picture_size_field, "--picture-size-field", "P.png",
                    "Draw the size field: .png, .svg or .pdf.", "", {"mesh"}));
    t.push_back(row(&Options::max_quads, "--max-quads", "N",
                    "Refuse at once (exit 2, naming the narrowest place) a region whose "
                    "estimated quad count is above N (0: what fits in this machine's memory at "
                    "200 bytes per quad).",
                    "0", {"mesh"}, "max_quads"));
    t.push_back(row(&Options::resample, "--resample", "",
                    "Resample every boundary ring at spacing h, even where its segments lie "
                    "within [h/2, 2h].",
                    "off", {"mesh"}, "resample"));
    t.push_back(row(&Options::seamless, "--seamless", "",
                    "Partitioned meshing: every part lays the whole region's lattice and the "
                    "separators through open water run along its lines, so that the parts' "
                    "meshes join there without a seam of irregular vertices (uniform size "
                    "only; experimental).",
                    "off", {"mesh"}, "seamless"));
    t.push_back(row(&Options::feature_angle, "--feature-angle", "DEG",
                    "When resampling, keep every boundary vertex that turns by more than this.",
                    "20", {"mesh"}, "feature_angle"));
    t.push_back(row(&Options::keep_features, "--keep-features", "",
                    "Refuse (exit 2, naming the place) a region that the mesh would change: a "
                    "feature (slot, channel, notch) narrower than the boundary spacing closed "
                    "off by a chord, or a ring dropped. Without it such changes are made and "
                    "reported (the report's fidelity block, and a note).",
                    "off", {"mesh"}, "keep_features"));
    t.push_back(row(&Options::msh_version, "--msh-version", "V",
                    "Gmsh MSH version of the output: 4.1 or 2.2 (for older readers).", "4.1",
                    {"mesh"}));
    t.push_back(row(&Options::binary, "--binary", "", "Write MSH 4.1 in binary.", "off", {"mesh"}));
    t.push_back(row(&Options::split, "--split", "",
                    "Also write one file per part, OUT_N.msh|.vtu (and OUT.pvtu for .vtu).", "off",
                    {"mesh"}));
    t.push_back(row(&Options::region, "--region", "INPUT",
                    "Check the mesh against this region (boundary on it, one loop per ring, "
                    "same area).",
                    "", {"quality"}, "region"));
    t.push_back(
        row(&Options::area_rtol, "--area-rtol", "R",
            "With --region: the largest relative difference of the mesh's area from "
            "the region's that is valid. 1e-9 for a boundary kept as given; a "
            "resampled boundary cuts chords across the input (the Gulf at h = 2 km: "
            "3.5e-5), so pass about 1e-4 there (as with tests/tools/check.py's --area-rtol).",
            "1e-9", {"quality"}, "area_rtol"));
    t.push_back(row(&Options::layer, "--layer", "NAME",
                    "The OGR layer to read (default: the first).", "",
                    {"info", "quality", "mesh", "partition"}, "layer"));
    t.push_back(row(&Options::domain, "--domain", "W,S,E,N|AREA",
                    "The input is land (shoreline polygons): mesh the water inside this box (in "
                    "the region's CRS, as info prints its bounding box) or polygon file, the "
                    "domain minus the land; its edges are open boundary (tag 2), the "
                    "shorelines land; water pieces not connected to the largest (or to "
                    "--seed-point) are dropped, with a note.",
                    "", {"info", "mesh", "partition"}, "domain"));
    t.push_back(row(&Options::seed_point, "--seed-point", "X,Y",
                    "With --domain: keep the water piece containing this point.", "",
                    {"info", "mesh", "partition"}, "seed_point"));
    t.push_back(row(&Options::crs, "--crs", "CRS",
                    "Project the input to this CRS (e.g. EPSG:32615) instead of the automatic "
                    "local equal-area one used for lon/lat input.",
                    "", {"info", "quality", "mesh", "partition"}, "crs"));
    t.push_back(row(&Options::report, "--report", "R.json",
                    "Write the JSON report (SPEC §4) instead of the summary on stdout.", "",
                    {"info", "quality", "mesh", "partition"}));
    t.push_back(row(&Options::picture, "--picture", "FILE", "Draw a picture: .png, .svg or .pdf.",
                    "", {"info", "quality", "mesh", "partition"}));
    t.push_back(row(&Options::picture_size, "--picture-size", "PX",
                    fmt::format("Long side of the picture in pixels ({} to {}).", kMinPictureSide,
                                kMaxPictureSide),
                    "1600", {"info", "quality", "mesh", "partition"}));
    t.push_back(row(&Options::zoom, "--zoom", "X0,Y0,X1,Y1",
                    "Draw the mesh picture of this window only (region coordinates), at the "
                    "picture's full size: the quads' edges where they are too small to see "
                    "whole.",
                    "", {"quality", "mesh"}, "zoom"));
    return t;
  }();
  return table;
}

void add_options(CLI::App& app, const std::string& command, Options& options) {
  for (const auto& spec : option_table()) {
    if (std::find(spec.commands.begin(), spec.commands.end(), command) == spec.commands.end())
      continue;
    auto* opt = spec.add(app, options, spec);
    if (spec.positional) opt->required();
    if (spec.flags == "--method") opt->check(CLI::IsMember(accepted_methods(command)));
    if (spec.flags == "-k,--parts") opt->check(CLI::Range(1, 1 << 24));
    if (spec.flags == "--cells") opt->check(CLI::Range(std::int64_t{1}, std::int64_t{1} << 28));
    if (spec.flags == "--cvt-iterations") opt->check(CLI::Range(0, 100000));
    if (spec.flags == "--imbalance") opt->check(CLI::Range(0.0, 1.0));
    if (spec.flags == "--angle-weight") opt->check(CLI::Range(0.0, 100.0));
    if (spec.flags == "--threads") opt->check(CLI::Range(0, 4096));
    if (spec.flags == "--msh-version") opt->check(CLI::IsMember({"4.1", "2.2"}));
    if (spec.flags == "--size") opt->check(CLI::NonNegativeNumber);
    if (spec.flags == "--feature-angle") opt->check(CLI::Range(0.0, 180.0));
    if (spec.flags == "--size-min" || spec.flags == "--size-max" || spec.flags == "--max-quads" ||
        spec.flags == "--wavelength" || spec.flags == "--depth-search")
      opt->check(CLI::NonNegativeNumber);
    if (spec.flags == "--grade") opt->check(CLI::Range(1e-3, 10.0));
    if (spec.flags == "--cells-across") opt->check(CLI::Range(0, 1000));
    if (spec.flags == "--open-marker") opt->check(CLI::Range(0, 2147483647));
    if (spec.flags == "--depth-sign") opt->check(CLI::IsMember({"1", "-1"}));
    if (spec.flags == "--area-rtol") opt->check(CLI::Range(0.0, 1.0));
    // At parse time, not when drawing: a refusal then would leave the mesh file written.
    if (spec.flags == "--picture-size") opt->check(CLI::Range(kMinPictureSide, kMaxPictureSide));
  }
}

nlohmann::json params_json(const std::string& command, const Options& options) {
  nlohmann::json params = nlohmann::json::object();
  for (const auto& spec : option_table())
    if (!spec.report_key.empty() &&
        std::find(spec.commands.begin(), spec.commands.end(), command) != spec.commands.end())
      params[spec.report_key] = spec.value(options);
  return params;
}

std::string options_markdown() {
  std::string out =
      "# paraquad options\n\n"
      "Generated from the options table (`app/options.cpp`) by `paraquad --options-markdown`;\n"
      "a test keeps this file and the table in step.\n\n"
      "| option | value | commands | default | report key | meaning |\n"
      "|---|---|---|---|---|---|\n";
  for (const auto& s : option_table()) {
    std::string commands;
    for (const auto& c : s.commands) commands += (commands.empty() ? "" : ", ") + c;
    std::string flags = s.flags;
    std::replace(flags.begin(), flags.end(), ',', ' ');
    out +=
        fmt::format("| `{}` | {} | {} | {} | {} | {} |\n", flags, s.positional ? "" : s.value_name,
                    commands, s.default_text.empty() ? "" : "`" + s.default_text + "`",
                    s.report_key.empty() ? "" : "`" + s.report_key + "`", s.help);
  }
  return out;
}

}  // namespace paraquad::cli
