// dump_subregions — every part's rings as the subregions stage built them, for looking at a
// partitioned mesh's bad corners with the parts over it. A development tool (it asserts
// nothing; the pipeline's tests do).
//
// Usage: dump_subregions INPUT SIZE K OUT.geojson [METHOD [seamless]]
//   INPUT a region file or built-in shape, SIZE the target h, K the number of parts,
//   METHOD the partition method (default cvt-gp), seamless: PipelineOptions::seamless. Writes one
//   GeoJSON feature per part ring (a LineString, properties: part, ring, hole), one per
//   tessellation cell (its outer ring; properties: cell, cell_part, area) and one MultiPoint of the
//   separator nodes.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "io/region_io.hpp"
#include "pipeline/mesh_partitioned.hpp"
#include "region/builtin.hpp"
#include "region/validate.hpp"

int main(int argc, char** argv) {
  using namespace paraquad;
  if (argc < 5) {
    std::fprintf(stderr, "usage: dump_subregions INPUT SIZE K OUT.geojson [METHOD]\n");
    return 2;
  }
  const std::string input = argv[1];
  Context ctx;
  Region region =
      input.rfind("builtin:", 0) == 0 ? make_builtin(input) : read_region(input, {}, ctx);
  validate_region(region, ctx);
  PipelineOptions options;
  options.mesh.size = std::atof(argv[2]);
  options.partition.k = std::atoi(argv[3]);
  if (argc > 5) options.partition.method = argv[5];
  options.seamless = argc > 6 && std::string(argv[6]) == "seamless";
  const PipelineResult plan = plan_partitioned(region, options, ctx);
  const Subregions& sub = plan.subregions;
  nlohmann::json features = nlohmann::json::array();
  for (std::size_t p = 0; p < sub.part_region.size(); ++p) {
    const Region& r = sub.part_region[p];
    for (std::int64_t k = 0; k < r.n_rings(); ++k) {
      nlohmann::json coords = nlohmann::json::array();
      for (auto i = r.ring_start[k]; i < r.ring_start[k + 1]; ++i)
        coords.push_back({r.points[i].x, r.points[i].y});
      coords.push_back({r.points[r.ring_start[k]].x, r.points[r.ring_start[k]].y});
      features.push_back(
          {{"type", "Feature"},
           {"properties", {{"part", p}, {"ring", k}, {"hole", r.ring_is_hole[k] != 0}}},
           {"geometry", {{"type", "LineString"}, {"coordinates", coords}}}});
    }
  }
  // The prepared boundary the tessellation was built on.
  const Region& prepared = plan.tessellated.n_rings() > 0 ? plan.tessellated : plan.prepared;
  for (std::int64_t k = 0; k < prepared.n_rings(); ++k) {
    nlohmann::json coords = nlohmann::json::array();
    for (auto i = prepared.ring_start[k]; i < prepared.ring_start[k + 1]; ++i)
      coords.push_back({prepared.points[i].x, prepared.points[i].y});
    coords.push_back(coords.front());
    features.push_back({{"type", "Feature"},
                        {"properties", {{"prepared_ring", k}}},
                        {"geometry", {{"type", "LineString"}, {"coordinates", coords}}}});
  }
  // The tessellation's cells (outer rings), with their part and area.
  const Tessellation& t = plan.partition.tessellation;
  for (std::int64_t c = 0; c < t.n_cells(); ++c) {
    const auto r = t.cell_ring_start[c];
    nlohmann::json coords = nlohmann::json::array();
    for (auto i = t.ring_start[r]; i < t.ring_start[r + 1]; ++i)
      coords.push_back({t.vertices[t.ring_vertex[i]].x, t.vertices[t.ring_vertex[i]].y});
    coords.push_back(coords.front());
    features.push_back(
        {{"type", "Feature"},
         {"properties",
          {{"cell", c}, {"cell_part", plan.partition.partition.part[c]}, {"area", t.cell_area[c]}}},
         {"geometry", {{"type", "LineString"}, {"coordinates", coords}}}});
  }
  nlohmann::json separator = nlohmann::json::array();
  for (std::size_t n = 0; n < sub.node.size(); ++n)
    if (sub.node_on_separator[n]) separator.push_back({sub.node[n].x, sub.node[n].y});
  features.push_back({{"type", "Feature"},
                      {"properties", {{"separator_nodes", separator.size()}}},
                      {"geometry", {{"type", "MultiPoint"}, {"coordinates", separator}}}});
  std::ofstream(argv[4]) << nlohmann::json{{"type", "FeatureCollection"}, {"features", features}};
  std::printf("%zu parts, %zu nodes\n", sub.part_region.size(), sub.node.size());
  return 0;
}
