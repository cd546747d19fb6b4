// paraquad — the subregions of a partition (SPEC §1.5): every part's boundary loops, with
// its share of the region's boundary (the region's own vertices) and the separator curves
// it shares with its neighbours, each curve sampled once so that both neighbours hold
// bitwise-identical vertices.
#pragma once

#include <cstdint>
#include <vector>

#include "partition/partition.hpp"
#include "quadmesh/lattice_frame.hpp"
#include "region/region.hpp"
#include "tessellation/tessellation.hpp"

namespace paraquad {

/// Every subregion boundary vertex of the whole partition ("node"), once, and every
/// part's subregion as a Region whose points are nodes.
struct Subregions {
  std::vector<Point> node;  ///< node coordinates
  std::vector<std::int32_t>
      node_tag;  ///< boundary tag (> 0) on the region boundary, 0 on separators
  std::vector<std::uint8_t>
      node_on_separator;            ///< 1 for nodes of a separator curve (junctions included)
  std::vector<Region> part_region;  ///< per part (k): rings of node coordinates
  std::vector<std::vector<std::int64_t>> part_node;  ///< per part: node id of each region point
  /// per part, per point i: 1 when segment i (point i → next) lies on the region's boundary
  std::vector<std::vector<std::uint8_t>> part_segment_on_boundary;
  /// per part, per point i: the ring of the prepared region that segment i lies on (or -1)
  std::vector<std::vector<std::int32_t>> part_segment_ring;
  std::int64_t n_curves = 0;           ///< separator curves
  std::int64_t parity_splits = 0;      ///< region-boundary segments split for parity
  std::int64_t snapped_endpoints = 0;  ///< separator ends moved onto a nearby boundary vertex
  /// separator curves sampled finer (or on their polyline) because a chord crossed the
  /// boundary or another curve
  std::int64_t repaired_curves = 0;
  std::int64_t orthogonalised_ends =
      0;  ///< separator ends turned to leave the boundary at right angles
  /// Boundary nodes put on the input ring off the prepared boundary: separator ends that
  /// met a prepared chord (a resampled ring's segment) off the input ring, and parity
  /// splits of a chord, moved onto the input ring between the chord's ends. The prepared
  /// region must then take these points too (boundary_as_meshed).
  std::int64_t boundary_points_added = 0;
  /// separator ends left on a chord farther than the fidelity tolerance (1e-9 of the input's
  /// diagonal) from the input ring (moving them would have come too near another node or
  /// made a crossing)
  std::int64_t ends_off_input = 0;
  /// separator curves laid along the parts' shared lattice, and junctions moved onto it
  std::int64_t lattice_curves = 0, lattice_junctions = 0;
  /// of the laid curves, those with an odd segment count (between two coastal parts)
  std::int64_t lattice_odd_curves = 0;
  /// 1 when a part came out odd with no region segment to split, and the subregions were
  /// built again with every curve even
  std::int64_t lattice_even_fallback = 0;
};

/// The region's boundary as the subregions hold it: `prepared` itself when no boundary
/// point was added (sub.boundary_points_added == 0) and not `always`, else each prepared ring
/// walked along the parts' region-boundary segments from its first point (every prepared point is a
/// node), so that it also has the nodes put on the input ring, the crossings and parity
/// splits between them. The mesh of the parts has exactly this boundary.
Region boundary_as_meshed(const Region& prepared, const Subregions& sub, bool always = false);

/// Builds the subregions of `partition` of `tessellation`, a tessellation of `region` (the
/// prepared boundary: its vertices are tessellation vertices) at target size h. In order
/// (the passes of pipeline/subregions_detail.hpp, where each one's rules are written):
///  - separator curves: maximal chains of separator edges between the same two parts,
///    ending where three parts meet or at the region boundary;
///  - snapping: a curve end on a region segment moves onto a nearby region vertex under one
///    policy of tolerances relative to h (SnapPolicy: within h/3, or where its first edge
///    grazes the vertex), unless that would squeeze a part or swing an edge onto the coast;
///    a junction of curves within h/3 of the boundary, one edge from it, moves onto it;
///  - nodes: a crossing of the boundary by an edge inside one part is no node (the part's
///    ring keeps the region's segment whole);
///  - sampling: a curve of length l gets 2·⌈l/(2h)⌉ equal segments along its polyline;
///    with a graded `field`, 2·⌈n/2⌉ segments of equal spacing count n = ∫ ds / h(s), and
///    the snapping and end rules take their fractions of the field's h at each end;
///  - ends at the boundary: turned to leave it at right angles where there is room;
///  - with a `lattice` (the one the parts lay; uniform sizing only), curves through open
///    water laid along its lines at its spacing (align_curves_to_lattice);
///  - ends on the input: a separator end on a resampled chord, off the `input` ring (when
///    given), moves onto the input ring between the chord's ends (then the prepared
///    region is boundary_as_meshed);
///  - needle ends: an end whose first chord meets the boundary at under 15 degrees, or that
///    was left off the input, moves onto a boundary neighbour where that is better;
///  - chord repair: a curve whose chords cross the boundary or another curve is sampled
///    finer there (a departure from SPEC §1.5's count that validity needs; counts stay
///    even, both neighbours share the samples);
///  - part rings: each part's polygons' rings (outer counter-clockwise, holes clockwise);
///  - parity: an odd polygon has its longest region-boundary segment split — the longest
///    whose midpoint lies on `input` when given (the region before its boundary was
///    resampled).
/// Throws InternalError when the part geometry is inconsistent.
Subregions build_subregions(const Region& region, const Tessellation& tessellation,
                            const Partition& partition, double h, const Region* input = nullptr,
                            const SizeFunction* field = nullptr,
                            const LatticeFrame* lattice = nullptr);

}  // namespace paraquad
