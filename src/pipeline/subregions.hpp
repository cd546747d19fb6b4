// paraquad — the subregions of a partition (SPEC §1.5): every part's boundary loops, with
// its share of the region's boundary (the region's own vertices) and the separator curves
// it shares with its neighbours, each curve sampled once so that both neighbours hold
// bitwise-identical vertices.
#pragma once

#include <cstdint>
#include <vector>

#include "cvt/tessellation.hpp"
#include "partition/partition.hpp"
#include "region/region.hpp"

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
};

/// Builds the subregions of `partition` of `tessellation`, a tessellation of `region` (the
/// prepared boundary: its vertices are tessellation vertices) at target size h.
///  - A separator curve is a maximal chain of separator edges between the same two parts;
///    it ends where three parts meet or at the region boundary. A curve of length l gets
///    2·⌈l / (2h)⌉ equal segments along its polyline.
///  - A curve that ends on the region boundary within h/3 of a region vertex ends at that
///    vertex instead (no sliver segment) — unless another curve already ends there or
///    takes that vertex, the curve's first edge from the vertex would cut the boundary, or
///    the curve's other end lies within one region segment of the vertex (the part between
///    them would close to nothing), or the first edge from the vertex would keep less than
///    half the clearance from the boundary that the edge from the crossing had. A curve
///    whose first edge passes within h/20 of the far end of its crossing's segment ends
///    there instead, however far (no crescent between the edge and a headland).
///  - Where an edge between two cells of the same part crosses the region boundary, that
///    crossing is no node: the part's ring keeps the region's segment whole, so every
///    boundary node that no separator ends at is a region vertex or a parity split.
///  - Where a chord between two samples would cross the boundary or another curve (a
///    polyline bending round an islet), that curve is sampled finer there (each pair of
///    segments cut in four, at last the polyline's own vertices): a departure from
///    SPEC §1.5's count that validity needs; both neighbours still share the samples and
///    every curve keeps an even count. `repaired_curves` counts them.
///  - Each part's rings are its polygons' rings (outer counter-clockwise, holes clockwise);
///    a polygon whose segment count is odd has its longest region-boundary segment split —
///    the longest whose midpoint lies on `input` when given (the region before its boundary
///    was resampled: a chord's midpoint would put a mesh vertex off the input boundary).
/// Throws InternalError when the part geometry is inconsistent.
Subregions build_subregions(const Region& region, const Tessellation& tessellation,
                            const Partition& partition, double h, const Region* input = nullptr);

}  // namespace paraquad
