// paraquad — graph-only connectivity and weight figures of a partition of a DualGraph.
//
// These work on the dual graph alone (no tessellation geometry), so partitioners can check
// their own results cheaply; the geometric figures of SPEC §2 live in partition/figures.hpp.
#pragma once

#include <cstdint>
#include <vector>

#include "tessellation/dual_graph.hpp"
#include "partition/partition.hpp"

namespace paraquad {

/// Connected components of the whole graph.
/// Output: component id per node (0 .. count-1, numbered in order of their smallest node);
/// returns the number of components.
std::int32_t graph_components(const DualGraph& graph, std::vector<std::int32_t>* component);

/// Pieces of every part: the connected components of the subgraph induced by each part.
/// Input: a partition with part[v] in [0, k) for every node.
/// Output: per part, its number of pieces (0 for an empty part).
std::vector<std::int32_t> graph_part_pieces(const DualGraph& graph, const Partition& partition);

/// True when every part is non-empty and one connected piece of the graph.
bool graph_parts_connected(const DualGraph& graph, const Partition& partition);

/// Total node weight of every part (k entries).
std::vector<double> graph_part_weights(const DualGraph& graph, const Partition& partition);

/// Cut weight: sum of the weights of the arcs whose ends lie in different parts, each
/// undirected arc counted once (for a CVT dual graph: the separator length L_S).
double graph_cut_weight(const DualGraph& graph, const Partition& partition);

}  // namespace paraquad
