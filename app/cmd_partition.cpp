// paraquad partition: the region cut into k parts (SPEC §1.2–1.4), its figures (SPEC §2),
// the parts as GeoJSON and a picture.
#include <fmt/format.h>

#include <cmath>

#include "commands.hpp"
#include "core/resources.hpp"
#include "io/parts_io.hpp"
#include "partition/part_geometry.hpp"
#include "pipeline/partition_region.hpp"
#include "render/render.hpp"

namespace paraquad::cli {
namespace {

// JSON has no infinity: an empty part's R_W is reported as null.
nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

}  // namespace

nlohmann::json partition_json(const PartitionFigures& f) {
  nlohmann::json j = {
      {"k", f.areas.size()}, {"R_W", finite_or_null(f.R_W)}, {"R_C", f.R_C},
      {"L_S", f.L_S},        {"delta_theta", f.delta_theta}, {"delta_theta_std", f.delta_theta_std},
      {"N_C", f.N_C},        {"connected", f.connected},     {"areas", f.areas}};
  if (!f.estimated_quads.empty()) {
    j["R_W_estimated_quads"] = finite_or_null(f.R_W_estimated);
    j["estimated_quads"] = f.estimated_quads;
  }
  return j;
}

nlohmann::json cvt_json(const CvtResult& c, std::int64_t pieces) {
  return {{"cells", c.sites.size()},
          {"pieces", pieces},
          {"empty_cells", c.empty_cells},
          {"p", 8},
          {"energy_initial", c.energy_initial},
          {"energy_final", c.energy_final},
          {"iterations", c.iterations},
          {"evaluations", c.evaluations},
          {"gradient_norm_initial", c.gradient_norm_initial},
          {"gradient_norm_final", c.gradient_norm_final},
          {"stop_reason", c.stop_reason},
          {"squareness", c.squareness}};
}

int run_partition(const Options& options, Session& session) {
  const Stopwatch total;
  nlohmann::json timing, cpu;  // wall and CPU seconds per stage
  if (!options.picture.empty()) check_picture_path(options.picture);  // before any output
  const Region region = load_region(options.input, options, session, timing, nullptr, &cpu);

  PartitionOptions po;
  po.method = options.method;
  po.k = options.k;
  po.imbalance = options.imbalance;
  po.angle_weight = options.angle_weight;
  po.cvt.cells = options.cells;
  po.cvt.iterations = options.cvt_iterations;
  // A graded field weighs the cells by their estimated quads (balance by work).
  Stopwatch field_clock;
  const CliSizing graded = build_cli_sizing(options, region, session);
  if (graded.field) {
    timing["size_field"] = field_clock.seconds();
    cpu["size_field"] = field_clock.cpu_seconds();
  }
  const Sizing sizing = graded.field ? Sizing{graded.field->h_max(), graded.field}
                                     : settle_sizing(region, options.size);
  session.progress.update("partitioning");
  const RegionPartition rp = partition_region(region, sizing, po, session.ctx);
  session.progress.finish();
  timing["cvt"] = rp.seconds_cvt;
  timing["partition"] = rp.seconds_partition;
  cpu["cvt"] = rp.cpu_seconds_cvt;
  cpu["partition"] = rp.cpu_seconds_partition;

  Stopwatch clock;
  if (!options.output.empty() || !options.picture.empty()) {
    const PartPolygons polygons = part_polygons(rp.tessellation, rp.partition);
    if (!options.output.empty())
      write_parts_geojson(rp.tessellation, rp.partition, polygons, region.crs, options.output);
    if (!options.picture.empty()) {
      PictureOptions picture{options.picture_size,
                             fmt::format("{} — {}, k = {}, R_W {:.3f}, R_C {:.4g}, δθ {:.3f}",
                                         region.source, options.method, rp.partition.k,
                                         rp.figures.R_W, rp.figures.R_C, rp.figures.delta_theta)};
      draw_partition(rp.tessellation, rp.partition, polygons, options.picture, picture);
    }
  }
  timing["write"] = clock.seconds();
  timing["total"] = total.seconds();
  cpu["write"] = clock.cpu_seconds();
  cpu["total"] = total.cpu_seconds();

  nlohmann::json params = params_json("partition", options);
  nlohmann::json report = {{"command", "partition"},
                           {"input", input_json(region)},
                           {"params", params},
                           {"partition", partition_json(rp.figures)},
                           {"notes", session.notes},
                           {"timing_s", timing},
                           {"cpu_s", cpu},
                           {"peak_rss_mb", peak_rss_mb()}};
  if (rp.cvt) report["cvt"] = cvt_json(*rp.cvt, rp.tessellation.n_cells());
  report["partitioner"] = {{"cut", rp.report.cut},
                           {"max_imbalance", rp.report.max_imbalance},
                           {"balanced", rp.report.balanced},
                           {"repaired_pieces", rp.report.repaired_pieces},
                           {"pinch_moves", rp.report.pinch_moves},
                           {"metis_calls", rp.report.metis_calls},
                           {"notes", rp.report.notes}};
  if (!options.report.empty()) write_report(options.report, report);
  if (session.capture) {
    // The library gets the parts' polygons as rings of coordinates, beside the report.
    const PartPolygons polygons = part_polygons(rp.tessellation, rp.partition);
    auto parts = nlohmann::json::array();
    for (std::int64_t q = 0; q < polygons.n_polygons(); ++q) {
      auto rings = nlohmann::json::array();
      for (auto r = polygons.polygon_ring_start[q]; r < polygons.polygon_ring_start[q + 1]; ++r) {
        auto ring = nlohmann::json::array();
        for (auto i = polygons.ring_start[r]; i < polygons.ring_start[r + 1]; ++i) {
          const Point p = rp.tessellation.vertices[polygons.ring_vertex[i]];
          ring.push_back({p.x, p.y});
        }
        rings.push_back(std::move(ring));
      }
      parts.push_back({{"part", polygons.polygon_part[q]}, {"rings", std::move(rings)}});
    }
    session.capture->parts = std::move(parts);
    session.capture->report = std::move(report);
    return 0;
  }
  if (!options.report.empty()) return 0;
  const auto& f = rp.figures;
  fmt::print("{}\n", region.source);
  fmt::print("  method / parts       {} / {}\n", options.method, rp.partition.k);
  if (rp.cvt)
    fmt::print(
        "  CVT                  {} cells, {} iterations, energy {:.4g} → {:.4g}, squareness "
        "{:.3f}\n",
        rp.cvt->sites.size(), rp.cvt->iterations, rp.cvt->energy_initial, rp.cvt->energy_final,
        rp.cvt->squareness);
  fmt::print("  R_W / R_C / L_S      {:.4f} / {:.6g} / {:.6g}\n", f.R_W, f.R_C, f.L_S);
  fmt::print("  δθ mean / std (N_C)  {:.4f} / {:.4f} ({})\n", f.delta_theta, f.delta_theta_std,
             f.N_C);
  fmt::print("  connected            {}\n", f.connected ? "yes" : "no");
  fmt::print("  time                 {:.3f} s CVT, {:.3f} s partition, {:.3f} s total\n",
             rp.seconds_cvt, rp.seconds_partition, timing["total"].get<double>());
  if (!options.output.empty()) fmt::print("  wrote                {}\n", options.output);
  return 0;
}

}  // namespace paraquad::cli
