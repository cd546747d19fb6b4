// paraquad — the whole job (SPEC §1): partition, subregions, parallel meshing of every
// subregion with the quad mesher, merge on the shared separator vertices, relaxation near
// the separators.
#pragma once

#include <array>
#include <span>
#include <string>
#include <vector>

#include "pipeline/partition_region.hpp"
#include "pipeline/subregions.hpp"
#include "quadmesh/mesher.hpp"
#include "quadmesh/quad_mesh.hpp"

namespace paraquad {

struct PipelineOptions {
  PartitionOptions partition;
  MeshOptions mesh;
  int relax_rings = 5;        ///< band around the separators (rings of quads)
  int relax_iterations = 50;  ///< Jacobi iterations at most
  /// A Laplacian move is undone when it leaves a quad below min(relax_floor, its SJ before):
  /// 0.5, the mesher's own smoothing floor. At 0.2 the relaxation made the band's worst
  /// quads itself (builtin:key:4000, k = 64: part-mesh quads of SJ 0.50–0.56 at the band's
  /// edge ended at 0.30–0.45).
  double relax_floor = 0.5;
  /// Worst-quad optimisation of the band after the Laplacian (relax_separators): band
  /// vertices of a quad below this SJ move (worst first). Above the floor so that it also
  /// lifts the quads the floor kept from falling further, not only the ones below it.
  double optimize_below = 0.7;
  int optimize_rounds = 50;  ///< ... in at most this many rounds (0: off)
};

struct PartMeshReport {
  std::int32_t part = 0;
  double area = 0.0;
  std::int64_t n_boundary_vertices = 0;
  std::int64_t n_quads = 0;
  double seconds = 0.0;
  std::string error;  ///< empty when the part meshed
  MeshStats stats;
};

struct PipelineResult {
  QuadMesh mesh;
  Region prepared;  ///< the region's boundary as meshed (resampled where needed)
  RegionPartition partition;
  Subregions subregions;
  std::vector<PartMeshReport> per_part;
  double size = 0.0;
  double seconds_prepare = 0.0, seconds_subregions = 0.0, seconds_mesh = 0.0, seconds_merge = 0.0,
         seconds_relax = 0.0;
  /// per part and one past the last (k + 1): the first interior vertex and the first quad
  /// of the part in the merged mesh (set by finish_partitioned)
  std::vector<std::int64_t> part_vertex_at, part_quad_at;
  std::int64_t relax_band_vertices = 0;  ///< vertices in the band
  std::int64_t relaxed_vertices = 0;     ///< vertices that moved
  int relax_iterations_done = 0;
  std::int64_t optimized_vertices = 0;  ///< band vertices the worst-quad optimisation moved
  int optimize_rounds_done = 0;         ///< its rounds that moved a vertex
};

/// Stage 1 of the pipeline (identical on every process): the prepared boundary, the
/// partition, the subregions, and per_part filled with areas (n_quads and times still 0).
PipelineResult plan_partitioned(const Region& region, const PipelineOptions& options,
                                const Context& ctx);

/// Stage 2: meshes the listed parts of `plan` (ctx.threads oneTBB workers, the largest
/// first), into meshes[p] (meshes must have one slot per part), filling per_part[p].
/// Failures are recorded in per_part[p].error, never thrown.
void mesh_parts(PipelineResult& plan, const std::vector<std::int32_t>& parts,
                const PipelineOptions& options, const Context& ctx, std::vector<QuadMesh>& meshes);

/// Stage 3: throws InternalError naming every failed part; else merges the meshes of all
/// parts and relaxes near the separators, into plan.mesh.
void finish_partitioned(PipelineResult& plan, std::vector<QuadMesh>& meshes,
                        const PipelineOptions& options, const Context& ctx);

/// Parts assigned to `ranks` processes by estimated work (area), longest first, each to the
/// least loaded process (ties: the lowest rank). Result: per rank, its parts ascending.
std::vector<std::vector<std::int32_t>> assign_parts(const PipelineResult& plan, int ranks);

/// Runs the whole pipeline on a validated region (stages 1–3 in one process). Parts are meshed in
/// parallel (ctx.threads oneTBB workers, largest estimated work first); the result depends only on
/// the input and the options. A part that fails is reported by id in per_part and the call throws
/// InternalError naming every failed part (after all parts were tried).
PipelineResult mesh_partitioned(const Region& region, const PipelineOptions& options,
                                const Context& ctx);

/// Merges per-part meshes whose first vertices are their subregion's boundary points (in
/// order) into one mesh: nodes first (by node id), then each part's interior vertices in
/// part order. Quads keep their part in quad_part. The numbering is known from the part
/// sizes, so parts are copied in parallel (current oneTBB arena).
QuadMesh merge_part_meshes(const Subregions& subregions, const std::vector<QuadMesh>& parts);

/// Where merge_part_meshes puts each part (k + 1 entries each): its first interior vertex
/// (after the subregion nodes) and its first quad.
void merged_layout(const Subregions& subregions, const std::vector<QuadMesh>& parts,
                   std::vector<std::int64_t>& vertex_at, std::vector<std::int64_t>& quad_at);

/// Appends the region-boundary edges of the merged mesh (node ids, with tag and ring), part
/// by part, exactly as merge_part_meshes lists them.
void add_merged_boundary(const Subregions& subregions, QuadMesh& out);

/// What relax_separators did.
struct RelaxFigures {
  std::int64_t band = 0;       ///< band vertices
  std::int64_t relaxed = 0;    ///< vertices the Laplacian moved
  int iterations = 0;          ///< Laplacian iterations done
  std::int64_t optimized = 0;  ///< vertices the optimisation moved
  int optimize_rounds = 0;     ///< optimisation rounds in which a vertex moved
};

/// Jacobi–Laplacian relaxation of the vertices within options.relax_rings rings of a
/// separator node: up to options.relax_iterations iterations (fewer when no vertex moves
/// more than 1e-3 of its mean edge length), each reading the previous positions (so the
/// result depends neither on an order nor on the number of threads: it runs in parallel in
/// the current oneTBB arena); the moves of every quad that would end below
/// min(options.relax_floor, its SJ before the iteration) are undone. Vertices with a
/// boundary tag never move.
/// Work is kept to the band and to what changed (an active set): a vertex's Laplacian
/// target is recomputed only when it or an edge neighbour moved in the last iteration, a
/// quad's SJ before only when a corner moved, and after a round of undoing only the quads
/// around the vertices put back are checked again; each value equals a full recomputation
/// from the same positions, bitwise.
/// Then the worst-quad optimisation of the band (see StarQuad, optimize_star): rounds in
/// which every band vertex whose smallest quad SJ is below options.optimize_below proposes the
/// position a pattern search finds, and a proposer moves only when it wins against every
/// other proposer sharing a quad with it (band_vertex_yields); so the movers of a round share
/// no quad, each one's new smallest SJ is what its search found, and neither the minimum nor
/// the result depends on an order, a thread count or a process count. Up to
/// options.optimize_rounds rounds, until no proposer is left. Region boundary vertices
/// (a boundary tag) never move.
RelaxFigures relax_separators(QuadMesh& mesh, const std::vector<std::uint8_t>& seed_vertex,
                              const PipelineOptions& options);

/// One quad around a vertex v being optimised: the quad's corners in mesh order, v at
/// corner `at`. Both the threads and the MPI relaxation list v's quads in ascending global
/// quad id, so that the search below gives bitwise the same position in either.
struct StarQuad {
  std::array<Point, 4> corner;
  int at = 0;
};

/// The smallest scaled Jacobian of the quads of `star` with its vertex at `p`.
double star_min_sj(std::span<const StarQuad> star, Point p);

/// Pattern search (as optimize_quads does): from the vertex's position, steps of 0.2 of its
/// mean edge length in eight directions, the step halved when no direction improves the
/// smallest SJ by more than 1e-9, down to 2e-3 of that length. Returns the best position
/// (the start when nothing improves) and its smallest SJ in `best`.
Point optimize_star(std::span<const StarQuad> star, double& best);

/// The optimisation's rule for who moves: a proposer with smallest SJ `sj` and global id
/// `id` yields to a proposer (sj_other, id_other) sharing a quad with it when that one is
/// worse off (smaller SJ) or, equal, has the smaller id.
inline bool band_vertex_yields(double sj, std::int64_t id, double sj_other, std::int64_t id_other) {
  return sj_other < sj || (sj_other == sj && id_other < id);
}

}  // namespace paraquad
