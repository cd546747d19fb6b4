// paraquad CLI — running under mpirun (SPEC §3): every process plans the same partition,
// meshes the parts assigned to it (by estimated work, longest first), and sends its
// sub-meshes to rank 0, which merges, relaxes and writes exactly what a single process
// would write. Without mpirun the binary never initialises MPI.
#pragma once

#include <cstdint>
#include <vector>

#include "pipeline/mesh_partitioned.hpp"

namespace paraquad::cli {

struct MpiWorld {
  bool active = false;  ///< launched by mpirun (MPI initialised)
  int rank = 0;
  int size = 1;
};

/// Initialises MPI when the environment says mpirun started us; otherwise inactive.
MpiWorld mpi_start(int* argc, char*** argv);
/// Finalises MPI if it was initialised.
void mpi_stop(const MpiWorld& world);

/// What each rank reports of its meshing.
struct RankTiming {
  int rank = 0;
  std::int64_t parts = 0;
  double mesh_s = 0.0;
};

/// Meshes this rank's parts of `plan` (assign_parts) and gathers every part's mesh and
/// report on rank 0 (meshes and plan.per_part complete there; other ranks keep only theirs).
/// Returns, on rank 0, every rank's timing (in rank order).
std::vector<RankTiming> mesh_parts_distributed(const MpiWorld& world, PipelineResult& plan,
                                               const PipelineOptions& options, const Context& ctx,
                                               std::vector<QuadMesh>& meshes);

}  // namespace paraquad::cli
