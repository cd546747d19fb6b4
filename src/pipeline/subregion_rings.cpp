// Subregion passes: every part's rings, and their parity (pipeline/subregions_detail.hpp).
#include <algorithm>
#include <string>

#include "core/error.hpp"
#include "partition/part_geometry.hpp"
#include "pipeline/subregions_detail.hpp"

namespace paraquad::subregions_detail {
namespace {

/// Drops consecutive repeats of a node (snapping makes two consecutive nodes equal), the
/// later one's segment kept, and repeats of the first node at the end.
RingNodes without_repeats(const RingNodes& ring) {
  RingNodes out;
  for (std::size_t j = 0; j < ring.node.size(); ++j) {
    if (!out.node.empty() && out.node.back() == ring.node[j]) {
      out.on_boundary.back() = ring.on_boundary[j];
      out.region_ring.back() = ring.region_ring[j];
      continue;
    }
    out.node.push_back(ring.node[j]);
    out.on_boundary.push_back(ring.on_boundary[j]);
    out.region_ring.push_back(ring.region_ring[j]);
  }
  while (out.node.size() > 1 && out.node.back() == out.node.front()) {
    out.node.pop_back();
    out.on_boundary.pop_back();
    out.region_ring.pop_back();
  }
  return out;
}

}  // namespace

std::uint64_t edge_key(std::int64_t a, std::int64_t b) {
  return (static_cast<std::uint64_t>(std::min(a, b)) << 32) ^
         static_cast<std::uint64_t>(std::max(a, b));
}

RingNodes ring_nodes(const Region& region, const SeparatorCurves& curves,
                     const BoundaryLinks& links,
                     const std::unordered_map<std::uint64_t, std::int64_t>& edge_of,
                     const std::vector<std::int64_t>& vertex_node,
                     const std::vector<std::vector<std::int64_t>>& curve_nodes,
                     const std::int64_t* ring, std::int64_t len) {
  auto region_ring_of_point = [&](std::int64_t rp) {
    auto it = std::upper_bound(region.ring_start.begin(), region.ring_start.end(), rp);
    return static_cast<std::int32_t>(it - region.ring_start.begin() - 1);
  };
  // The region ring of a boundary stretch between two crossings (no region vertex at either
  // end): the ring of the first region vertex along the boundary from w. (It was left to the
  // stretch's neighbours, and a part touching the boundary along that one stretch, between
  // two separators, had none: its parity split could not look for the input there, and
  // left a vertex 20 m off it, sweep seed 109.)
  auto ring_along = [&](std::int64_t v) -> std::int32_t {
    for (std::size_t guard = 0; v >= 0 && guard < links.next.size(); ++guard) {
      if (links.vertex_region_point[v] >= 0)
        return region_ring_of_point(links.vertex_region_point[v]);
      v = links.next[v];
    }
    return -1;
  };
  RingNodes raw;
  for (std::int64_t j = 0; j < len; ++j) {
    const auto u = ring[j], w = ring[(j + 1) % len];
    const auto it = edge_of.find(edge_key(u, w));
    if (it == edge_of.end())
      throw InternalError("subregions: a part ring edge is not a tessellation edge");
    const auto c = curves.edge_curve[it->second];
    if (c >= 0) {
      const auto& cv = curves.curve_vertices[c];
      // Emit the curve once, when the ring enters it at one of its ends.
      const bool forward = cv.front() == u && cv[1] == w;
      const bool backward = cv.back() == u && cv[cv.size() - 2] == w;
      if (!forward && !backward) continue;
      const auto& cn = curve_nodes[c];
      for (std::size_t s = 0; s + 1 < cn.size(); ++s) {
        raw.node.push_back(forward ? cn[s] : cn[cn.size() - 1 - s]);
        raw.on_boundary.push_back(0);
        raw.region_ring.push_back(-1);
      }
    } else {
      if (vertex_node[u] < 0) continue;  // dropped: the segment runs on to the next node
      raw.node.push_back(vertex_node[u]);
      raw.on_boundary.push_back(1);
      const auto rp = links.vertex_region_point[u] >= 0 ? links.vertex_region_point[u]
                                                        : links.vertex_region_point[w];
      raw.region_ring.push_back(rp >= 0 ? region_ring_of_point(rp) : ring_along(w));
    }
  }
  RingNodes out = without_repeats(raw);
  // A boundary stretch between two crossings has no region vertex of its own: it lies on
  // the same region ring as its neighbours along the same stretch.
  auto& rr = out.region_ring;
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t i = 0; i < rr.size(); ++i) {
      if (!out.on_boundary[i] || rr[i] >= 0) continue;
      for (const std::size_t n : {(i + 1) % rr.size(), (i + rr.size() - 1) % rr.size()})
        if (out.on_boundary[n] && rr[n] >= 0) {
          rr[i] = rr[n];
          changed = true;
          break;
        }
    }
  }
  return out;
}

bool split_for_parity(Subregions& out, std::int32_t p, std::size_t first_point,
                      const BoundaryIndex* input, double tolerance, const InputRings* rings) {
  Region& sub = out.part_region[p];
  auto& node_ids = out.part_node[p];
  auto& on_boundary = out.part_segment_on_boundary[p];
  auto& seg_ring = out.part_segment_ring[p];
  if ((node_ids.size() - first_point) % 2 == 0) return false;
  std::int64_t best = -1;
  double best_len = -1;
  for (const bool on_input : {input != nullptr, false}) {
    for (std::int64_t r = 0; r < sub.n_rings(); ++r) {
      if (static_cast<std::size_t>(sub.ring_start[r]) < first_point) continue;
      for (auto i = sub.ring_start[r]; i < sub.ring_start[r + 1]; ++i) {
        if (!on_boundary[i]) continue;
        const Point a = sub.points[i], c = sub.points[sub.next_in_ring(r, i)];
        const double l = distance(a, c);
        if (!(l > best_len)) continue;
        if (on_input && input->clear_of(0.5 * (a + c), tolerance)) continue;
        best_len = l, best = i;
      }
    }
    if (best >= 0) break;
  }
  if (best < 0)
    throw OddPartWithoutRegionSegment("subregions: part " + std::to_string(p) +
                                      " has an odd boundary without a region segment");
  auto ring_of = [&](std::int64_t i) {
    std::int64_t r = 0;
    while (sub.ring_start[r + 1] <= i) ++r;
    return r;
  };
  std::int64_t r = ring_of(best);
  Point mid = 0.5 * (sub.points[best] + sub.points[sub.next_in_ring(r, best)]);
  if (rings && input && input->clear_of(mid, tolerance)) {
    // No midpoint is on the input: the longest segment that has a point of the input ring
    // between its ends (InputRings::between) clear of the part's own rings too (a separator
    // next to the segment) is split there instead; the longest's midpoint when none has.
    std::vector<std::pair<double, std::int64_t>> by_length;
    for (std::int64_t rr = 0; rr < sub.n_rings(); ++rr) {
      if (static_cast<std::size_t>(sub.ring_start[rr]) < first_point) continue;
      for (auto i = sub.ring_start[rr]; i < sub.ring_start[rr + 1]; ++i)
        if (on_boundary[i] && seg_ring[i] >= 0)
          by_length.emplace_back(-distance(sub.points[i], sub.points[sub.next_in_ring(rr, i)]), i);
    }
    std::stable_sort(by_length.begin(), by_length.end(),
                     [](const auto& x, const auto& y) { return x.first < y.first; });
    const BoundaryIndex own(sub);
    constexpr double kShort = 1e-7;
    auto clear_of_own = [&](Point a, Point on, Point b) {
      return !own.crosses(a + kShort * (on - a), on, -1) &&
             !own.crosses(on, b + kShort * (on - b), -1);
    };
    bool found = false;
    for (const auto& [len, i] : by_length) {
      const auto ri = ring_of(i);
      const Point a = sub.points[i], b = sub.points[sub.next_in_ring(ri, i)];
      const auto on = rings->between(seg_ring[i], a, b, tolerance);
      if (!on || !clear_of_own(a, *on, b)) continue;
      best = i, r = ri, mid = *on, found = true;
      ++out.boundary_points_added;
      break;
    }
    // None in the middle half: the clear point of the input nearest the middle of any
    // segment, before a midpoint off the input (sweep seed 1687, -k 64: 16.7 m off).
    double best_balance = 0.0;
    for (std::size_t n = 0; !found && n < by_length.size(); ++n) {
      const auto i = by_length[n].second;
      const auto ri = ring_of(i);
      const Point a = sub.points[i], b = sub.points[sub.next_in_ring(ri, i)];
      double balance = 0.0;
      const auto on = rings->split_anywhere(seg_ring[i], a, b, tolerance, balance);
      if (!on || !(balance > best_balance) || !clear_of_own(a, *on, b)) continue;
      best = i, r = ri, mid = *on, best_balance = balance;
    }
    if (!found && best_balance > 0) ++out.boundary_points_added;
  }
  const auto tag = out.node_tag[node_ids[best]];
  const auto id = add_node(out, mid, tag > 0 ? tag : 1, false);
  ++out.parity_splits;
  // Insert after `best` in every per-point array and shift the later ring starts.
  const auto at = best + 1;
  sub.points.insert(sub.points.begin() + at, mid);
  sub.segment_tag.insert(sub.segment_tag.begin() + at, sub.segment_tag[best]);
  sub.vertex_source.insert(sub.vertex_source.begin() + at, -1);
  node_ids.insert(node_ids.begin() + at, id);
  on_boundary.insert(on_boundary.begin() + at, 1);
  seg_ring.insert(seg_ring.begin() + at, seg_ring[best]);
  for (auto rr = r + 1; rr < static_cast<std::int64_t>(sub.ring_start.size()); ++rr)
    ++sub.ring_start[rr];
  return true;
}

void build_part_rings(const Region& region, const Tessellation& t, const Partition& partition,
                      const SeparatorCurves& curves, const BoundaryLinks& links,
                      const std::vector<std::int64_t>& vertex_node,
                      const std::vector<std::vector<std::int64_t>>& curve_nodes,
                      const BoundaryIndex* input, double tolerance, Subregions& out,
                      const InputRings* rings) {
  std::unordered_map<std::uint64_t, std::int64_t> edge_of;
  edge_of.reserve(t.n_edges() * 2);
  for (std::int64_t e = 0; e < t.n_edges(); ++e)
    edge_of.emplace(edge_key(t.edge_vertices[e][0], t.edge_vertices[e][1]), e);
  const PartPolygons polys = part_polygons(t, partition);
  const auto k = partition.k;
  out.part_region.resize(k);
  out.part_node.resize(k);
  out.part_segment_on_boundary.resize(k);
  out.part_segment_ring.resize(k);
  for (std::int32_t p = 0; p < k; ++p) {
    Region& sub = out.part_region[p];
    sub.source = region.source + " part " + std::to_string(p);
    sub.crs = region.crs;
    for (auto q = polys.part_polygon_start[p]; q < polys.part_polygon_start[p + 1]; ++q) {
      const std::size_t polygon_first_point = out.part_node[p].size();
      for (auto r = polys.polygon_ring_start[q]; r < polys.polygon_ring_start[q + 1]; ++r) {
        const auto b0 = polys.ring_start[r], len = polys.ring_start[r + 1] - b0;
        const RingNodes ring = ring_nodes(region, curves, links, edge_of, vertex_node, curve_nodes,
                                          polys.ring_vertex.data() + b0, len);
        if (ring.node.size() < 3)
          throw InternalError("subregions: part " + std::to_string(p) + " has a degenerate ring");
        sub.begin_ring(r != polys.polygon_ring_start[q],
                       RingSource{p, static_cast<std::int32_t>(q), static_cast<std::int32_t>(r)});
        for (std::size_t j = 0; j < ring.node.size(); ++j) {
          sub.add_point(out.node[ring.node[j]], std::max(1, out.node_tag[ring.node[j]]));
          out.part_node[p].push_back(ring.node[j]);
          out.part_segment_on_boundary[p].push_back(ring.on_boundary[j]);
          out.part_segment_ring[p].push_back(ring.region_ring[j]);
        }
        sub.end_ring();
      }
      split_for_parity(out, p, polygon_first_point, input, tolerance, rings);
    }
  }
}

}  // namespace paraquad::subregions_detail
