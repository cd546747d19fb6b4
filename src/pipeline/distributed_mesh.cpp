// paraquad — meshing the parts over the processes, their global numbering, and gathering
// the whole mesh or the timings (distributed.hpp).
#include <chrono>
#include <string>

#include "core/error.hpp"
#include "core/resources.hpp"
#include "pipeline/distributed.hpp"

namespace paraquad {

DistributedMesh mesh_parts_distributed(Exchange& ex, PipelineResult& plan,
                                       const PipelineOptions& options, const Context& ctx) {
  DistributedMesh dm;
  const auto k = static_cast<std::int32_t>(plan.per_part.size());
  dm.assignment = assign_parts(plan, ex.size());
  dm.part_rank.assign(k, 0);
  for (int r = 0; r < ex.size(); ++r)
    for (const auto p : dm.assignment[r]) dm.part_rank[p] = r;
  const auto& mine = dm.assignment[ex.rank()];
  dm.meshes.resize(k);
  const auto start = std::chrono::steady_clock::now();
  const double cpu_start = process_cpu_seconds();
  mesh_parts(plan, mine, options, ctx, dm.meshes);
  dm.own.rank = ex.rank();
  dm.own.parts = static_cast<std::int64_t>(mine.size());
  dm.own.mesh_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  dm.own.mesh_cpu_s = process_cpu_seconds() - cpu_start;

  // Every part's report and counts on every rank.
  ByteWriter w;
  for (const auto p : mine) {
    const auto& rep = plan.per_part[p];
    w.put(p);
    w.put(rep.seconds);
    w.put(rep.n_quads);
    w.put(rep.stats.fallback_fronts);
    w.put(rep.stats.refinements);
    w.put(rep.stats.mended_patches);
    w.put<std::int64_t>(dm.meshes[p].n_vertices());
    w.put_array(std::span<const char>(rep.error));
  }
  dm.part_interior.assign(k, 0);
  dm.part_quads.assign(k, 0);
  const auto all = ex.allgather(w.bytes);
  for (int r = 0; r < ex.size(); ++r) {
    ByteReader in{all[r]};
    for (std::size_t j = 0; j < dm.assignment[r].size(); ++j) {
      const auto p = in.get<std::int32_t>();
      if (p < 0 || p >= k) throw InternalError("exchange: a part id out of range");
      auto& rep = plan.per_part[p];
      rep.seconds = in.get<double>();
      rep.n_quads = in.get<std::int64_t>();
      rep.stats.fallback_fronts = in.get<std::int64_t>();
      rep.stats.refinements = in.get<std::int64_t>();
      rep.stats.mended_patches = in.get<std::int64_t>();
      const auto n_vertices = in.get<std::int64_t>();
      const auto err = in.get_array<char>();
      rep.error.assign(err.begin(), err.end());
      dm.part_quads[p] = rep.n_quads;
      if (rep.error.empty())
        dm.part_interior[p] =
            n_vertices - static_cast<std::int64_t>(plan.subregions.part_node[p].size());
    }
  }
  std::string failed;
  for (const auto& rep : plan.per_part)
    if (!rep.error.empty()) failed += "\n  part " + std::to_string(rep.part) + ": " + rep.error;
  if (!failed.empty())
    throw InternalError(plan.prepared.source + ": subregions could not be meshed:" + failed);

  // The global numbering: nodes, then each part's interior vertices; quads part by part.
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = process_cpu_seconds();
  dm.n_nodes = static_cast<std::int64_t>(plan.subregions.node.size());
  dm.vertex_offset.assign(k, 0);
  dm.quad_offset.assign(k, 0);
  std::int64_t nv = dm.n_nodes, nq = 0;
  for (std::int32_t p = 0; p < k; ++p) {
    dm.vertex_offset[p] = nv;
    dm.quad_offset[p] = nq;
    nv += dm.part_interior[p];
    nq += dm.part_quads[p];
  }
  dm.n_vertices = nv;
  dm.n_quads = nq;
  dm.node_coords = plan.subregions.node;
  add_merged_boundary(plan.subregions, dm.boundary);
  dm.boundary.crs = plan.prepared.crs;
  plan.seconds_merge = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  plan.cpu_seconds_merge = process_cpu_seconds() - cpu0;
  return dm;
}

std::vector<RankTiming> gather_timings(Exchange& ex, const RankTiming& own) {
  ByteWriter w;
  w.put(own);
  const auto all = ex.allgather(w.bytes);
  std::vector<RankTiming> out;
  if (ex.rank() != 0) return out;
  for (const auto& bytes : all) {
    ByteReader in{bytes};
    out.push_back(in.get<RankTiming>());
  }
  return out;
}

QuadMesh gather_mesh(Exchange& ex, const PipelineResult& plan, const DistributedMesh& dm) {
  const auto k = plan.per_part.size();
  QuadMesh mesh;
  if (ex.size() == 1) {
    mesh = merge_part_meshes(plan.subregions, dm.meshes);
  } else {
    std::vector<std::vector<char>> out(ex.size());
    ByteWriter w;
    for (const auto p : dm.assignment[ex.rank()]) {
      w.put_array(std::span<const Point>(dm.meshes[p].coords));
      w.put_array(std::span<const std::array<std::int64_t, 4>>(dm.meshes[p].quads));
    }
    out[0] = std::move(w.bytes);
    const auto in = ex.alltoall(out);
    if (ex.rank() != 0) return {};
    std::vector<QuadMesh> parts(k);
    for (int r = 0; r < ex.size(); ++r) {
      ByteReader read{in[r]};
      for (const auto p : dm.assignment[r]) {
        parts[p].coords = read.get_array<Point>();
        parts[p].quads = read.get_array<std::array<std::int64_t, 4>>();
      }
    }
    mesh = merge_part_meshes(plan.subregions, parts);
  }
  for (std::int64_t v = 0; v < dm.n_nodes; ++v) mesh.coords[v] = dm.node_coords[v];
  mesh.crs = plan.prepared.crs;
  return mesh;
}

}  // namespace paraquad
