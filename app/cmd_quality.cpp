// paraquad quality: validity and quality figures of any quad mesh (SPEC §2).
#include <fmt/format.h>

#include <optional>

#include "commands.hpp"
#include "core/error.hpp"
#include "core/resources.hpp"
#include "io/mesh_io.hpp"
#include "render/render.hpp"

namespace paraquad::cli {

int run_quality(const Options& options, Session& session) {
  const Stopwatch total;
  nlohmann::json timing;
  if (!options.picture.empty()) check_picture_path(options.picture);  // before any output
  (void)zoom_window(options.zoom);                                      // a bad --zoom too

  Stopwatch clock;
  session.progress.update("reading mesh");
  const QuadMesh mesh = read_msh(options.input);
  std::optional<Region> region;
  timing["read"] = clock.seconds();
  if (!options.region.empty()) {
    nlohmann::json region_timing;
    region = load_region(options.region, options, session, region_timing);
    timing["read_region"] =
        region_timing["read"].get<double>() + region_timing["validate"].get<double>();
  }

  clock = Stopwatch();
  session.progress.update("measuring");
  const MeshQuality quality = assess_quality(mesh, region ? &*region : nullptr, options.area_rtol);
  timing["quality"] = clock.seconds();
  session.progress.finish();

  clock = Stopwatch();
  if (!options.picture.empty()) {
    PictureOptions picture{
        options.picture_size,
        fmt::format("{} — {} quads, SJ mean {:.3f} min {:.3f}, {} + {} singular vertices",
                    options.input, quality.n_quads, quality.sj_mean, quality.sj_min,
                    quality.singularities, quality.singularities_boundary)};
    picture.zoom = zoom_window(options.zoom);
    draw_mesh(mesh, quality, options.picture, picture);
  }
  timing["write"] = clock.seconds();
  timing["total"] = total.seconds();

  nlohmann::json report = {{"command", "quality"},
                           {"mesh_file", options.input},
                           {"params", params_json("quality", options)},
                           {"mesh", mesh_json(quality)},
                           {"notes", session.notes},
                           {"timing_s", timing},
                           {"peak_rss_mb", peak_rss_mb()}};
  if (region) report["input"] = input_json(*region);
  if (!options.report.empty()) {
    write_report(options.report, report);
  } else {
    fmt::print("{}\n", options.input);
    fmt::print("  vertices / quads     {} / {}\n", quality.n_vertices, quality.n_quads);
    fmt::print("  non-quads, inverted  {}, {}\n", quality.n_non_quads, quality.inverted);
    fmt::print("  SJ mean / std / min  {:.4f} / {:.4f} / {:.4f}\n", quality.sj_mean, quality.sj_std,
               quality.sj_min);
    fmt::print("  singularities        {} interior, {} boundary\n", quality.singularities,
               quality.singularities_boundary);
    if (quality.has_region)
      fmt::print("  area vs region       {:.3g} relative\n", quality.area_rel_diff);
    fmt::print("  valid                {}\n", quality.valid ? "yes" : "no");
  }
  if (!quality.valid) {
    std::string why;
    for (const auto& p : quality.problems) why += "\n  " + p;
    throw InputError(fmt::format("{}: the mesh is not valid:{}", options.input, why));
  }
  return 0;
}

}  // namespace paraquad::cli
