// paraquad — the MADD baseline (SPEC §1 `madd`; issue 5 item 4): medial axis domain
// decomposition after Linardakis & Chrisochoides (ACM TOMS Algorithm 870, 2008), as
// summarised in SPEC §7.3.
//
// What is followed
// - Repeated bisection until k parts, the subdomain of largest weight (area) first.
// - Every bisection re-triangulates its subdomain: CGAL's constrained Delaunay triangulation
//   of the subdomain's sampled boundary alone (first without interior points), so the
//   triangles' circumcentres approximate the subdomain's medial axis. Chosen over
//   "triangulate once at size h": interior Steiner points would make the circumcentres
//   meaningless as medial-axis points and the radii no longer normal to the boundary.
// - Every triangle whose largest angle is below 90° − 1° is split into three nodes by the
//   radii from its circumcentre to its corners (node weight: the sub-triangle's area);
//   obtuse (and right, or within 1° of right) triangles, whose circumcentre is outside or on
//   an edge, and triangles with two or three boundary edges are one node each (whole).
// - Arcs cross a radius (separator piece: circumcentre → corner) or a Delaunay edge (piece:
//   the edge). Every corner is a boundary vertex, so every separator piece meets the
//   boundary; θ_min is its smallest angle with the boundary edges at the boundary end(s).
//   Arc weight = length × 1/(θ_min − Φ + 1), Φ = 0.9·π/3; where θ_min < Φ the two nodes
//   are merged outright. The merged graph is bisected by METIS (multilevel bisection,
//   PartGraphRecursive with 2 parts, cut objective, fixed seed, weights scaled by
//   metis_scaled_weights) and stray pieces are glued back (repair_part_connectivity).
//   (Departure: a greedy rebalancing follows, see below.)
// - The cut becomes the separator polylines (radii through medial-axis points, Delaunay
//   edges); every separator bordering a subdomain that will be cut again is resampled at
//   spacing ≈ h, so the next triangulation sees a uniformly sampled boundary.
//
// Where it departs
// - k need not be a power of two: every subdomain carries a part budget n (the root: k, or
//   the share of each region component, Adams apportionment by area), is split into
//   ⌊n/2⌋ : ⌈n/2⌉ with METIS target fractions in that proportion (the published halving
//   would give R_W = 2 for k = 5); the order (largest first) then does not change the result.
// - Balance. METIS gets ubfactor ub = 1 + max(0.01, imbalance / ⌈log2 k⌉). The repair can
//   move large stray pieces (islands cut METIS's sides apart), so a greedy rebalancing
//   follows: boundary nodes of the heavier side, best cut gain first, move across while
//   that side stays connected, until it is within ub. A cut is accepted when each side
//   weighs at most (ub + 0.03) × its target —
//   much tighter than the published "larger side under 70–75 %" (with that bound and no
//   retries, builtin:key gave R_W 1.7 at k = 32 and 3.3 at k = 128). When the boundary-only
//   triangulation cannot give such a cut (its merged nodes are too coarse: a square's corner fans
//   merge into quarters, the big triangles at medial-axis branch points are whole), the bisection
//   is retried on the same boundary with interior Steiner points (centroids of the triangles above
//   1/128, then 1/512, of the subdomain's area, inserted round by round; at those interior vertices
//   there is no boundary angle, θ counts as π/2), then also without the small-angle
//   merging (small angles only weighted, coefficient 1/(max(θ − Φ, −0.9) + 1)); the first
//   accepted cut wins, else the best balanced one. report.notes says how many bisections
//   needed which attempt, and how many still left a side above the published 75 % bound.
// - No smoothing of separator endpoints along the boundary: endpoints stay at boundary
//   sample vertices (moving them would move the region's own boundary vertices or vertices
//   shared with neighbouring parts).
// - The region's boundary segments longer than 1.5 h are subdivided into round(l / h)
//   pieces first (the published method takes the boundary sampling as given).
// - δθ (SPEC §2) counts every vertex: the separator samples, where a straight separator
//   runs through at 180°, each add a pair with δ = 0, which lowers MADD's mean δθ against
//   methods whose separators bend at every vertex.
//
// Output. The cells of the tessellation are the merged groups of each final part's last
// triangulation: one edge-connected polygon per group (outer ring counter-clockwise, holes
// clockwise), built from the boundary edges of its triangles / sub-triangles; vertices are
// shared (region points, boundary subdivision points, circumcentres, separator samples), so
// partition_figures, part_polygons and the parts GeoJSON work on it. The partition gives
// every final part one id; every part is one edge-connected piece when the region is
// connected (several region components: each gets its own parts when k ≥ their number).
// Deterministic: same region, k, h, imbalance and ctx.seed → the same result.
#pragma once

#include "core/context.hpp"
#include "tessellation/tessellation.hpp"
#include "partition/graph_partition.hpp"
#include "partition/partition.hpp"
#include "region/region.hpp"
#include "region/sizing.hpp"

namespace paraquad {

struct MaddResult {
  Tessellation tessellation;  ///< merged groups as cells, edges built
  Partition partition;        ///< k parts of those cells
  PartitionReport report;     ///< METIS calls, repairs, notes; figures of the final graph
};

/// Input: a validated region (region/validate.hpp), k ≥ 1 parts, h the boundary sampling
/// spacing (h <= 0: the mean boundary segment length), imbalance ε (0.10 = ±10 %; sets the
/// per-bisection METIS tolerance), ctx.seed (METIS), ctx.log (notes), ctx.progress.
/// Output: see MaddResult; report's figures (R_W, cut, connected, ...) are measured on the
/// dual graph of the output tessellation (measure_partition).
/// Throws InputError when a subdomain's triangulation has too few nodes for its part
/// budget (k too large for the boundary sampling: lower h), InternalError on a geometric
/// failure (constraints that cross).
MaddResult partition_madd(const Region& region, int k, const Sizing& sizing, double imbalance,
                          const Context& ctx);

}  // namespace paraquad
