// paraquad — internals shared by the graph partitioners (graph_partition.cpp,
// recursive_bisection.cpp). Not a public interface.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "tessellation/dual_graph.hpp"
#include "tessellation/tessellation.hpp"
#include "partition/graph_partition.hpp"

namespace paraquad::gp_detail {

/// Components of a CSR graph (offsets `start`, neighbours `adj`, n nodes) keeping only the
/// arcs whose ends share a label (all arcs when `label` is null). Returns the number of
/// components; `component` gets each node's. Shared by DualGraph and LocalGraph users.
template <class Index>
std::int32_t csr_label_components(const std::vector<Index>& start, const std::vector<Index>& adj,
                                  Index n, const std::int32_t* label,
                                  std::vector<std::int32_t>& component) {
  component.assign(static_cast<std::size_t>(n), -1);
  std::vector<Index> stack;
  std::int32_t count = 0;
  for (Index s = 0; s < n; ++s) {
    if (component[s] >= 0) continue;
    component[s] = count;
    stack.push_back(s);
    while (!stack.empty()) {
      const Index u = stack.back();
      stack.pop_back();
      for (Index a = start[u]; a < start[u + 1]; ++a) {
        const Index w = adj[a];
        if (component[w] >= 0 || (label && label[w] != label[u])) continue;
        component[w] = count;
        stack.push_back(w);
      }
    }
    ++count;
  }
  return count;
}

/// A compact copy of a DualGraph (32-bit indices, as METIS wants them) or of a subgraph of
/// one. Arcs of a node are sorted by neighbour; both directions carry the same weight.
struct LocalGraph {
  std::vector<std::int32_t> start;  ///< n + 1 offsets
  std::vector<std::int32_t> adj;
  std::vector<double> arc_w;
  std::vector<double> node_w;
  std::int32_t n() const { return static_cast<std::int32_t>(node_w.size()); }
  double total_node_weight() const;
  double total_arc_weight() const;  ///< both directions
};

/// Validates `graph` (CSR offsets, sorted neighbours without duplicates or self-loops,
/// every arc present in both directions, finite non-negative weights) and copies it.
/// The two directions of an arc get their mean weight, so they are bitwise equal.
/// Throws InternalError naming the first fault.
LocalGraph local_graph(const DualGraph& graph);

/// The subgraph induced by `nodes` (ascending ids of `g`); local node i is nodes[i].
/// `scratch` has g.n() entries, all -1 on entry and on return.
LocalGraph induced_subgraph(const LocalGraph& g, const std::vector<std::int32_t>& nodes,
                            std::vector<std::int32_t>& scratch);

/// Connected components of `g` restricted to arcs whose ends share `label` (all arcs when
/// `label` is null), numbered in order of their smallest node. Returns their number.
std::int32_t components(const LocalGraph& g, const std::int32_t* label,
                        std::vector<std::int32_t>& component);

/// METIS weights of `g` (see metis_scaled_weights).
void scale_for_metis(const LocalGraph& g, std::vector<std::int32_t>& node_weight,
                     std::vector<std::int32_t>& arc_weight);

/// One METIS call on `g` (nparts ≥ 2): k-way (optionally with contiguity) or recursive
/// bisection, cut objective, `tpwgts` target fractions (may be empty: equal), `ubfactor`
/// (1 + imbalance), fixed seed. Returns false when METIS reports an error.
bool metis_partition(const LocalGraph& g, int nparts, const std::vector<double>& tpwgts,
                     double ubfactor, bool kway, bool contig, std::uint64_t seed,
                     std::vector<std::int32_t>& part, PartitionReport* report);

/// Parts per component by the Adams (smallest divisor) method: every component gets one
/// part, then each further part goes to the component whose weight per part is largest
/// (never more parts than nodes), which minimises the heaviest mean part weight.
/// Requires k ≥ the number of components.
std::vector<std::int32_t> apportion_parts(const std::vector<double>& weight,
                                          const std::vector<std::int32_t>& count, int k);

/// Whether a node can leave its part without disconnecting it, decided locally: a BFS from
/// one same-part neighbour, through same-part nodes other than v, must reach every other
/// same-part neighbour within `budget` visited nodes. Conservative (a "false" may be a
/// move that would have been safe around a long hole), never wrong when it says "true".
class RemovalCheck {
 public:
  explicit RemovalCheck(std::int32_t n, int budget = 160) : mark_(n, 0), budget_(budget) {}
  bool safe(const LocalGraph& g, const std::int32_t* label, std::int32_t v);

 private:
  std::vector<std::uint32_t> mark_;
  std::uint32_t stamp_ = 0;
  std::vector<std::int32_t> queue_;
  int budget_;
};

/// Region-growing repair on a LocalGraph (see repair_part_connectivity). Returns nodes moved.
std::int64_t repair_pieces(const LocalGraph& g, std::vector<std::int32_t>& part, int k,
                           PartitionReport* report);

/// The separator angle term D_θ (SPEC §2's δ summed over every pair of separator edges at
/// every tessellation vertex) of a partition of a tessellation's cells, weighted by μ, in
/// the two forms the partitioner needs (SPEC §7.2, folding the angle term):
/// - exact change of D_θ when one cell changes part (k-way refinement gains);
/// - within one bisection, the term folded into arc weights.
/// Graph node i is tessellation cell i.
class AngleTerm {
 public:
  /// Throws InternalError when the graph and the tessellation disagree on the cell count.
  AngleTerm(const Tessellation& tessellation, const LocalGraph& g, double mu);
  double mu() const { return mu_; }
  /// D_θ of labels `part` (unweighted), and the number of separator pairs N_C.
  double penalty(const std::int32_t* part, std::int64_t* pairs = nullptr) const;
  /// D_θ(after) − D_θ(before) when cell v moves to part q (unweighted).
  double delta(const std::int32_t* part, std::int32_t v, std::int32_t q) const;
  /// Adds μ·ψ to the arc weights of `sub`, the subgraph induced by `nodes` (ascending),
  /// about to be bisected. `local` maps graph nodes to sub's ids (−1 outside);
  /// `subset` gives every node's current subset (nodes of different subsets end in
  /// different parts, so an edge between them is already a separator). Exact where a
  /// vertex has three cells; pairs of edges that share no cell (vertices of degree ≥ 4),
  /// and pairs whose two outer cells are not neighbours, are left out. Weights stay
  /// ≥ 1 % of the shared length, and symmetric.
  void fold(LocalGraph& sub, const std::vector<std::int32_t>& nodes,
            const std::vector<std::int32_t>& local, const std::vector<std::int64_t>& subset) const;

 private:
  struct Pair {
    std::int32_t e, f;  ///< interior edges (indices into edge_cells_)
    double phi;         ///< deviation of their angle from the nearest multiple of π/2
  };
  std::vector<std::array<std::int32_t, 2>> edge_cells_;
  std::vector<Pair> pairs_;
  std::vector<std::int32_t> cell_pair_start_, cell_pairs_;  ///< pairs touching each cell
  double mu_;
};

}  // namespace paraquad::gp_detail
