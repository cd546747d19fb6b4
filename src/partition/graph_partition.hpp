// paraquad — k-way partitions of a weighted dual graph (SPEC §1.4; issue 5 items 1 and 3).
//
// Two partitioners share this interface:
// - partition_recursive_bisection: the cvt-gp method. Recursive bisection with a per-level
//   balance window (so the ±imbalance bound on the final parts does not compound), METIS
//   multilevel bisection as the initial cut, region-growing connectivity repair, FM
//   refinement that never disconnects a side, and a final k-way refinement.
// - partition_metis_kway: the METIS baseline (PartGraphKway, contiguity requested), repaired
//   by region growing when a part comes back in pieces.
//
// Both are deterministic (same graph, k, imbalance and seed → same partition), single
// threaded, and keep no global state. Node weights are balanced, arc weights are cut.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/context.hpp"
#include "tessellation/dual_graph.hpp"
#include "tessellation/tessellation.hpp"
#include "partition/partition.hpp"

namespace paraquad {

/// What a partitioner did and achieved. All figures are computed from the result, not
/// assumed. Counters add up when the same report is passed to several calls.
struct PartitionReport {
  std::int64_t metis_calls = 0;       ///< METIS_PartGraph* invocations
  std::int64_t repaired_pieces = 0;   ///< stray pieces moved by k-way region growing
  std::int64_t repaired_nodes = 0;    ///< nodes moved by region growing (k-way, bisections)
  std::int64_t late_repairs = 0;      ///< of those, nodes moved after refinement (should be 0:
                                      ///< refinement never disconnects; a safety net)
  std::int64_t refine_moves = 0;      ///< nodes moved by bisection FM refinement (kept)
  std::int64_t kway_moves = 0;        ///< nodes moved by the final k-way refinement
  std::int64_t pinch_moves = 0;       ///< cells moved so that no part touches itself at a
                                      ///< vertex (repair_pinched_parts)
  std::int32_t graph_components = 0;  ///< connected components of the input graph
  double cut = 0.0;                   ///< final cut weight (each arc once)
  double R_W = 0.0;                   ///< max part weight / min part weight (inf if empty)
  double max_imbalance = 0.0;         ///< max_i |W_i / (W / k) − 1|
  bool connected = false;             ///< every part non-empty and one piece
  bool balanced = false;              ///< every part within [1 − imbalance, 1 + imbalance] × W/k
  double angle_penalty = 0.0;         ///< D_θ = Σ δ over separator pairs (angle variant only)
  std::int64_t angle_pairs = 0;       ///< N_C, the number of those pairs (angle variant only)
  std::vector<std::string> notes;     ///< repairs and compromises, for the user
};

/// The cvt-gp partitioner: recursive bisection of `graph` into k parts.
/// Inputs: k ≥ 1 parts (k ≤ n_nodes for non-empty parts); imbalance ε (0.10 = ±10 %): every
/// final part should weigh within [1 − ε, 1 + ε] × W/k; ctx.seed seeds METIS; ctx.log gets
/// the report's notes. When the graph has several components (a region in pieces) and
/// k ≥ their number, each component gets its own parts (as many as keep its parts closest
/// to W/k, at least one), so every part stays connected and the balance target of a part
/// is its component's weight over its part count; with more components than parts, parts
/// are connected within each component only (noted).
/// Output: the partition; `report` (may be null) gets the figures and notes.
Partition partition_recursive_bisection(const DualGraph& graph, int k, double imbalance,
                                        const Context& ctx, PartitionReport* report);

/// cvt-gp with the separator angle term (issue 5 item 2): the objective becomes
/// cut length + μ·D_θ, D_θ = Σ δ over every pair of separator edges at every tessellation
/// vertex (SPEC §2), μ = angle_weight × the mean arc weight, so λ is scale-free: a pair
/// deviating by δ radians costs as much as λ·δ mean shared lengths of cut. Within each
/// bisection the term is folded into the arc weights (exact at vertices of three cells —
/// generic Voronoi vertices; pairs at other vertices left out); the final k-way
/// refinement uses exact gains of cut + μ·D_θ.
/// Inputs: as partition_recursive_bisection, plus the tessellation whose cell i is graph
/// node i, and angle_weight λ ≥ 0 (0 gives the plain partition's objective).
/// Output: the partition; report->angle_penalty / angle_pairs get D_θ and N_C.
Partition partition_recursive_bisection_angle(const DualGraph& graph,
                                              const Tessellation& tessellation, int k,
                                              double imbalance, double angle_weight,
                                              const Context& ctx, PartitionReport* report);

/// The METIS baseline: METIS_PartGraphKway (cut objective, contiguity on when the graph is
/// connected; per component otherwise, or without contiguity when there are more
/// components than parts), weights scaled to 32-bit integers, fixed seed.
/// Inputs: k ≥ 1; imbalance ε → METIS ubvec 1 + ε (bounds only the heaviest part); seed.
/// Output: the partition after region-growing repair of any part METIS left in pieces;
/// `report` (may be null) gets the figures and notes.
Partition partition_metis_kway(const DualGraph& graph, int k, double imbalance,
                               PartitionReport* report, std::uint64_t seed = 0);

/// Region-growing connectivity repair: in every part the heaviest piece stays, and every
/// other piece moves to the neighbouring part whose main piece it shares most arc weight
/// with (pieces touching only other stray pieces wait for a later round). Pieces that
/// touch no other part (whole graph components) stay. Balance is not restored.
/// Input/output: `partition`. Returns the number of nodes moved; counts go to `report`.
std::int64_t repair_part_connectivity(const DualGraph& graph, Partition& partition,
                                      PartitionReport* report);

/// Fills the figures of `report` (cut, R_W, max_imbalance, connected, balanced against
/// W/k ± ε) from a partition.
void measure_partition(const DualGraph& graph, const Partition& partition, double imbalance,
                       PartitionReport& report);

/// The graph as METIS sees it: node weights scaled so that their total stays ≤ 2^27
/// (every node ≥ 1), arc weights scaled so that the total over all arcs (both directions)
/// stays ≤ 2^27 (every arc ≥ 1, the same integer in both directions). Keeping both totals
/// far below 2^31 leaves room for the sums METIS forms while coarsening.
/// Throws InternalError for a non-finite or negative weight or an asymmetric graph.
struct MetisWeights {
  std::vector<std::int32_t> node_weight;
  std::vector<std::int32_t> arc_weight;  ///< per arc of graph.adjacency
};
MetisWeights metis_scaled_weights(const DualGraph& graph);

}  // namespace paraquad
