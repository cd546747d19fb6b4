// Subregion passes: separator curves, boundary links and nodes (pipeline/subregions_detail.hpp).
#include <algorithm>
#include <map>
#include <utility>

#include "pipeline/subregions_detail.hpp"

namespace paraquad::subregions_detail {

SeparatorCurves separator_curves(const Tessellation& t, const Partition& partition) {
  const std::int64_t nv = t.n_vertices();
  SeparatorCurves out;
  auto part_of_cell = [&](std::int64_t c) { return c < 0 ? -1 : partition.part[c]; };
  auto is_separator = [&](std::int64_t e) {
    const auto a = t.edge_cells[e][0], b = t.edge_cells[e][1];
    return a >= 0 && b >= 0 && part_of_cell(a) != part_of_cell(b);
  };
  auto& sep_at = out.sep_at;
  sep_at.resize(nv);
  for (std::int64_t e = 0; e < t.n_edges(); ++e)
    if (is_separator(e)) {
      sep_at[t.edge_vertices[e][0]].push_back(e);
      sep_at[t.edge_vertices[e][1]].push_back(e);
    }
  auto pair_of = [&](std::int64_t e) {
    const auto a = part_of_cell(t.edge_cells[e][0]), b = part_of_cell(t.edge_cells[e][1]);
    return std::pair{std::min(a, b), std::max(a, b)};
  };
  auto& is_break = out.is_break;
  is_break.assign(nv, 0);
  for (std::int64_t v = 0; v < nv; ++v)
    is_break[v] = t.vertex_on_boundary[v] || (!sep_at[v].empty() && sep_at[v].size() != 2) ||
                  (sep_at[v].size() == 2 && pair_of(sep_at[v][0]) != pair_of(sep_at[v][1]));

  out.edge_curve.assign(t.n_edges(), -1);
  auto walk = [&](std::int64_t start, std::int64_t e0) {
    std::vector<std::int64_t> vs{start};
    const auto c = static_cast<std::int64_t>(out.curve_vertices.size());
    std::int64_t v = start, e = e0;
    for (;;) {
      out.edge_curve[e] = c;
      const auto w = t.edge_vertices[e][0] == v ? t.edge_vertices[e][1] : t.edge_vertices[e][0];
      vs.push_back(w);
      v = w;
      if (is_break[v] || v == start) break;
      e = sep_at[v][0] == e ? sep_at[v][1] : sep_at[v][0];
      if (out.edge_curve[e] >= 0) break;
    }
    out.curve_vertices.push_back(std::move(vs));
  };
  for (std::int64_t v = 0; v < nv; ++v)
    if (is_break[v])
      for (const auto e : sep_at[v])
        if (out.edge_curve[e] < 0) walk(v, e);
  for (std::int64_t v = 0; v < nv; ++v)
    for (const auto e : sep_at[v])
      if (out.edge_curve[e] < 0) {
        is_break[v] = 1;  // a closed curve starts (and ends) at its smallest vertex
        walk(v, e);
      }
  return out;
}

std::vector<std::uint8_t> curves_between_coastal_parts(const Tessellation& t,
                                                       const Partition& partition,
                                                       const SeparatorCurves& curves) {
  std::vector<std::uint8_t> coastal(static_cast<std::size_t>(partition.k), 0);
  for (std::int64_t e = 0; e < t.n_edges(); ++e) {
    const auto a = t.edge_cells[e][0], b = t.edge_cells[e][1];
    if ((a < 0) != (b < 0)) coastal[partition.part[a < 0 ? b : a]] = 1;
  }
  std::vector<std::uint8_t> out(curves.curve_vertices.size(), 1);
  for (std::int64_t e = 0; e < t.n_edges(); ++e) {
    const auto c = curves.edge_curve[e];
    if (c < 0) continue;
    for (const auto cell : t.edge_cells[e])
      if (!coastal[partition.part[cell]]) out[c] = 0;
  }
  return out;
}

BoundaryLinks boundary_links(const Region& region, const Tessellation& t) {
  const std::int64_t nv = t.n_vertices();
  BoundaryLinks out;
  // Matched by coordinates: the CVT keeps region vertices bitwise.
  std::map<std::pair<double, double>, std::int64_t> region_point;
  for (std::int64_t i = 0; i < region.n_points(); ++i)
    region_point.emplace(std::pair{region.points[i].x, region.points[i].y}, i);
  out.vertex_region_point.assign(nv, -1);
  for (std::int64_t v = 0; v < nv; ++v)
    if (t.vertex_on_boundary[v]) {
      auto it = region_point.find({t.vertices[v].x, t.vertices[v].y});
      if (it != region_point.end()) out.vertex_region_point[v] = it->second;
    }
  out.prev.assign(nv, -1);
  out.next.assign(nv, -1);
  for (std::int64_t e = 0; e < t.n_edges(); ++e) {
    const auto a = t.edge_vertices[e][0], b = t.edge_vertices[e][1];
    if (t.edge_cells[e][0] >= 0 && t.edge_cells[e][1] < 0) out.next[a] = b, out.prev[b] = a;
    if (t.edge_cells[e][1] >= 0 && t.edge_cells[e][0] < 0) out.next[b] = a, out.prev[a] = b;
  }
  return out;
}

std::int64_t add_node(Subregions& out, Point p, std::int32_t tag, bool on_separator) {
  out.node.push_back(p);
  out.node_tag.push_back(tag);
  out.node_on_separator.push_back(on_separator ? 1 : 0);
  return static_cast<std::int64_t>(out.node.size()) - 1;
}

std::vector<std::int64_t> place_nodes(const Tessellation& t, const Region& region,
                                      const SeparatorCurves& curves, const BoundaryLinks& links,
                                      const std::vector<std::int64_t>& snap_to, Subregions& out) {
  const std::int64_t nv = t.n_vertices();
  const auto& sep_at = curves.sep_at;
  // A boundary vertex's tag: that of the region segment leaving it, and for a vertex inside
  // a region segment (a separator's end) that of the segment it lies on, found at the
  // segment's first point, back along the boundary. (It was 1 there: the stretch from a
  // separator's end to the next region point lost its tag, an --open-marker side cut in two.)
  auto vertex_tag = [&](std::int64_t v) -> std::int32_t {
    if (!t.vertex_on_boundary[v]) return 0;
    std::int64_t u = v;
    for (std::int64_t guard = 0; u >= 0 && links.vertex_region_point[u] < 0 && guard < nv; ++guard)
      u = links.prev[u];
    const auto rp = u >= 0 ? links.vertex_region_point[u] : -1;
    return rp >= 0 ? std::max(1, region.segment_tag[rp]) : 1;
  };
  auto dropped = [&](std::int64_t v) {
    return t.vertex_on_boundary[v] && links.vertex_region_point[v] < 0 && sep_at[v].empty();
  };
  std::vector<std::int64_t> vertex_node(nv, -1);
  for (std::int64_t v = 0; v < nv; ++v) {
    if (snap_to[v] >= 0 || dropped(v)) continue;
    if (t.vertex_on_boundary[v] || curves.is_break[v])
      vertex_node[v] = add_node(out, t.vertices[v], vertex_tag(v), !sep_at[v].empty());
  }
  for (std::int64_t v = 0; v < nv; ++v)
    if (snap_to[v] >= 0) {
      vertex_node[v] = vertex_node[snap_to[v]];
      out.node_on_separator[vertex_node[v]] = 1;
    }
  return vertex_node;
}

}  // namespace paraquad::subregions_detail
