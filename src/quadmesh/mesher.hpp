// paraquad — the quad mesher: all-quadrilateral meshing of one region (SPEC §1.6).
//
// Design (see docs/MESHER.md, which uses the same step numbers as this list, the steps'
// file headers and mesher.cpp): a Q-Morph-style advancing front on a background
// triangulation.
//  1. Boundary preparation (prepare_boundary): every ring kept or resampled at spacing h,
//     every connected component with an even number of segments. The mesh never adds,
//     moves or drops a prepared boundary vertex.
//  2. Interior points: rows of an advancing front offset inward from every ring at
//     distance h (paving's end, side, corner and reversal classes), points that collide
//     with another front, the boundary or points already placed dropped, so that fronts
//     merge and split where they meet; a square lattice aligned with the boundary where no
//     row reaches; Delaunay refinement where the boundary is finer than h (the size field).
//  3. A constrained Delaunay triangulation (CGAL) of the boundary and the points.
//     3b. The lattice's core: lattice cells deep inside are quads as they are, and only the
//     band between the region's rings and the core's loops is triangulated.
//  4. Pairing: triangles merged in pairs into quads, front by front from the boundary
//     inward (Lee & Lo; the Q-Morph front order), best quad first.
//  5. Closure: the leftover triangles (an even number per component, by parity) joined in
//     pairs by paths of split edges, every element replaced by a template. Always all-quad.
//  6. Clean-up and smoothing, never moving the boundary, never inverting a quad and never
//     lowering the minimum scaled Jacobian: 6a. topological clean-up (rotate_edges,
//     clean_topology); 6b. Laplacian smoothing (smooth_mesh) and single-vertex
//     optimisation of the worst quads (optimize_quads); 6c. joint optimisation
//     (optimize_quads_jointly); 6d. local repair of what moving vertices cannot lift.
//  7. Mending in patches: in large regions, the quads a round leaves below a target are
//     meshed again locally, a patch's new quads kept only when they are better.
// Steps 3 to 7 form a round; a round whose closure or SJ floor fails (or, a few times, one
// that leaves quads below the soft target) refines the points there and runs again, and
// the best valid round is the result.
#pragma once

#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "core/context.hpp"
#include "quadmesh/lattice_frame.hpp"
#include "quadmesh/quad_mesh.hpp"
#include "region/region.hpp"
#include "region/sizing.hpp"

namespace paraquad {

/// Meshes of at least this many points give freed heap pages back to the system between
/// the mesher's steps (MeshOptions::trim_heap_points) and in assess_quality.
inline constexpr std::int64_t kMeshTrimHeapPoints = std::int64_t{1} << 16;

struct MeshOptions {
  /// The requested target edge length h (<= 0: the default, settle_sizing); read by
  /// prepare_boundary alone, which settles the Sizing every later stage is given.
  double size = 0.0;
  /// A graded size field (src/sizing); when set, options.size is not read and the sizing is
  /// {field->h_max(), field}. Null: uniform.
  std::shared_ptr<const SizeFunction> size_field;
  bool resample = false;          ///< resample every ring even when its segments fit [h/2, 2h]
  double feature_angle_deg = 20;  ///< boundary vertices turning more than this are kept
  int boundary_rows = 2;          ///< rows of the front before the lattice takes over
  int smoothing_iterations = 8;   ///< global smoothing passes
  /// Quads left below the SJ floor or the soft target (SJ 0.2) by a whole-region round are
  /// meshed again in patches around them (step 7) before any further round, in regions of
  /// 2^13 points or more (below, a whole round costs less); off for the patches themselves
  /// (their own rounds refine them) and in tests of the rounds.
  bool mend_patches = true;
  /// Between steps, freed heap pages go back to the system for meshes of at least this
  /// many points, so that the peak memory is the largest step's, not that of a step plus
  /// what the ones before it freed (builtin:pipe:4000: 240 → 169 B per quad). Every
  /// trimmed page is faulted in again by the next step: the pipeline, meshing many parts
  /// at once, sets 2^20 for them (trimming its parts took key:20000 -k 64 from 21 to 29 s).
  std::int64_t trim_heap_points = kMeshTrimHeapPoints;
  /// prepare_boundary refuses (InputError, naming the narrowest place) a region whose
  /// estimate_quads is above this; <= 0: no limit.
  double max_quads = 0;
  /// With a graded field, rows of the front follow it into the graded zone; a region whose
  /// rounds fail with them is meshed again without (off: only that second way).
  bool graded_rows = true;
  /// The lattice of the core (step 2): a partition's, the whole region's lattice_frame_of
  /// shared by every part so that their cores are one lattice and their separators can run
  /// along its lines (its spacing must be the sizing's h); none: the region's own.
  std::optional<LatticeFrame> lattice_frame;
  /// The region's own lattice (no lattice_frame) in phase with its straight sides parallel
  /// to it where they agree (lattice_frame_of): a rectangle or an L meshes as one grid. The
  /// pipeline's parts keep the half cell (their sides are separators sampled at their own
  /// spacing: builtin:pipe:4000 at k 256, SJ min 0.594 → 0.549 with the phase).
  bool lattice_phase_from_sides = true;
  /// Per point of the region meshed: 1 where no row of the front is offset from it (a
  /// part's separator vertices, which the shared lattice meets: PipelineOptions::seamless);
  /// read only when it has a flag per point (patches of step 7 get none).
  std::vector<std::uint8_t> rowless_vertices;
  /// Workers for prepare_boundary's quad estimate over a graded field (the only part of
  /// preparation that runs in parallel; the result does not depend on it).
  int estimate_threads = 1;
};

/// The quads a region needs at its sizing, known before meshing (issue 20: no hangs).
struct QuadEstimate {
  double quads = 0;          ///< area_quads + channel_quads
  double area_quads = 0;     ///< ∫ h⁻² dA over the region
  /// Quads the narrow places need beyond the area term: along every stretch of boundary
  /// that faces another (across the water) closer than h/2, ∫ ds / width, halved (two
  /// sides). A channel w wide and L long adds about L / w.
  double channel_quads = 0;
  double narrowest_width = INFINITY;  ///< the smallest width found across the water
  Point narrowest_at{};               ///< where (on the boundary)
  /// The boundary segment whose channel needs the most quads: where, its width, its
  /// length and those quads.
  Point worst_at{};
  double worst_width = INFINITY, worst_length = 0, worst_segment_quads = 0;
};

/// Estimates the quads `region` (validated) needs at `sizing`: the area term by
/// sizing/size_field.hpp's estimated_quads (`threads` workers), the narrow places linear
/// in the boundary's segments (an R-tree query each). Deterministic.
QuadEstimate estimate_quads(const Region& region, const Sizing& sizing, int threads = 1);

/// MeshOptions::trim_heap_points for the pipeline's parts.
inline constexpr std::int64_t kPartTrimHeapPoints = std::int64_t{1} << 20;

/// Figures of one meshing run, for the report.
struct MeshStats {
  double size = 0.0;                     ///< h used (a figure for the report, never read)
  std::int64_t n_boundary_segments = 0;  ///< after preparation
  std::int64_t rings_resampled = 0;
  std::int64_t segments_split_for_parity = 0;
  std::int64_t interior_points = 0;
  std::int64_t triangles = 0;
  std::int64_t leftover_triangles = 0;  ///< closed by the parity templates
  std::int64_t fallback_fronts = 0;     ///< leftover pairs closed by split paths
  std::int64_t refinements = 0;         ///< rounds of local refinement the closure needed
  std::int64_t mended_patches = 0;      ///< patches meshed again whose quads were kept (step 7)
  QuadEstimate estimate;                ///< set by prepare_boundary
  std::int64_t smoothing_moves = 0;
  std::int64_t edge_rotations = 0;  ///< topological clean-up
  /// Seconds per step: points, triangulation, pairing, closure, smoothing, final check.
  double t_points = 0, t_triangulate = 0, t_pair = 0, t_close = 0, t_smooth = 0, t_check = 0;
};

/// What boundary preparation hands to every later stage: the boundary as it will be
/// meshed, and the sizing settled for it.
struct PreparedRegion {
  Region region;
  Sizing sizing;
};

/// The prepared boundary (step 1): a copy of `region` with rings resampled where needed and
/// every connected component (an outer ring, its holes) holding an even number of segments
/// (the longest segment of an odd component is split), and the sizing settled from
/// options.size (settle_sizing on the input region). Requires a validated region.
PreparedRegion prepare_boundary(const Region& region, const MeshOptions& options, MeshStats& stats);

/// Meshes a region whose boundary is already prepared (even segment count per component)
/// at `sizing` (options.size is not read). The result is all-quad, conforming, with no quad
/// of SJ <= 0 and exactly the prepared boundary; throws InternalError if that cannot be
/// achieved (never expected).
QuadMesh mesh_prepared_region(const Region& prepared, const Sizing& sizing,
                              const MeshOptions& options, const Context& ctx, MeshStats& stats);
/// The same for what prepare_boundary returned.
QuadMesh mesh_prepared_region(const PreparedRegion& prepared, const MeshOptions& options,
                              const Context& ctx, MeshStats& stats);

/// prepare_boundary then mesh_prepared_region.
QuadMesh mesh_region(const Region& region, const MeshOptions& options, const Context& ctx,
                     MeshStats& stats);

/// Topological clean-up (step 6a): rotates interior edges (the shared edge of two quads is replaced
/// by another diagonal of their hexagon) when that brings the vertices' quad counts closer
/// to regular (4 inside; on the boundary the count its angle calls for) and keeps both new
/// quads' SJ at least min(their SJ before, 0.35). Boundary edges never change. Returns the
/// number of rotations. Deterministic.
std::int64_t rotate_edges(QuadMesh& mesh, int sweeps);

/// Topological clean-up (step 6a) around every irregular interior vertex (valence != 4): edge
/// rotations and diagonal collapses (a quad's two opposite corners merged), one that lowers
/// Σ|valence − 4| at once or a neutral one followed by one that does; a change is kept when,
/// after local Laplacian passes, no quad around it is below min(0.3, the smallest SJ there
/// before), so the mesh minimum never falls below min(0.3, what it was) (the optimisation
/// that follows lifts such quads). Boundary vertices keep their quad counts and positions;
/// merged interior vertices and collapsed quads are removed (the others keep their order,
/// boundary vertices their ids). Up to `sweeps` sweeps; returns the changes kept. A sweep
/// searches again only around the vertices that a kept change came near since their last
/// search (the same search would find nothing again); `search_all` searches around every
/// irregular vertex in every sweep (tests: the result is the same). Deterministic.
std::int64_t clean_topology(QuadMesh& mesh, int sweeps, bool search_all = false);

/// Smoothing (step 6b) of the free vertices (those on no boundary edge: mesh.boundary_edges,
/// or the edges used by one quad when that list is empty): Gauss–Seidel passes in vertex
/// order moving each vertex toward the centroid of its edge neighbours, a move kept only if
/// no incident quad ends below min(its SJ before, 0.5) — so no quad is inverted and the
/// minimum never falls. Returns the number of moves kept. Deterministic.
std::int64_t smooth_mesh(QuadMesh& mesh, int iterations);

/// Optimisation of the worst quads (step 6b, after smoothing): every free vertex of a quad with SJ
/// below `below` moves, by pattern search, to where the smallest SJ of its quads is largest,
/// in vertex order, for up to `sweeps` sweeps. No vertex's local minimum falls, so neither
/// does the mesh's; boundary vertices never move. Returns the moves kept. Deterministic.
std::int64_t optimize_quads(QuadMesh& mesh, double below, int sweeps);

/// Optimisation of the quads that optimize_quads leaves below `below` (step 6c): for each
/// such quad (in index order), its free corners and their free edge neighbours (16 at most)
/// move together by a random search seeded with the quad's index, a trial kept only when
/// the smallest SJ of their quads rises; so no quad around them ends below that smallest SJ
/// before, and the mesh minimum never falls. Free: on no boundary edge and of vertex tag 0.
/// Returns the quads whose surroundings rose. Deterministic.
std::int64_t optimize_quads_jointly(QuadMesh& mesh, double below);

}  // namespace paraquad
