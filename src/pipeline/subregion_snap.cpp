// Subregion pass: snapping separator ends onto nearby region vertices, under SnapPolicy
// (pipeline/subregions_detail.hpp).
#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "pipeline/subregions_detail.hpp"

namespace paraquad::subregions_detail {

SnapRules::SnapRules(const Tessellation& t, const Region& region, const SeparatorCurves& curves,
                     const BoundaryLinks& links, const std::vector<std::int64_t>& snap_to, double h,
                     const SnapPolicy& policy, const SizeFunction* field)
    : t_(t),
      curves_(curves),
      links_(links),
      snap_to_(snap_to),
      h_(h),
      field_(field),
      policy_(policy),
      region_index_(region) {}

double SnapRules::h_at(std::int64_t v) const { return field_ ? field_->at(t_.vertices[v]) : h_; }

// The far end of separator edge e from its boundary end v (itself snapped, if it was).
std::int64_t SnapRules::first_edge_end(std::int64_t v, std::int64_t e) const {
  const auto x = t_.edge_vertices[e][0] == v ? t_.edge_vertices[e][1] : t_.edge_vertices[e][0];
  return snap_to_[x] >= 0 ? snap_to_[x] : x;
}

bool SnapRules::free(std::int64_t w, const std::vector<std::uint8_t>& taken) const {
  return w >= 0 && links_.vertex_region_point[w] >= 0 && !taken[w] && curves_.sep_at[w].empty();
}

bool SnapRules::first_edges_clear(std::int64_t v, std::int64_t w) const {
  for (const auto e : curves_.sep_at[v]) {
    const auto x = first_edge_end(v, e);
    if (x == w) continue;  // a junction's own edge to w (it collapses)
    Point to = t_.vertices[x];
    if (t_.vertex_on_boundary[x]) to = to + policy_.touch_offset * (t_.vertices[w] - to);
    if (region_index_.crosses(t_.vertices[w], to, links_.vertex_region_point[w])) return false;
  }
  return true;
}

bool SnapRules::collapses(std::int64_t v, std::int64_t w) const {
  const std::int64_t nv = t_.n_vertices();
  for (const auto e : curves_.sep_at[v]) {
    const auto& cv = curves_.curve_vertices[curves_.edge_curve[e]];
    auto x = cv.front() == v ? cv.back() : cv.front();
    if (snap_to_[x] >= 0) x = snap_to_[x];
    if (x == w) return true;
    for (const auto* step : {&links_.prev, &links_.next}) {
      // Along the boundary from w over crossings (not region vertices) to the next region
      // vertex, both included.
      for (std::int64_t y = (*step)[w], guard = 0; y >= 0 && guard < nv; y = (*step)[y], ++guard) {
        if (y != v && y == x) return true;
        if (links_.vertex_region_point[y] >= 0) break;
      }
    }
  }
  return false;
}

double SnapRules::clearance(Point a, Point b, std::int64_t skip, double h) const {
  double lo = 0.0, hi = policy_.clearance_cap.of(h);
  if (region_index_.segment_clear_of(a, b, hi, skip)) return hi;
  for (int k = 0; k < policy_.clearance_bisections; ++k) {
    const double mid = 0.5 * (lo + hi);
    (region_index_.segment_clear_of(a, b, mid, skip) ? lo : hi) = mid;
  }
  return lo;
}

bool SnapRules::keeps_clear(std::int64_t v, std::int64_t w) const {
  const double h = h_at(v);
  for (const auto e : curves_.sep_at[v]) {
    const auto x = first_edge_end(v, e);
    if (x == w) continue;  // a junction's own edge to w (it collapses)
    Point to = t_.vertices[x];
    if (t_.vertex_on_boundary[x]) {
      const double l = distance(t_.vertices[v], to);
      const double shortening =
          std::min(policy_.boundary_end_shortening * l, policy_.boundary_end_shortening_cap.of(h));
      to = to + (shortening / std::max(l, 1e-300)) * (t_.vertices[v] - to);
    }
    const auto skip = links_.vertex_region_point[w];
    if (clearance(t_.vertices[w], to, skip, h) <
        policy_.clearance_kept * clearance(t_.vertices[v], to, skip, h))
      return false;
  }
  return true;
}

bool SnapRules::grazes(std::int64_t v, std::int64_t w) const {
  for (const auto e : curves_.sep_at[v]) {
    const auto x = first_edge_end(v, e);
    if (point_segment_distance(t_.vertices[w], t_.vertices[v], t_.vertices[x]) <
        policy_.graze_radius.of(h_at(v)))
      return true;
  }
  return false;
}

std::vector<std::int64_t> snap_curve_ends(const Tessellation& t, const Region& region,
                                          const SeparatorCurves& curves, const BoundaryLinks& links,
                                          double h, const SnapPolicy& policy, std::int64_t& snapped,
                                          const SizeFunction* field, const Partition* partition) {
  const std::int64_t nv = t.n_vertices();
  std::vector<std::int64_t> snap_to(nv, -1);
  std::vector<std::uint8_t> taken(nv, 0);
  const SnapRules rules(t, region, curves, links, snap_to, h, policy, field);
  // Per part, its boundary edges; per boundary edge, its part (with the partition).
  std::vector<std::int64_t> part_boundary_edges;
  std::unordered_map<std::uint64_t, std::int32_t> boundary_edge_part;
  if (partition) {
    part_boundary_edges.assign(partition->k, 0);
    for (std::int64_t e = 0; e < t.n_edges(); ++e) {
      const auto [c0, c1] = t.edge_cells[e];
      if ((c0 < 0) == (c1 < 0)) continue;
      const auto p = partition->part[c0 < 0 ? c1 : c0];
      ++part_boundary_edges[p];
      boundary_edge_part.emplace(edge_key(t.edge_vertices[e][0], t.edge_vertices[e][1]), p);
    }
  }
  auto edge_part = [&](std::int64_t v, std::int64_t w) -> std::int32_t {
    const auto it = w >= 0 ? boundary_edge_part.find(edge_key(v, w)) : boundary_edge_part.end();
    return it == boundary_edge_part.end() ? -1 : it->second;
  };
  // The other end of curve vertices cv from v, through its snap (as it stands).
  auto far_end = [&](const std::vector<std::int64_t>& cv, std::int64_t v) {
    const auto w = cv.front() == v ? cv.back() : cv.front();
    return snap_to[w] >= 0 ? snap_to[w] : w;
  };
  // The far ends of the curves from boundary vertex u.
  auto far_ends = [&](std::int64_t u, std::vector<std::int64_t>& ends) {
    for (const auto e : curves.sep_at[u])
      ends.push_back(far_end(curves.curve_vertices[curves.edge_curve[e]], u));
  };
  // The boundary edge v–w is all the boundary its part has left (after the snaps so far),
  // and no curve from v shares its far end with one already ending at w (the part between
  // two such curves would have two nodes).
  auto lone_boundary_edge = [&](std::int64_t v, std::int64_t w) {
    const auto p = partition ? edge_part(v, w) : -1;
    if (p < 0 || part_boundary_edges[p] != 1) return false;
    std::vector<std::int64_t> from_v, at_w;
    far_ends(v, from_v);
    for (const auto u : {w, links.prev[w], links.next[w]})
      if (u >= 0 && u != v && (u == w || snap_to[u] == w)) far_ends(u, at_w);
    for (const auto x : from_v)
      if (std::find(at_w.begin(), at_w.end(), x) != at_w.end()) return false;
    return true;
  };
  for (std::int64_t v = 0; v < nv; ++v) {
    if (!t.vertex_on_boundary[v] || links.vertex_region_point[v] >= 0 || curves.sep_at[v].empty())
      continue;
    const double radius = policy.snap_radius.of(rules.h_at(v));
    std::int64_t best = -1;
    double best_d = radius;
    bool best_grazed = false;
    for (const auto w : {links.prev[v], links.next[v]}) {
      const double d = w >= 0 ? distance(t.vertices[v], t.vertices[w]) : INFINITY;
      if (!rules.free(w, taken) &&
          !(w >= 0 && links.vertex_region_point[w] >= 0 && d < radius && lone_boundary_edge(v, w)))
        continue;
      const bool grazed = d >= radius && rules.grazes(v, w);
      if (!(grazed || d < best_d) || (best_grazed && !grazed)) continue;
      if (rules.first_edges_clear(v, w) && !rules.collapses(v, w) && rules.keeps_clear(v, w))
        best = w, best_d = grazed ? best_d : d, best_grazed = grazed;
    }
    if (best >= 0) {
      snap_to[v] = best;
      taken[best] = 1;
      ++snapped;
      if (partition) {
        // The edge v–best goes to the part on v's other side.
        const auto other = best == links.prev[v] ? links.next[v] : links.prev[v];
        const auto lost = edge_part(v, best), gained = edge_part(v, other);
        if (lost >= 0 && gained >= 0) --part_boundary_edges[lost], ++part_boundary_edges[gained];
      }
    }
  }
  // Junctions next to the boundary: a break inside the region whose curve to the boundary
  // is one edge, ending within the snap radius at a region vertex w (itself or through its
  // snap), moves onto w and that curve vanishes. Left inside, the junction's other curves
  // leave it nearly along the coast, and the part between them and the short curve is a
  // needle its mesher cannot close (sweep seed 960, -k 64 part 17: a junction 4.7 m off
  // the coast at h = 88, an angle of 4.5 degrees).
  for (std::int64_t v = 0; v < nv; ++v) {
    if (t.vertex_on_boundary[v] || !curves.is_break[v] || curves.sep_at[v].size() < 2) continue;
    const double radius = policy.snap_radius.of(rules.h_at(v));
    std::int64_t best = -1;
    double best_d = radius;
    for (const auto e : curves.sep_at[v]) {
      const auto& cv = curves.curve_vertices[curves.edge_curve[e]];
      if (cv.size() != 2) continue;
      const auto w = far_end(cv, v);
      if (!t.vertex_on_boundary[w] || links.vertex_region_point[w] < 0) continue;
      const double d = distance(t.vertices[v], t.vertices[w]);
      if (d < best_d) best = w, best_d = d;
    }
    if (best < 0) continue;
    // Every other curve keeps two distinct ends, and its first edge, from w, crosses no
    // boundary segment and keeps its clearance.
    bool loops = false;
    for (const auto e : curves.sep_at[v]) {
      const auto& cv = curves.curve_vertices[curves.edge_curve[e]];
      const auto x = far_end(cv, v);
      if (cv.size() == 2 && x == best) continue;  // the curve that vanishes (or another to w)
      if (x == best || x == v) loops = true;
    }
    if (loops || !rules.first_edges_clear(v, best) || !rules.keeps_clear(v, best)) continue;
    snap_to[v] = best;
    ++snapped;
  }
  return snap_to;
}

}  // namespace paraquad::subregions_detail
