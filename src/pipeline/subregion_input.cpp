// Subregion pass: separator ends moved from the prepared boundary's chords onto the input
// ring (pipeline/subregions_detail.hpp), and the prepared region given the same points
// (pipeline/subregions.hpp).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <cmath>
#include <map>
#include <optional>

#include "core/error.hpp"
#include "pipeline/subregions_detail.hpp"

namespace paraquad {
namespace subregions_detail {
namespace {

namespace bgi = boost::geometry::index;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;

}  // namespace

InputRings::InputRings(const Region& input, const Region& prepared)
    : input_(input), prepared_index_(prepared) {
  SegmentBoxes boxes = segment_boxes(input);
  tree_ = decltype(tree_)(boxes.values.begin(), boxes.values.end());
}

namespace {
double projection(Point q, Point a, Point b) {
  const Point d = b - a;
  const double l2 = dot(d, d);
  return l2 > 0 ? std::clamp(dot(q - a, d) / l2, 0.0, 1.0) : 0.0;
}
}  // namespace

double InputRings::locate(std::int64_t r, Point p, double tolerance) const {
  using BPoint = SegmentBoxes::BPoint;
  using BBox = SegmentBoxes::BBox;
  hits_.clear();
  tree_.query(bgi::intersects(BBox(BPoint(p.x - tolerance, p.y - tolerance),
                                   BPoint(p.x + tolerance, p.y + tolerance))),
              std::back_inserter(hits_));
  std::sort(hits_.begin(), hits_.end(),
            [](const auto& a, const auto& b) { return a.second < b.second; });
  const auto start = input_.ring_start[r], end = input_.ring_start[r + 1];
  double best = INFINITY, s = -1.0;
  for (const auto& [box, i] : hits_) {
    if (i < start || i >= end) continue;
    const Point a = input_.points[i], b = input_.points[input_.next_in_ring(r, i)];
    const double f = projection(p, a, b);
    const double d = distance(p, a + f * (b - a));
    if (d <= tolerance && d < best) best = d, s = static_cast<double>(i - start) + f;
  }
  const auto n = static_cast<double>(end - start);
  return s >= n ? s - n : s;
}

Point InputRings::nearest(std::int64_t r, double s0, double s1, Point q, double& s) const {
  const auto start = input_.ring_start[r];
  const auto n = input_.ring_size(r);
  if (s1 <= s0) s1 += static_cast<double>(n);
  double best = INFINITY;
  Point at = q;
  s = s0;
  for (auto j = static_cast<std::int64_t>(std::floor(s0)); static_cast<double>(j) < s1; ++j) {
    const auto i = start + j % n;
    const Point a = input_.points[i], b = input_.points[input_.next_in_ring(r, i)];
    const double lo = std::max(0.0, s0 - static_cast<double>(j));
    const double hi = std::min(1.0, s1 - static_cast<double>(j));
    const double f = std::clamp(projection(q, a, b), lo, hi);
    const Point x = f == 0.0 ? a : f == 1.0 ? b : a + f * (b - a);
    const double d = distance(q, x);
    if (d < best) best = d, at = x, s = static_cast<double>(j) + f;
  }
  return at;
}

Point InputRings::at_fraction(std::int64_t r, double s0, double s1, double g, double& s) const {
  const auto start = input_.ring_start[r];
  const auto n = input_.ring_size(r);
  if (s1 <= s0) s1 += static_cast<double>(n);
  auto piece = [&](std::int64_t j, double& lo, double& hi) {
    lo = std::max(0.0, s0 - static_cast<double>(j));
    hi = std::min(1.0, s1 - static_cast<double>(j));
    const auto i = start + j % n;
    return distance(input_.points[i], input_.points[input_.next_in_ring(r, i)]) * (hi - lo);
  };
  const auto j0 = static_cast<std::int64_t>(std::floor(s0));
  double total = 0.0, lo = 0.0, hi = 0.0;
  for (auto j = j0; static_cast<double>(j) < s1; ++j) total += piece(j, lo, hi);
  double left = g * total;
  for (auto j = j0; static_cast<double>(j) < s1; ++j) {
    const double l = piece(j, lo, hi);
    if (left <= l || static_cast<double>(j + 1) >= s1) {
      const double f = l > 0 ? lo + (hi - lo) * std::min(1.0, left / l) : lo;
      const auto i = start + j % n;
      const Point a = input_.points[i], b = input_.points[input_.next_in_ring(r, i)];
      s = static_cast<double>(j) + f;
      return a + f * (b - a);
    }
    left -= l;
  }
  s = s0;
  return input_.points[start + j0 % n];
}

Point InputRings::point_at(std::int64_t r, double s) const {
  const auto j = static_cast<std::int64_t>(std::floor(s));
  const double f = s - static_cast<double>(j);
  const auto i = input_.ring_start[r] + j % input_.ring_size(r);
  const Point p0 = input_.points[i];
  return f == 0.0 ? p0 : p0 + f * (input_.points[input_.next_in_ring(r, i)] - p0);
}

std::optional<Point> InputRings::split_anywhere(std::int64_t r, Point a, Point b, double tolerance,
                                                double& balance) const {
  const double sa = locate(r, a, tolerance), sb = locate(r, b, tolerance);
  balance = 0.0;
  if (sa < 0 || sb < 0) return std::nullopt;
  const double l = distance(a, b);
  std::optional<Point> best;
  for (int k = 1; k < 16; ++k) {
    double s = 0.0;
    const Point x = at_fraction(r, sa, sb, k / 16.0, s);
    const double nearer = std::min(distance(x, a), distance(x, b)) / l;
    if (!(nearer > balance) || !clear_split(a, x, b)) continue;
    best = x, balance = nearer;
  }
  return best;
}

bool InputRings::clear_split(Point a, Point p, Point b) const {
  constexpr double kShort = 1e-7;
  return !prepared_index_.crosses(a + kShort * (p - a), p, -1) &&
         !prepared_index_.crosses(p, b + kShort * (p - b), -1);
}

std::optional<Point> InputRings::between(std::int64_t r, Point a, Point b, double tolerance) const {
  const double sa = locate(r, a, tolerance), sb = locate(r, b, tolerance);
  if (sa < 0 || sb < 0) return std::nullopt;
  const double l = distance(a, b);
  auto fits = [&](Point x) {
    return distance(x, a) >= 0.25 * l && distance(x, b) >= 0.25 * l &&
           distance(x, 0.5 * (a + b)) < 0.5 * l && clear_split(a, x, b);
  };
  double s = 0.0;
  const Point near = nearest(r, sa, sb, 0.5 * (a + b), s);
  if (fits(near)) return near;
  const Point half = at_fraction(r, sa, sb, 0.5, s);
  if (fits(half)) return half;
  return std::nullopt;
}

void move_ends_onto_input(const Tessellation& t, const Region& region, const Region& input,
                          const InputRings& rings, const BoundaryLinks& links,
                          const std::vector<std::int64_t>& vertex_node,
                          const std::vector<std::int64_t>& snap_to,
                          const std::vector<std::vector<std::int64_t>>& curve_nodes,
                          double tolerance, double keep, Subregions& out,
                          std::vector<std::int64_t>* ends_left_off) {
  if (input.n_rings() != region.n_rings()) return;
  const std::int64_t nv = t.n_vertices();
  // Per node: its neighbours along its curves (the samples next to each end).
  std::map<std::int64_t, std::vector<std::int64_t>> curve_neighbours;
  for (const auto& nodes : curve_nodes)
    if (nodes.size() >= 2) {
      curve_neighbours[nodes.front()].push_back(nodes[1]);
      curve_neighbours[nodes.back()].push_back(nodes[nodes.size() - 2]);
    }
  auto ring_of = [&](std::int64_t i) {
    return static_cast<std::int64_t>(
               std::upper_bound(region.ring_start.begin(), region.ring_start.end(), i) -
               region.ring_start.begin()) -
           1;
  };
  // The curve chords (consecutive samples), for the crossing test of a move.
  using BPoint = SegmentBoxes::BPoint;
  using BBox = SegmentBoxes::BBox;
  std::vector<std::array<std::int64_t, 2>> chords;
  std::vector<std::pair<BBox, std::size_t>> boxes;
  for (const auto& nodes : curve_nodes)
    for (std::size_t j = 0; j + 1 < nodes.size(); ++j) {
      const Point p = out.node[nodes[j]], q = out.node[nodes[j + 1]];
      boxes.emplace_back(BBox(BPoint(std::min(p.x, q.x), std::min(p.y, q.y)),
                              BPoint(std::max(p.x, q.x), std::max(p.y, q.y))),
                         chords.size());
      chords.push_back({nodes[j], nodes[j + 1]});
    }
  const bgi::rtree<std::pair<BBox, std::size_t>, bgi::rstar<16>> chord_tree(boxes);
  double max_move = 0.0;  // chords' boxes are where their ends were before any move
  // True when segment (from node `id` at p) → node `o` crosses no curve chord without id
  // or o, tested short of o by 1e-7 of its length.
  auto clear_of_chords = [&](std::int64_t id, Point p, std::int64_t o) {
    const Point q = out.node[o] + 1e-7 * (p - out.node[o]);
    const double m = max_move;
    std::vector<std::pair<BBox, std::size_t>> hits;
    chord_tree.query(bgi::intersects(BBox(BPoint(std::min(p.x, q.x) - m, std::min(p.y, q.y) - m),
                                          BPoint(std::max(p.x, q.x) + m, std::max(p.y, q.y) + m))),
                     std::back_inserter(hits));
    const K::Segment_2 s(K::Point_2(p.x, p.y), K::Point_2(q.x, q.y));
    for (const auto& [box, c] : hits) {
      const auto [u, v] = chords[c];
      if (u == id || v == id || u == o || v == o) continue;
      const Point pu = out.node[u], pv = out.node[v];
      if (CGAL::do_intersect(s, K::Segment_2(K::Point_2(pu.x, pu.y), K::Point_2(pv.x, pv.y))))
        return false;
    }
    return true;
  };
  // The crossings with a node, chord by chord (the chord's first region point), in order
  // along it: each chord is walked once from its first region point.
  for (std::int64_t a = 0; a < nv; ++a) {
    const auto ia = t.vertex_on_boundary[a] ? links.vertex_region_point[a] : -1;
    if (ia < 0 || links.next[a] < 0) continue;
    std::vector<std::int64_t> crossings;
    std::int64_t b = links.next[a];
    for (std::int64_t guard = 0; b >= 0 && links.vertex_region_point[b] < 0 && guard < nv;
         ++guard) {
      if (vertex_node[b] >= 0 && snap_to[b] < 0) crossings.push_back(b);
      b = links.next[b];
    }
    if (crossings.empty() || b < 0) continue;
    const auto r = ring_of(ia);
    const Point pa = t.vertices[a], pb = t.vertices[b];
    // Only the ends off the input ring move.
    bool off = false;
    for (const auto v : crossings) {
      double s = 0.0;
      const double sa = rings.locate(r, pa, tolerance), sb = rings.locate(r, pb, tolerance);
      if (sa < 0 || sb < 0) break;
      off = off || distance(t.vertices[v], rings.nearest(r, sa, sb, t.vertices[v], s)) > keep;
    }
    if (!off) continue;
    const double sa = rings.locate(r, pa, tolerance), sb = rings.locate(r, pb, tolerance);
    if (sa < 0 || sb < 0) {
      out.ends_off_input += static_cast<std::int64_t>(crossings.size());
      if (ends_left_off)
        for (const auto v : crossings) ends_left_off->push_back(vertex_node[v]);
      continue;
    }
    const double sb_unwrapped = sb > sa ? sb : sb + static_cast<double>(input.ring_size(r));
    std::vector<Point> to(crossings.size());
    std::vector<double> param(crossings.size());
    bool ordered = true;
    for (std::size_t k = 0; k < crossings.size(); ++k) {
      to[k] = rings.nearest(r, sa, sb, t.vertices[crossings[k]], param[k]);
      ordered = ordered && (k == 0 || param[k] > param[k - 1]);
    }
    if (!ordered) {
      const double chord = distance(pa, pb);
      for (std::size_t k = 0; k < crossings.size(); ++k)
        to[k] =
            rings.at_fraction(r, sa, sb, distance(pa, t.vertices[crossings[k]]) / chord, param[k]);
    }
    // The parameters a crossing's new place must lie strictly between: the previous
    // crossing's (as placed) and the next one's (as aimed), so the ends keep their order.
    double placed_before = sa;
    for (std::size_t k = 0; k < crossings.size(); ++k) {
      const auto id = vertex_node[crossings[k]];
      if (!(distance(out.node[id], to[k]) > keep)) {
        placed_before = param[k];
        continue;
      }
      // Nodes next to it: the chord's ends or the crossings between, and its curves' samples.
      std::vector<std::int64_t> near{
          k == 0 ? vertex_node[a] : vertex_node[crossings[k - 1]],
          k + 1 == crossings.size() ? vertex_node[b] : vertex_node[crossings[k + 1]]};
      if (auto it = curve_neighbours.find(id); it != curve_neighbours.end())
        near.insert(near.end(), it->second.begin(), it->second.end());
      // A place that keeps at least half of each neighbour's distance to it (a move along
      // the boundary towards a neighbour is the one that must stay under half the
      // distance), whose boundary segments are clear_split and whose new segments cross no
      // curve chord; the nearest place must besides be a move shorter than its nearest
      // neighbour's distance (the others are tried only when it fails).
      auto room_at = [&](Point p, bool nearest_place) {
        const double moved = distance(out.node[id], p);
        for (const auto o : near) {
          if (o < 0 || o == id) continue;
          const double before = distance(out.node[o], out.node[id]);
          if ((nearest_place && !(moved < before)) || !(distance(out.node[o], p) > 0.5 * before))
            return false;
        }
        if (!rings.clear_split(out.node[near[0]], p, out.node[near[1]])) return false;
        for (std::size_t j = 0; j < near.size(); ++j) {
          if (near[j] < 0) continue;
          if (!clear_of_chords(id, p, near[j])) return false;
          // A first curve chord crosses the prepared chord it left (when the input lies
          // outside it), but no other prepared segment.
          const Point o = out.node[near[j]];
          if (j >= 2 && rings.crosses_prepared(p, o + 1e-7 * (p - o), ia)) return false;
        }
        return true;
      };
      const double placed_after = k + 1 == crossings.size() ? sb_unwrapped : param[k + 1];
      std::optional<Point> place;
      double place_param = param[k];
      if (room_at(to[k], true)) place = to[k];
      // (An end within the tolerance of the input is on it all the same: not moved farther.)
      if (!place && distance(out.node[id], to[k]) > tolerance) {
        // The nearest place has no room (a neighbour too near, a chord in the way): the
        // input's own vertices between the neighbours' places, and the arc-length midpoint
        // between them, nearest first.
        std::vector<std::pair<double, double>> others;  // (distance, parameter)
        for (auto j = static_cast<std::int64_t>(std::floor(placed_before)) + 1;
             static_cast<double>(j) < placed_after; ++j)
          others.emplace_back(distance(out.node[id], rings.point_at(r, static_cast<double>(j))),
                              static_cast<double>(j));
        double mid = 0.0;
        rings.at_fraction(r, placed_before, placed_after, 0.5, mid);
        if (mid > placed_before && mid < placed_after)
          others.emplace_back(distance(out.node[id], rings.point_at(r, mid)), mid);
        std::sort(others.begin(), others.end());
        for (const auto& [d, s] : others)
          if (room_at(rings.point_at(r, s), false)) {
            place = rings.point_at(r, s), place_param = s;
            break;
          }
      }
      const double moved = distance(out.node[id], place ? *place : to[k]);
      if (!place) {
        // Within the tolerance it is on the input all the same (SPEC §2 "Fidelity").
        if (moved > tolerance) {
          ++out.ends_off_input;
          if (ends_left_off) ends_left_off->push_back(id);
        }
        continue;
      }
      placed_before = place_param;
      max_move = std::max(max_move, moved);
      out.node[id] = *place;
      ++out.boundary_points_added;
    }
  }
}

}  // namespace subregions_detail

Region boundary_as_meshed(const Region& prepared, const Subregions& sub, bool always) {
  if (sub.boundary_points_added == 0 && !always) return prepared;
  // Successor of every node along the region boundary, with the segment's tag.
  const auto n = sub.node.size();
  std::vector<std::int64_t> next(n, -1);
  std::vector<std::int32_t> tag(n, 1);
  for (std::size_t p = 0; p < sub.part_region.size(); ++p) {
    const Region& r = sub.part_region[p];
    for (std::int64_t ring = 0; ring < r.n_rings(); ++ring)
      for (auto i = r.ring_start[ring]; i < r.ring_start[ring + 1]; ++i)
        if (sub.part_segment_on_boundary[p][i]) {
          next[sub.part_node[p][i]] = sub.part_node[p][r.next_in_ring(ring, i)];
          tag[sub.part_node[p][i]] = r.segment_tag[i];
        }
  }
  std::map<std::pair<double, double>, std::int64_t> node_at;
  for (std::size_t id = 0; id < n; ++id)
    if (next[id] >= 0) node_at.emplace(std::pair{sub.node[id].x, sub.node[id].y}, id);
  Region out;
  out.source = prepared.source;
  out.crs = prepared.crs;
  out.ring_roles_from_nesting = prepared.ring_roles_from_nesting;
  out.hole_points = prepared.hole_points;
  out.ring_parent = prepared.ring_parent;
  for (std::int64_t r = 0; r < prepared.n_rings(); ++r) {
    const Point first = prepared.points[prepared.ring_start[r]];
    const auto it = node_at.find({first.x, first.y});
    if (it == node_at.end())
      throw InternalError("subregions: a prepared ring's first point is no boundary node");
    out.begin_ring(prepared.ring_is_hole[r], prepared.ring_source[r]);
    std::int64_t id = it->second;
    for (std::size_t guard = 0; guard <= n; ++guard) {
      out.add_point(sub.node[id], tag[id]);
      id = next[id];
      if (id < 0) throw InternalError("subregions: the parts' boundary is not closed");
      if (id == it->second) break;
    }
    out.end_ring();
  }
  return out;
}

}  // namespace paraquad
