// paraquad — `--method exact`: the geometry-integrated partition model solved to proven
// optimality for small graphs (SPEC §1 baselines; issue 5 item 5).
//
// The model of one bisection (k = 2): a binary x_v per node (its side), a separator
// indicator y_a = |x_u − x_v| per arc, and
//
//   minimise   L_S + λ·D_θ        (L_S = Σ_a w_a y_a, w_a the arc's shared length;
//                                  D_θ = Σ δ over the pairs of separator edges at every
//                                  tessellation vertex, exactly as SPEC §2 counts them)
//   subject to each side's weight within [1 − ε, 1 + ε] × W/2 (to 1e-12·W),
//              each side non-empty and connected.
//
// y_a is pinned to x_u XOR x_v by four rows (so arc costs may be negative), and every pair
// term φ·[e sep][f sep] is exact:
// - both edges between the same two cells: φ·y_a;
// - the edges share a cell s, e = (o1, s), f = (s, o2), and o1, o2 are neighbours (every pair
//   at a vertex of three cells): φ·(y_e + y_f − y_g)/2, linear and exact for two labels
//   (the fold of SPEC §7.2); with the triangle rows of (e, f, g) as tight in the LP as the
//   product's own linearisation;
// - otherwise (opposite edges at a vertex of ≥ 4 cells, outer cells not neighbours):
//   an auxiliary z ≥ y_e + y_f − 1, z ≥ 0 with cost φ, which is y_e·y_f at the optimum.
// So vertices of any degree are handled exactly; no pair is left out. Connectivity:
// x_u ≤ Σ_{v∈N(u)} x_v per node and side up front; node-cut constraints
// x_a + x_b − Σ_{s∈S} x_s ≤ 1 and their complements 2 − x_a − x_b − Σ_{s∈S}(1 − x_s) ≤ 1,
// S a minimal separator of two pieces a, b of a side, added lazily — in the branch and bound
// at integral LP solutions, and in an outer loop that re-solves until the optimum returned
// has both sides connected. Valid knapsack-tree inequalities
// Σ_{e∈T} min(W(T_e), W − H)·y_e ≥ W − H (T a shortest-path tree of the LP's y, W(T_e) the
// weight below e, H the heaviest side allowed) and triangle inequalities on 3-cliques
// tighten the LP bound. Solved with COIN-OR CBC (one thread, no time or node limit, so
// deterministic), a greedy connected start improved by local search as incumbent, objective
// scaled by the mean arc length, gap 0 (1e-9 of that unit).
//
// k > 2: recursive bisection, each bisection solved exactly with the model above (so each
// cut is optimal given the cuts above it; the k-way result is not a proven k-way optimum).
// Sides get ⌊k/2⌋ and ⌈k/2⌉ parts; their windows follow cvt-gp's non-compounding rule
// (graph_partition.hpp): a subset still to be split r more times keeps its mean part weight
// within ±ε·(L − r)/L of W/k (L = ⌈log2 k⌉); when that window admits no connected
// bisection the bisection is solved again in the full ±ε window (noted). Angle pairs with
// one edge already a separator (cells in different subsets) cost λ·φ·y of the other;
// pairs with an edge inside a subset not split yet count when that subset is split. No
// backtracking: a bisection with no connected solution even in the full window throws.
#pragma once

#include <cstdint>

#include "tessellation/dual_graph.hpp"
#include "tessellation/tessellation.hpp"
#include "partition/graph_partition.hpp"
#include "partition/partition.hpp"

namespace paraquad {

/// The largest graph partition_exact accepts.
inline constexpr std::int64_t kExactMaxNodes = 200;

/// The exact partitioner (see above). Inputs: the dual graph whose node i is cell i of
/// `tessellation` (edges built); 1 ≤ k ≤ n_nodes ≤ kExactMaxNodes, a connected graph when
/// k ≥ 2; imbalance ε ∈ [0, 1); angle_weight λ ≥ 0, literal: the objective is
/// L_S + λ·D_θ in the tessellation's length units (cvt-gp's λ is scale-free, μ = λ × mean
/// arc weight: pass that product to get the same trade-off).
/// Output: the partition (deterministic). `report` (may be null) gets the figures
/// (measure_partition), angle_penalty = D_θ, angle_pairs = N_C, and notes with the
/// objective and the solve statistics (branch-and-bound nodes, lazy cuts, re-solves, time).
/// Throws InputError for a graph larger than kExactMaxNodes, k out of range, a disconnected
/// graph, ε or λ out of range, or when no bisection meets the balance window with both sides
/// connected; InternalError when the tessellation does not match the graph or CBC fails.
Partition partition_exact(const DualGraph& graph, const Tessellation& tessellation, int k,
                          double imbalance, double angle_weight, PartitionReport* report);

}  // namespace paraquad
