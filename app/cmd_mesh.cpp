// paraquad mesh: the whole job on one region. With --method none the region is meshed by
// one advancing front (the paper's sequential algorithm); with a partition method it runs
// the pipeline: partition, subregions, parallel meshing, merge, relaxation.
#include <fmt/format.h>

#include "commands.hpp"
#include "core/error.hpp"
#include "core/resources.hpp"
#include "huge_pages.hpp"
#include "io/mesh_io.hpp"
#include "io/open_boundary.hpp"
#include "io/output_crs.hpp"
#include "io/size_raster.hpp"
#include "pipeline/distributed.hpp"
#include "quadmesh/fidelity.hpp"
#include "quadmesh/mesher.hpp"
#include "region/water_region.hpp"
#include "render/render.hpp"
#include "sizing/size_field.hpp"

namespace paraquad::cli {
namespace {

MshFormat msh_format(const Options& options) {
  return options.msh_version == "2.2" ? MshFormat::v22_ascii
         : options.binary             ? MshFormat::v41_binary
                                      : MshFormat::v41_ascii;
}

[[noreturn]] void throw_invalid(const std::string& input, const MeshQuality& quality) {
  std::string why;
  for (const auto& p : quality.problems) why += "\n  " + p;
  throw InternalError(fmt::format("{}: the mesher produced an invalid mesh:{}", input, why));
}

/// --keep-features: refuses (InputError, exit 2) a region whose prepared boundary closes a
/// feature or drops a ring, naming the largest such feature (or the first ring).
void refuse_closed_features(const Region& region, const Region& prepared, const Sizing& sizing,
                            int threads) {
  FidelityOptions fo;
  fo.max_listed = 1;
  fo.threads = threads;
  const Fidelity f = measure_fidelity(region, prepared, sizing, fo);
  if (!f.features_closed.empty()) {
    const auto& c = f.features_closed.front();
    throw InputError(fmt::format(
        "{}: a feature at ({:.10g}, {:.10g}), {:.2g} wide, narrower than the boundary spacing "
        "h = {:.3g}, would be closed (--keep-features)",
        region.source, c.location.x, c.location.y, c.width, sizing.at(c.location)));
  }
  if (!f.rings_dropped.empty()) {
    const auto& d = f.rings_dropped.front();
    throw InputError(fmt::format(
        "{}: ring {} at ({:.10g}, {:.10g}), of area {:.3g}, would be dropped (--keep-features)",
        region.source, d.ring, d.location.x, d.location.y, d.area));
  }
}

/// The note that says where the mesh changed the region (never silently).
void note_changes(const Fidelity& f, const Context& ctx) {
  if (f.features_closed_count == 0 && f.rings_dropped_count == 0) return;
  std::string what;
  if (f.features_closed_count > 0) {
    const auto& c = f.features_closed.front();
    what = fmt::format(
        "{} features narrower than the boundary spacing closed ({:.4g} of area; the largest at "
        "({:.10g}, {:.10g}), {:.3g} wide)",
        f.features_closed_count, f.features_closed_area, c.location.x, c.location.y, c.width);
  }
  if (f.rings_dropped_count > 0) {
    const auto& d = f.rings_dropped.front();
    what += fmt::format("{}{} rings dropped (the first: ring {} at ({:.10g}, {:.10g}))",
                        what.empty() ? "" : ", ", f.rings_dropped_count, d.ring, d.location.x,
                        d.location.y);
  }
  ctx.log("the mesh changes the region: " + what +
          "; see the report's fidelity block, or refuse with --keep-features");
}

}  // namespace

int run_mesh(const Options& options, Session& session) {
  const Stopwatch total;
  // Per stage: wall seconds (timing_s) and the process's CPU seconds (cpu_s, every thread).
  nlohmann::json timing, cpu;
  const auto stamp = [&](const char* stage, const Stopwatch& clock) {
    timing[stage] = clock.seconds();
    cpu[stage] = clock.cpu_seconds();
  };
  if (!options.picture.empty()) check_picture_path(options.picture);  // before any output
  (void)zoom_window(options.zoom);                                    // a bad --zoom too
  if (!options.output.empty()) check_mesh_path(options.output);       // before meshing
  if (!options.picture_size_field.empty()) check_picture_path(options.picture_size_field);

  Region region = load_region(options.input, options, session, timing, nullptr, &cpu);
  // --depth: every node's depth in the mesh file (the model grids' depth column, .msh's node
  // data, .vtu's point data), the DEM read before meshing (a bad one stops the run at once).
  // --output-crs: the writers get coordinates in that CRS, so the depths are sampled from it.
  ModelGridOptions model_grid;
  model_grid.open_tag = options.open_marker;
  // --domain: the domain's edges are the open boundary (unless --open-marker says another).
  if (!options.domain.empty() && options.open_marker == 0) model_grid.open_tag = kDomainEdgeTag;
  model_grid.crs = options.output_crs;
  if (!options.output.empty() && std::filesystem::path(options.output).extension() == ".ll" &&
      options.output_crs.empty())
    throw InputError(
        fmt::format("{}: SCHISM's hgrid.ll holds lon/lat coordinates: give "
                    "--output-crs EPSG:4326 (or write .gr3)",
                    options.output));
  if (!options.output_crs.empty() && region.crs.empty())
    throw InputError(fmt::format("--output-crs {}: {} has no CRS (model units) to transform from",
                                 options.output_crs, options.input));
  // --open-boundary: the segments along the lines get the open tag (--open-marker's, or one
  // the region does not use), which the model grids write as open segments.
  OpenBoundaryMarking open_marked;
  if (!options.open_boundary.empty()) {
    std::int32_t tag = options.open_marker;
    if (tag <= 0) {
      tag = 2;
      for (const auto t : region.segment_tag) tag = std::max(tag, t + 1);
    }
    open_marked = mark_open_boundary(region, options.open_boundary, options.open_tolerance, tag,
                                     options.open_attribute);
    for (const auto& note : open_marked.notes) session.ctx.log(note);
    model_grid.open_tag = tag;
    session.ctx.log(fmt::format(
        "--open-boundary {}: {} boundary segments ({:.6g} long) along its {} lines are open "
        "(tag {})",
        options.open_boundary, open_marked.segments, open_marked.length, open_marked.lines, tag));
  }
  if (!options.depth.empty() && !options.output.empty())
    model_grid.depth = node_depth_sampler(
        options.depth, options.output_crs.empty() ? region.crs : options.output_crs,
        options.depth_sign, options.depth_search);

  Stopwatch clock;
  const CliSizing graded = build_cli_sizing(options, region, session);
  if (graded.field) stamp("size_field", clock);
  clock = Stopwatch();
  MeshOptions mesh_options;
  mesh_options.size = options.size;
  mesh_options.size_field = graded.field;
  mesh_options.estimate_threads = session.ctx.threads;
  // What fits in memory, at 200 bytes per quad (the pipeline's peak is 116 on the Gulf at
  // 400 m, k = 64; the sequential mesher's 169 to 240 on builtin:pipe).
  mesh_options.max_quads =
      options.max_quads > 0 ? options.max_quads : physical_memory_bytes() / kBytesPerQuadBudget;
  mesh_options.resample = options.resample;
  mesh_options.feature_angle_deg = options.feature_angle;
  MeshStats stats;
  Sizing settled;
  Region prepared;
  QuadMesh mesh;
  MeshQuality quality;
  const bool partitioned = options.method != "none";  // meshed, measured, written by parts
  std::int64_t halo_vertices = 0;  // ghost vertices received per exchange, all ranks
  nlohmann::json pipeline_block, per_part = nlohmann::json::array(), partition_block;
  Fidelity fidelity;
  FidelityOptions fidelity_options;
  fidelity_options.threads = session.ctx.threads;
  MeshFileSummary written;        // the output file's figures (none without -o)
  double round_trip_error = 0.0;  // --output-crs: the largest, in the region's units
  if (options.method == "none") {
    PreparedRegion p = prepare_boundary(region, mesh_options, stats);
    settled = p.sizing;
    if (options.keep_features)
      refuse_closed_features(region, p.region, p.sizing, session.ctx.threads);
    const Sizing sizing = p.sizing;
    mesh = mesh_prepared_region(p, mesh_options, session.ctx, stats);
    prepared = std::move(p.region);
    stamp("mesh", clock);
    clock = Stopwatch();
    session.progress.update("measuring");
    quality = assess_quality(mesh, &prepared);
    stamp("quality", clock);
    session.progress.finish();
    if (!quality.valid) throw_invalid(options.input, quality);
    // The mesh's boundary is exactly the prepared boundary.
    clock = Stopwatch();
    fidelity = measure_fidelity(region, prepared, sizing, fidelity_options);
    stamp("fidelity", clock);
    clock = Stopwatch();
    if (!options.output.empty()) {
      // --output-crs: the file's coordinates transformed, the mesh's kept for what follows.
      std::vector<Point> kept;
      if (!options.output_crs.empty()) {
        kept = mesh.coords;
        round_trip_error = transform_for_output(region.crs, options.output_crs, mesh.coords);
      }
      written = write_mesh(mesh, options.output, msh_format(options), model_grid);
      if (options.split) write_mesh_parts(mesh, options.output, msh_format(options), model_grid);
      if (!kept.empty()) mesh.coords = std::move(kept);
    }
  } else {
    PipelineOptions po;
    po.mesh = mesh_options;
    po.partition.method = options.method;
    po.partition.k = options.k;
    po.seamless = options.seamless;
    if (options.seamless && graded.field)
      session.ctx.log(
          "--seamless lays separators along one lattice at one size: with a graded size field "
          "it is not applied");
    po.partition.imbalance = options.imbalance;
    po.partition.angle_weight = options.angle_weight;
    po.partition.cvt.cells = options.cells;
    po.partition.cvt.iterations = options.cvt_iterations;
    if (options.keep_features) {
      MeshStats scratch;
      const PreparedRegion p = prepare_boundary(region, mesh_options, scratch);
      refuse_closed_features(region, p.region, p.sizing, session.ctx.threads);
    }
    session.progress.update("meshing subregions");
    // Every process plans the same partition and meshes, relaxes, measures and writes its
    // parts (one process: all of them); rank 0 reports.
    Exchange& ex = *session.exchange;
    PipelineResult r = plan_partitioned(region, po, session.ctx);
    settled = r.sizing;
    stats.estimate = r.estimate;
    DistributedMesh dm = mesh_parts_distributed(ex, r, po, session.ctx);
    relax_distributed(ex, r, po, session.ctx, dm);
    clock = Stopwatch();
    session.progress.update("measuring");
    quality = assess_quality_distributed(ex, r, dm, session.ctx);
    stamp("quality", clock);
    session.progress.finish();
    if (!quality.valid) throw_invalid(options.input, quality);
    clock = Stopwatch();
    if (!options.output.empty()) {
      // --output-crs: every rank's coordinates transformed for the file, then put back.
      std::vector<Point> kept_nodes;
      std::vector<std::vector<Point>> kept_parts(dm.meshes.size());
      if (!options.output_crs.empty()) {
        kept_nodes = dm.node_coords;
        for (const auto p : dm.assignment[ex.rank()]) kept_parts[p] = dm.meshes[p].coords;
        round_trip_error = transform_distributed_for_output(ex, dm, region.crs, options.output_crs);
      }
      written = write_mesh_distributed(ex, r, dm, options.output, msh_format(options),
                                       options.split, model_grid);
      if (!options.output_crs.empty()) {
        dm.node_coords = std::move(kept_nodes);
        for (const auto p : dm.assignment[ex.rank()])
          dm.meshes[p].coords = std::move(kept_parts[p]);
      }
    }
    stamp("write", clock);
    // The picture and a graded mesh's edge/size ratios read the whole mesh (collective).
    // The library (session.capture) takes the whole mesh back.
    if (!options.picture.empty() || !settled.uniform() || session.capture)
      mesh = gather_mesh(ex, r, dm);
    const std::vector<RankTiming> ranks = gather_timings(ex, dm.own);
    if (ex.rank() != 0) return 0;
    for (const auto& t : ranks) halo_vertices += t.halo_vertices;
    // The mesh's boundary: the parts' region-boundary segments (relaxation moves none).
    clock = Stopwatch();
    fidelity = measure_fidelity(region, boundary_as_meshed(r.prepared, r.subregions, true),
                                r.sizing, fidelity_options);
    stamp("fidelity", clock);
    prepared = std::move(r.prepared);
    stats.size = r.sizing.h;
    stats.n_boundary_segments = prepared.n_points();
    for (const auto& p : r.per_part) {
      stats.fallback_fronts += p.stats.fallback_fronts;
      stats.refinements += p.stats.refinements;
      stats.mended_patches += p.stats.mended_patches;
      // Holes of the subregion: islands of the region (or other parts) inside the part.
      std::int64_t holes = 0;
      for (const auto h : r.subregions.part_region[p.part].ring_is_hole) holes += h;
      per_part.push_back({{"part", p.part},
                          {"area", p.area},
                          {"n_boundary_vertices", p.n_boundary_vertices},
                          {"n_holes", holes},
                          {"n_quads", p.n_quads},
                          {"mesh_s", p.seconds},
                          {"fallback_fronts", p.stats.fallback_fronts}});
      if (!settled.uniform()) per_part.back()["estimated_quads"] = p.work;
    }
    timing["prepare"] = r.seconds_prepare;
    timing["cvt"] = r.partition.seconds_cvt;
    timing["partition"] = r.partition.seconds_partition;
    timing["subregions"] = r.seconds_subregions;
    timing["mesh"] = r.seconds_mesh;
    timing["merge"] = r.seconds_merge;
    timing["relax"] = r.seconds_relax;
    cpu["prepare"] = r.cpu_seconds_prepare;
    cpu["cvt"] = r.partition.cpu_seconds_cvt;
    cpu["partition"] = r.partition.cpu_seconds_partition;
    cpu["subregions"] = r.cpu_seconds_subregions;
    cpu["merge"] = r.cpu_seconds_merge;
    // Meshing and relaxation: the slowest rank's wall time, every rank's CPU time.
    double mesh_cpu = 0.0, relax_cpu = 0.0;
    for (const auto& t : ranks) {
      timing["mesh"] = std::max(timing["mesh"].get<double>(), t.mesh_s);
      timing["relax"] = std::max(timing["relax"].get<double>(), t.relax_s);
      mesh_cpu += t.mesh_cpu_s;
      relax_cpu += t.relax_cpu_s;
    }
    cpu["mesh"] = mesh_cpu;
    cpu["relax"] = relax_cpu;
    partition_block = partition_json(r.partition.figures);
    // Balance by what was made: R_W by the quads each part actually holds.
    double q_lo = INFINITY, q_hi = 0;
    for (const auto& p : r.per_part)
      q_lo = std::min(q_lo, static_cast<double>(p.n_quads)),
      q_hi = std::max(q_hi, static_cast<double>(p.n_quads));
    partition_block["R_W_quads"] =
        q_lo > 0 && std::isfinite(q_lo) ? nlohmann::json(q_hi / q_lo) : nlohmann::json(nullptr);
    pipeline_block = {{"separator_curves", r.subregions.n_curves},
                      {"subregion_vertices", r.subregions.node.size()},
                      {"parity_splits", r.subregions.parity_splits},
                      {"snapped_separator_ends", r.subregions.snapped_endpoints},
                      {"refined_separator_curves", r.subregions.repaired_curves},
                      {"boundary_points_added", r.subregions.boundary_points_added},
                      {"separator_ends_off_input", r.subregions.ends_off_input},
                      {"relax_band_vertices", r.relax_band_vertices},
                      {"relaxed_vertices", r.relaxed_vertices},
                      {"relax_iterations", r.relax_iterations_done},
                      {"optimized_vertices", r.optimized_vertices},
                      {"optimize_rounds", r.optimize_rounds_done}};
    if (r.lattice) {
      pipeline_block["lattice_separator_curves"] = r.subregions.lattice_curves;
      pipeline_block["lattice_junctions"] = r.subregions.lattice_junctions;
      pipeline_block["lattice_odd_separator_curves"] = r.subregions.lattice_odd_curves;
      pipeline_block["lattice_even_fallback"] = r.subregions.lattice_even_fallback;
    }
    auto per_rank = nlohmann::json::array();
    for (const auto& t : ranks)
      per_rank.push_back({{"rank", t.rank},
                          {"parts", t.parts},
                          {"mesh_s", t.mesh_s},
                          {"relax_s", t.relax_s},
                          {"mesh_cpu_s", t.mesh_cpu_s},
                          {"relax_cpu_s", t.relax_cpu_s},
                          {"halo_vertices", t.halo_vertices},
                          {"bytes_written", t.bytes_written}});
    pipeline_block["per_rank"] = per_rank;
    pipeline_block["halo_vertices"] = halo_vertices;
    if (r.partition.cvt)
      pipeline_block["cvt"] = cvt_json(*r.partition.cvt, r.partition.tessellation.n_cells());
  }

  session.progress.finish();
  // Graded meshes only (a uniform run would pay a sort of every edge for what SJ shows).
  const EdgeSizeRatios ratios =
      settled.uniform() ? EdgeSizeRatios{} : edge_size_ratios(mesh, settled);
  note_changes(fidelity, session.ctx);
  const Stopwatch picture_clock;
  if (!options.picture_size_field.empty() && graded.field)
    draw_size_field(region, *graded.field, options.picture_size_field,
                    PictureOptions{options.picture_size,
                                   fmt::format("{} — size field {:.4g} to {:.4g}, about {:.3g} "
                                               "quads",
                                               region.source, graded.stats.h_min,
                                               graded.stats.h_max, stats.estimate.quads)});
  if (!options.picture.empty()) {
    PictureOptions picture{
        options.picture_size,
        fmt::format("{} — {} quads, h = {:.4g}, SJ mean {:.3f} min {:.3f}, {} singular vertices",
                    region.source, quality.n_quads, stats.size, quality.sj_mean, quality.sj_min,
                    quality.singularities)};
    // A model grid's picture shows its boundary types (as the file has them).
    if (!options.output.empty()) {
      const auto format = mesh_file_format(options.output, MeshFileFormat::msh41_ascii);
      picture.boundary_types = is_model_grid(format) || format == MeshFileFormat::ugrid;
    }
    picture.boundary_types = picture.boundary_types || model_grid.open_tag > 0;
    picture.zoom = zoom_window(options.zoom);
    if (picture.zoom)
      picture.caption +=
          fmt::format("; window [{:.8g}, {:.8g}] x [{:.8g}, {:.8g}]", picture.zoom->xmin,
                      picture.zoom->xmax, picture.zoom->ymin, picture.zoom->ymax);
    picture.open_tag = model_grid.open_tag;
    if (picture.boundary_types)
      picture.caption += "; boundary: open red, mainland black, islands brown";
    // A partitioned run keeps no per-quad figures: measure the gathered mesh for the picture.
    draw_mesh(mesh, partitioned ? assess_quality(mesh, &prepared) : quality, options.picture,
              picture);
  }
  // The picture counts as output (with --method none `clock` runs since the write began).
  timing["write"] =
      partitioned ? timing["write"].get<double>() + picture_clock.seconds() : clock.seconds();
  cpu["write"] =
      partitioned ? cpu["write"].get<double>() + picture_clock.cpu_seconds() : clock.cpu_seconds();
  stamp("total", total);

  nlohmann::json params = params_json("mesh", options);
  params["size"] = stats.size;
  params["threads"] = session.ctx.threads;
  params["ranks"] = session.exchange->size();
  params["huge_pages"] = huge_pages_requested();
  auto mesh_block = mesh_json(quality);
  mesh_block["fallback_fronts"] = stats.fallback_fronts;
  nlohmann::json report = {{"command", "mesh"},
                           {"input", input_json(region)},
                           {"params", params},
                           {"mesh", mesh_block},
                           {"sizing", sizing_json(graded, settled, stats.estimate, ratios)},
                           {"per_part", per_part},
                           {"fidelity", fidelity_json(fidelity)},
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
                             {"mended_patches", stats.mended_patches},
                             {"timing_s",
                              {{"points", stats.t_points},
                               {"triangulate", stats.t_triangulate},
                               {"pair", stats.t_pair},
                               {"close", stats.t_close},
                               {"smooth", stats.t_smooth},
                               {"check", stats.t_check}}}}},
                           {"notes", session.notes},
                           {"timing_s", timing},
                           {"cpu_s", cpu},
                           {"peak_rss_mb", peak_rss_mb()}};
  if (!options.output.empty())
    report["output"] = {{"file", options.output},
                        {"format", written.format},
                        {"nodes", written.nodes},
                        {"elements", written.elements},
                        {"quads_split_into_triangles", written.quads_split},
                        {"boundary",
                         {{"mainland_segments", written.mainland_segments},
                          {"mainland_edges", written.mainland_edges},
                          {"island_segments", written.island_segments},
                          {"island_edges", written.island_edges},
                          {"open_segments", written.open_segments},
                          {"open_edges", written.open_edges}}}};
  if (written.edges > 0) report["output"]["edges"] = written.edges;
  if (!options.output.empty() && !options.open_boundary.empty())
    report["output"]["open_boundary"] = {
        {"lines_file", options.open_boundary}, {"attribute", options.open_attribute},
        {"lines", open_marked.lines},          {"region_segments", open_marked.segments},
        {"length", open_marked.length},        {"tag", model_grid.open_tag}};
  if (!options.output.empty() && !options.output_crs.empty())
    report["output"]["crs"] = {
        {"crs", options.output_crs}, {"from", region.crs}, {"round_trip_error", round_trip_error}};
  if (written.depth)
    report["output"]["depth"] = {{"raster", options.depth},
                                 {"min", written.depth_min},
                                 {"max", written.depth_max},
                                 {"nodes_searched", written.depth_searched},
                                 {"search_radius", options.depth_search}};
  if (!partition_block.is_null()) {
    report["partition"] = partition_block;
    report["pipeline"] = pipeline_block;
  }
  if (!options.report.empty()) write_report(options.report, report);
  if (session.capture) {
    if (mesh.quad_part.empty()) mesh.quad_part.assign(mesh.quads.size(), 0);
    session.capture->report = std::move(report);
    session.capture->mesh = std::move(mesh);
    session.capture->open_tag = model_grid.open_tag;
    return 0;
  }
  if (!options.report.empty()) return 0;
  fmt::print("{}\n", region.source);
  fmt::print("  h                    {:.6g} ({} boundary segments)\n", stats.size,
             stats.n_boundary_segments);
  if (!settled.uniform())
    fmt::print(
        "  edge / h(x)          {:.3f} / {:.3f} / {:.3f} (5th / 50th / 95th), {:.1f} % in "
        "[0.7, 1.4]\n",
        ratios.p5, ratios.p50, ratios.p95, 100 * ratios.share_within);
  fmt::print("  vertices / quads     {} / {}\n", quality.n_vertices, quality.n_quads);
  fmt::print("  SJ mean / std / min  {:.4f} / {:.4f} / {:.4f}\n", quality.sj_mean, quality.sj_std,
             quality.sj_min);
  fmt::print("  singularities        {} interior, {} boundary\n", quality.singularities,
             quality.singularities_boundary);
  fmt::print("  fallback fronts      {}\n", stats.fallback_fronts);
  fmt::print(
      "  fidelity             Hausdorff {:.4g} ({:.3g} h), area {:+.3g} relative, {} boundary "
      "vertices off the input, {} features closed, {} rings dropped\n",
      fidelity.hausdorff, fidelity.hausdorff_h, fidelity.area_relative_difference,
      fidelity.boundary_vertices_off_input, fidelity.features_closed_count,
      fidelity.rings_dropped_count);
  fmt::print("  time                 {:.3f} s meshing, {:.3f} s total ({:.0f} quads/s)\n",
             timing["mesh"].get<double>(), timing["total"].get<double>(),
             quality.n_quads / std::max(1e-9, timing["mesh"].get<double>()));
  if (!options.output.empty()) {
    fmt::print("  wrote                {}", options.output);
    if (!options.output_crs.empty())
      fmt::print(" (in {}, round trip error {:.3g})", options.output_crs, round_trip_error);
    if (written.quads_split > 0)
      fmt::print(" ({} triangles: each quad split along its shorter diagonal)", written.elements);
    if (written.depth)
      fmt::print(" (depths {:.4g} to {:.4g}, {} nodes searched)", written.depth_min,
                 written.depth_max, written.depth_searched);
    if (written.mainland_segments + written.island_segments > 0)
      fmt::print(" ({} open, {} mainland and {} island boundaries)", written.open_segments,
                 written.mainland_segments, written.island_segments);
    fmt::print("\n");
  }
  return 0;
}

}  // namespace paraquad::cli
