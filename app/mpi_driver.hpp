// paraquad CLI — running under mpirun (SPEC §3): every process plans the same partition,
// meshes the parts assigned to it (by estimated work, longest first), relaxes the band
// vertices of its parts (exchanging the halo with the other processes every iteration),
// measures its parts, and writes their byte ranges of the one output file collectively
// (MPI-IO), so that the file is exactly what a single process would write. Rank 0 holds
// only the shared separator/boundary nodes and the report. Without mpirun the binary never
// initialises MPI.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "io/mesh_io.hpp"
#include "io/mesh_sections.hpp"
#include "pipeline/mesh_partitioned.hpp"
#include "quadmesh/quality.hpp"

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

/// What each rank reports of its work.
struct RankTiming {
  int rank = 0;
  std::int64_t parts = 0;
  double mesh_s = 0.0;
  double relax_s = 0.0;
  std::int64_t halo_vertices = 0;  ///< ghost vertices this rank receives every exchange
  std::int64_t bytes_written = 0;  ///< of the main output file
};

/// This rank's share of a mesh spread over the processes. Global numbering (the one the
/// single-process merge gives): the subregion nodes 0..n_nodes-1, then the interior vertices
/// of each part in part order; quads part by part.
struct DistributedMesh {
  std::vector<std::vector<std::int32_t>> assignment;  ///< per rank, its parts (ascending)
  std::vector<int> part_rank;                         ///< per part, its rank
  std::vector<QuadMesh> meshes;         ///< per part, only this rank's: boundary points first
  std::vector<std::vector<double>> sj;  ///< per part (this rank's): scaled Jacobian per quad
  std::vector<std::int64_t> part_interior, part_quads;   ///< per part (every part)
  std::vector<std::int64_t> vertex_offset, quad_offset;  ///< per part: first global ids
  std::int64_t n_nodes = 0, n_vertices = 0, n_quads = 0;
  std::vector<Point> node_coords;  ///< rank 0: every node's final position
  QuadMesh boundary;               ///< every rank: node coordinates and the merged boundary edges
  RankTiming own;                  ///< this rank's figures
};

/// Meshes this rank's parts of `plan` (assign_parts), gathers every part's report on rank 0
/// (plan.per_part complete there) and every part's vertex and quad counts on every rank.
/// Throws InternalError on every rank when a part failed (rank 0's message names them).
DistributedMesh mesh_parts_distributed(const MpiWorld& world, PipelineResult& plan,
                                       const PipelineOptions& options, const Context& ctx);

/// The relaxation of relax_separators, spread over the ranks: each rank moves the band
/// vertices it owns (interior vertices of its parts; a shared node belongs to the rank of
/// the lowest part holding it) and every iteration receives the positions and states of
/// the ghost vertices its quads use from their owners; the stopping tests are global sums.
/// Bitwise the result of the single-process relaxation. Fills plan's relax figures (every
/// rank), dm.meshes' coordinates, dm.node_coords (rank 0) and dm.own.relax_s / halo.
void relax_distributed(const MpiWorld& world, PipelineResult& plan, const PipelineOptions& options,
                       const Context& ctx, DistributedMesh& dm);

/// assess_quality's figures for the distributed mesh, complete on rank 0: SJ mean and
/// standard deviation from per-part sums added in part order, minimum, inverted quads,
/// singularities (node valences summed over the parts), validity (every part valid against
/// its relaxed subregion, areas and boundary loops against `plan.prepared`). Fills dm.sj.
MeshQuality assess_quality_distributed(const MpiWorld& world, const PipelineResult& plan,
                                       DistributedMesh& dm);

/// The same figures for a one-process run, from the merged mesh of `plan` (layout:
/// plan.part_vertex_at, plan.part_quad_at): each part rebuilt and measured on its own on
/// `threads` oneTBB workers, the sums in part order (bitwise assess_quality's figures; also
/// quad_sj, not singular_vertices). Falls back to assess_quality when a part holds a node
/// twice or the layout is unknown.
MeshQuality assess_quality_parts(const PipelineResult& plan, const QuadMesh& mesh, int threads);

/// Writes the distributed mesh into `path` (.msh as `format`, or .vtu) collectively with
/// MPI-IO: rank 0 writes the headers and the node block, every rank the blocks of its
/// parts, at offsets from the byte lengths of every block (laid out by part id). Written
/// to a temporary file beside `path` and renamed: no partial file on failure. With `split`
/// also one file per part (written by its rank, as write_mesh_parts names them) and, for
/// .vtu, the .pvtu index (rank 0). Throws InputError for another extension, InternalError
/// on a failure (on every rank).
void write_mesh_distributed(const MpiWorld& world, const PipelineResult& plan, DistributedMesh& dm,
                            const std::filesystem::path& path, MshFormat format, bool split);

/// Gathers the whole mesh on rank 0 (for a picture): the merge of every part's mesh with
/// the nodes at their final positions. Empty on the other ranks.
QuadMesh gather_mesh(const MpiWorld& world, const PipelineResult& plan, const DistributedMesh& dm);

/// Every rank's RankTiming, on rank 0 (rank order); empty elsewhere.
std::vector<RankTiming> gather_timings(const MpiWorld& world, const RankTiming& own);

}  // namespace paraquad::cli
