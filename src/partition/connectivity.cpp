#include "partition/connectivity.hpp"

#include <fmt/format.h>

#include "core/error.hpp"
#include "partition/graph_partition_detail.hpp"

namespace paraquad {

namespace {

void check_labels(const DualGraph& graph, const Partition& partition) {
  if (static_cast<std::int64_t>(partition.part.size()) != graph.n_nodes())
    throw InternalError(fmt::format("partition has {} labels for a graph of {} nodes",
                                    partition.part.size(), graph.n_nodes()));
  for (std::size_t v = 0; v < partition.part.size(); ++v)
    if (partition.part[v] < 0 || partition.part[v] >= partition.k)
      throw InternalError(
          fmt::format("node {} has part {} outside [0, {})", v, partition.part[v], partition.k));
}

/// Components of the subgraph keeping only the arcs whose ends share a label (all arcs
/// when `label` is null). Returns the number of components; `component` gets the ids.
std::int32_t label_components(const DualGraph& graph, const std::int32_t* label,
                              std::vector<std::int32_t>& component) {
  return gp_detail::csr_label_components(graph.arc_start, graph.adjacency, graph.n_nodes(), label,
                                         component);
}

}  // namespace

std::int32_t graph_components(const DualGraph& graph, std::vector<std::int32_t>* component) {
  std::vector<std::int32_t> local;
  std::vector<std::int32_t>& out = component ? *component : local;
  return label_components(graph, nullptr, out);
}

std::vector<std::int32_t> graph_part_pieces(const DualGraph& graph, const Partition& partition) {
  check_labels(graph, partition);
  std::vector<std::int32_t> component;
  const std::int32_t count = label_components(graph, partition.part.data(), component);
  // Components are numbered in order of their first node, so each is seen first at a node
  // of its own part.
  std::vector<std::int32_t> pieces(partition.k, 0);
  std::vector<char> seen(count, 0);
  for (std::size_t v = 0; v < partition.part.size(); ++v)
    if (!seen[component[v]]) {
      seen[component[v]] = 1;
      ++pieces[partition.part[v]];
    }
  return pieces;
}

bool graph_parts_connected(const DualGraph& graph, const Partition& partition) {
  for (const std::int32_t p : graph_part_pieces(graph, partition))
    if (p != 1) return false;
  return true;
}

std::vector<double> graph_part_weights(const DualGraph& graph, const Partition& partition) {
  check_labels(graph, partition);
  std::vector<double> weight(partition.k, 0.0);
  for (std::size_t v = 0; v < partition.part.size(); ++v)
    weight[partition.part[v]] += graph.node_weight[v];
  return weight;
}

double graph_cut_weight(const DualGraph& graph, const Partition& partition) {
  check_labels(graph, partition);
  double cut = 0.0;
  for (std::int64_t u = 0; u < graph.n_nodes(); ++u)
    for (std::int64_t a = graph.arc_start[u]; a < graph.arc_start[u + 1]; ++a) {
      const std::int64_t w = graph.adjacency[a];
      if (w > u && partition.part[w] != partition.part[u]) cut += graph.arc_weight[a];
    }
  return cut;
}

}  // namespace paraquad
