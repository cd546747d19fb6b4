// Subregion passes: sampling the separator curves, turning their ends at the boundary, and
// repairing chords that cross (pipeline/subregions_detail.hpp).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <cmath>
#include <unordered_map>

#include "pipeline/subregions_detail.hpp"

namespace paraquad::subregions_detail {
namespace {

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using BPoint = bg::model::point<double, 2, bg::cs::cartesian>;
using BBox = bg::model::box<BPoint>;

/// The point at arc length s along the polyline: the same interpolation as the first
/// sampling, and exactly a polyline vertex at its own length.
Point point_along(const Polyline& line, double s) {
  const auto& pts = line.pts;
  const auto& along = line.along;
  std::size_t seg = 1;
  while (seg + 1 < pts.size() && along[seg] < s) ++seg;
  if (s == along[seg]) return pts[seg];
  const double l = along[seg] - along[seg - 1];
  const double f = l > 0 ? (s - along[seg - 1]) / l : 0.0;
  return pts[seg - 1] + f * (pts[seg] - pts[seg - 1]);
}

/// A chord between two nodes: of curve `curve` (its `index`-th segment), or of the boundary
/// (curve -1).
struct Chord {
  std::int64_t a, b;
  std::int64_t curve;
  std::int64_t index;
};

/// The next boundary vertex from v (along `step`) that has a node, or -1.
std::int64_t next_node_vertex(const std::vector<std::int64_t>& step,
                              const std::vector<std::int64_t>& vertex_node, std::int64_t v) {
  std::int64_t u = step[v];
  for (std::size_t guard = 0; u >= 0 && vertex_node[u] < 0 && guard < step.size(); ++guard)
    u = step[u];
  return u >= 0 && vertex_node[u] >= 0 ? u : -1;
}

/// The boundary between consecutive nodes, over the boundary vertices that are no node
/// (where a cell edge inside one part meets the boundary).
std::vector<Chord> boundary_chords(const Tessellation& t, const BoundaryLinks& links,
                                   const std::vector<std::int64_t>& vertex_node) {
  std::vector<Chord> boundary;
  for (std::int64_t v = 0; v < t.n_vertices(); ++v) {
    if (vertex_node[v] < 0 || links.next[v] < 0) continue;
    const std::int64_t w = next_node_vertex(links.next, vertex_node, v);
    if (w >= 0 && vertex_node[w] != vertex_node[v])
      boundary.push_back({vertex_node[v], vertex_node[w], -1, 0});
  }
  return boundary;
}

/// True when chords g and o cross (exactly); chords sharing one node cross only when they
/// overlap, chords sharing both never.
bool chords_cross(const std::vector<Point>& node, const Chord& g, const Chord& o) {
  const int shared = (g.a == o.a || g.a == o.b) + (g.b == o.a || g.b == o.b);
  if (shared == 2) return false;
  if (shared == 1) {
    const auto p = (g.a == o.a || g.a == o.b) ? g.a : g.b;
    const auto q = g.a == p ? g.b : g.a, r = o.a == p ? o.b : o.a;
    return overlap_at_shared_end(node[p], node[q], node[r]);
  }
  return segments_meet(node[g.a], node[g.b], node[o.a], node[o.b]);
}

/// Per curve, per pair of segments: 1 when a chord of the pair crosses the boundary or
/// another chord (a curve with none is left empty). Returns false when nothing crosses.
bool flag_crossing_chords(const std::vector<Chord>& boundary,
                          const std::vector<std::vector<std::int64_t>>& curve_nodes,
                          const std::vector<Point>& node,
                          std::vector<std::vector<std::uint8_t>>& flagged) {
  std::vector<Chord> chords = boundary;
  for (std::size_t c = 0; c < curve_nodes.size(); ++c)
    for (std::size_t j = 0; j + 1 < curve_nodes[c].size(); ++j)
      if (curve_nodes[c][j] != curve_nodes[c][j + 1])  // not a vanished curve
        chords.push_back({curve_nodes[c][j], curve_nodes[c][j + 1], static_cast<std::int64_t>(c),
                          static_cast<std::int64_t>(j)});
  std::vector<std::pair<BBox, std::size_t>> values;
  values.reserve(chords.size());
  for (std::size_t i = 0; i < chords.size(); ++i) {
    const Point p = node[chords[i].a], q = node[chords[i].b];
    values.emplace_back(BBox(BPoint(std::min(p.x, q.x), std::min(p.y, q.y)),
                             BPoint(std::max(p.x, q.x), std::max(p.y, q.y))),
                        i);
  }
  const bgi::rtree<std::pair<BBox, std::size_t>, bgi::rstar<16>> tree(values);
  flagged.assign(curve_nodes.size(), {});
  auto flag = [&](const Chord& g) {
    auto& f = flagged[g.curve];
    if (f.empty()) f.assign(curve_nodes[g.curve].size() / 2, 0);
    f[g.index / 2] = 1;
  };
  bool any = false;
  std::vector<std::pair<BBox, std::size_t>> hits;
  for (std::size_t i = boundary.size(); i < chords.size(); ++i) {
    hits.clear();
    tree.query(bgi::intersects(values[i].first), std::back_inserter(hits));
    for (const auto& [box, j] : hits) {
      if (j == i || (j >= boundary.size() && j < i)) continue;  // each pair of chords once
      if (!chords_cross(node, chords[i], chords[j])) continue;
      flag(chords[i]);
      if (chords[j].curve >= 0) flag(chords[j]);
      any = true;
    }
  }
  return any;
}

/// How a repaired curve is sampled: the arc length of every sample, and per pair of
/// segments its level (times cut in four, or kPolyline: on the polyline's own vertices).
struct CurveParams {
  static constexpr std::uint8_t kMaxLevel = 4, kPolyline = 255;
  std::vector<double> s;
  std::vector<std::uint8_t> level;
};

/// The samples of one curve after one round: each flagged pair of segments cut in four, or
/// (at kMaxLevel) replaced by the polyline's vertices inside it and the midpoints between.
void refine_params(CurveParams& cp, const std::vector<std::uint8_t>& flagged,
                   const std::vector<double>& along) {
  std::vector<double> s2{0.0};
  std::vector<std::uint8_t> lv2;
  for (std::size_t i = 0; i < cp.level.size(); ++i) {
    const double a = cp.s[2 * i], m = cp.s[2 * i + 1], b = cp.s[2 * i + 2];
    if (!flagged[i] || cp.level[i] == CurveParams::kPolyline) {
      s2.insert(s2.end(), {m, b});
      lv2.push_back(cp.level[i]);
    } else if (cp.level[i] < CurveParams::kMaxLevel) {
      for (int q = 1; q <= 4; ++q) s2.push_back(q == 4 ? b : a + (b - a) * q / 4.0);
      lv2.insert(lv2.end(), 2, static_cast<std::uint8_t>(cp.level[i] + 1));
    } else {
      std::vector<double> corner{a};
      for (std::size_t k = 1; k + 1 < along.size(); ++k)
        if (along[k] > a && along[k] < b) corner.push_back(along[k]);
      corner.push_back(b);
      for (std::size_t k = 1; k < corner.size(); ++k) {
        s2.insert(s2.end(), {0.5 * (corner[k - 1] + corner[k]), corner[k]});
        lv2.push_back(CurveParams::kPolyline);
      }
    }
  }
  cp.s = std::move(s2);
  cp.level = std::move(lv2);
}

/// The arc length along `line` of the point nearest to p, searched from segment `from`
/// on (samples are in order along their polyline); `from` is left at that segment.
double arc_length_of(const Polyline& line, Point p, std::size_t& from) {
  const auto& pts = line.pts;
  double best = INFINITY, at = line.along[std::min(from, pts.size() - 1)];
  std::size_t best_seg = from;
  for (std::size_t k = std::max<std::size_t>(from, 1); k < pts.size(); ++k) {
    const Point a = pts[k - 1], d = pts[k] - a;
    const double l2 = dot(d, d);
    const double f = l2 > 0 ? std::clamp(dot(p - a, d) / l2, 0.0, 1.0) : 0.0;
    const double dist = distance(p, a + f * d);
    if (dist < best) {
      best = dist, best_seg = k;
      at = line.along[k - 1] + f * (line.along[k] - line.along[k - 1]);
    }
    if (best == 0.0) break;
  }
  from = best_seg;
  return at;
}

/// q strictly inside the closed polygon `poly` by the even-odd rule (a ray to +x, half-open
/// on y), with exact orientation predicates; a q on an edge is not inside. The polygon need
/// not be simple (a turned chain may cross the chain it replaces).
bool strictly_inside(const std::vector<Point>& poly, Point q) {
  const K::Point_2 kq(q.x, q.y);
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Point a = poly[j], b = poly[i];
    const auto o = CGAL::orientation(K::Point_2(a.x, a.y), K::Point_2(b.x, b.y), kq);
    if (o == CGAL::COLLINEAR && std::min(a.x, b.x) <= q.x && q.x <= std::max(a.x, b.x) &&
        std::min(a.y, b.y) <= q.y && q.y <= std::max(a.y, b.y))
      return false;  // on the edge
    const bool up = a.y <= q.y && q.y < b.y, down = b.y <= q.y && q.y < a.y;
    if ((up && o == CGAL::LEFT_TURN) || (down && o == CGAL::RIGHT_TURN)) in = !in;
  }
  return in;
}

}  // namespace

bool overlap_at_shared_end(Point p, Point q, Point r) {
  return CGAL::orientation(K::Point_2(p.x, p.y), K::Point_2(q.x, q.y), K::Point_2(r.x, r.y)) ==
             CGAL::COLLINEAR &&
         dot(q - p, r - p) > 0;
}

bool segments_meet(Point a, Point b, Point c, Point d) {
  return CGAL::do_intersect(K::Segment_2(K::Point_2(a.x, a.y), K::Point_2(b.x, b.y)),
                            K::Segment_2(K::Point_2(c.x, c.y), K::Point_2(d.x, d.y)));
}

BoundaryNodeIndex::BoundaryNodeIndex(const Subregions& out) : node_(out.node) {
  std::vector<std::pair<BPoint, std::size_t>> values;
  for (std::size_t id = 0; id < out.node.size(); ++id)
    if (out.node_tag[id] > 0) values.emplace_back(BPoint(out.node[id].x, out.node[id].y), id);
  tree_ = Tree(values.begin(), values.end());  // packed (STR) build
}

bool BoundaryNodeIndex::holds_node(const std::vector<Point>& poly, std::int64_t skip_a,
                                   std::int64_t skip_b) const {
  Box box;
  for (const Point p : poly) box.add(p);
  std::vector<std::pair<BPoint, std::size_t>> hits;
  tree_.query(bgi::intersects(BBox(BPoint(box.xmin, box.ymin), BPoint(box.xmax, box.ymax))),
              std::back_inserter(hits));
  for (const auto& [bp, id] : hits) {
    const auto i = static_cast<std::int64_t>(id);
    if (i != skip_a && i != skip_b && strictly_inside(poly, node_[i])) return true;
  }
  return false;
}

namespace {

/// Per curve, per pair of segments: flags (in `flagged`, as flag_crossing_chords) every
/// chord whose shortcut — the polygon between the chord and the polyline piece it stands
/// for, between its nodes' arc lengths `s` — holds a boundary node: the chord would put
/// that node's island (or coast) on its other side without crossing its boundary (Gulf of
/// Mexico, --method cvt -k 256, with samples graded at fine ends: part 299's hole outside
/// every outer ring). Returns true when it flagged any.
bool flag_shortcuts(const std::vector<Polyline>& lines, const std::vector<std::vector<double>>& s,
                    const std::vector<std::vector<std::int64_t>>& curve_nodes,
                    const std::vector<Point>& node, const BoundaryNodeIndex& boundary_nodes,
                    std::vector<std::vector<std::uint8_t>>& flagged) {
  bool any = false;
  std::vector<Point> poly;
  for (std::size_t c = 0; c < curve_nodes.size(); ++c) {
    const auto& nodes = curve_nodes[c];
    const auto& line = lines[c];
    for (std::size_t j = 0; j + 1 < nodes.size(); ++j) {
      if (nodes[j] == nodes[j + 1]) continue;
      const double s0 = s[c][j], s1 = s[c][j + 1];
      poly.assign(1, node[nodes[j]]);
      for (std::size_t k = 1; k + 1 < line.pts.size(); ++k)
        if (line.along[k] > s0 && line.along[k] < s1) poly.push_back(line.pts[k]);
      if (poly.size() < 2) continue;  // the chord is on one polyline segment
      poly.push_back(node[nodes[j + 1]]);
      if (!boundary_nodes.holds_node(poly, nodes[j], nodes[j + 1])) continue;
      auto& f = flagged[c];
      if (f.empty()) f.assign(nodes.size() / 2, 0);
      f[j / 2] = 1;
      any = true;
    }
  }
  return any;
}

}  // namespace

void drop_unused_nodes(Subregions& out, std::vector<std::int64_t>& vertex_node,
                       std::vector<std::vector<std::int64_t>>& curve_nodes) {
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

Polyline curve_polyline(const Tessellation& t, const std::vector<std::int64_t>& vertices,
                        const std::vector<std::int64_t>& snap_to) {
  Polyline line;
  for (const auto v : vertices) line.pts.push_back(t.vertices[snap_to[v] >= 0 ? snap_to[v] : v]);
  line.along.assign(line.pts.size(), 0.0);
  for (std::size_t k = 1; k < line.pts.size(); ++k)
    line.along[k] = line.along[k - 1] + distance(line.pts[k - 1], line.pts[k]);
  return line;
}

namespace {

/// The inner samples of a polyline at the size size_at(p, s) (p at arc length s): the
/// polyline cut into pieces no longer than a fifth of the size at their start, ∫ ds / h
/// summed by the trapezoid rule, 2·⌈n/2⌉ − 1 samples at equal fractions of it.
template <class SizeAt>
std::vector<double> samples_at_size(const Polyline& line, SizeAt&& size_at) {
  const auto& pts = line.pts;
  const auto& along = line.along;
  // (arc length, spacings so far) at every cut.
  std::vector<std::pair<double, double>> cum{{0.0, 0.0}};
  double h_prev = size_at(pts.front(), 0.0);
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const double l = along[i] - along[i - 1];
    if (!(l > 0)) continue;
    double done = 0;
    while (done < l) {
      const double step = std::min(l - done, 0.2 * h_prev);
      done += step;
      const Point p = pts[i - 1] + (done / l) * (pts[i] - pts[i - 1]);
      const double h_here = size_at(p, along[i - 1] + done);
      cum.emplace_back(along[i - 1] + done,
                       cum.back().second + step * 0.5 * (1 / h_prev + 1 / h_here));
      h_prev = h_here;
    }
  }
  const double total = cum.back().second;
  const auto n = 2 * std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(total / 2)));
  std::vector<double> at;
  at.reserve(static_cast<std::size_t>(n - 1));
  std::size_t k = 1;
  for (std::int64_t j = 1; j < n; ++j) {
    const double target = total * static_cast<double>(j) / static_cast<double>(n);
    while (k + 1 < cum.size() && cum[k].second < target) ++k;
    const auto& [s0, f0] = cum[k - 1];
    const auto& [s1, f1] = cum[k];
    at.push_back(f1 > f0 ? s0 + (target - f0) / (f1 - f0) * (s1 - s0) : s0);
  }
  return at;
}

/// The region's own spacing at a curve end (tessellation vertex v, snapped): the length of
/// the region segment a crossing lies on, the mean of a region vertex's two segments; 0
/// inside the region (a junction) or where the boundary cannot be followed.
double boundary_spacing_at(const Tessellation& t, const BoundaryLinks& links, std::int64_t v) {
  if (!t.vertex_on_boundary[v] || links.prev[v] < 0 || links.next[v] < 0) return 0.0;
  auto region_point = [&](const std::vector<std::int64_t>& step) {
    std::int64_t u = step[v];
    for (std::size_t guard = 0; u >= 0 && links.vertex_region_point[u] < 0 && guard < step.size();
         ++guard)
      u = step[u];
    return u;
  };
  const auto p = region_point(links.prev), n = region_point(links.next);
  if (p < 0 || n < 0) return 0.0;
  if (links.vertex_region_point[v] < 0) return distance(t.vertices[p], t.vertices[n]);
  return 0.5 * (distance(t.vertices[p], t.vertices[v]) + distance(t.vertices[v], t.vertices[n]));
}

}  // namespace

std::vector<double> graded_curve_samples(const Polyline& line, const SizeFunction& field) {
  return samples_at_size(line, [&](Point p, double) { return field.at(p); });
}

std::vector<std::vector<std::int64_t>> sample_curves(
    const Tessellation& t, const SeparatorCurves& curves, const std::vector<std::int64_t>& snap_to,
    const std::vector<std::int64_t>& vertex_node, double h, Subregions& out,
    const SizeFunction* field, const BoundaryLinks* links_or_null) {
  // An end is fine when its region spacing is under half of h; samples grow from it by 0.3
  // of the distance (a spacing ratio of about 1.3 from one to the next).
  constexpr double kFineEnd = 0.5, kEndGrowth = 0.3;
  const BoundaryLinks no_links;
  const BoundaryLinks& links = links_or_null ? *links_or_null : no_links;
  auto end_vertex = [&](std::int64_t v) { return snap_to[v] >= 0 ? snap_to[v] : v; };
  auto spacing_at = [&](std::int64_t v) {
    return links_or_null ? boundary_spacing_at(t, links, end_vertex(v)) : 0.0;
  };
  std::vector<std::vector<std::int64_t>> curve_nodes(curves.curve_vertices.size());
  std::vector<double> at;  // arc-length positions of the inner samples
  for (std::size_t c = 0; c < curves.curve_vertices.size(); ++c) {
    const auto& vs = curves.curve_vertices[c];
    const Polyline line = curve_polyline(t, vs, snap_to);
    const auto& pts = line.pts;
    const auto& along = line.along;
    const double length = along.back();
    if (vertex_node[vs.front()] == vertex_node[vs.back()] && !(length > 0)) {
      // A junction's curve to the boundary, gone with the junction's snap onto its end.
      curve_nodes[c] = {vertex_node[vs.front()], vertex_node[vs.back()]};
      continue;
    }
    if (field) {
      at = graded_curve_samples(line, *field);
    } else if (const double b0 = spacing_at(vs.front()), b1 = spacing_at(vs.back());
               (b0 > 0 && b0 < kFineEnd * h) || (b1 > 0 && b1 < kFineEnd * h)) {
      // An end where the region's own segments are much shorter than h (a channel's mouth,
      // an inlet kept at its width): the samples start at that spacing and grow by
      // kEndGrowth of the distance, up to h (Gulf of Mexico at 2 km, -k 256: a separator
      // sampled at 2 km into a 200 m inlet made quads of SJ 0.105).
      const double s0 = b0 > 0 && b0 < kFineEnd * h ? b0 : h;
      const double s1 = b1 > 0 && b1 < kFineEnd * h ? b1 : h;
      at = samples_at_size(line, [&](Point, double s) {
        return std::min({h, s0 + kEndGrowth * s, s1 + kEndGrowth * (length - s)});
      });
    } else {
      const auto n =
          2 * std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(length / (2 * h))));
      at.resize(static_cast<std::size_t>(n - 1));
      for (std::int64_t j = 1; j < n; ++j)
        at[j - 1] = length * static_cast<double>(j) / static_cast<double>(n);
    }
    auto& nodes = curve_nodes[c];
    nodes.push_back(vertex_node[vs.front()]);
    // Incremental, and interpolating even at a polyline vertex (unlike point_along).
    std::size_t seg = 1;
    for (const double s : at) {
      while (seg + 1 < pts.size() && along[seg] < s) ++seg;
      const double l = along[seg] - along[seg - 1];
      const double f = l > 0 ? (s - along[seg - 1]) / l : 0.0;
      nodes.push_back(add_node(out, pts[seg - 1] + f * (pts[seg] - pts[seg - 1]), 0, true));
    }
    nodes.push_back(vertex_node[vs.back()]);
  }
  return curve_nodes;
}

std::vector<std::uint8_t> orthogonalise_curve_ends(
    const Tessellation& t, const SeparatorCurves& curves, const BoundaryLinks& links,
    const std::vector<std::int64_t>& snap_to,
    const std::vector<std::vector<std::int64_t>>& curve_nodes, double h, Subregions& out,
    const SizeFunction* field) {
  std::vector<std::uint8_t> turned(curve_nodes.size(), 0);
  std::vector<std::int64_t> node_curve(out.node.size(), -1);
  for (std::size_t c = 0; c < curve_nodes.size(); ++c)
    for (const auto id : curve_nodes[c]) node_curve[id] = static_cast<std::int64_t>(c);
  const NodeGrid grid(out.node, h);
  const BoundaryNodeIndex boundary_nodes(out);
  for (std::size_t c = 0; c < curve_nodes.size(); ++c) {
    const auto& nodes = curve_nodes[c];
    if (nodes.size() < 3) continue;
    for (int end = 0; end < 2; ++end) {
      auto tv = end == 0 ? curves.curve_vertices[c].front() : curves.curve_vertices[c].back();
      // A junction snapped onto the boundary holds several curves: none is turned there.
      if (!t.vertex_on_boundary[tv] && snap_to[tv] >= 0) continue;
      if (snap_to[tv] >= 0) tv = snap_to[tv];
      if (!t.vertex_on_boundary[tv] || links.prev[tv] < 0 || links.next[tv] < 0) continue;
      const Point e = t.vertices[tv];
      // The window and the clearance in units of the size at the end (graded: the field's;
      // the grid's cells are h_max, at least every local size, so its 3 x 3 search holds).
      const double h_end = field ? field->at(e) : h;
      const Point tangent = t.vertices[links.next[tv]] - t.vertices[links.prev[tv]];
      const double tl = norm(tangent);
      if (!(tl > 0)) continue;
      const Point normal{-tangent.y / tl, tangent.x / tl};
      const std::size_t m = nodes.size();
      auto at = [&](std::size_t j) { return end == 0 ? nodes[j] : nodes[m - 1 - j]; };
      const Point first = out.node[at(1)] - e;
      // Every separator that leaves the boundary inward, however shallow: one left along
      // the coast makes the part between them a needle (skerry coast at h = 45, k 64: a
      // first chord at 3 degrees to a 90 m segment, SJ 0.058; turning was refused under
      // 14.5 degrees before).
      if (!(dot(first, normal) > 0)) continue;
      // Clear of every node but this curve's own samples and its end.
      const auto c64 = static_cast<std::int64_t>(c);
      std::vector<std::pair<std::int64_t, Point>> moved;
      double s = 0.0;
      bool clear = true;
      for (std::size_t j = 1; j + 1 < m && clear; ++j) {
        s += distance(out.node[at(j - 1)], out.node[at(j)]);
        if (s >= 3 * h_end) break;
        const double w = std::clamp((3 * h_end - s) / (2 * h_end), 0.0, 1.0);
        const Point target = e + s * normal;
        const Point p = (1 - w) * out.node[at(j)] + w * target;
        clear = grid.all_near(p, [&](std::int64_t id) {
          if (node_curve[id] == c64 && out.node_tag[id] == 0) return true;
          return id == at(0) || !(distance(out.node[id], p) < 0.5 * h_end);
        });
        moved.emplace_back(at(j), p);
      }
      if (!clear || moved.empty()) continue;
      // The turned samples must keep every island on the side it was: no boundary node in
      // the polygon between the new chain and the old one (a 300 m island at h = 2 km is
      // clear of every moved sample by h/2 and can still change sides).
      std::vector<Point> swept{e};
      for (const auto& [id, p] : moved) swept.push_back(p);
      swept.push_back(out.node[at(moved.size() + 1)]);
      for (std::size_t j = moved.size(); j >= 1; --j) swept.push_back(out.node[at(j)]);
      if (boundary_nodes.holds_node(swept, at(0))) continue;
      for (const auto& [id, p] : moved) out.node[id] = p;
      if (!moved.empty()) ++out.orthogonalised_ends, turned[c] = 1;
    }
  }
  return turned;
}

std::int64_t repair_crossing_chords(const Tessellation& t, const SeparatorCurves& curves,
                                    const std::vector<std::int64_t>& snap_to,
                                    const BoundaryLinks& links,
                                    std::vector<std::int64_t>& vertex_node,
                                    std::vector<std::uint8_t> curve_orthogonalised, Subregions& out,
                                    std::vector<std::vector<std::int64_t>>& curve_nodes) {
  const std::vector<Chord> boundary = boundary_chords(t, links, vertex_node);
  std::vector<CurveParams> params(curve_nodes.size());
  std::vector<std::uint8_t> changed(curve_nodes.size(), 0);
  bool renumber = false;
  std::vector<std::vector<std::uint8_t>> flagged;
  std::vector<Polyline> lines;
  lines.reserve(curve_nodes.size());
  for (std::size_t c = 0; c < curve_nodes.size(); ++c)
    lines.push_back(curve_polyline(t, curves.curve_vertices[c], snap_to));
  // The boundary nodes (they do not move here), for the shortcut test.
  const BoundaryNodeIndex boundary_nodes(out);
  // A curve's samples' arc lengths: its own once it was refined, else their projections
  // onto its polyline.
  auto arc_lengths = [&](std::size_t c) {
    if (!params[c].s.empty()) return params[c].s;
    std::vector<double> s;
    std::size_t from = 1;
    const auto& nodes = curve_nodes[c];
    for (std::size_t j = 0; j < nodes.size(); ++j)
      s.push_back(j == 0                  ? 0.0
                  : j + 1 == nodes.size() ? lines[c].along.back()
                                          : arc_length_of(lines[c], out.node[nodes[j]], from));
    return s;
  };
  for (int round = 0; round < 12; ++round) {
    bool any = flag_crossing_chords(boundary, curve_nodes, out.node, flagged);
    std::vector<std::vector<double>> s(curve_nodes.size());
    for (std::size_t c = 0; c < curve_nodes.size(); ++c)
      if (!curve_orthogonalised[c]) s[c] = arc_lengths(c);
    // (Turned ends are off their polyline: they go back onto it when flagged, and are
    // tested from then on.)
    for (std::size_t c = 0; c < curve_nodes.size(); ++c)
      if (curve_orthogonalised[c]) s[c].assign(curve_nodes[c].size(), 0.0);
    any = flag_shortcuts(lines, s, curve_nodes, out.node, boundary_nodes, flagged) || any;
    if (!any) break;
    for (std::size_t c = 0; c < curve_nodes.size(); ++c) {
      if (flagged[c].empty()) continue;
      changed[c] = 1;
      auto& nodes = curve_nodes[c];
      const Polyline& line = lines[c];
      const double length = line.along.back();
      const auto n = static_cast<double>(nodes.size() - 1);
      if (curve_orthogonalised[c]) {
        // Back on the polyline, at the same arc lengths (the same node ids).
        curve_orthogonalised[c] = 0;
        for (std::size_t j = 1; j + 1 < nodes.size(); ++j)
          out.node[nodes[j]] = point_along(line, length * static_cast<double>(j) / n);
        continue;
      }
      auto& cp = params[c];
      if (cp.s.empty()) {
        // Uniform samples keep their exact arc lengths; others (graded) their projections.
        bool uniform = true;
        for (std::size_t j = 1; j + 1 < nodes.size() && uniform; ++j) {
          const Point u = point_along(line, length * static_cast<double>(j) / n);
          uniform = u.x == out.node[nodes[j]].x && u.y == out.node[nodes[j]].y;
        }
        cp.s = uniform ? std::vector<double>() : arc_lengths(c);
        if (uniform)
          for (std::size_t j = 0; j < nodes.size(); ++j)
            cp.s.push_back(j + 1 == nodes.size() ? length : length * static_cast<double>(j) / n);
        cp.level.assign(nodes.size() / 2, 0);
      }
      refine_params(cp, flagged[c], line.along);
      std::vector<std::int64_t> fresh{nodes.front()};
      for (std::size_t j = 1; j + 1 < cp.s.size(); ++j)
        fresh.push_back(add_node(out, point_along(line, cp.s[j]), 0, true));
      fresh.push_back(nodes.back());
      nodes = std::move(fresh);
      renumber = true;
    }
  }
  if (renumber) drop_unused_nodes(out, vertex_node, curve_nodes);
  return std::count(changed.begin(), changed.end(), 1);
}

}  // namespace paraquad::subregions_detail

namespace paraquad::subregions_detail {

namespace {

/// The unsigned angle between directions u and v, in [0, pi].
double angle_between(Point u, Point v) {
  return std::atan2(std::abs(u.x * v.y - u.y * v.x), dot(u, v));
}

}  // namespace

std::int64_t snap_needle_ends(const Tessellation& t, const SeparatorCurves& curves,
                              const BoundaryLinks& links, std::vector<std::int64_t>& snap_to,
                              std::vector<std::int64_t>& vertex_node,
                              std::vector<std::vector<std::int64_t>>& curve_nodes,
                              const std::vector<std::int64_t>& ends_left_off, Subregions& out) {
  constexpr double kDegree = 3.14159265358979323846 / 180.0;
  constexpr double kNeedle = 15.0 * kDegree;
  // An end off the input may take a sharper angle than a needle's to get onto it: a corner
  // of 10 degrees is one its part's mesher closes (sweep seeds 956, 1363, 1437 at -k 64:
  // ends 54, 25 and 6 m off the input whose neighbours meet the curve at 10.6 to 13.9
  // degrees).
  constexpr double kOffInputFloor = 10.0 * kDegree;
  std::vector<std::uint8_t> left_off(out.node.size(), 0);
  for (const auto id : ends_left_off) left_off[id] = 1;
  // Curve ends per node (a snap target must hold none).
  std::vector<std::int32_t> ends_at(out.node.size(), 0);
  for (const auto& nodes : curve_nodes)
    if (nodes.size() >= 2 && nodes.front() != nodes.back())
      ++ends_at[nodes.front()], ++ends_at[nodes.back()];
  // Every chord (boundary and curve) once, for the crossing tests of the new chords; chords
  // through a removed end are skipped, the new chords are tested one against the other.
  std::vector<Chord> chords = boundary_chords(t, links, vertex_node);
  for (std::size_t c = 0; c < curve_nodes.size(); ++c)
    for (std::size_t j = 0; j + 1 < curve_nodes[c].size(); ++j)
      if (curve_nodes[c][j] != curve_nodes[c][j + 1])
        chords.push_back({curve_nodes[c][j], curve_nodes[c][j + 1], static_cast<std::int64_t>(c),
                          static_cast<std::int64_t>(j)});
  std::vector<std::pair<BBox, std::size_t>> values;
  values.reserve(chords.size());
  for (std::size_t i = 0; i < chords.size(); ++i) {
    const Point p = out.node[chords[i].a], q = out.node[chords[i].b];
    values.emplace_back(BBox(BPoint(std::min(p.x, q.x), std::min(p.y, q.y)),
                             BPoint(std::max(p.x, q.x), std::max(p.y, q.y))),
                        i);
  }
  const bgi::rtree<std::pair<BBox, std::size_t>, bgi::rstar<16>> chord_tree(values);
  std::vector<std::pair<BPoint, std::size_t>> node_values;
  node_values.reserve(out.node.size());
  for (std::size_t id = 0; id < out.node.size(); ++id)
    node_values.emplace_back(BPoint(out.node[id].x, out.node[id].y), id);
  const bgi::rtree<std::pair<BPoint, std::size_t>, bgi::rstar<16>> node_tree(node_values);
  std::vector<std::uint8_t> removed(out.node.size(), 0);
  std::vector<Chord> added;
  auto box_of = [&](std::int64_t a, std::int64_t b) {
    const Point p = out.node[a], q = out.node[b];
    return BBox(BPoint(std::min(p.x, q.x), std::min(p.y, q.y)),
                BPoint(std::max(p.x, q.x), std::max(p.y, q.y)));
  };
  auto crosses_any = [&](const Chord& g) {
    std::vector<std::pair<BBox, std::size_t>> hits;
    chord_tree.query(bgi::intersects(box_of(g.a, g.b)), std::back_inserter(hits));
    for (const auto& [box, i] : hits) {
      const Chord& o = chords[i];
      if (removed[o.a] || removed[o.b]) continue;
      if (chords_cross(out.node, g, o)) return true;
    }
    for (const Chord& o : added)
      if (chords_cross(out.node, g, o)) return true;
    return false;
  };
  std::int64_t snapped = 0;
  for (std::size_t c = 0; c < curve_nodes.size(); ++c) {
    auto& nodes = curve_nodes[c];
    if (nodes.size() < 2 || nodes.front() == nodes.back()) continue;
    for (int end = 0; end < 2; ++end) {
      const auto tv = end == 0 ? curves.curve_vertices[c].front() : curves.curve_vertices[c].back();
      // Only an unsnapped crossing: a region vertex or a snapped end is where it should be.
      if (!t.vertex_on_boundary[tv] || snap_to[tv] >= 0 || links.vertex_region_point[tv] >= 0)
        continue;
      const std::size_t m = nodes.size();
      const auto e = end == 0 ? nodes[0] : nodes[m - 1];
      const auto s1 = end == 0 ? nodes[1] : nodes[m - 2];
      const auto other_end = end == 0 ? nodes[m - 1] : nodes[0];
      if (vertex_node[tv] != e || ends_at[e] != 1) continue;
      const auto pv = next_node_vertex(links.prev, vertex_node, tv);
      const auto nv = next_node_vertex(links.next, vertex_node, tv);
      if (pv < 0 || nv < 0) continue;
      const Point pe = out.node[e], ps = out.node[s1];
      const double before = std::min(angle_between(ps - pe, out.node[vertex_node[pv]] - pe),
                                     angle_between(ps - pe, out.node[vertex_node[nv]] - pe));
      const bool needle = before < kNeedle;
      if (!needle && !left_off[e]) continue;
      // A needle's end moves where the smallest angle grows; an end left off the input
      // moves where it does not fall below kOffInputFloor (or the angle it had).
      const double floor_angle = needle ? before : std::min(before, kOffInputFloor);
      std::int64_t best = -1;
      double best_after = 0.0;
      for (const auto w : {pv, nv}) {
        if (links.vertex_region_point[w] < 0 || !curves.sep_at[w].empty()) continue;
        const auto wn = vertex_node[w];
        if (ends_at[wn] != 0 || wn == other_end || removed[wn]) continue;
        const auto beyond = next_node_vertex(w == pv ? links.prev : links.next, vertex_node, w);
        const auto across = w == pv ? nv : pv;
        if (beyond < 0) continue;
        const Point pw = out.node[wn];
        const double after = std::min(angle_between(ps - pw, out.node[vertex_node[beyond]] - pw),
                                      angle_between(ps - pw, out.node[vertex_node[across]] - pw));
        if (needle ? !(after > floor_angle) : !(after >= floor_angle)) continue;
        if (best >= 0 && !(after > best_after)) continue;
        // The new curve chord and the boundary chord that replaces the two at e cross
        // nothing, and no node lies in the triangle (e, w, s1) that changes part.
        removed[e] = 1;
        const bool crossing = crosses_any({wn, s1, static_cast<std::int64_t>(c), 0}) ||
                              crosses_any({vertex_node[pv], vertex_node[nv], -1, 0});
        removed[e] = 0;
        if (crossing) continue;
        const K::Triangle_2 triangle(K::Point_2(pe.x, pe.y), K::Point_2(pw.x, pw.y),
                                     K::Point_2(ps.x, ps.y));
        bool empty = true;
        if (!triangle.is_degenerate()) {
          std::vector<std::pair<BPoint, std::size_t>> inside;
          node_tree.query(bgi::intersects(BBox(
                              BPoint(std::min({pe.x, pw.x, ps.x}), std::min({pe.y, pw.y, ps.y})),
                              BPoint(std::max({pe.x, pw.x, ps.x}), std::max({pe.y, pw.y, ps.y})))),
                          std::back_inserter(inside));
          for (const auto& [bp, id] : inside) {
            const auto i = static_cast<std::int64_t>(id);
            if (i == e || i == wn || i == s1 || removed[i]) continue;
            if (triangle.bounded_side(K::Point_2(out.node[i].x, out.node[i].y)) !=
                CGAL::ON_UNBOUNDED_SIDE)
              empty = false;
          }
        }
        if (!empty) continue;
        best = w, best_after = after;
      }
      if (best < 0) continue;
      const auto wn = vertex_node[best];
      removed[e] = 1;
      added.push_back({wn, s1, static_cast<std::int64_t>(c), 0});
      added.push_back({vertex_node[pv], vertex_node[nv], -1, 0});
      if (left_off[e]) --out.ends_off_input;
      snap_to[tv] = best;
      vertex_node[tv] = wn;
      (end == 0 ? nodes[0] : nodes[m - 1]) = wn;
      out.node_on_separator[wn] = 1;
      ends_at[wn] = 1;
      ends_at[e] = 0;
      ++out.snapped_endpoints;
      ++snapped;
    }
  }
  if (snapped > 0) drop_unused_nodes(out, vertex_node, curve_nodes);
  return snapped;
}

}  // namespace paraquad::subregions_detail
