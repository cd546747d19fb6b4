// paraquad — the polygons of the parts of a partitioned tessellation (SPEC §1.5): what the
// parts GeoJSON holds, what the pictures fill, and where subregion boundaries come from.
//
// A part's boundary is made of the tessellation edges with the part on one side and another
// part (a separator) or the outside of the region on the other. Those edges are chained into
// rings of tessellation vertex ids, so two neighbouring parts list the same vertices along
// their common separator (bitwise equal coordinates), and every vertex is kept, collinear
// ones included (the δθ of SPEC §2 is counted at every vertex). Each edge-connected piece of
// a part (partition/figures.hpp) is one polygon: its outer ring counter-clockwise, then its
// holes clockwise. Rings are simple: a boundary that touches itself at a vertex is split
// there, so two pieces touching at a vertex are two polygons, and a hole touching the outer
// ring at a vertex is a hole of that polygon.
#pragma once

#include <cstdint>
#include <vector>

#include "tessellation/dual_graph.hpp"
#include "tessellation/tessellation.hpp"
#include "partition/partition.hpp"

namespace paraquad {

/// Polygons of every part, as a struct of arrays. Part p owns polygons
/// part_polygon_start[p] .. part_polygon_start[p+1]); polygon q owns rings
/// polygon_ring_start[q] .. polygon_ring_start[q+1]), the first its outer ring; ring r is
/// ring_vertex[ring_start[r] .. ring_start[r+1]) (tessellation vertex ids, closed
/// implicitly, no vertex twice).
struct PartPolygons {
  std::vector<std::int64_t> part_polygon_start;  ///< k + 1 offsets
  std::vector<std::int32_t> polygon_part;        ///< per polygon: its part
  std::vector<std::int64_t> polygon_ring_start;  ///< n_polygons + 1 offsets
  std::vector<std::int64_t> ring_start;          ///< n_rings + 1 offsets
  std::vector<std::int64_t> ring_vertex;         ///< tessellation vertex ids

  std::int64_t n_polygons() const { return static_cast<std::int64_t>(polygon_part.size()); }
  std::int64_t n_rings() const { return static_cast<std::int64_t>(ring_start.size()) - 1; }
  std::int64_t n_parts() const { return static_cast<std::int64_t>(part_polygon_start.size()) - 1; }
};

/// Input: a tessellation with built edges and a valid partition (require_valid_partition).
/// Output: the parts' polygons. Polygons of a part come in increasing order of their piece's
/// smallest cell id; rings and their starting vertices follow the order of the edges, so
/// the result depends only on the input. Throws InternalError when the part boundaries do
/// not close into rings (edges inconsistent with the cells) or a piece has no outer ring.
PartPolygons part_polygons(const Tessellation& tessellation, const Partition& partition);

/// Signed area of ring r of `polygons` (shoelace relative to the ring's first vertex):
/// positive for the counter-clockwise outer rings, negative for holes.
double ring_signed_area(const Tessellation& tessellation, const PartPolygons& polygons,
                        std::int64_t r);

/// Area of polygon q: its outer ring's area minus its holes'.
double polygon_area(const Tessellation& tessellation, const PartPolygons& polygons, std::int64_t q);

/// Parts that touch themselves at a vertex ("pinched"): around a tessellation vertex the
/// cells of one part form two or more runs, separated by other parts' cells (or by the
/// outside of the region at a boundary vertex). Such a part is one piece, but its boundary
/// passes the vertex twice (an island touched at one corner by another part's triangle:
/// the part's outer ring touches its hole there), which no subregion mesh can take.
/// Repair, vertex by vertex in id order, a few passes: of the moves that undo the pinch —
/// give the cells between two runs to the pinched part, or give one of its runs to the
/// part next to it — the one that moves the least area and leaves every part it takes
/// cells from non-empty. A part that the move would cut in pieces keeps its largest; the
/// others go with the move (they touch the moved cells), so every part stays one piece.
/// Pinches with no such move stay (the subregion builder then names the part). Input: a tessellation with built edges, its dual graph
/// and a partition into one-piece parts. Output: `partition` changed in place; returns the
/// number of cells moved (0 when no part is pinched).
std::int64_t repair_pinched_parts(const Tessellation& tessellation, const DualGraph& graph,
                                  Partition& partition);

/// Vertices at which some part is pinched (see repair_pinched_parts), ascending.
std::vector<std::int64_t> pinched_part_vertices(const Tessellation& tessellation,
                                                const Partition& partition);

}  // namespace paraquad
