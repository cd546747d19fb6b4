// paraquad — the partition figures of SPEC §2 (R_W, R_C, L_S, δθ, N_C, connected) and the
// edge-connected pieces of the parts, computed from a tessellation's edges.
//
// The figures are those tests/tools/check.py computes from the parts GeoJSON
// (io/parts_io.hpp), here from the cells and edges instead of from coordinates: a separator
// is a tessellation edge with cells of two different parts on its sides, δθ is taken over
// every vertex and every unordered pair of separator edges incident to it, and a part is
// connected when it is one edge-connected piece (cells joined through edges of positive
// length) — which is when part_polygons (partition/part_geometry.hpp) gives it one polygon.
#pragma once

#include <cstdint>
#include <vector>

#include "tessellation/tessellation.hpp"
#include "partition/partition.hpp"

namespace paraquad {

/// Throws InternalError unless partition.k >= 1 and partition.part has one entry in
/// [0, k) per cell of the tessellation (a partitioner that got it wrong is a bug).
void require_valid_partition(const Tessellation& tessellation, const Partition& partition);

/// The edge-connected pieces of the parts: two cells of the same part are in the same piece
/// when a chain of cells of that part joins them, each sharing an edge of positive length
/// with the next. Cells touching at a vertex only are not joined.
struct PartPieces {
  std::vector<std::int64_t> cell_piece;     ///< per cell: its piece
  std::vector<std::int32_t> piece_part;     ///< per piece: its part
  std::vector<std::int64_t> part_n_pieces;  ///< per part (k entries): its number of pieces
  std::int64_t n_pieces() const { return static_cast<std::int64_t>(piece_part.size()); }
};

/// Input: a tessellation with built edges and a valid partition of its cells. Output: the
/// pieces, numbered in increasing order of their smallest cell id (so deterministic).
/// Throws as require_valid_partition.
PartPieces part_pieces(const Tessellation& tessellation, const Partition& partition);

/// Number of edge-connected pieces of every part (k entries; 0 for an empty part).
std::vector<std::int64_t> part_components(const Tessellation& tessellation,
                                          const Partition& partition);

/// Input: a tessellation with built edges (build_tessellation_edges) and a valid partition.
/// Output: the figures of SPEC §2 (partition/partition.hpp). areas: sum of cell_area per part
/// (compensated); R_W = max/min area, inf when a part is empty; L_S: length of the edges
/// whose two cells lie in different parts (the region boundary excluded); R_C = L_S / (k A_M)
/// with A_M = tessellation_area; at every vertex, every unordered pair of its separator
/// edges of positive length counts once in N_C with δ = min_k |θ − kπ/2|, θ ∈ [0, π] the
/// angle between the two edges (atan2(|cross|, dot): accurate also near 0 and π, where the
/// checker's acos loses half the digits); delta_theta and delta_theta_std are δ's mean and
/// population standard deviation (0 when N_C = 0); connected: every part has exactly one
/// piece. Throws as require_valid_partition.
PartitionFigures partition_figures(const Tessellation& tessellation, const Partition& partition);

}  // namespace paraquad
