#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <vector>
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/resources.hpp"
#include "io/region_io.hpp"
#include "region/water_region.hpp"

namespace paraquad::cli {

Session::Session(bool quiet) : progress(!quiet) {
  ctx.log = [this, quiet](std::string_view note) {
    progress.finish();
    if (!quiet) std::fprintf(stderr, "note: %.*s\n", static_cast<int>(note.size()), note.data());
    notes.emplace_back(note);
  };
  ctx.progress = [this](std::string_view stage, double fraction) {
    progress.update(stage, fraction);
  };
}

std::optional<std::vector<double>> parse_numbers(const std::string& text, std::size_t n) {
  std::vector<double> v;
  std::size_t at = 0;
  while (at <= text.size() && v.size() < n + 1) {
    const auto comma = std::min(text.find(',', at), text.size());
    const std::string part = text.substr(at, comma - at);
    char* end = nullptr;
    const double x = std::strtod(part.c_str(), &end);
    if (part.empty() || end != part.c_str() + part.size() || !std::isfinite(x)) return std::nullopt;
    v.push_back(x);
    at = comma + 1;
  }
  if (v.size() != n) return std::nullopt;
  return v;
}

std::optional<Box> zoom_window(const std::string& text) {
  if (text.empty()) return std::nullopt;
  const auto v = parse_numbers(text, 4);
  if (!v || !((*v)[0] < (*v)[2] && (*v)[1] < (*v)[3]))
    throw InputError(fmt::format("--zoom {}: give X0,Y0,X1,Y1 with X0 < X1 and Y0 < Y1", text));
  return Box{(*v)[0], (*v)[1], (*v)[2], (*v)[3]};
}

namespace {

/// --domain: `land` (the input) turned into the water inside the domain.
Region water_inside_domain(const Region& land, const Options& options, Session& session) {
  Region domain;
  if (const auto box = parse_numbers(options.domain, 4)) {
    const auto& b = *box;
    if (!(b[0] < b[2] && b[1] < b[3]))
      throw InputError(fmt::format("--domain {}: W,S,E,N with W < E and S < N", options.domain));
    domain = box_region(Box{b[0], b[1], b[2], b[3]}, land.crs);
  } else {
    domain = read_region(options.domain, {"", ""}, session.ctx);
    if (!domain.crs.empty() && !land.crs.empty() && domain.crs != land.crs)
      domain = read_region(options.domain, {"", land.crs}, session.ctx);
  }
  std::optional<Point> seed;
  if (!options.seed_point.empty()) {
    const auto xy = parse_numbers(options.seed_point, 2);
    if (!xy) throw InputError(fmt::format("--seed-point {}: give X,Y", options.seed_point));
    seed = Point{(*xy)[0], (*xy)[1]};
  }
  WaterRegion w = water_region(land, domain, seed);
  for (const auto& note : w.notes) session.ctx.log(note);
  session.ctx.log(fmt::format(
      "--domain {}: the water is {} minus {} land polygons: {} piece(s), one kept ({:.6g} of "
      "area), {} segments on the domain's edges (open boundary, tag {})",
      options.domain, domain.source, w.land_polygons, w.pieces, w.area_kept, w.open_segments,
      kDomainEdgeTag));
  return std::move(w.region);
}

}  // namespace

Region load_region(const std::string& input, const Options& options, Session& session,
                   nlohmann::json& timing, ValidationSummary* summary, nlohmann::json* cpu) {
  Stopwatch clock;
  session.progress.update("reading");
  Region region = session.given_region ? *session.given_region
                                       : read_region(input, {options.layer, options.crs}, session.ctx);
  if (!options.domain.empty()) region = water_inside_domain(region, options, session);
  timing["read"] = clock.seconds();
  if (cpu) (*cpu)["read"] = clock.cpu_seconds();
  clock = Stopwatch();
  session.progress.update("validating");
  const auto s = validate_region(region, session.ctx);
  if (summary) *summary = s;
  timing["validate"] = clock.seconds();
  if (cpu) (*cpu)["validate"] = clock.cpu_seconds();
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

nlohmann::json fidelity_json(const Fidelity& f) {
  // The worst rings first (at most 10), by distance.
  std::vector<RingFidelity> rings = f.rings;
  std::stable_sort(rings.begin(), rings.end(),
                   [](const auto& a, const auto& b) { return a.hausdorff > b.hausdorff; });
  if (rings.size() > 10) rings.resize(10);
  auto worst = nlohmann::json::array();
  for (const auto& r : rings)
    worst.push_back(
        {{"ring", r.ring}, {"loops", r.loops}, {"max", r.hausdorff}, {"max_h", r.hausdorff_h}});
  auto dropped = nlohmann::json::array();
  for (const auto& d : f.rings_dropped)
    dropped.push_back(
        {{"ring", d.ring}, {"location", {d.location.x, d.location.y}}, {"area", d.area}});
  auto closed = nlohmann::json::array();
  for (const auto& c : f.features_closed)
    closed.push_back({{"location", {c.location.x, c.location.y}},
                      {"width", c.width},
                      {"area", c.area},
                      {"depth", c.depth},
                      {"lost", c.lost}});
  return {{"tolerance", f.tolerance},
          {"boundary_vertices", f.boundary_vertices},
          {"boundary_vertices_off_input", f.boundary_vertices_off_input},
          {"max_vertex_distance", f.max_vertex_distance},
          {"hausdorff",
           {{"max", f.hausdorff},
            {"max_h", f.hausdorff_h},
            {"mesh_to_input", f.mesh_to_input},
            {"input_to_mesh", f.input_to_mesh},
            {"sample_spacing", f.sample_spacing},
            {"rings_followed", f.rings.size()},
            {"worst_rings", worst}}},
          {"area_input", f.area_input},
          {"area_mesh", f.area_mesh},
          {"area_difference", f.area_difference},
          {"area_relative_difference", f.area_relative_difference},
          {"rings_dropped", dropped},
          {"rings_dropped_count", f.rings_dropped_count},
          {"features_closed", closed},
          {"features_closed_count", f.features_closed_count},
          {"features_closed_area", f.features_closed_area}};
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
