// paraquad — the weighted dual graph of a tessellation (SPEC §1.3).
#pragma once

#include <cstdint>
#include <vector>

#include "tessellation/tessellation.hpp"

namespace paraquad {

/// One node per cell (weight: its area), one arc per pair of cells that share at least one
/// edge (weight: the total length they share). Stored as compressed adjacency (CSR): the
/// arcs of node u are adjacency[arc_start[u] .. arc_start[u+1]), sorted by neighbour id,
/// each undirected arc appearing once in each direction with the same weight. No
/// self-loops. arc_edges lists, per arc, the tessellation edges it stands for (so that
/// separator angles can be evaluated: SPEC §2's δθ).
struct DualGraph {
  std::vector<double> node_weight;           ///< cell area
  std::vector<double> node_boundary_length;  ///< length of the region boundary in the cell
  std::vector<std::int64_t> arc_start;       ///< n_nodes + 1 offsets
  std::vector<std::int64_t> adjacency;       ///< neighbour node of each arc
  std::vector<double> arc_weight;            ///< shared length of each arc (> 0)
  std::vector<std::int64_t> arc_edge_start;  ///< n_arcs + 1 offsets into arc_edges
  std::vector<std::int64_t> arc_edges;       ///< tessellation edge ids per arc

  std::int64_t n_nodes() const { return static_cast<std::int64_t>(node_weight.size()); }
  std::int64_t n_arcs() const { return static_cast<std::int64_t>(adjacency.size()); }
};

/// Builds the dual graph of a tessellation whose edges are built (build_tessellation_edges).
/// Edges of zero length do not make two cells neighbours.
DualGraph build_dual_graph(const Tessellation& tessellation);

}  // namespace paraquad
