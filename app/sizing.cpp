// paraquad CLI — the size field the options ask for (issue 20), its report block and its
// picture. Uniform unless --size-min and --size-max are given.
#include <fmt/format.h>

#include "commands.hpp"
#include "core/error.hpp"
#include "io/size_raster.hpp"

namespace paraquad::cli {

CliSizing build_cli_sizing(const Options& o, const Region& region, Session& session) {
  CliSizing out;
  const bool graded = o.size_min > 0 || o.size_max > 0;
  if (!graded) {
    for (const auto& [given, flag] :
         {std::pair{!o.size_field.empty(), "--size-field"}, {o.wavelength > 0, "--wavelength"}, {o.cells_across >= 0, "--cells-across"},
          {o.no_boundary_grading, "--no-boundary-grading"},
          {!o.picture_size_field.empty(), "--picture-size-field"}})
      if (given)
        throw InputError(fmt::format("{} makes a graded mesh: give --size-min and --size-max", flag));
    return out;
  }
  if (o.size > 0) throw InputError("--size and --size-min/--size-max: give one or the other");
  if (!(o.size_min > 0) || !(o.size_max > o.size_min))
    throw InputError(fmt::format(
        "a graded mesh needs 0 < --size-min < --size-max (got --size-min {} --size-max {})",
        o.size_min, o.size_max));
  // --depth alone gives the model grids' node depths; with --wavelength also the tidal rule.
  if (o.wavelength > 0 && o.depth.empty())
    throw InputError("--wavelength needs --depth (the tidal rule reads the depth there)");
  SizeRules rules;
  rules.h_min = o.size_min;
  rules.h_max = o.size_max;
  rules.grade = o.grade;
  rules.distance = !o.no_boundary_grading;
  rules.cells_across = o.cells_across < 0 ? 3 : o.cells_across;
  if (!o.size_field.empty()) rules.sampled.push_back(raster_size_rule(o.size_field, region.crs));
  if (!o.depth.empty() && o.wavelength > 0)
    rules.sampled.push_back(wavelength_size_rule(o.depth, region.crs, o.wavelength, o.depth_sign));
  session.progress.update("size field");
  out.field = build_size_field(region, rules, session.ctx, &out.stats);
  return out;
}

nlohmann::json sizing_json(const CliSizing& sizing, const Sizing& settled,
                           const QuadEstimate& estimate, const EdgeSizeRatios& ratios) {
  nlohmann::json j = {{"graded", !settled.uniform()},
                      {"h", settled.h},
                      {"estimated_quads", estimate.quads},
                      {"estimated_quads_area", estimate.area_quads},
                      {"estimated_quads_narrow_places", estimate.channel_quads}};
  if (std::isfinite(estimate.narrowest_width))
    j["narrowest"] = {{"x", estimate.narrowest_at.x},
                      {"y", estimate.narrowest_at.y},
                      {"width", estimate.narrowest_width}};
  if (ratios.n_edges > 0)
    j["edge_size_ratio"] = {{"p5", ratios.p5},
                            {"p50", ratios.p50},
                            {"p95", ratios.p95},
                            {"share_in_0.7_1.4", ratios.share_within}};
  if (sizing.field) {
    const auto& s = sizing.stats;
    j["h_min"] = s.h_min;
    j["h_max"] = s.h_max;
    j["field_estimated_quads"] = s.estimated_quads;
    j["seconds"] = s.seconds;
    j["grid"] = {{"nx", s.grid_nx}, {"ny", s.grid_ny}, {"cell", s.grid_cell}};
    auto rules = nlohmann::json::object();
    for (const auto& [name, share] : s.rule_share) rules[name] = share;
    j["rule_share"] = rules;
  }
  return j;
}

}  // namespace paraquad::cli
