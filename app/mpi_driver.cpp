#include "mpi_driver.hpp"

#include <mpi.h>

#include <chrono>
#include <cstdlib>
#include <string>

#include "core/error.hpp"
#include "mpi_util.hpp"

namespace paraquad::cli {
namespace {

bool launched_by_mpirun() {
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE", "PMI_RANK"})
    if (std::getenv(var)) return true;
  return false;
}

}  // namespace

MpiWorld mpi_start(int* argc, char*** argv) {
  MpiWorld w;
  if (!launched_by_mpirun()) return w;
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  w.active = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &w.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &w.size);
  return w;
}

void mpi_stop(const MpiWorld& w) {
  if (w.active) MPI_Finalize();
}

DistributedMesh mesh_parts_distributed(const MpiWorld& world, PipelineResult& plan,
                                       const PipelineOptions& options, const Context& ctx) {
  DistributedMesh dm;
  const auto k = static_cast<std::int32_t>(plan.per_part.size());
  dm.assignment = assign_parts(plan, world.size);
  dm.part_rank.assign(k, 0);
  for (int r = 0; r < world.size; ++r)
    for (const auto p : dm.assignment[r]) dm.part_rank[p] = r;
  const auto& mine = dm.assignment[world.rank];
  dm.meshes.resize(k);
  const auto start = std::chrono::steady_clock::now();
  mesh_parts(plan, mine, options, ctx, dm.meshes);
  dm.own.rank = world.rank;
  dm.own.parts = static_cast<std::int64_t>(mine.size());
  dm.own.mesh_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // Every part's report on rank 0.
  if (world.rank != 0) {
    mpi::Writer w;
    for (const auto p : mine) {
      const auto& rep = plan.per_part[p];
      w.put(p);
      w.put(rep.seconds);
      w.put(rep.n_quads);
      w.put(rep.stats.fallback_fronts);
      w.put(rep.stats.refinements);
      w.put(rep.stats.mended_patches);
      w.put_array(std::vector<char>(rep.error.begin(), rep.error.end()));
    }
    mpi::send_bytes(w.bytes, 0);
  } else {
    for (int r = 1; r < world.size; ++r) {
      const auto bytes = mpi::receive_bytes(r);
      mpi::Reader in{bytes};
      for (std::size_t j = 0; j < dm.assignment[r].size(); ++j) {
        auto& rep = plan.per_part.at(in.get<std::int32_t>());
        rep.seconds = in.get<double>();
        rep.n_quads = in.get<std::int64_t>();
        rep.stats.fallback_fronts = in.get<std::int64_t>();
        rep.stats.refinements = in.get<std::int64_t>();
        rep.stats.mended_patches = in.get<std::int64_t>();
        const auto err = in.get_array<char>();
        rep.error.assign(err.begin(), err.end());
      }
    }
  }
  std::string failed;
  for (const auto p : mine)
    if (!plan.per_part[p].error.empty()) failed = "x";
  if (mpi::any(!failed.empty())) {
    if (world.rank != 0) throw InternalError("a subregion could not be meshed");
    for (const auto& rep : plan.per_part)
      if (!rep.error.empty()) failed += "\n  part " + std::to_string(rep.part) + ": " + rep.error;
    throw InternalError(plan.prepared.source +
                        ": subregions could not be meshed:" + failed.substr(1));
  }

  // Every part's counts on every rank, and the global numbering.
  dm.n_nodes = static_cast<std::int64_t>(plan.subregions.node.size());
  dm.part_interior.assign(k, 0);
  dm.part_quads.assign(k, 0);
  for (const auto p : mine) {
    dm.part_interior[p] =
        dm.meshes[p].n_vertices() - static_cast<std::int64_t>(plan.subregions.part_node[p].size());
    dm.part_quads[p] = dm.meshes[p].n_quads();
  }
  mpi::allreduce(dm.part_interior, MPI_INT64_T, MPI_SUM);
  mpi::allreduce(dm.part_quads, MPI_INT64_T, MPI_SUM);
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
  if (world.rank == 0)
    for (std::int32_t p = 0; p < k; ++p) plan.per_part[p].n_quads = dm.part_quads[p];
  dm.boundary.coords = plan.subregions.node;
  add_merged_boundary(plan.subregions, dm.boundary);
  dm.boundary.crs = plan.prepared.crs;
  return dm;
}

std::vector<RankTiming> gather_timings(const MpiWorld& world, const RankTiming& own) {
  const double mine[6] = {static_cast<double>(own.rank),
                          static_cast<double>(own.parts),
                          own.mesh_s,
                          own.relax_s,
                          static_cast<double>(own.halo_vertices),
                          static_cast<double>(own.bytes_written)};
  std::vector<double> all(world.rank == 0 ? 6 * world.size : 6);
  MPI_Gather(mine, 6, MPI_DOUBLE, all.data(), 6, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  std::vector<RankTiming> out;
  if (world.rank != 0) return out;
  for (int r = 0; r < world.size; ++r) {
    const double* t = all.data() + 6 * r;
    out.push_back({static_cast<int>(t[0]), static_cast<std::int64_t>(t[1]), t[2], t[3],
                   static_cast<std::int64_t>(t[4]), static_cast<std::int64_t>(t[5])});
  }
  return out;
}

QuadMesh gather_mesh(const MpiWorld& world, const PipelineResult& plan, const DistributedMesh& dm) {
  const auto k = plan.per_part.size();
  if (world.rank != 0) {
    mpi::Writer w;
    for (const auto p : dm.assignment[world.rank]) {
      w.put_array(dm.meshes[p].coords);
      w.put_array(dm.meshes[p].quads);
    }
    mpi::send_bytes(w.bytes, 0);
    return {};
  }
  std::vector<QuadMesh> parts(k);
  for (const auto p : dm.assignment[0]) parts[p] = dm.meshes[p];
  for (int r = 1; r < world.size; ++r) {
    const auto bytes = mpi::receive_bytes(r);
    mpi::Reader in{bytes};
    for (const auto p : dm.assignment[r]) {
      parts[p].coords = in.get_array<Point>();
      parts[p].quads = in.get_array<std::array<std::int64_t, 4>>();
    }
  }
  QuadMesh mesh = merge_part_meshes(plan.subregions, parts);
  for (std::int64_t v = 0; v < dm.n_nodes; ++v) mesh.coords[v] = dm.node_coords[v];
  mesh.crs = plan.prepared.crs;
  return mesh;
}

}  // namespace paraquad::cli
