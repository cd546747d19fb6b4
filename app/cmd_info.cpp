// paraquad info: read, validate and describe a region; optionally write it back and draw it.
#include <fmt/format.h>

#include "commands.hpp"
#include "core/resources.hpp"
#include "io/region_io.hpp"
#include "render/render.hpp"

namespace paraquad::cli {

int run_info(const Options& options, Session& session) {
  const Stopwatch total;
  nlohmann::json timing;
  if (!options.picture.empty()) check_picture_path(options.picture);  // before any output

  ValidationSummary summary;
  const Region region = load_region(options.input, options, session, timing, &summary);

  Stopwatch clock;
  if (!options.output.empty()) write_region(region, options.output);
  if (!options.picture.empty()) {
    std::int64_t holes = 0;
    for (auto h : region.ring_is_hole) holes += h;
    PictureOptions picture{options.picture_size,
                           fmt::format("{} — {} rings ({} holes), {} vertices", region.source,
                                       region.n_rings(), holes, region.n_points())};
    draw_region(region, options.picture, picture);
  }
  timing["write"] = clock.seconds();
  timing["total"] = total.seconds();

  nlohmann::json report = {{"command", "info"},
                           {"input", input_json(region)},
                           {"params", params_json("info", options)},
                           {"validation",
                            {{"repeated_points_removed", summary.repeated_points_removed},
                             {"rings_reversed", summary.rings_reversed}}},
                           {"notes", session.notes},
                           {"timing_s", timing},
                           {"peak_rss_mb", peak_rss_mb()}};
  if (!options.report.empty()) {
    write_report(options.report, report);
    return 0;
  }
  const auto& in = report["input"];
  fmt::print("{}\n", region.source);
  fmt::print("  crs                  {}\n", region.crs.empty() ? "(model units)" : region.crs);
  fmt::print("  rings                {} ({} outer, {} holes)\n", region.n_rings(),
             in["n_outer_rings"].get<std::int64_t>(), in["n_holes"].get<std::int64_t>());
  fmt::print("  boundary segments    {}\n", region.n_points());
  fmt::print("  area                 {:.10g}\n", in["area"].get<double>());
  fmt::print("  perimeter            {:.10g}\n", in["perimeter"].get<double>());
  fmt::print("  mean segment length  {:.6g}\n", in["mean_segment_length"].get<double>());
  const Box b = region_bounds(region);
  fmt::print("  bounding box         [{:.10g}, {:.10g}] x [{:.10g}, {:.10g}]\n", b.xmin, b.xmax,
             b.ymin, b.ymax);
  fmt::print("  read + validate      {:.3f} s\n",
             timing["read"].get<double>() + timing["validate"].get<double>());
  if (!options.output.empty()) fmt::print("  wrote                {}\n", options.output);
  if (!options.picture.empty()) fmt::print("  picture              {}\n", options.picture);
  return 0;
}

}  // namespace paraquad::cli
