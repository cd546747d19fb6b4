#include "pipeline/subregions.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <cmath>
#include <map>
#include <optional>
#include <unordered_map>

#include "core/error.hpp"
#include "partition/part_geometry.hpp"
#include "quadmesh/mesher_detail.hpp"

namespace paraquad {
namespace {

std::uint64_t edge_key(std::int64_t a, std::int64_t b) {
  return (static_cast<std::uint64_t>(std::min(a, b)) << 32) ^
         static_cast<std::uint64_t>(std::max(a, b));
}

/// The point at arc length s along the polyline pts (cumulative lengths `along`): the same
/// interpolation as the first sampling, and exactly a polyline vertex at its own length.
Point point_along(const std::vector<Point>& pts, const std::vector<double>& along, double s) {
  std::size_t seg = 1;
  while (seg + 1 < pts.size() && along[seg] < s) ++seg;
  if (s == along[seg]) return pts[seg];
  const double l = along[seg] - along[seg - 1];
  const double f = l > 0 ? (s - along[seg - 1]) / l : 0.0;
  return pts[seg - 1] + f * (pts[seg] - pts[seg - 1]);
}

/// Separator samples are joined by straight chords, and a chord can cut across the
/// boundary or another curve where the tessellation's polyline passes close to a small
/// island or bends around one (the Gulf of Mexico at h = 480 m: a chord through an islet's
/// corner, gulf_1e7_part_ring_touches_itself). Every chord is tested against the region
/// boundary (the tessellation's boundary edges) and every other chord, exactly; a curve
/// with a crossing chord first loses its right-angle ends (back on its polyline), then the
/// pair of segments holding the chord is cut into four, up to four times, and at last
/// replaced by the polyline's own vertices with the midpoints between them — the polyline
/// is inside the region, so the loop ends. Every curve keeps an even number of segments.
/// Curves whose samples change get new nodes (the unused ones are removed, ids kept in
/// order). Returns the number of curves changed.
std::int64_t repair_crossing_chords(const Tessellation& t,
                                    const std::vector<std::vector<std::int64_t>>& curve_vertices,
                                    const std::vector<std::int64_t>& snap_to,
                                    const std::vector<std::int64_t>& next_on_boundary,
                                    std::vector<std::int64_t>& vertex_node,
                                    std::vector<std::uint8_t> curve_orthogonalised, Subregions& out,
                                    std::vector<std::vector<std::int64_t>>& curve_nodes) {
  namespace bg = boost::geometry;
  namespace bgi = boost::geometry::index;
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using BPoint = bg::model::point<double, 2, bg::cs::cartesian>;
  using BBox = bg::model::box<BPoint>;
  struct Segment {
    std::int64_t a, b;   // node ids
    std::int64_t curve;  // -1: a boundary edge
    std::int64_t index;  // the segment's index along its curve
  };
  // Boundary segments between consecutive nodes (over the boundary vertices that are no
  // node: where a cell edge inside one part meets the boundary).
  std::vector<Segment> boundary;
  for (std::int64_t v = 0; v < t.n_vertices(); ++v) {
    if (vertex_node[v] < 0 || next_on_boundary[v] < 0) continue;
    std::int64_t w = next_on_boundary[v];
    for (std::int64_t guard = 0; w >= 0 && vertex_node[w] < 0 && guard < t.n_vertices(); ++guard)
      w = next_on_boundary[w];
    if (w >= 0 && vertex_node[w] >= 0 && vertex_node[w] != vertex_node[v])
      boundary.push_back({vertex_node[v], vertex_node[w], -1, 0});
  }
  constexpr std::uint8_t kMaxLevel = 4, kPolyline = 255;
  // Per changed curve: the arc lengths of its samples and the level of each pair.
  std::vector<std::vector<double>> params(curve_nodes.size());
  std::vector<std::vector<std::uint8_t>> levels(curve_nodes.size());
  auto polyline = [&](std::size_t c, std::vector<Point>& pts, std::vector<double>& along) {
    pts.clear();
    for (const auto v : curve_vertices[c])
      pts.push_back(t.vertices[snap_to[v] >= 0 ? snap_to[v] : v]);
    along.assign(pts.size(), 0.0);
    for (std::size_t k = 1; k < pts.size(); ++k)
      along[k] = along[k - 1] + distance(pts[k - 1], pts[k]);
  };
  std::vector<std::uint8_t> changed(curve_nodes.size(), 0);
  bool renumber = false;
  std::vector<Point> pts;
  std::vector<double> along;
  for (int round = 0; round < 12; ++round) {
    std::vector<Segment> segs = boundary;
    for (std::size_t c = 0; c < curve_nodes.size(); ++c)
      for (std::size_t j = 0; j + 1 < curve_nodes[c].size(); ++j)
        segs.push_back({curve_nodes[c][j], curve_nodes[c][j + 1], static_cast<std::int64_t>(c),
                        static_cast<std::int64_t>(j)});
    auto box_of = [&](const Segment& g) {
      const Point p = out.node[g.a], q = out.node[g.b];
      return BBox(BPoint(std::min(p.x, q.x), std::min(p.y, q.y)),
                  BPoint(std::max(p.x, q.x), std::max(p.y, q.y)));
    };
    std::vector<std::pair<BBox, std::size_t>> values;
    values.reserve(segs.size());
    for (std::size_t i = 0; i < segs.size(); ++i) values.emplace_back(box_of(segs[i]), i);
    const bgi::rtree<std::pair<BBox, std::size_t>, bgi::rstar<16>> tree(values);
    auto kp = [&](std::int64_t id) { return K::Point_2(out.node[id].x, out.node[id].y); };
    auto crossing = [&](const Segment& g, const Segment& o) {
      const int shared = (g.a == o.a || g.a == o.b) + (g.b == o.a || g.b == o.b);
      if (shared == 2) return false;
      if (shared == 1) {  // they meet at a node: a crossing only when they overlap
        const auto p = (g.a == o.a || g.a == o.b) ? g.a : g.b;
        const auto q = g.a == p ? g.b : g.a, r = o.a == p ? o.b : o.a;
        return CGAL::orientation(kp(p), kp(q), kp(r)) == CGAL::COLLINEAR &&
               dot(out.node[q] - out.node[p], out.node[r] - out.node[p]) > 0;
      }
      return CGAL::do_intersect(K::Segment_2(kp(g.a), kp(g.b)), K::Segment_2(kp(o.a), kp(o.b)));
    };
    std::vector<std::vector<std::uint8_t>> flagged(curve_nodes.size());
    auto flag = [&](const Segment& g) {
      auto& f = flagged[g.curve];
      if (f.empty()) f.assign(curve_nodes[g.curve].size() / 2, 0);
      f[g.index / 2] = 1;
    };
    bool any = false;
    std::vector<std::pair<BBox, std::size_t>> hits;
    for (std::size_t i = boundary.size(); i < segs.size(); ++i) {
      hits.clear();
      tree.query(bgi::intersects(values[i].first), std::back_inserter(hits));
      for (const auto& [box, j] : hits) {
        if (j == i || (j >= boundary.size() && j < i)) continue;  // each pair of chords once
        if (!crossing(segs[i], segs[j])) continue;
        flag(segs[i]);
        if (segs[j].curve >= 0) flag(segs[j]);
        any = true;
      }
    }
    if (!any) break;
    for (std::size_t c = 0; c < curve_nodes.size(); ++c) {
      if (flagged[c].empty()) continue;
      changed[c] = 1;
      auto& nodes = curve_nodes[c];
      polyline(c, pts, along);
      const double length = along.back();
      if (curve_orthogonalised[c]) {
        // Back on the polyline, at the same arc lengths (the same node ids).
        curve_orthogonalised[c] = 0;
        const auto n = static_cast<double>(nodes.size() - 1);
        for (std::size_t j = 1; j + 1 < nodes.size(); ++j)
          out.node[nodes[j]] = point_along(pts, along, length * static_cast<double>(j) / n);
        continue;
      }
      auto& s = params[c];
      auto& lv = levels[c];
      if (s.empty()) {
        const auto n = static_cast<double>(nodes.size() - 1);
        for (std::size_t j = 0; j < nodes.size(); ++j)
          s.push_back(j + 1 == nodes.size() ? length : length * static_cast<double>(j) / n);
        lv.assign(nodes.size() / 2, 0);
      }
      std::vector<double> s2{0.0};
      std::vector<std::uint8_t> lv2;
      for (std::size_t i = 0; i < lv.size(); ++i) {
        const double a = s[2 * i], m = s[2 * i + 1], b = s[2 * i + 2];
        if (!flagged[c][i] || lv[i] == kPolyline) {
          s2.insert(s2.end(), {m, b});
          lv2.push_back(lv[i]);
        } else if (lv[i] < kMaxLevel) {
          for (int q = 1; q <= 4; ++q) s2.push_back(q == 4 ? b : a + (b - a) * q / 4.0);
          lv2.insert(lv2.end(), 2, static_cast<std::uint8_t>(lv[i] + 1));
        } else {
          std::vector<double> corner{a};
          for (std::size_t k = 1; k + 1 < along.size(); ++k)
            if (along[k] > a && along[k] < b) corner.push_back(along[k]);
          corner.push_back(b);
          for (std::size_t k = 1; k < corner.size(); ++k) {
            s2.insert(s2.end(), {0.5 * (corner[k - 1] + corner[k]), corner[k]});
            lv2.push_back(kPolyline);
          }
        }
      }
      s = std::move(s2);
      lv = std::move(lv2);
      std::vector<std::int64_t> fresh{nodes.front()};
      for (std::size_t j = 1; j + 1 < s.size(); ++j) {
        out.node.push_back(point_along(pts, along, s[j]));
        out.node_tag.push_back(0);
        out.node_on_separator.push_back(1);
        fresh.push_back(static_cast<std::int64_t>(out.node.size()) - 1);
      }
      fresh.push_back(nodes.back());
      nodes = std::move(fresh);
      renumber = true;
    }
  }
  if (renumber) {
    // Drop the nodes no curve or vertex uses any more; the others keep their order.
    std::vector<std::int64_t> new_id(out.node.size(), -1);
    for (const auto id : vertex_node)
      if (id >= 0) new_id[id] = 0;
    for (const auto& nodes : curve_nodes)
      for (const auto id : nodes) new_id[id] = 0;
    std::int64_t next = 0;
    for (std::size_t id = 0; id < out.node.size(); ++id)
      if (new_id[id] >= 0) {
        new_id[id] = next;
        out.node[next] = out.node[id];
        out.node_tag[next] = out.node_tag[id];
        out.node_on_separator[next] = out.node_on_separator[id];
        ++next;
      }
    out.node.resize(next);
    out.node_tag.resize(next);
    out.node_on_separator.resize(next);
    for (auto& id : vertex_node)
      if (id >= 0) id = new_id[id];
    for (auto& nodes : curve_nodes)
      for (auto& id : nodes) id = new_id[id];
  }
  return std::count(changed.begin(), changed.end(), 1);
}

}  // namespace

Subregions build_subregions(const Region& region, const Tessellation& t, const Partition& partition,
                            double h, const Region* input) {
  Subregions out;
  std::optional<detail::BoundaryIndex> input_index;
  double on_input_tolerance = 0.0;
  if (input) {
    input_index.emplace(*input);
    const Box b = region_bounds(*input);
    on_input_tolerance = 1e-9 * std::hypot(b.width(), b.height());
  }
  const std::int64_t nv = t.n_vertices();
  // Tessellation edges by vertex pair.
  std::unordered_map<std::uint64_t, std::int64_t> edge_of;
  edge_of.reserve(t.n_edges() * 2);
  for (std::int64_t e = 0; e < t.n_edges(); ++e)
    edge_of.emplace(edge_key(t.edge_vertices[e][0], t.edge_vertices[e][1]), e);
  auto part_of_cell = [&](std::int64_t c) { return c < 0 ? -1 : partition.part[c]; };
  auto is_separator = [&](std::int64_t e) {
    const auto a = t.edge_cells[e][0], b = t.edge_cells[e][1];
    return a >= 0 && b >= 0 && part_of_cell(a) != part_of_cell(b);
  };

  // Region vertices of the tessellation: their tag and ring, from the prepared region
  // (matched by coordinates: the CVT keeps region vertices bitwise).
  std::map<std::pair<double, double>, std::int64_t> region_point;
  for (std::int64_t i = 0; i < region.n_points(); ++i)
    region_point.emplace(std::pair{region.points[i].x, region.points[i].y}, i);
  std::vector<std::int64_t> vertex_region_point(nv, -1);
  for (std::int64_t v = 0; v < nv; ++v)
    if (t.vertex_on_boundary[v]) {
      auto it = region_point.find({t.vertices[v].x, t.vertices[v].y});
      if (it != region_point.end()) vertex_region_point[v] = it->second;
    }

  // Separator edges around every vertex.
  std::vector<std::vector<std::int64_t>> sep_at(nv);
  for (std::int64_t e = 0; e < t.n_edges(); ++e)
    if (is_separator(e)) {
      sep_at[t.edge_vertices[e][0]].push_back(e);
      sep_at[t.edge_vertices[e][1]].push_back(e);
    }
  auto pair_of = [&](std::int64_t e) {
    const auto a = part_of_cell(t.edge_cells[e][0]), b = part_of_cell(t.edge_cells[e][1]);
    return std::pair{std::min(a, b), std::max(a, b)};
  };
  // A curve breaks at the region boundary, where the number of separators is not two, or
  // where the two separators divide different pairs of parts.
  std::vector<std::uint8_t> is_break(nv, 0);
  for (std::int64_t v = 0; v < nv; ++v)
    is_break[v] = t.vertex_on_boundary[v] || (!sep_at[v].empty() && sep_at[v].size() != 2) ||
                  (sep_at[v].size() == 2 && pair_of(sep_at[v][0]) != pair_of(sep_at[v][1]));

  // Nodes: every tessellation vertex on the region boundary or at a curve break is a node.
  std::vector<std::int64_t> vertex_node(nv, -1);
  auto add_node = [&](Point p, std::int32_t tag, bool sep) {
    out.node.push_back(p);
    out.node_tag.push_back(tag);
    out.node_on_separator.push_back(sep ? 1 : 0);
    return static_cast<std::int64_t>(out.node.size()) - 1;
  };
  auto vertex_tag = [&](std::int64_t v) -> std::int32_t {
    if (!t.vertex_on_boundary[v]) return 0;
    const auto rp = vertex_region_point[v];
    return rp >= 0 ? std::max(1, region.segment_tag[rp]) : 1;
  };

  // Curves: walk from breaks, then the closed ones (from their smallest vertex).
  std::vector<std::int64_t> edge_curve(t.n_edges(), -1);
  std::vector<std::vector<std::int64_t>> curve_vertices;
  auto walk = [&](std::int64_t start, std::int64_t e0) {
    std::vector<std::int64_t> vs{start};
    const auto c = static_cast<std::int64_t>(curve_vertices.size());
    std::int64_t v = start, e = e0;
    for (;;) {
      edge_curve[e] = c;
      const auto w = t.edge_vertices[e][0] == v ? t.edge_vertices[e][1] : t.edge_vertices[e][0];
      vs.push_back(w);
      v = w;
      if (is_break[v] || v == start) break;
      const auto next = sep_at[v][0] == e ? sep_at[v][1] : sep_at[v][0];
      e = next;
      if (edge_curve[e] >= 0) break;
    }
    curve_vertices.push_back(std::move(vs));
  };
  for (std::int64_t v = 0; v < nv; ++v)
    if (is_break[v])
      for (const auto e : sep_at[v])
        if (edge_curve[e] < 0) walk(v, e);
  for (std::int64_t v = 0; v < nv; ++v)
    for (const auto e : sep_at[v])
      if (edge_curve[e] < 0) {
        is_break[v] = 1;  // a closed curve starts (and ends) at its smallest vertex
        walk(v, e);
      }
  out.n_curves = static_cast<std::int64_t>(curve_vertices.size());

  // Boundary-ending curves whose end lies within h/3 of a region vertex end at it. The
  // end vertex is a crossing on a region segment; its neighbours along the boundary are the
  // segment's end points.
  std::vector<std::int64_t> snap_to(nv, -1);
  auto canonical = [&](std::int64_t v) { return snap_to[v] >= 0 ? snap_to[v] : v; };
  // Boundary neighbours of each boundary vertex, along the boundary with the region on
  // the left: bprev → v → bnext.
  std::vector<std::int64_t> bprev(nv, -1), bnext(nv, -1);
  for (std::int64_t e = 0; e < t.n_edges(); ++e) {
    const auto a = t.edge_vertices[e][0], b = t.edge_vertices[e][1];
    if (t.edge_cells[e][0] >= 0 && t.edge_cells[e][1] < 0) bnext[a] = b, bprev[b] = a;
    if (t.edge_cells[e][1] >= 0 && t.edge_cells[e][0] < 0) bnext[b] = a, bprev[a] = b;
  }
  {
    // A region vertex takes at most one snapped end, and none when a separator already ends
    // there: two crossings on either side of a small island's corner snapping to it would
    // squeeze the part between them to a point, and the part around the island would
    // touch itself there (gulf_1e7_part_ring_touches_itself).
    // Nor when the separator's first edge, from the vertex instead of the crossing, would
    // cut across the boundary (an islet's corner between them).
    std::vector<std::uint8_t> taken(nv, 0);
    const detail::BoundaryIndex region_index(region);
    // The far end of separator edge e from its boundary end v (itself snapped, if it was).
    auto first_edge_end = [&](std::int64_t v, std::int64_t e) {
      return canonical(t.edge_vertices[e][0] == v ? t.edge_vertices[e][1] : t.edge_vertices[e][0]);
    };
    auto first_edges_clear = [&](std::int64_t v, std::int64_t w) {
      for (const auto e : sep_at[v]) {
        const auto x = first_edge_end(v, e);
        Point to = t.vertices[x];
        // An end on the boundary touches it: test the edge short of that end.
        if (t.vertex_on_boundary[x]) to = to + 1e-7 * (t.vertices[w] - to);
        if (region_index.crosses(t.vertices[w], to, vertex_region_point[w])) return false;
      }
      return true;
    };
    // Nor when the curve's other end lies on the boundary within one region segment of the
    // vertex (or is the vertex): a straight curve would then close onto that segment and
    // squeeze a small cell between them to nothing (gulf_cvt_cell_collapses_onto_a_segment:
    // a corner cell cut off by one Voronoi edge, both ends snapped to the segment's ends).
    auto other_end = [&](std::int64_t v, std::int64_t e) {
      const auto& cv = curve_vertices[edge_curve[e]];
      return canonical(cv.front() == v ? cv.back() : cv.front());
    };
    auto collapses = [&](std::int64_t v, std::int64_t w) {
      for (const auto e : sep_at[v]) {
        const auto x = other_end(v, e);
        if (x == w) return true;
        for (const auto* step : {&bprev, &bnext}) {
          // Along the boundary from w over crossings (not region vertices) to the next
          // region vertex, both included.
          for (std::int64_t y = (*step)[w], guard = 0; y >= 0 && guard < nv;
               y = (*step)[y], ++guard) {
            if (y != v && y == x) return true;
            if (vertex_region_point[y] >= 0) break;
          }
        }
      }
      return false;
    };
    // Nor when the curve's first edge from the vertex passes much nearer the boundary than
    // from the crossing: a snap 70 m toward an islet swung a 3.6 km edge to within metres of
    // the islet's side, a sliver for the part mesher (gulf_snap_swings_a_separator_onto_an_
    // islet: the Gulf at h = 2 km, k = 256). The clearances leave out the segments at the
    // vertex (the crossing lies on one of them).
    auto clearance = [&](Point a, Point b, std::int64_t skip) {
      double lo = 0.0, hi = h / 8.0;
      if (region_index.segment_clear_of(a, b, hi, skip)) return hi;
      for (int k = 0; k < 12; ++k) {
        const double mid = 0.5 * (lo + hi);
        (region_index.segment_clear_of(a, b, mid, skip) ? lo : hi) = mid;
      }
      return lo;
    };
    auto keeps_clear = [&](std::int64_t v, std::int64_t w) {
      for (const auto e : sep_at[v]) {
        const auto x = first_edge_end(v, e);
        Point to = t.vertices[x];
        if (t.vertex_on_boundary[x]) {
          // An edge across to another boundary point: measured short of that end, where its
          // own segment comes near.
          const double l = distance(t.vertices[v], to);
          to = to + (std::min(0.25 * l, h / 4.0) / std::max(l, 1e-300)) * (t.vertices[v] - to);
        }
        const auto skip = vertex_region_point[w];
        if (clearance(t.vertices[w], to, skip) < 0.5 * clearance(t.vertices[v], to, skip))
          return false;
      }
      return true;
    };
    // And a curve whose first edge grazes the far end of the crossing's segment (passes
    // within h/20 of it) ends there, however far that is: the part between the edge and the
    // coast would be a crescent thinner than its mesh could fill (gulf_separator_grazes_a_
    // headland: the Gulf at h = 400 m, an edge 3.4 m from a headland's vertex, SJ 0.003).
    auto grazes = [&](std::int64_t v, std::int64_t w) {
      for (const auto e : sep_at[v]) {
        const auto x = first_edge_end(v, e);
        if (detail::point_segment_distance(t.vertices[w], t.vertices[v], t.vertices[x]) < h / 20.0)
          return true;
      }
      return false;
    };
    for (std::int64_t v = 0; v < nv; ++v) {
      if (!t.vertex_on_boundary[v] || vertex_region_point[v] >= 0 || sep_at[v].empty()) continue;
      std::int64_t best = -1;
      double best_d = h / 3.0;
      bool best_grazed = false;
      for (const auto w : {bprev[v], bnext[v]}) {
        if (w < 0 || vertex_region_point[w] < 0 || taken[w] || !sep_at[w].empty()) continue;
        const double d = distance(t.vertices[v], t.vertices[w]);
        const bool grazed = d >= h / 3.0 && grazes(v, w);
        if (!(grazed || d < best_d) || (best_grazed && !grazed)) continue;
        if (first_edges_clear(v, w) && !collapses(v, w) && keeps_clear(v, w))
          best = w, best_d = grazed ? best_d : d, best_grazed = grazed;
      }
      if (best >= 0) {
        snap_to[v] = best;
        taken[best] = 1;
        ++out.snapped_endpoints;
      }
    }
  }
  // A boundary vertex that is neither a region vertex nor a separator's end (an edge between
  // two cells of one part crossing the boundary) is no node: the part's ring keeps the
  // region's segment whole (gulf_cvt_gp_part_ring_has_a_2_cm_segment: such crossings 2 cm
  // from a region vertex gave the part mesher a sliver boundary).
  auto dropped = [&](std::int64_t v) {
    return t.vertex_on_boundary[v] && vertex_region_point[v] < 0 && sep_at[v].empty();
  };
  for (std::int64_t v = 0; v < nv; ++v) {
    if (snap_to[v] >= 0 || dropped(v)) continue;
    if (t.vertex_on_boundary[v] || is_break[v])
      vertex_node[v] = add_node(t.vertices[v], vertex_tag(v), !sep_at[v].empty());
  }
  for (std::int64_t v = 0; v < nv; ++v)
    if (snap_to[v] >= 0) {
      vertex_node[v] = vertex_node[snap_to[v]];
      out.node_on_separator[vertex_node[v]] = 1;
    }

  // Samples of every curve, from its first vertex to its last: 2⌈l / 2h⌉ equal segments.
  std::vector<std::vector<std::int64_t>> curve_nodes(curve_vertices.size());
  for (std::size_t c = 0; c < curve_vertices.size(); ++c) {
    const auto& vs = curve_vertices[c];
    std::vector<Point> pts;
    for (const auto v : vs) pts.push_back(t.vertices[canonical(v)]);
    std::vector<double> along(pts.size(), 0.0);
    for (std::size_t k = 1; k < pts.size(); ++k)
      along[k] = along[k - 1] + distance(pts[k - 1], pts[k]);
    const double length = along.back();
    const auto n =
        2 * std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(length / (2 * h))));
    auto& nodes = curve_nodes[c];
    nodes.push_back(vertex_node[vs.front()]);
    std::size_t seg = 1;
    for (std::int64_t j = 1; j < n; ++j) {
      const double s = length * static_cast<double>(j) / static_cast<double>(n);
      while (seg + 1 < pts.size() && along[seg] < s) ++seg;
      const double l = along[seg] - along[seg - 1];
      const double f = l > 0 ? (s - along[seg - 1]) / l : 0.0;
      nodes.push_back(add_node(pts[seg - 1] + f * (pts[seg] - pts[seg - 1]), 0, true));
    }
    nodes.push_back(vertex_node[vs.back()]);
  }

  std::vector<std::uint8_t> curve_orthogonalised(curve_vertices.size(), 0);
  // Separators should leave the region's boundary at right angles (a quad mesher meets an
  // acute separator with a sliver). Near each boundary end, the samples within 3h are
  // pulled toward the inward normal line — fully up to h, fading out by 3h — unless that
  // brings a sample within h/2 of a node of another curve or of the boundary. Samples are
  // per curve, so both neighbours still see the same vertices.
  {
    // Nodes in a grid of cell h, for the clearance test.
    std::unordered_map<std::uint64_t, std::vector<std::int64_t>> grid;
    auto cell_of = [&](Point p) {
      const auto ix = static_cast<std::int64_t>(std::floor(p.x / h)) + (1 << 30);
      const auto iy = static_cast<std::int64_t>(std::floor(p.y / h)) + (1 << 30);
      return std::pair{ix, iy};
    };
    auto key_of = [](std::int64_t ix, std::int64_t iy) {
      return (static_cast<std::uint64_t>(ix) << 32) ^ static_cast<std::uint64_t>(iy);
    };
    std::vector<std::int64_t> node_curve(out.node.size(), -1);
    for (std::size_t c = 0; c < curve_nodes.size(); ++c)
      for (const auto id : curve_nodes[c]) node_curve[id] = static_cast<std::int64_t>(c);
    for (std::size_t id = 0; id < out.node.size(); ++id) {
      const auto [ix, iy] = cell_of(out.node[id]);
      grid[key_of(ix, iy)].push_back(static_cast<std::int64_t>(id));
    }
    for (std::size_t c = 0; c < curve_nodes.size(); ++c) {
      auto& nodes = curve_nodes[c];
      if (nodes.size() < 3) continue;
      for (int end = 0; end < 2; ++end) {
        const auto tv = canonical(end == 0 ? curve_vertices[c].front() : curve_vertices[c].back());
        if (!t.vertex_on_boundary[tv] || bprev[tv] < 0 || bnext[tv] < 0) continue;
        const Point e = t.vertices[tv];
        const Point tangent = t.vertices[bnext[tv]] - t.vertices[bprev[tv]];
        const double tl = norm(tangent);
        if (!(tl > 0)) continue;
        const Point normal{-tangent.y / tl, tangent.x / tl};
        const std::size_t m = nodes.size();
        auto at = [&](std::size_t j) -> std::int64_t& {
          return end == 0 ? nodes[j] : nodes[m - 1 - j];
        };
        const Point first = out.node[at(1)] - e;
        // Only separators that leave the boundary inward, not along it.
        if (dot(first, normal) < 0.25 * norm(first)) continue;
        std::vector<std::pair<std::int64_t, Point>> moved;
        double s = 0.0;
        bool clear = true;
        for (std::size_t j = 1; j + 1 < m && clear; ++j) {
          s += distance(out.node[at(j - 1)], out.node[at(j)]);
          if (s >= 3 * h) break;
          const double w = std::clamp((3 * h - s) / (2 * h), 0.0, 1.0);
          const Point target = e + s * normal;
          const Point p = (1 - w) * out.node[at(j)] + w * target;
          const auto [ix, iy] = cell_of(p);
          for (std::int64_t dx = -1; dx <= 1 && clear; ++dx)
            for (std::int64_t dy = -1; dy <= 1 && clear; ++dy) {
              auto it = grid.find(key_of(ix + dx, iy + dy));
              if (it == grid.end()) continue;
              for (const auto id : it->second) {
                if (node_curve[id] == static_cast<std::int64_t>(c) && out.node_tag[id] == 0)
                  continue;
                if (id == at(0)) continue;
                if (distance(out.node[id], p) < 0.5 * h) {
                  clear = false;
                  break;
                }
              }
            }
          moved.emplace_back(at(j), p);
        }
        if (!clear) continue;
        for (const auto& [id, p] : moved) out.node[id] = p;
        if (!moved.empty()) ++out.orthogonalised_ends, curve_orthogonalised[c] = 1;
      }
    }
  }

  out.repaired_curves = repair_crossing_chords(t, curve_vertices, snap_to, bnext, vertex_node,
                                               curve_orthogonalised, out, curve_nodes);

  // Each part's rings.
  const PartPolygons polys = part_polygons(t, partition);
  const auto k = partition.k;
  out.part_region.resize(k);
  out.part_node.resize(k);
  out.part_segment_on_boundary.resize(k);
  out.part_segment_ring.resize(k);
  auto region_ring_of_point = [&](std::int64_t rp) {
    auto it = std::upper_bound(region.ring_start.begin(), region.ring_start.end(), rp);
    return static_cast<std::int32_t>(it - region.ring_start.begin() - 1);
  };
  for (std::int32_t p = 0; p < k; ++p) {
    Region& sub = out.part_region[p];
    sub.source = region.source + " part " + std::to_string(p);
    sub.crs = region.crs;
    auto& node_ids = out.part_node[p];
    auto& on_boundary = out.part_segment_on_boundary[p];
    auto& seg_ring = out.part_segment_ring[p];
    for (auto q = polys.part_polygon_start[p]; q < polys.part_polygon_start[p + 1]; ++q) {
      const std::size_t polygon_first_point = node_ids.size();
      for (auto r = polys.polygon_ring_start[q]; r < polys.polygon_ring_start[q + 1]; ++r) {
        const bool hole = r != polys.polygon_ring_start[q];
        std::vector<std::int64_t> ring_nodes;
        std::vector<std::uint8_t> ring_bnd;
        std::vector<std::int32_t> ring_rr;
        const auto b0 = polys.ring_start[r], len = polys.ring_start[r + 1] - b0;
        for (std::int64_t j = 0; j < len; ++j) {
          const auto u = polys.ring_vertex[b0 + j], w = polys.ring_vertex[b0 + (j + 1) % len];
          const auto it = edge_of.find(edge_key(u, w));
          if (it == edge_of.end())
            throw InternalError("subregions: a part ring edge is not a tessellation edge");
          const auto e = it->second;
          if (is_separator(e)) {
            const auto c = edge_curve[e];
            const auto& cv = curve_vertices[c];
            // Emit the curve once, when the ring enters it at one of its ends.
            const bool forward = cv.front() == u && cv[1] == w;
            const bool backward = cv.back() == u && cv[cv.size() - 2] == w;
            if (!forward && !backward) continue;
            const auto& cn = curve_nodes[c];
            for (std::size_t s = 0; s + 1 < cn.size(); ++s) {
              ring_nodes.push_back(forward ? cn[s] : cn[cn.size() - 1 - s]);
              ring_bnd.push_back(0);
              ring_rr.push_back(-1);
            }
          } else {
            if (vertex_node[u] < 0) continue;  // dropped: the segment runs on to the next node
            ring_nodes.push_back(vertex_node[u]);
            ring_bnd.push_back(1);
            const auto rp =
                vertex_region_point[u] >= 0 ? vertex_region_point[u] : vertex_region_point[w];
            ring_rr.push_back(rp >= 0 ? region_ring_of_point(rp) : -1);
          }
        }
        // Snapping can make two consecutive nodes equal: drop the repeat (and its segment).
        std::vector<std::int64_t> nodes2;
        std::vector<std::uint8_t> bnd2;
        std::vector<std::int32_t> rr2;
        for (std::size_t j = 0; j < ring_nodes.size(); ++j) {
          if (!nodes2.empty() && nodes2.back() == ring_nodes[j]) {
            bnd2.back() = ring_bnd[j];
            rr2.back() = ring_rr[j];
            continue;
          }
          nodes2.push_back(ring_nodes[j]);
          bnd2.push_back(ring_bnd[j]);
          rr2.push_back(ring_rr[j]);
        }
        while (nodes2.size() > 1 && nodes2.back() == nodes2.front()) {
          nodes2.pop_back();
          bnd2.pop_back();
          rr2.pop_back();
        }
        // A boundary stretch between two crossings has no region vertex of its own: it lies
        // on the same region ring as its neighbours along the same stretch.
        for (bool changed = true; changed;) {
          changed = false;
          for (std::size_t i = 0; i < rr2.size(); ++i) {
            if (!bnd2[i] || rr2[i] >= 0) continue;
            for (const std::size_t n : {(i + 1) % rr2.size(), (i + rr2.size() - 1) % rr2.size()})
              if (bnd2[n] && rr2[n] >= 0) {
                rr2[i] = rr2[n];
                changed = true;
                break;
              }
          }
        }
        if (nodes2.size() < 3)
          throw InternalError("subregions: part " + std::to_string(p) + " has a degenerate ring");
        sub.begin_ring(hole,
                       RingSource{p, static_cast<std::int32_t>(q), static_cast<std::int32_t>(r)});
        for (std::size_t j = 0; j < nodes2.size(); ++j) {
          sub.add_point(out.node[nodes2[j]], std::max(1, out.node_tag[nodes2[j]]));
          node_ids.push_back(nodes2[j]);
          on_boundary.push_back(bnd2[j]);
          seg_ring.push_back(rr2[j]);
        }
        sub.end_ring();
      }
      // Parity of the polygon: split its longest region-boundary segment when odd.
      const std::size_t count = node_ids.size() - polygon_first_point;
      if (count % 2 == 1) {
        std::int64_t best = -1;
        double best_len = -1;
        for (const bool on_input : {input_index.has_value(), false}) {
          for (std::int64_t r = 0; r < sub.n_rings(); ++r) {
            if (static_cast<std::size_t>(sub.ring_start[r]) < polygon_first_point) continue;
            for (auto i = sub.ring_start[r]; i < sub.ring_start[r + 1]; ++i) {
              if (!on_boundary[i]) continue;
              const Point a = sub.points[i], c = sub.points[sub.next_in_ring(r, i)];
              const double l = distance(a, c);
              if (!(l > best_len)) continue;
              if (on_input && input_index->clear_of(0.5 * (a + c), on_input_tolerance)) continue;
              best_len = l, best = i;
            }
          }
          if (best >= 0) break;
        }
        if (best < 0)
          throw InternalError("subregions: part " + std::to_string(p) +
                              " has an odd boundary without a region segment");
        std::int64_t r = 0;
        while (sub.ring_start[r + 1] <= best) ++r;
        const auto nb = sub.next_in_ring(r, best);
        const Point mid = 0.5 * (sub.points[best] + sub.points[nb]);
        const auto id = add_node(
            mid, out.node_tag[node_ids[best]] > 0 ? out.node_tag[node_ids[best]] : 1, false);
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
      }
    }
  }
  return out;
}

}  // namespace paraquad
