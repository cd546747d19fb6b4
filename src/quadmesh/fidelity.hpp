// paraquad — geometric fidelity of a mesh to the region it was given (SPEC §2 "Fidelity",
// §4 `fidelity`): how far the mesh boundary is from the *input* boundary, how much area
// it gained or lost, which input rings it dropped and which narrow features it closed.
//
// The mesh is given by its boundary loops as a Region (mesh_boundary_region of a QuadMesh,
// or the prepared boundary the mesh conforms to exactly). Every figure is computed from
// the two sets of rings alone, so tests/tools/check.py computes the same ones from files.
#pragma once

#include <cstdint>
#include <vector>

#include "quadmesh/quad_mesh.hpp"
#include "region/region.hpp"
#include "region/sizing.hpp"

namespace paraquad {

struct FidelityOptions {
  /// A boundary vertex is on the input boundary when within this fraction of the input's
  /// bounding-box diagonal of it (SPEC §2: 1e-9).
  double on_boundary_rel = 1e-9;
  /// Hausdorff sampling: every segment of both boundaries is cut into m = ⌈L / δ⌉ equal
  /// pieces (at least 1), δ = sample_fraction · h, and the exact point-to-segment distance
  /// of every piece end (segment ends included) to the other boundary is taken. Since the
  /// distance to a set is 1-Lipschitz, the true directed Hausdorff distance lies in
  /// [sampled, sampled + δ/2]: with 1/16, within h/32.
  double sample_fraction = 1.0 / 16.0;
  /// A piece of the symmetric difference between the input and the mesh counts when its
  /// area exceeds this fraction of the input's area...
  double feature_area_rel = 1e-10;
  /// ... and it is deep for its size: its depth (the largest distance of its vertices from
  /// the mesh boundary) is at least this fraction of its perimeter. A slot or channel cut
  /// off (depth d, width w ≪ d: perimeter ≈ 2d) or a notch deeper than its mouth counts;
  /// the thin lenses between resampled chords and the arcs they replace (depth a sagitta,
  /// perimeter twice their length along the boundary) do not, nor does a shallow bay
  /// (those show in the Hausdorff distance).
  double feature_depth_of_perimeter = 0.25;
  /// At most this many rings and features listed (the counts and areas cover all).
  std::size_t max_listed = 100;
  /// Worker threads (0: the calling arena's, every core unless inside one). The figures do
  /// not depend on it.
  int threads = 0;
};

/// Per input ring: the Hausdorff distance between it and the mesh loops that follow it.
struct RingFidelity {
  std::int64_t ring = 0;     ///< input ring index
  std::int64_t loops = 0;    ///< mesh loops that follow it
  double hausdorff = 0.0;    ///< max of both directed distances (region units)
  double hausdorff_h = 0.0;  ///< the same, each sample's distance over h at the sample
};

/// An input ring that no mesh loop follows.
struct DroppedRing {
  std::int64_t ring = 0;
  Point location;     ///< its first vertex
  double area = 0.0;  ///< |its area|
};

/// A piece of the symmetric difference of input and mesh (a feature closed off, or a piece
/// added): the region between one mesh boundary segment, whose ends lie on the input ring
/// its loop follows, and the stretch of that ring between them. (Where that stretch
/// crosses the segment the piece is a figure eight: its area is then the net one.)
struct ClosedFeature {
  Point location;      ///< a point inside it
  double area = 0.0;   ///< its area
  double width = 0.0;  ///< 2·area / perimeter (the width of a long thin strip, exactly)
  double depth = 0.0;  ///< largest distance of its vertices from the mesh boundary
  bool lost = true;    ///< inside the input, outside the mesh (else: added by the mesh)
};

struct Fidelity {
  double tolerance = 0.0;  ///< on_boundary_rel × the input's diagonal
  std::int64_t boundary_vertices = 0;
  std::int64_t boundary_vertices_off_input = 0;  ///< farther than `tolerance` from it
  double max_vertex_distance = 0.0;  ///< largest distance of a mesh boundary vertex to it
  double hausdorff = 0.0;            ///< two-sided, sampled (FidelityOptions)
  double hausdorff_h = 0.0;          ///< largest sample distance over h at the sample
  double mesh_to_input = 0.0, input_to_mesh = 0.0;  ///< the two directed distances
  double sample_spacing = 0.0;                      ///< δ used (at h)
  std::vector<RingFidelity> rings;                  ///< per input ring followed, by ring
  double area_input = 0.0, area_mesh = 0.0;
  double area_difference = 0.0;           ///< mesh − input
  double area_relative_difference = 0.0;  ///< (mesh − input) / input
  std::vector<DroppedRing> rings_dropped;
  std::int64_t rings_dropped_count = 0;
  std::vector<ClosedFeature> features_closed;  ///< largest area first, at most max_listed
  std::int64_t features_closed_count = 0;
  double features_closed_area = 0.0;
};

/// The boundary loops of `mesh` (its boundary_edges, or the edges of one quad only when
/// those are empty) as a Region of rings, in walk order; loops that are not closed are
/// skipped.
Region mesh_boundary_region(const QuadMesh& mesh);

/// Measures `boundary` (the mesh's boundary loops) against `input` (validated) at `sizing`.
/// Mesh loops follow the input ring nearest to most of their vertices.
Fidelity measure_fidelity(const Region& input, const Region& boundary, const Sizing& sizing,
                          const FidelityOptions& options = {});

}  // namespace paraquad
