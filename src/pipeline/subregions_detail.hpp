// paraquad — the passes of build_subregions (pipeline/subregions.hpp), one family per file:
//   subregion_curves.cpp   separator curves, boundary links, nodes
//   subregion_snap.cpp     snapping curve ends onto region vertices (SnapPolicy)
//   subregion_samples.cpp  sampling, ends at the boundary, chord repair
//   subregion_rings.cpp    part rings, parity
// Internal to the pipeline (and its tests): not a public header.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include "core/error.hpp"
#include "partition/partition.hpp"
#include "pipeline/subregions.hpp"
#include "quadmesh/boundary_index.hpp"
#include "quadmesh/lattice_frame.hpp"
#include "region/region.hpp"
#include "tessellation/tessellation.hpp"

namespace paraquad::subregions_detail {

/// The maximal chains of separator edges (edges between cells of two different parts).
/// split_for_parity's failure: a part with an odd number of boundary segments and none on
/// the region boundary to split (build_subregions then samples every curve even).
class OddPartWithoutRegionSegment : public InternalError {
 public:
  using InternalError::InternalError;
};

struct SeparatorCurves {
  std::vector<std::vector<std::int64_t>> sep_at;  ///< per vertex: its separator edges
  /// per vertex: 1 where a curve may end — on the region boundary, where the number of
  /// separators is not two, where two separators divide different pairs of parts, and at
  /// the first vertex of a closed curve
  std::vector<std::uint8_t> is_break;
  std::vector<std::int64_t> edge_curve;  ///< per edge: its curve, or -1 (no separator)
  /// per curve: its tessellation vertices, first to last (a closed curve repeats its first)
  std::vector<std::vector<std::int64_t>> curve_vertices;
};

/// Input: a tessellation with built edges and a partition of its cells.
/// Output: its separator curves. A curve is walked from each break vertex (ascending) along
/// each of its unvisited separators until the next break; what is left are closed curves,
/// each walked from its smallest vertex, which becomes a break.
SeparatorCurves separator_curves(const Tessellation& t, const Partition& partition);

/// How the tessellation's boundary vertices sit on the prepared region.
struct BoundaryLinks {
  /// per vertex: the region point with bitwise the same coordinates (the CVT keeps region
  /// vertices), or -1 (a crossing: where a cell edge meets a region segment)
  std::vector<std::int64_t> vertex_region_point;
  /// per boundary vertex: its neighbours along the boundary, region on the left
  /// (prev → v → next); -1 elsewhere
  std::vector<std::int64_t> prev, next;
};

/// Input: the prepared region and a tessellation of it. Output: its boundary links.
BoundaryLinks boundary_links(const Region& region, const Tessellation& t);

/// A tolerance as a fraction num/den of a length: of(x) = x·num/den, so that h/3 is computed
/// as h/3 exactly (no double holds 1/3: h·(1/3) could differ from h/3 in its last bit, and
/// the subregions with it).
struct Fraction {
  double num = 1.0, den = 1.0;
  double of(double x) const { return x * num / den; }
};

/// When a separator end on the region boundary (a crossing of a region segment) moves onto
/// a region vertex w next to it. Lengths are fractions of the target size h; the rules that
/// refuse a snap are each a predicate of snap_curve_ends, named below.
struct SnapPolicy {
  /// Snap radius: an end within h/3 of w moves onto it, so that no segment shorter than
  /// h/3 is left between the crossing and the vertex (a sliver for the part mesher).
  Fraction snap_radius{1.0, 3.0};
  /// Grazing (rule `grazes`): an end whose first edge passes within h/20 of w moves onto w
  /// however far it is, since the part between the edge and the coast would be a crescent
  /// thinner than its mesh could fill (gulf_separator_grazes_a_headland: an edge 3.4 m from
  /// a headland at h = 400 m, SJ 0.003). A grazed vertex is preferred to a nearer one.
  Fraction graze_radius{1.0, 20.0};
  /// Clearance (rule `keeps_clear`): the clearance of a first edge from the boundary is
  /// measured up to h/8 (12 bisections): farther than that no edge is a sliver's side, and
  /// the cap keeps the R-tree queries small.
  Fraction clearance_cap{1.0, 8.0};
  int clearance_bisections = 12;
  /// Clearance kept (rule `keeps_clear`): a snap is refused when the first edge from w
  /// keeps less than half the clearance the edge from the crossing had: a snap 70 m toward
  /// an islet swung a 3.6 km edge to within metres of it (gulf_snap_swings_a_separator_onto_
  /// an_islet). Dimensionless.
  double clearance_kept = 0.5;
  /// Clearance of an edge to another boundary point (rule `keeps_clear`): measured short of
  /// that end, where its own segment comes near, by a quarter of the edge's length but at
  /// most h/4 (an edge much longer than h is shortened by h/4 only). Dimensionless, and a
  /// fraction of h.
  double boundary_end_shortening = 0.25;
  Fraction boundary_end_shortening_cap{1.0, 4.0};
  /// Touching (rule `first_edges_clear`): a first edge whose far end lies on the boundary
  /// touches it there, so the crossing test moves that end toward w by 1e-7 of the edge's
  /// length. This one is relative to the edge, not to h: an offset of 1e-7 of the edge
  /// stays far above rounding (1e-16 relative) and far below any feature of the region,
  /// whatever the edge's length against h; as a fraction of h it would be an absolute
  /// offset of a different size per edge, and change the subregions.
  double touch_offset = 1e-7;
};

/// The rules of one snap: may the separator end v (a crossing on the boundary, with
/// separators) move onto region vertex w (a boundary neighbour of v)? Each rule reads the
/// snaps made so far (`snap_to`, the far end of an already-snapped edge is its vertex).
class SnapRules {
 public:
  SnapRules(const Tessellation& t, const Region& region, const SeparatorCurves& curves,
            const BoundaryLinks& links, const std::vector<std::int64_t>& snap_to, double h,
            const SnapPolicy& policy, const SizeFunction* field = nullptr);
  /// The size the policy's fractions are of at tessellation vertex v: h, or the graded
  /// field's value there.
  double h_at(std::int64_t v) const;
  /// Refused when w already has a separator or a snapped end (two crossings either side of
  /// an islet's corner snapping to it would squeeze the part between them to a point:
  /// gulf_1e7_part_ring_touches_itself).
  bool free(std::int64_t w, const std::vector<std::uint8_t>& taken) const;
  /// Allowed only when no first edge of v's separators, from w instead of v, crosses the
  /// boundary (an islet's corner between them). Edges ending on the boundary are tested
  /// short of that end by policy.touch_offset.
  bool first_edges_clear(std::int64_t v, std::int64_t w) const;
  /// Refused when a curve from v has its other end at w or within one region segment of w
  /// along the boundary: the curve would close onto that segment and squeeze a cell to
  /// nothing (gulf_cvt_cell_collapses_onto_a_segment).
  bool collapses(std::int64_t v, std::int64_t w) const;
  /// The clearance of segment (a, b) from the boundary segments without region point `skip`,
  /// capped at policy.clearance_cap of h (bisected below it).
  double clearance(Point a, Point b, std::int64_t skip, double h) const;
  /// Refused when a first edge from w keeps less than policy.clearance_kept of the
  /// clearance the edge from v had.
  bool keeps_clear(std::int64_t v, std::int64_t w) const;
  /// True when a first edge of v passes within policy.graze_radius of w.
  bool grazes(std::int64_t v, std::int64_t w) const;

 private:
  std::int64_t first_edge_end(std::int64_t v, std::int64_t e) const;
  const Tessellation& t_;
  const SeparatorCurves& curves_;
  const BoundaryLinks& links_;
  const std::vector<std::int64_t>& snap_to_;
  double h_;
  const SizeFunction* field_;
  SnapPolicy policy_;
  BoundaryIndex region_index_;
};

/// Input: the tessellation, the prepared region, its curves and links, h and the policy.
/// Output: per vertex, the region vertex its curves' end moves onto, or -1. Vertices in
/// ascending order; of the two boundary neighbours (prev first) the nearest within the snap
/// radius, or a grazed one, that the rules allow. Then every junction inside the region (a
/// break with two or more separators) whose curve to the boundary is a single edge ending,
/// directly or through its snap, at a region vertex w within the snap radius moves onto w
/// (that curve vanishes: both its ends are w), when no other curve of it would end at w
/// too and first_edges_clear and keeps_clear allow w. Adds the snaps to `snapped`.
/// With the partition, a crossing may also move onto a region vertex w within the snap
/// radius that already holds an end, when the boundary edge between them is the only
/// boundary its part has: that part then touches the boundary at w alone, where it
/// touched it along a sliver (sweep seed 1658, -k 64: 3.7 cm between two curves' ends,
/// part 63 could not be closed).
std::vector<std::int64_t> snap_curve_ends(const Tessellation& t, const Region& region,
                                          const SeparatorCurves& curves, const BoundaryLinks& links,
                                          double h, const SnapPolicy& policy, std::int64_t& snapped,
                                          const SizeFunction* field = nullptr,
                                          const Partition* partition = nullptr);

/// Chords (p, q) and (p, r) that share the end p meet beyond it only where they overlap:
/// r on the line pq, on q's side of p (exact orientation).
bool overlap_at_shared_end(Point p, Point q, Point r);
/// True when segments (a, b) and (c, d) cross or touch (exact predicates).
bool segments_meet(Point a, Point b, Point c, Point d);

/// The boundary nodes of a Subregions (node_tag > 0) where they are when it is built, for
/// one question: does a polygon hold one? A turned end, a separator laid on the lattice, or
/// a chord standing for a piece of its polyline, whose polygon holds a boundary node would
/// put that node's island (or coast) on the other side of the separator without crossing
/// its boundary.
class BoundaryNodeIndex {
 public:
  explicit BoundaryNodeIndex(const Subregions& out);
  /// True when a boundary node other than `skip_a` and `skip_b` lies strictly inside `poly`
  /// (by the even-odd rule with exact predicates; `poly` need not be simple; one on its
  /// boundary, such as a corner, is not: the inexact test this replaced counted a curve's
  /// far end, a corner of the polygon its turned end sweeps, as inside about half the time,
  /// and refused the turn: 7 ends of the skerry coast at h = 45, k 64).
  bool holds_node(const std::vector<Point>& poly, std::int64_t skip_a,
                  std::int64_t skip_b = -1) const;

 private:
  using BPoint = boost::geometry::model::point<double, 2, boost::geometry::cs::cartesian>;
  using Tree = boost::geometry::index::rtree<std::pair<BPoint, std::size_t>,
                                             boost::geometry::index::rstar<16>>;
  const std::vector<Point>& node_;
  Tree tree_;
};

/// Nodes in a grid of cell h, for clearance tests within h of a point.
class NodeGrid {
 public:
  NodeGrid(const std::vector<Point>& nodes, double h) : h_(h) {
    for (std::size_t id = 0; id < nodes.size(); ++id) {
      const auto [ix, iy] = cell_of(nodes[id]);
      grid_[key_of(ix, iy)].push_back(static_cast<std::int64_t>(id));
    }
  }
  /// True when accept(id) holds for every node id in the 3 × 3 cells around p (stops at the
  /// first refusal).
  template <class Accept>
  bool all_near(Point p, Accept&& accept) const {
    const auto [ix, iy] = cell_of(p);
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        auto it = grid_.find(key_of(ix + dx, iy + dy));
        if (it == grid_.end()) continue;
        for (const auto id : it->second)
          if (!accept(id)) return false;
      }
    return true;
  }

 private:
  std::pair<std::int64_t, std::int64_t> cell_of(Point p) const {
    const auto ix = static_cast<std::int64_t>(std::floor(p.x / h_)) + (1 << 30);
    const auto iy = static_cast<std::int64_t>(std::floor(p.y / h_)) + (1 << 30);
    return {ix, iy};
  }
  static std::uint64_t key_of(std::int64_t ix, std::int64_t iy) {
    return (static_cast<std::uint64_t>(ix) << 32) ^ static_cast<std::uint64_t>(iy);
  }
  double h_;
  std::unordered_map<std::uint64_t, std::vector<std::int64_t>> grid_;
};

/// Removes the nodes that no vertex or curve uses any more; the others keep their order
/// (vertex_node and curve_nodes renumbered).
void drop_unused_nodes(Subregions& out, std::vector<std::int64_t>& vertex_node,
                       std::vector<std::vector<std::int64_t>>& curve_nodes);

/// Appends a node to `out` (coordinates, tag, on a separator or not); returns its id.
std::int64_t add_node(Subregions& out, Point p, std::int32_t tag, bool on_separator);

/// Input: the tessellation, the prepared region, curves, links and snaps. Output: per
/// vertex its node (-1: none), nodes appended to `out` in vertex order: every boundary
/// vertex and break is a node, but a snapped end takes its vertex's node, and a crossing
/// without separators (an edge between two cells of one part) is dropped: its part's ring
/// keeps the region's segment whole (gulf_cvt_gp_part_ring_has_a_2_cm_segment).
std::vector<std::int64_t> place_nodes(const Tessellation& t, const Region& region,
                                      const SeparatorCurves& curves, const BoundaryLinks& links,
                                      const std::vector<std::int64_t>& snap_to, Subregions& out);

/// A curve's polyline (its vertices, snapped ends moved) and cumulative arc lengths.
struct Polyline {
  std::vector<Point> pts;
  std::vector<double> along;
};
Polyline curve_polyline(const Tessellation& t, const std::vector<std::int64_t>& vertices,
                        const std::vector<std::int64_t>& snap_to);

/// Input: curves, snaps, vertex nodes, h, a graded size field or null, and the boundary
/// links or null. Output: per curve its node ids, first end to last: uniform, 2·⌈l/(2h)⌉ (at
/// least 2) equal segments along its polyline — but with `links`, a curve with an end where
/// the region's spacing b (the region segment a crossing lies on, a region vertex's mean
/// segment) is under h/2 takes 2·⌈n/2⌉ segments of equal spacing count at the size
/// min(h, b + 0.3·d) (d the distance along it from that end); graded, 2·⌈n/2⌉ segments of equal
/// spacing count, n = ∫ ds / h(s) (graded_curve_samples). The inner samples are appended to `out`
/// as separator nodes, curve by curve.
std::vector<std::vector<std::int64_t>> sample_curves(
    const Tessellation& t, const SeparatorCurves& curves, const std::vector<std::int64_t>& snap_to,
    const std::vector<std::int64_t>& vertex_node, double h, Subregions& out,
    const SizeFunction* field = nullptr, const BoundaryLinks* links = nullptr);

/// The arc-length positions of the inner samples of a polyline (`along` its cumulative
/// lengths) sampled at a graded size: the polyline is cut into pieces no longer than a
/// fifth of the size at their start, ∫ ds / h summed by the trapezoid rule, and the
/// 2·⌈n/2⌉ − 1 inner samples placed at equal fractions of it.
std::vector<double> graded_curve_samples(const Polyline& line, const SizeFunction& field);

/// Separators should leave the region's boundary at right angles (a quad mesher meets an
/// acute separator with a sliver). At each curve end on the boundary (with both boundary
/// neighbours) whose first segment leaves inward (its component along the inward normal at
/// least a quarter of its length), the samples within 3h are pulled toward the normal line —
/// fully up to h, fading out by 3h — unless a moved sample would come within h/2 of a node
/// of another curve or of the boundary. Output: per curve 1 when an end was turned (and
/// out.orthogonalised_ends counts the ends); samples move in `out`.
std::vector<std::uint8_t> orthogonalise_curve_ends(
    const Tessellation& t, const SeparatorCurves& curves, const BoundaryLinks& links,
    const std::vector<std::int64_t>& snap_to,
    const std::vector<std::vector<std::int64_t>>& curve_nodes, double h, Subregions& out,
    const SizeFunction* field = nullptr);

/// The input region's rings as closed polylines, each with a parameter s ∈ [0, n): s = j + f
/// is the point at fraction f of the ring's j-th segment. Segments in an R-tree; queries are
/// not thread-safe.
class InputRings {
 public:
  /// `prepared`: the prepared region (the boundary the tessellation was built on), for
  /// clear_split.
  InputRings(const Region& input, const Region& prepared);
  const Region& region() const { return input_; }
  /// True when the two segments a → p and p → b (a and b existing boundary nodes, p a new
  /// one off the prepared boundary) cross or touch no segment of the prepared region,
  /// tested short of a and b by 1e-7 of their lengths (exact predicates).
  bool clear_split(Point a, Point p, Point b) const;
  /// BoundaryIndex::crosses on the prepared region.
  bool crosses_prepared(Point a, Point b, std::int64_t skip) const {
    return prepared_index_.crosses(a, b, skip);
  }
  /// The parameter of p on ring r (its nearest segment of that ring within `tolerance`), or
  /// -1 when p is not on ring r.
  double locate(std::int64_t r, Point p, double tolerance) const;
  /// The nearest point to q on ring r between parameters s0 and s1 (forward, wrapping), and
  /// its parameter (unwrapped: in [s0, s1 + n)) in `s`.
  Point nearest(std::int64_t r, double s0, double s1, Point q, double& s) const;
  /// The point at fraction g of the arc length of ring r between s0 and s1, and its
  /// parameter in `s`.
  Point at_fraction(std::int64_t r, double s0, double s1, double g, double& s) const;
  /// The point of ring r at parameter s (wrapping; exactly the vertex where s is whole).
  Point point_at(std::int64_t r, double s) const;
  /// A point of ring r between a and b (both on it within `tolerance`, forward from a) to
  /// split the segment (a, b) with: the nearest to its midpoint, else the arc-length
  /// midpoint, provided it is at least a quarter of |ab| from both ends, within |ab|/2 of
  /// the midpoint and clear_split; none otherwise.
  std::optional<Point> between(std::int64_t r, Point a, Point b, double tolerance) const;
  /// The last resort of a parity split of (a, b) (both on ring r within `tolerance`): of the
  /// points of ring r between them at fractions 1/16 … 15/16 of its arc length, the
  /// clear_split one farthest from its nearer end (`balance`: that distance over |ab|), or
  /// none (a prepared chord the input zigzags across can leave only a point near b clear:
  /// sweep seed 1687, -k 64).
  std::optional<Point> split_anywhere(std::int64_t r, Point a, Point b, double tolerance,
                                      double& balance) const;

 private:
  const Region& input_;
  BoundaryIndex prepared_index_;
  boost::geometry::index::rtree<SegmentBoxes::Value, boost::geometry::index::rstar<16>> tree_;
  mutable std::vector<SegmentBoxes::Value> hits_;
};

/// Separator ends on the input boundary. Every curve end that is a crossing of a prepared
/// segment (a tessellation boundary vertex that is no region point, not snapped) and lies
/// farther than `keep` from the `input` ring that segment follows is moved onto that input
/// ring, between the input positions of the segment's two end points (both on the input
/// ring, within `tolerance`): to its nearest point there (several ends on one segment keep
/// their order, else they go by arc-length fraction). A place has no room when it would
/// leave the end nearer than half its distance to a node next to it (along the boundary or
/// its curves), or its new boundary segments would not be clear_split, or its new segments
/// (boundary and first curve chords) would cross a curve chord, or its first curve chords
/// the prepared boundary away from its chord; the nearest place has no room either when the
/// move is no shorter than the distance to a node next to it. Without room there, the
/// input's vertices between the neighbouring ends' places and the arc-length midpoint
/// between them are tried, nearest first (sweep seed 917, -k 16: the nearest place 8.6 m
/// from the chord's end, 31.7 m off the input at h = 163, and an input vertex 50 m from
/// both). An end with no place stays, and is counted in out.ends_off_input when it is
/// farther than `tolerance` from the input ring (its node listed in `ends_left_off`). Moved ends
/// are listed in out.inserted. Requires the prepared region's rings to follow the input's ring by
/// ring (prepare_boundary).
void move_ends_onto_input(const Tessellation& t, const Region& region, const Region& input,
                          const InputRings& rings, const BoundaryLinks& links,
                          const std::vector<std::int64_t>& vertex_node,
                          const std::vector<std::int64_t>& snap_to,
                          const std::vector<std::vector<std::int64_t>>& curve_nodes,
                          double tolerance, double keep, Subregions& out,
                          std::vector<std::int64_t>* ends_left_off = nullptr);

/// Needles at separator ends. A curve end at an unsnapped crossing e (a node of that curve
/// only) whose first chord (e, s1) meets the boundary at less than 15 degrees on either side
/// — the part there a needle its mesher cannot close (sweep seed 768, -k 16: a chord 0.11 m
/// from a coast vertex at h = 452) — or that move_ends_onto_input left off the input
/// (`ends_left_off`, node ids), moves onto a boundary neighbour w (a region vertex with no
/// separator and no curve end, not the curve's other end), as a snap (snap_to,
/// vertex_node, the curve's end node): for a needle only where the smallest angle at the end
/// grows, for an end off the input where it stays at least min(10 degrees, its angle), the
/// larger of the two neighbours' angles first; never when the new chord (w, s1) or the
/// boundary chord that replaces the two at e would cross a chord, or a node lies in the
/// triangle (e, w, s1). Unused nodes are dropped (ids kept in order). Returns the number of
/// ends moved (added to out.snapped_endpoints; the off-input ones leave out.ends_off_input).
std::int64_t snap_needle_ends(const Tessellation& t, const SeparatorCurves& curves,
                              const BoundaryLinks& links, std::vector<std::int64_t>& snap_to,
                              std::vector<std::int64_t>& vertex_node,
                              std::vector<std::vector<std::int64_t>>& curve_nodes,
                              const std::vector<std::int64_t>& ends_left_off, Subregions& out);

/// How separators are laid along a lattice (align_curves_to_lattice); lengths are
/// fractions of the lattice's spacing h.
struct LatticePolicy {
  /// A curve node is deep when no region segment comes nearer than this: the boundary's
  /// rows of the front (2 at h) and a row of room end there.
  double deep = 3.0;
  /// No node of a laid path nearer to the boundary than this.
  double min_depth = 1.5;
  /// The chord from a curve's kept part to its first lattice node: at least and at most.
  double min_chord = 0.5, max_chord = 1.6;
  /// No node of a laid path (or moved junction) nearer than this to a node that stays.
  double min_clearance = 0.5;
};

/// Separators along the lattice the parts share (issue 25). Each curve whose deep nodes
/// (LatticePolicy::deep) are one run of three or more is laid, through that run, on a
/// 4-connected path of `frame`'s nodes (one node per lattice step, nearest to its samples;
/// laid.node is bitwise LatticeFrame::node): a junction inside the region moves onto its
/// nearest node of even colour (i + j) not taken by another junction (within 1.6 h) when
/// every curve there is laid from it; else the path starts near the curve's first or second
/// deep node from that end (a node within 1.5 h of it), reached from the end by a straight
/// run of equal chords (as many as the shallow nodes, or one fewer, each 0.5 h to 1.6 h),
/// the choices making the curve's segment count even, unless `odd_allowed[c]` (given per
/// curve; both its parts have a region segment, where the parity split evens each part: a
/// straight run at h then fits where an even count would squeeze or stretch it). Where two
/// paths would meet in a corner node, the later turns through the corner's other node when
/// it is free. A curve is left as it was when no such choice exists, or its path would
/// share a node with another curve, come nearer than min_depth to the boundary or nearer
/// than min_clearance to a node that stays or to another laid curve's; then the junctions
/// on it stay too (iterated until nothing changes). Replaced nodes are dropped
/// (drop_unused_nodes); out.lattice_curves and out.lattice_junctions count what moved.
/// The straight runs cross no region segment, and no boundary node lies between a curve as
/// it was and as it is laid. Returns per curve 1 when it was laid (off its polyline: the
/// chord repair samples it on its polyline again when a chord of it crosses).
std::vector<std::uint8_t> align_curves_to_lattice(
    const Region& region, std::vector<std::int64_t>& vertex_node,
    std::vector<std::vector<std::int64_t>>& curve_nodes, const LatticeFrame& frame,
    const LatticePolicy& policy, const std::vector<std::uint8_t>& odd_allowed, Subregions& out);

/// build_subregions for given `curves` of the partition, with `odd_allowed` per curve
/// (align_curves_to_lattice's; ignored without a lattice). Throws OddPartWithoutRegionSegment
/// when a part comes out odd with no region segment to split.
Subregions build_subregions_with(const Region& region, const Tessellation& t,
                                 const Partition& partition, const SeparatorCurves& curves,
                                 double h, const Region* input, const SizeFunction* field,
                                 const LatticeFrame* lattice,
                                 const std::vector<std::uint8_t>& odd_allowed);

/// Per curve of `curves`, 1 when both parts either side of it have a cell edge on the region
/// boundary (then build_part_rings can even either part by a parity split), else 0.
std::vector<std::uint8_t> curves_between_coastal_parts(const Tessellation& t,
                                                       const Partition& partition,
                                                       const SeparatorCurves& curves);

/// Chords between consecutive samples are tested against the boundary between nodes and
/// against each other, exactly; a curve with a crossing chord first loses its right-angle
/// ends (back on its polyline), then the pair of segments holding the chord is cut in four
/// (up to four times), at last replaced by the polyline's own vertices and the midpoints
/// between them — the polyline is inside the region, so the loop ends (at most 12 rounds).
/// Every curve keeps an even number of segments; changed curves get new nodes and the unused
/// ones are removed (ids kept in order). Returns the number of curves changed.
std::int64_t repair_crossing_chords(const Tessellation& t, const SeparatorCurves& curves,
                                    const std::vector<std::int64_t>& snap_to,
                                    const BoundaryLinks& links,
                                    std::vector<std::int64_t>& vertex_node,
                                    std::vector<std::uint8_t> curve_orthogonalised, Subregions& out,
                                    std::vector<std::vector<std::int64_t>>& curve_nodes);

/// The rings of one part polygon, before they go into the part's Region: node ids, 1 for a
/// segment on the region boundary, and the prepared region's ring of that segment (or -1).
struct RingNodes {
  std::vector<std::int64_t> node;
  std::vector<std::uint8_t> on_boundary;
  std::vector<std::int32_t> region_ring;
};

/// Input: a ring of tessellation vertices (a part polygon's ring), its curves, nodes and
/// the edges by vertex pair (edge_key). Output: the ring's nodes — along a separator the
/// curve's samples (emitted once, where the ring enters it at one end), along the boundary
/// the vertices' nodes (dropped vertices skipped) — repeats from snapping dropped, and
/// boundary segments between two crossings given their neighbours' region ring.
/// Throws InternalError when a ring edge is no tessellation edge.
RingNodes ring_nodes(const Region& region, const SeparatorCurves& curves,
                     const BoundaryLinks& links,
                     const std::unordered_map<std::uint64_t, std::int64_t>& edge_of,
                     const std::vector<std::int64_t>& vertex_node,
                     const std::vector<std::vector<std::int64_t>>& curve_nodes,
                     const std::int64_t* ring, std::int64_t len);

/// The key of the undirected edge (a, b) in `edge_of` maps.
std::uint64_t edge_key(std::int64_t a, std::int64_t b);

/// Input: the region on the input boundary when given (the region before its boundary was
/// resampled) and its tolerance; part p's rings in `out` from point `first_point` on (one
/// polygon). When the polygon's segment count is odd its longest region-boundary segment —
/// the longest whose midpoint lies on `input` (within `tolerance`) when given, else the
/// longest — is split at its midpoint (a new node, counted in out.parity_splits); when that
/// midpoint is off the input and `rings` is given, at InputRings::between instead (on the
/// input ring between the segment's ends). Returns
/// true when a segment was split; throws InternalError when the polygon is odd and has no
/// region-boundary segment.
bool split_for_parity(Subregions& out, std::int32_t p, std::size_t first_point,
                      const BoundaryIndex* input, double tolerance,
                      const InputRings* rings = nullptr);

/// Input: everything above, and the input region's index and tolerance (or null). Output:
/// every part's Region, node ids, boundary flags and region rings in `out`: its polygons'
/// rings (part_polygons: outer counter-clockwise, holes clockwise), each polygon made even
/// by split_for_parity. Throws InternalError when the part geometry is inconsistent.
void build_part_rings(const Region& region, const Tessellation& t, const Partition& partition,
                      const SeparatorCurves& curves, const BoundaryLinks& links,
                      const std::vector<std::int64_t>& vertex_node,
                      const std::vector<std::vector<std::int64_t>>& curve_nodes,
                      const BoundaryIndex* input, double tolerance, Subregions& out,
                      const InputRings* rings = nullptr);

}  // namespace paraquad::subregions_detail
