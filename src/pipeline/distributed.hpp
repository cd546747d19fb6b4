// paraquad — the stages after the partition, written once for any number of processes
// (SPEC §1.6–1.8, §3): every process plans the same partition (plan_partitioned), meshes
// the parts assigned to it (by estimated work, longest first), relaxes the band vertices of
// its parts (exchanging the halo with the other processes every iteration), measures its
// parts, and writes their byte ranges of the one output file, so that the file is exactly
// what one process writes. With InProcessExchange this is the one-process pipeline; with
// MpiExchange the same code runs over the ranks of mpirun. The mesh is never merged into
// one array except for a picture (gather_mesh).
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "io/mesh_io.hpp"
#include "pipeline/exchange.hpp"
#include "pipeline/mesh_partitioned.hpp"
#include "quadmesh/quality.hpp"

namespace paraquad {

/// What each process reports of its work.
struct RankTiming {
  int rank = 0;
  std::int64_t parts = 0;
  double mesh_s = 0.0;
  double relax_s = 0.0;
  double mesh_cpu_s = 0.0;         ///< this process's CPU time while meshing its parts
  double relax_cpu_s = 0.0;        ///< and while relaxing
  std::int64_t halo_vertices = 0;  ///< ghost vertices this rank receives every exchange
  std::int64_t bytes_written = 0;  ///< of the main output file
};

/// This process's share of a mesh spread over the processes. Global numbering (the one the
/// merge of merge_part_meshes gives): the subregion nodes 0..n_nodes-1, then the interior
/// vertices of each part in part order; quads part by part.
struct DistributedMesh {
  std::vector<std::vector<std::int32_t>> assignment;  ///< per rank, its parts (ascending)
  std::vector<int> part_rank;                         ///< per part, its rank
  std::vector<QuadMesh> meshes;  ///< per part, only this rank's: boundary points first
  std::vector<std::int64_t> part_interior, part_quads;   ///< per part (every part)
  std::vector<std::int64_t> vertex_offset, quad_offset;  ///< per part: first global ids
  std::int64_t n_nodes = 0, n_vertices = 0, n_quads = 0;
  std::vector<Point> node_coords;  ///< every rank: every node's position (final after relax)
  QuadMesh boundary;               ///< every rank: the merged boundary edges (tags, rings)
  RankTiming own;                  ///< this rank's figures
};

/// Meshes this rank's parts of `plan` (assign_parts over ex.size() ranks) on ctx.threads
/// workers, gathers every part's report on rank 0 (plan.per_part complete there) and every
/// part's vertex and quad counts on every rank. Throws InternalError on every rank when a
/// part failed (rank 0's message names every failed part).
DistributedMesh mesh_parts_distributed(Exchange& ex, PipelineResult& plan,
                                       const PipelineOptions& options, const Context& ctx);

/// Jacobi–Laplacian relaxation of the vertices within options.relax_rings rings of quads of
/// a separator node, then the worst-quad optimisation of that band (see relax.cpp for the
/// rules; PipelineOptions for the parameters). Each rank moves the band vertices it owns
/// (interior vertices of its parts; a node belongs to the rank of the lowest part holding
/// it) and receives the state of the ghosts its quads use from their owners at every step;
/// the stopping tests are global sums. The result depends neither on the thread count nor
/// on the rank count: bitwise the same positions. Region-boundary vertices never move.
/// Fills plan's relax figures and seconds_relax (every rank), dm.meshes' coordinates and
/// dm.node_coords (every rank), dm.own.relax_s and halo_vertices.
void relax_distributed(Exchange& ex, PipelineResult& plan, const PipelineOptions& options,
                       const Context& ctx, DistributedMesh& dm);

/// assess_quality's figures (against plan.prepared) of the distributed mesh, complete on
/// every rank and bitwise those of assess_quality on the merged mesh: SJ mean and standard
/// deviation from per-part sums added in part order, minimum, inverted quads,
/// singularities (node valences summed over the parts), validity (every part valid against
/// its relaxed subregion, area and boundary loops against plan.prepared). Per-quad SJ and
/// singular vertex lists are not filled (gather the mesh for those). Parts are measured on
/// ctx.threads workers.
MeshQuality assess_quality_distributed(Exchange& ex, const PipelineResult& plan,
                                       const DistributedMesh& dm, const Context& ctx);

/// Writes the distributed mesh into `path` (.msh as `format`, .vtu, or a model grid: .gr3,
/// .14, .2dm, as write_mesh writes them): rank 0 the headers
/// and the node block, every rank the blocks of its parts, laid out by part id; in one
/// process streamed in file order. Written to a temporary file beside `path` and renamed:
/// no partial file on failure. With `split` also one file per part (written by its rank,
/// as write_mesh_parts names them) and, for .vtu, the .pvtu index (rank 0). Throws
/// InputError for another extension, InternalError on a failure (on every rank). Returns
/// what the file holds (the same on every rank). `model.depth`: the node depths (every
/// format's, as write_mesh writes them), sampled at every vertex (each rank its own) before
/// anything is written: a node without one is an InputError on every rank.
/// --output-crs: every vertex's coordinates this rank holds (dm.node_coords, its parts'
/// meshes) transformed in place from `from` to `to` (io/output_crs.hpp); returns the largest
/// round-trip error over every rank. Throws InputError on every rank when a point cannot be
/// transformed on any (rank 0's message first).
double transform_distributed_for_output(Exchange& ex, DistributedMesh& dm, const std::string& from,
                                        const std::string& to);

MeshFileSummary write_mesh_distributed(Exchange& ex, const PipelineResult& plan,
                                       DistributedMesh& dm, const std::filesystem::path& path,
                                       MshFormat format, bool split,
                                       const ModelGridOptions& model = {});

/// The whole mesh on rank 0 (for a picture, or for a library caller): the merge of every
/// part's mesh with the nodes at their final positions. Empty on the other ranks.
QuadMesh gather_mesh(Exchange& ex, const PipelineResult& plan, const DistributedMesh& dm);

/// Every rank's RankTiming, on rank 0 (rank order); empty elsewhere.
std::vector<RankTiming> gather_timings(Exchange& ex, const RankTiming& own);

}  // namespace paraquad
