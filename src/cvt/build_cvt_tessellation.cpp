// paraquad — the output Tessellation from the clipped Voronoi cells.
//
// Loop vertices get global ids from their canonical keys (so neighbouring cells share
// them); tiny Voronoi edges are collapsed (CvtOptions::collapse_tolerance); every loop of
// positive area becomes a cell, each hole loop joins the outer loop that contains it.
#include "cvt/build_cvt_tessellation.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>
#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <map>
#include <numeric>

namespace paraquad::cvt_detail {
namespace {

double ring_area(const std::vector<Point>& v, const std::vector<std::int64_t>& ids) {
  double a = 0.0;
  const Point o = v[ids[0]];
  for (std::size_t k = 0; k < ids.size(); ++k)
    a += cross(v[ids[k]] - o, v[ids[(k + 1) % ids.size()]] - o);
  return 0.5 * a;
}

bool point_in_ring(Point p, const std::vector<Point>& v, const std::vector<std::int64_t>& ids) {
  bool in = false;
  for (std::size_t k = 0, l = ids.size() - 1; k < ids.size(); l = k++) {
    const Point a = v[ids[k]], b = v[ids[l]];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) in = !in;
  }
  return in;
}

std::int64_t find(std::vector<std::int64_t>& parent, std::int64_t x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

double orientation(Point a, Point b, Point c) { return cross(b - a, c - a); }

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

/// True when segment (c, d) meets the convex hull of the four points (the region an edge
/// sweeps when its ends move a → na, b → nb): the union of the triangles of every three of
/// them, a collinear three tested as its segments. Exact predicates.
bool meets_hull(Point c, Point d, const std::array<Point, 4>& q) {
  auto P = [](Point p) { return Kernel::Point_2(p.x, p.y); };
  const Kernel::Segment_2 s(P(c), P(d));
  for (int skip = 0; skip < 4; ++skip) {
    std::array<Kernel::Point_2, 3> t;
    for (int i = 0, n = 0; i < 4; ++i)
      if (i != skip) t[n++] = P(q[i]);
    if (CGAL::collinear(t[0], t[1], t[2])) {
      for (int i = 0; i < 3; ++i)
        if (t[i] != t[(i + 1) % 3] &&
            CGAL::do_intersect(s, Kernel::Segment_2(t[i], t[(i + 1) % 3])))
          return true;
      if (t[0] == t[1] && t[1] == t[2] && s.has_on(t[0])) return true;
    } else if (CGAL::do_intersect(s, Kernel::Triangle_2(t[0], t[1], t[2]))) {
      return true;
    }
  }
  return false;
}

/// A collapse moves the merged vertices to their mean, and with them every loop edge at
/// them: a long Voronoi edge whose end moves by δ sweeps a band up to δ wide, which can
/// carry it across an islet the cell was clipped around (cvt_collapse_moves_an_edge_across_
/// an_island: the Gulf at 256 cells, an edge moved ~650 m through a 500 m island). Every
/// collapse that makes an edge sweep over a boundary segment (the segment meets the hull
/// of the edge's old and new ends) is undone: its vertices stay apart. A segment through
/// the edge's fixed end (a crossing or a region vertex) is allowed when the moving end stays
/// strictly on its side. Undoing a collapse only shrinks the sweeps of the others (a
/// sweep's hull with one end kept in place lies inside the hull with both moved), so one
/// pass suffices.
void keep_collapses_off_the_boundary(const RegionClipper& clipper,
                                     const std::vector<std::vector<std::int64_t>>& loop_ids,
                                     const std::vector<VertexKey>& key_of,
                                     const std::vector<Point>& position,
                                     std::vector<std::int64_t>& parent) {
  const auto nv = static_cast<std::int64_t>(position.size());
  std::vector<std::int64_t> root(nv), size(nv, 0);
  std::vector<Point> mean(nv, Point{0, 0});
  for (std::int64_t v = 0; v < nv; ++v) {
    root[v] = find(parent, v);
    ++size[root[v]];
    mean[root[v]] = mean[root[v]] + position[v];
  }
  for (std::int64_t v = 0; v < nv; ++v)
    if (size[v] > 0) mean[v] = (1.0 / static_cast<double>(size[v])) * mean[v];
  const Region& region = clipper.region();
  // A fixed end lies on s: by its key, or within rounding (a Voronoi edge meeting the
  // boundary exactly at a region vertex gives a crossing on the segment before it).
  auto attached = [&](std::int64_t v, std::int64_t s) {
    const VertexKey& k = key_of[v];
    if (k.kind == VertexKey::voronoi) return false;
    if (k.kind == VertexKey::crossing && k.a == s) return true;
    if (k.kind == VertexKey::region_vertex &&
        (k.a == s || region.next_in_ring(clipper.ring_of(s), s) == k.a))
      return true;
    const Point c = region.points[s], d = region.points[region.next_in_ring(clipper.ring_of(s), s)];
    return CGAL::collinear(Kernel::Point_2(c.x, c.y), Kernel::Point_2(d.x, d.y),
                           Kernel::Point_2(position[v].x, position[v].y)) &&
           std::min(c.x, d.x) <= position[v].x && position[v].x <= std::max(c.x, d.x) &&
           std::min(c.y, d.y) <= position[v].y && position[v].y <= std::max(c.y, d.y);
  };
  std::vector<std::uint8_t> undo(nv, 0);
  std::vector<std::int64_t> near;
  for (const auto& ids : loop_ids)
    for (std::size_t k = 0; k < ids.size(); ++k) {
      const std::int64_t a = ids[k], b = ids[(k + 1) % ids.size()];
      const std::int64_t ra = root[a], rb = root[b];
      if (size[ra] < 2 && size[rb] < 2) continue;
      if ((size[ra] < 2 || undo[ra]) && (size[rb] < 2 || undo[rb])) continue;
      const Point pa = position[a], pb = position[b];
      const Point na = size[ra] > 1 ? mean[ra] : pa, nb = size[rb] > 1 ? mean[rb] : pb;
      const double delta = std::max(distance(pa, na), distance(pb, nb));
      if (delta == 0.0) continue;
      Box box;
      box.add(pa);
      box.add(pb);
      clipper.segments_near({box.xmin - delta, box.ymin - delta, box.xmax + delta, box.ymax + delta},
                            near);
      bool clear = true;
      for (const std::int64_t s : near) {
        const Point c = region.points[s], d = region.points[region.next_in_ring(clipper.ring_of(s), s)];
        if (attached(a, s) || attached(b, s)) {
          // The edge turns about its end on s: the moving end must stay on its side of s.
          const bool a_fixed = attached(a, s);
          const Point from = a_fixed ? pb : pa, to = a_fixed ? nb : na;
          const double o0 = orientation(c, d, from), o1 = orientation(c, d, to);
          if (!((o0 > 0 && o1 > 0) || (o0 < 0 && o1 < 0))) clear = false;
        } else if (meets_hull(c, d, {pa, pb, na, nb})) {
          clear = false;
        }
        if (!clear) break;
      }
      if (!clear) {
        if (size[ra] > 1) undo[ra] = 1;
        if (size[rb] > 1) undo[rb] = 1;
      }
    }
  for (std::int64_t v = 0; v < nv; ++v)
    if (undo[root[v]]) parent[v] = v;
}

}  // namespace

Tessellation build_cvt_tessellation(const RegionClipper& clipper, const std::vector<Point>& sites,
                                    const Point origin, double scale, const Region& original,
                                    double collapse_tolerance, const Context& ctx) {
  // More threads than cores would only oversubscribe (and make TBB warn).
  tbb::task_arena arena(std::clamp(ctx.threads, 1, tbb::info::default_concurrency()));
  const VoronoiDiagram d =
      arena.execute([&] { return voronoi_diagram(sites, clipper.bounds()); });
  const std::int64_t n = d.n_sites;
  std::vector<ClippedCell> cells(n);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, n, 64), [&](const auto& range) {
      for (std::int64_t i = range.begin(); i != range.end(); ++i)
        cells[i] = clip_cell(clipper, d, i);
    });
  });

  // Global vertex ids in order of first appearance (site by site): deterministic.
  std::map<VertexKey, std::int64_t> id_of;
  std::vector<Point> position;  // normalised
  std::vector<VertexKey> key_of;
  std::vector<std::vector<std::int64_t>> loop_ids;  // per loop
  std::vector<std::int64_t> loop_site;
  for (std::int64_t i = 0; i < n; ++i) {
    const ClippedCell& c = cells[i];
    for (std::int64_t l = 0; l < c.n_loops(); ++l) {
      std::vector<std::int64_t> ids;
      for (std::int64_t v = c.loop_start[l]; v < c.loop_start[l + 1]; ++v) {
        auto [it, fresh] =
            id_of.emplace(c.vertices[v].key, static_cast<std::int64_t>(position.size()));
        if (fresh) {
          position.push_back(c.vertices[v].p);
          key_of.push_back(c.vertices[v].key);
        }
        ids.push_back(it->second);
      }
      loop_ids.push_back(std::move(ids));
      loop_site.push_back(i);
    }
  }

  // Collapse short Voronoi–Voronoi edges (union–find; the merged point is the mean).
  const std::int64_t nv = static_cast<std::int64_t>(position.size());
  std::vector<std::int64_t> parent(nv);
  std::iota(parent.begin(), parent.end(), 0);
  if (collapse_tolerance > 0)
    for (const auto& ids : loop_ids)
      for (std::size_t k = 0; k < ids.size(); ++k) {
        const std::int64_t a = ids[k], b = ids[(k + 1) % ids.size()];
        if (key_of[a].kind == VertexKey::voronoi && key_of[b].kind == VertexKey::voronoi &&
            distance(position[a], position[b]) < collapse_tolerance) {
          const std::int64_t ra = find(parent, a), rb = find(parent, b);
          if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
        }
      }
  if (collapse_tolerance > 0) keep_collapses_off_the_boundary(clipper, loop_ids, key_of, position, parent);
  // Renumber the surviving vertices compactly, in order.
  std::vector<std::int64_t> new_id(nv, -1), count(nv, 0);
  std::vector<Point> sum(nv, Point{0, 0});
  Tessellation t;
  for (std::int64_t v = 0; v < nv; ++v) {
    const std::int64_t r = find(parent, v);
    sum[r] = sum[r] + position[v];
    ++count[r];
  }
  for (std::int64_t v = 0; v < nv; ++v) {
    if (parent[v] != v) continue;
    new_id[v] = t.n_vertices();
    const VertexKey& k = key_of[v];
    // Region vertices keep the input's coordinates bitwise.
    if (k.kind == VertexKey::region_vertex)
      t.vertices.push_back(original.points[k.a]);
    else {
      const Point p = (1.0 / static_cast<double>(count[v])) * sum[v];
      t.vertices.push_back({origin.x + scale * p.x, origin.y + scale * p.y});
    }
    t.vertex_on_boundary.push_back(k.kind == VertexKey::voronoi ? 0 : 1);
  }
  for (auto& ids : loop_ids) {
    std::vector<std::int64_t> out;
    for (const std::int64_t v : ids) {
      const std::int64_t w = new_id[find(parent, v)];
      if (out.empty() || out.back() != w) out.push_back(w);
    }
    while (out.size() > 1 && out.back() == out.front()) out.pop_back();
    ids = out.size() >= 3 ? std::move(out) : std::vector<std::int64_t>{};
  }

  // Cells: positive loops, each with the holes inside it.
  t.sites.resize(n);
  for (std::int64_t i = 0; i < n; ++i)
    t.sites[i] = {origin.x + scale * sites[i].x, origin.y + scale * sites[i].y};
  t.cell_ring_start.push_back(0);
  t.ring_start.push_back(0);
  std::size_t l0 = 0;
  while (l0 < loop_ids.size()) {
    std::size_t l1 = l0;
    while (l1 < loop_ids.size() && loop_site[l1] == loop_site[l0]) ++l1;
    std::vector<std::size_t> outer, holes;
    std::vector<double> area(l1 - l0, 0.0);
    for (std::size_t l = l0; l < l1; ++l) {
      if (loop_ids[l].empty()) continue;
      area[l - l0] = ring_area(t.vertices, loop_ids[l]);
      (area[l - l0] > 0 ? outer : holes).push_back(l);
    }
    std::vector<std::vector<std::size_t>> holes_of(outer.size());
    for (const std::size_t h : holes) {
      std::size_t best = 0;
      if (outer.size() > 1) {
        // A hole's vertex is not on its outer loop: test it (away from shared vertices).
        const Point p = t.vertices[loop_ids[h][0]];
        for (std::size_t o = 0; o < outer.size(); ++o)
          if (point_in_ring(p, t.vertices, loop_ids[outer[o]])) best = o;
      }
      if (!outer.empty()) holes_of[best].push_back(h);
    }
    for (std::size_t o = 0; o < outer.size(); ++o) {
      double a = area[outer[o] - l0];
      auto add_ring = [&](std::size_t l) {
        t.ring_vertex.insert(t.ring_vertex.end(), loop_ids[l].begin(), loop_ids[l].end());
        t.ring_start.push_back(static_cast<std::int64_t>(t.ring_vertex.size()));
      };
      add_ring(outer[o]);
      for (const std::size_t h : holes_of[o]) {
        add_ring(h);
        a += area[h - l0];
      }
      t.cell_site.push_back(loop_site[l0]);
      t.cell_area.push_back(a);
      t.cell_ring_start.push_back(static_cast<std::int64_t>(t.ring_start.size()) - 1);
    }
    l0 = l1;
  }
  build_tessellation_edges(t);
  return t;
}

}  // namespace paraquad::cvt_detail
