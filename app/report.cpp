#include <fmt/format.h>

#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "core/atomic_file.hpp"
#include "core/resources.hpp"
#include "io/region_io.hpp"

namespace paraquad::cli {

Session::Session() {
  ctx.log = [this](std::string_view note) {
    progress.finish();
    std::fprintf(stderr, "note: %.*s\n", static_cast<int>(note.size()), note.data());
    notes.emplace_back(note);
  };
  ctx.progress = [this](std::string_view stage, double fraction) {
    progress.update(stage, fraction);
  };
}

Region load_region(const std::string& input, const Options& options, Session& session,
                   nlohmann::json& timing, ValidationSummary* summary) {
  Stopwatch clock;
  session.progress.update("reading");
  Region region = read_region(input, {options.layer, options.crs}, session.ctx);
  timing["read"] = clock.seconds();
  clock = Stopwatch();
  session.progress.update("validating");
  const auto s = validate_region(region, session.ctx);
  if (summary) *summary = s;
  timing["validate"] = clock.seconds();
  session.progress.finish();
  return region;
}

nlohmann::json input_json(const Region& region) {
  std::int64_t holes = 0;
  for (auto h : region.ring_is_hole) holes += h;
  const Box b = region_bounds(region);
  return {{"source", region.source},
          {"crs", region.crs},
          {"n_rings", region.n_rings()},
          {"n_outer_rings", region.n_rings() - holes},
          {"n_holes", holes},
          {"n_boundary_segments", region.n_points()},
          {"area", region_area(region)},
          {"perimeter", region_perimeter(region)},
          {"mean_segment_length", mean_segment_length(region)},
          {"bbox", {b.xmin, b.ymin, b.xmax, b.ymax}}};
}

nlohmann::json mesh_json(const MeshQuality& q) {
  nlohmann::json m = {{"n_vertices", q.n_vertices},
                      {"n_quads", q.n_quads},
                      {"n_non_quads", q.n_non_quads},
                      {"inverted", q.inverted},
                      {"sj_mean", q.sj_mean},
                      {"sj_std", q.sj_std},
                      {"sj_min", q.sj_min},
                      {"singularities", q.singularities},
                      {"singularities_boundary", q.singularities_boundary},
                      {"n_boundary_edges", q.n_boundary_edges},
                      {"n_boundary_loops", q.n_boundary_loops},
                      {"mesh_area", q.mesh_area},
                      {"clockwise", q.clockwise},
                      {"valid", q.valid},
                      {"problems", q.problems}};
  if (q.has_region) {
    m["region_area"] = q.region_area;
    m["area_rel_diff"] = q.area_rel_diff;
    m["boundary_vertices_off_region"] = q.boundary_vertices_off_region;
  }
  return m;
}

void write_report(const std::string& path, const nlohmann::json& report) {
  const std::string text = report.dump(1) + "\n";
  if (path == "-") {
    std::cout << text;
    return;
  }
  write_file_atomically(
      path, [&](std::ostream& os) { os << text; }, false);
}

}  // namespace paraquad::cli
