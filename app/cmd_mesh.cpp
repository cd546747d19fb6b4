// paraquad mesh: the whole job on one region. With --method none (the only method so far)
// the region is meshed by one advancing front, the paper's sequential algorithm.
#include <fmt/format.h>

#include "commands.hpp"
#include "core/error.hpp"
#include "core/resources.hpp"
#include "io/mesh_io.hpp"
#include "quadmesh/mesher.hpp"
#include "render/render.hpp"

namespace paraquad::cli {

int run_mesh(const Options& options, Session& session) {
  const Stopwatch total;
  nlohmann::json timing;

  const Region region = load_region(options.input, options, session, timing);

  Stopwatch clock;
  MeshOptions mesh_options;
  mesh_options.size = options.size;
  mesh_options.resample = options.resample;
  mesh_options.feature_angle_deg = options.feature_angle;
  MeshStats stats;
  const Region prepared = prepare_boundary(region, mesh_options, stats);
  const QuadMesh mesh = mesh_prepared_region(prepared, mesh_options, session.ctx, stats);
  timing["mesh"] = clock.seconds();

  clock = Stopwatch();
  session.progress.update("measuring");
  const MeshQuality quality = assess_quality(mesh, &prepared);
  timing["quality"] = clock.seconds();
  session.progress.finish();
  if (!quality.valid) {
    std::string why;
    for (const auto& p : quality.problems) why += "\n  " + p;
    throw InternalError(
        fmt::format("{}: the mesher produced an invalid mesh:{}", options.input, why));
  }

  clock = Stopwatch();
  if (!options.output.empty()) {
    const auto format = options.msh_version == "2.2" ? MshFormat::v22_ascii
                        : options.binary             ? MshFormat::v41_binary
                                                     : MshFormat::v41_ascii;
    write_mesh(mesh, options.output, format);
  }
  if (!options.picture.empty()) {
    PictureOptions picture{
        options.picture_size,
        fmt::format("{} — {} quads, h = {:.4g}, SJ mean {:.3f} min {:.3f}, {} singular vertices",
                    region.source, quality.n_quads, stats.size, quality.sj_mean, quality.sj_min,
                    quality.singularities)};
    draw_mesh(mesh, quality, options.picture, picture);
  }
  timing["write"] = clock.seconds();
  timing["total"] = total.seconds();

  nlohmann::json params = params_json("mesh", options);
  params["size"] = stats.size;
  auto mesh_block = mesh_json(quality);
  mesh_block["fallback_fronts"] = stats.fallback_fronts;
  nlohmann::json report = {{"command", "mesh"},
                           {"input", input_json(region)},
                           {"params", params},
                           {"mesh", mesh_block},
                           {"mesher",
                            {{"n_boundary_segments", stats.n_boundary_segments},
                             {"rings_resampled", stats.rings_resampled},
                             {"segments_split_for_parity", stats.segments_split_for_parity},
                             {"interior_points", stats.interior_points},
                             {"triangles", stats.triangles},
                             {"leftover_triangles", stats.leftover_triangles},
                             {"smoothing_moves", stats.smoothing_moves},
                             {"edge_rotations", stats.edge_rotations},
                             {"refinements", stats.refinements},
                             {"timing_s",
                              {{"points", stats.t_points},
                               {"triangulate", stats.t_triangulate},
                               {"pair", stats.t_pair},
                               {"close", stats.t_close},
                               {"smooth", stats.t_smooth},
                               {"check", stats.t_check}}}}},
                           {"notes", session.notes},
                           {"timing_s", timing},
                           {"peak_rss_mb", peak_rss_mb()}};
  if (!options.report.empty()) {
    write_report(options.report, report);
    return 0;
  }
  fmt::print("{}\n", region.source);
  fmt::print("  h                    {:.6g} ({} boundary segments)\n", stats.size,
             stats.n_boundary_segments);
  fmt::print("  vertices / quads     {} / {}\n", quality.n_vertices, quality.n_quads);
  fmt::print("  SJ mean / std / min  {:.4f} / {:.4f} / {:.4f}\n", quality.sj_mean, quality.sj_std,
             quality.sj_min);
  fmt::print("  singularities        {} interior, {} boundary\n", quality.singularities,
             quality.singularities_boundary);
  fmt::print("  fallback fronts      {}\n", stats.fallback_fronts);
  fmt::print("  time                 {:.3f} s meshing, {:.3f} s total ({:.0f} quads/s)\n",
             timing["mesh"].get<double>(), timing["total"].get<double>(),
             quality.n_quads / std::max(1e-9, timing["mesh"].get<double>()));
  if (!options.output.empty()) fmt::print("  wrote                {}\n", options.output);
  return 0;
}

}  // namespace paraquad::cli
