// paraquad — the whole job (SPEC §1): partition, subregions, parallel meshing of every
// subregion with the quad mesher, merge on the shared separator vertices, relaxation near
// the separators.
#pragma once

#include <array>
#include <optional>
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
  /// Worst-quad optimisation of the band after the Laplacian (relax_distributed): band
  /// vertices of a quad below this SJ move (worst first). Above the floor so that it also
  /// lifts the quads the floor kept from falling further, not only the ones below it.
  double optimize_below = 0.7;
  int optimize_rounds = 50;  ///< ... in at most this many rounds (0: off)
  /// Seamless parts (issue 25): every part lays the whole region's lattice
  /// (lattice_frame_of the prepared region), and separators through open water run along
  /// its lines (uniform sizing only).
  bool seamless = false;
};

struct PartMeshReport {
  std::int32_t part = 0;
  double area = 0.0;
  double work = 0.0;  ///< estimated work: its estimated quads when graded, else its area
  std::int64_t n_boundary_vertices = 0;
  std::int64_t n_quads = 0;
  double seconds = 0.0;
  std::string error;  ///< empty when the part meshed
  MeshStats stats;
};

struct PipelineResult {
  QuadMesh mesh;
  Region prepared;  ///< the region's boundary as meshed (resampled where needed)
  /// The prepared boundary the partition and the subregions were built on, when the
  /// subregions added boundary points to it (then `prepared` has them too); else empty and
  /// the same as `prepared`.
  Region tessellated;
  Sizing sizing;          ///< settled by boundary preparation; what every later stage reads
  /// The lattice every part lays (PipelineOptions::seamless), or none.
  std::optional<LatticeFrame> lattice;
  QuadEstimate estimate;  ///< boundary preparation's estimate of the quads needed
  RegionPartition partition;
  Subregions subregions;
  std::vector<PartMeshReport> per_part;
  /// seconds_merge: the global numbering of the parts (and, in mesh_partitioned, the merge)
  double seconds_prepare = 0.0, seconds_subregions = 0.0, seconds_mesh = 0.0, seconds_merge = 0.0,
         seconds_relax = 0.0;
  /// The process's CPU time over the same stages (every thread).
  double cpu_seconds_prepare = 0.0, cpu_seconds_subregions = 0.0, cpu_seconds_mesh = 0.0,
         cpu_seconds_merge = 0.0, cpu_seconds_relax = 0.0;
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

/// Parts assigned to `ranks` processes by estimated work (PartMeshReport::work), longest first,
/// each to the least loaded process (ties: the lowest rank). Result: per rank, its parts ascending.
std::vector<std::vector<std::int32_t>> assign_parts(const PipelineResult& plan, int ranks);

/// Runs the whole pipeline on a validated region in one process: plan_partitioned, then the
/// stages of distributed.hpp with an InProcessExchange, and the parts merged into `mesh`.
/// Parts are meshed in parallel (ctx.threads oneTBB workers, largest estimated work first);
/// the result depends only on the input and the options. A part that fails is reported by
/// id in per_part and the call throws InternalError naming every failed part (after all
/// parts were tried).
PipelineResult mesh_partitioned(const Region& region, const PipelineOptions& options,
                                const Context& ctx);

/// Merges per-part meshes whose first vertices are their subregion's boundary points (in
/// order) into one mesh: nodes first (by node id), then each part's interior vertices in
/// part order. Quads keep their part in quad_part. The numbering is known from the part
/// sizes, so parts are copied in parallel (current oneTBB arena).
QuadMesh merge_part_meshes(const Subregions& subregions, const std::vector<QuadMesh>& parts);

/// Appends the region-boundary edges of the merged mesh (node ids, with tag and ring), part
/// by part, exactly as merge_part_meshes lists them.
void add_merged_boundary(const Subregions& subregions, QuadMesh& out);

/// One quad around a vertex v being optimised: the quad's corners in mesh order, v at
/// corner `at`. The relaxation lists v's quads in ascending global quad id, so that the
/// search below gives bitwise the same position whatever the number of processes.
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
