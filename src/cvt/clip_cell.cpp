// paraquad — one Voronoi cell clipped to the region.
//
// The cell is convex: the intersection of the half-planes f_k(y) = (x_j − x_i)·(y − m_ij) ≤ 0
// over its Delaunay neighbours j. Every boundary segment near the cell is clipped to it
// (Cyrus–Beck); the pieces chain along their rings into paths that enter and leave the cell
// (or into whole rings inside it); each path, from where it leaves, is joined to the next
// entry counter-clockwise along the cell's boundary (the region lies to the left of its
// boundary, so that stretch of the cell's boundary is inside the region). f_k is evaluated
// from the two sites only, so cell j computes exactly −f_k and the same crossing points.
#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "cvt/clipped_voronoi.hpp"

namespace paraquad::cvt_detail {
namespace {

struct Plane {
  Point normal;  // x_j − x_i
  Point mid;     // (x_i + x_j) / 2
  std::int64_t j;
  double eval(Point y) const { return dot(normal, y - mid); }
};

struct Piece {
  std::int64_t segment;
  double t0, t1;
  int enter_plane, exit_plane;  // -1: the piece starts (ends) at the segment's end point
};

// A point on the cell's boundary: the plane (edge) it lies on and where along it.
struct PerimeterPosition {
  int plane;
  double along;
  friend bool operator<(const PerimeterPosition& a, const PerimeterPosition& b) {
    return a.plane != b.plane ? a.plane < b.plane : a.along < b.along;
  }
};

struct Chain {
  std::vector<LoopVertex> vertices;
  PerimeterPosition entry, exit;
};

Point at(Point a, Point b, double t) {
  if (t == 0.0) return a;
  if (t == 1.0) return b;
  return {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
}

void push_unique(std::vector<LoopVertex>& out, const LoopVertex& v) {
  if (out.empty() || !(out.back().key == v.key)) out.push_back(v);
}

}  // namespace

ClippedCell clip_cell(const RegionClipper& clipper, const VoronoiDiagram& d, std::int64_t i) {
  ClippedCell out;
  const std::int64_t c0 = d.cell_start[i];
  const int m = static_cast<int>(d.cell_start[i + 1] - c0);
  if (m == 0) return out;
  const Region& region = clipper.region();
  const Point xi = d.all_sites[i];

  std::vector<Plane> planes(m);
  std::vector<Point> corner(m);
  Box box;
  for (int k = 0; k < m; ++k) {
    const std::int64_t j = d.cell_neighbor[c0 + k];
    const Point xj = d.all_sites[j];
    planes[k] = {xj - xi, 0.5 * (xi + xj), j};
    corner[k] = d.face_center[d.cell_face[c0 + k]];
    box.add(corner[k]);
  }
  auto corner_vertex = [&](int k) {
    return LoopVertex{corner[k], {VertexKey::voronoi, d.cell_face[c0 + k], 0, 0}};
  };
  auto whole_cell = [&] {
    for (int k = 0; k < m; ++k) out.vertices.push_back(corner_vertex(k));
    out.loop_start.push_back(static_cast<std::int64_t>(out.vertices.size()));
  };

  // Segments near the cell (the box padded so that a boundary vertex lying on the cell's
  // edge is found whatever the rounding of the circumcentres).
  const double pad =
      1e-9 * (1.0 + box.width() + box.height() + std::fabs(box.xmin) + std::fabs(box.ymin));
  Box query{box.xmin - pad, box.ymin - pad, box.xmax + pad, box.ymax + pad};
  thread_local std::vector<std::int64_t> near;
  clipper.segments_near(query, near);

  std::vector<Piece> pieces;
  for (const std::int64_t s : near) {
    const std::int64_t r = clipper.ring_of(s);
    const Point a = region.points[s], b = region.points[region.next_in_ring(r, s)];
    double t0 = 0.0, t1 = 1.0;
    int e0 = -1, e1 = -1;
    bool outside = false;
    for (int k = 0; k < m; ++k) {
      const double fa = planes[k].eval(a), fb = planes[k].eval(b);
      if (fa > 0.0 && fb > 0.0) {
        outside = true;
        break;
      }
      if (fa > 0.0) {
        const double t = fa / (fa - fb);
        if (t > t0) t0 = t, e0 = k;
      } else if (fb > 0.0) {
        const double t = fa / (fa - fb);
        // fb > 0 by a hair beside a large |fa| rounds t to 1: the segment still leaves the
        // cell there, at its end point (which is outside the plane: the next segment enters).
        if (t < t1 || (t == 1.0 && e1 < 0)) t1 = t, e1 = k;
      }
    }
    if (outside || t0 > t1) continue;
    pieces.push_back({s, t0, t1, e0, e1});
  }
  // By segment: piece_of searches them, and the paths start in this order. (Sorting the
  // pieces, not every nearby segment, is the cheaper half of the same order.)
  std::sort(pieces.begin(), pieces.end(),
            [](const Piece& a, const Piece& b) { return a.segment < b.segment; });
  if (pieces.empty()) {
    // The boundary does not meet the cell: the cell (which holds its site) is wholly inside
    // or wholly outside the region.
    if (clipper.inside(xi)) whole_cell();
    return out;
  }

  auto piece_of = [&](std::int64_t s) -> std::int64_t {
    auto it = std::lower_bound(pieces.begin(), pieces.end(), s,
                               [](const Piece& p, std::int64_t v) { return p.segment < v; });
    return it != pieces.end() && it->segment == s ? it - pieces.begin() : -1;
  };
  auto position = [&](int k, Point p) {
    const Point a = corner[k], b = corner[(k + 1) % m];
    return PerimeterPosition{k, dot(p - a, b - a)};
  };
  auto crossing_key = [&](std::int64_t s, int k) {
    const std::int64_t j = planes[k].j;
    return VertexKey{VertexKey::crossing, s, std::min(i, j), std::max(i, j)};
  };
  auto next_segment = [&](std::int64_t s) { return region.next_in_ring(clipper.ring_of(s), s); };
  auto fail = [&](const char* what) {
    throw InternalError("CVT clipping: cell of site " + std::to_string(i) + ": " + what);
  };

  // Paths through the cell, from an entry to an exit.
  std::vector<char> used(pieces.size(), 0);
  std::vector<Chain> chains;
  for (std::size_t p0 = 0; p0 < pieces.size(); ++p0) {
    if (pieces[p0].enter_plane < 0) continue;
    Chain chain;
    std::int64_t q = static_cast<std::int64_t>(p0);
    {
      const Piece& pc = pieces[q];
      const std::int64_t nb = next_segment(pc.segment);
      const Point a = region.points[pc.segment], b = region.points[nb];
      const Point e = at(a, b, pc.t0);
      const VertexKey key = pc.t0 == 1.0 ? VertexKey{VertexKey::region_vertex, nb, 0, 0}
                                         : crossing_key(pc.segment, pc.enter_plane);
      chain.vertices.push_back({e, key});
      chain.entry = position(pc.enter_plane, e);
    }
    for (std::size_t guard = 0;; ++guard) {
      if (guard > pieces.size()) fail("a boundary path does not end");
      used[q] = 1;
      const Piece& pc = pieces[q];
      const std::int64_t nb = next_segment(pc.segment);
      const Point a = region.points[pc.segment], b = region.points[nb];
      if (pc.exit_plane >= 0) {
        const Point x = at(a, b, pc.t1);
        const VertexKey key = pc.t1 == 0.0   ? VertexKey{VertexKey::region_vertex, pc.segment, 0, 0}
                              : pc.t1 == 1.0 ? VertexKey{VertexKey::region_vertex, nb, 0, 0}
                                             : crossing_key(pc.segment, pc.exit_plane);
        push_unique(chain.vertices, {x, key});
        chain.exit = position(pc.exit_plane, x);
        break;
      }
      push_unique(chain.vertices, {b, {VertexKey::region_vertex, nb, 0, 0}});
      q = piece_of(nb);
      if (q < 0 || pieces[q].enter_plane >= 0) fail("a boundary path breaks off inside the cell");
    }
    // A path that only touches the cell's boundary at one point changes nothing.
    if (chain.vertices.size() == 1) continue;
    chains.push_back(std::move(chain));
  }

  // Whole rings inside the cell.
  for (std::size_t p0 = 0; p0 < pieces.size(); ++p0) {
    if (used[p0]) continue;
    std::int64_t q = static_cast<std::int64_t>(p0);
    for (std::size_t guard = 0;; ++guard) {
      if (guard > pieces.size()) fail("a ring inside the cell does not close");
      const Piece& pc = pieces[q];
      if (pc.enter_plane >= 0 || pc.exit_plane >= 0) fail("a ring inside the cell leaves it");
      used[q] = 1;
      out.vertices.push_back(
          {region.points[pc.segment], {VertexKey::region_vertex, pc.segment, 0, 0}});
      q = piece_of(next_segment(pc.segment));
      if (q < 0) fail("a ring inside the cell breaks off");
      if (used[q]) break;
    }
    out.loop_start.push_back(static_cast<std::int64_t>(out.vertices.size()));
  }

  if (chains.empty()) {
    // Only whole rings (or touches): the cell's boundary is wholly inside or outside.
    if (clipper.inside(corner[0])) whole_cell();
    return out;
  }

  // Pair every exit with the next entry counter-clockwise along the cell's boundary.
  const std::size_t nc = chains.size();
  std::vector<std::size_t> by_entry(nc);
  for (std::size_t c = 0; c < nc; ++c) by_entry[c] = c;
  std::sort(by_entry.begin(), by_entry.end(),
            [&](std::size_t a, std::size_t b) { return chains[a].entry < chains[b].entry; });
  std::vector<std::size_t> next_chain(nc);
  std::vector<char> taken(nc, 0);
  for (std::size_t c = 0; c < nc; ++c) {
    auto it = std::upper_bound(
        by_entry.begin(), by_entry.end(), chains[c].exit,
        [&](const PerimeterPosition& x, std::size_t e) { return x < chains[e].entry; });
    const std::size_t n = it == by_entry.end() ? by_entry.front() : *it;
    if (taken[n]) fail("boundary crossings do not alternate along the cell");
    taken[n] = 1;
    next_chain[c] = n;
  }
  std::vector<char> done(nc, 0);
  for (std::size_t c0c = 0; c0c < nc; ++c0c) {
    if (done[c0c]) continue;
    const std::size_t first = out.vertices.size();
    std::size_t c = c0c;
    while (!done[c]) {
      done[c] = 1;
      for (const LoopVertex& v : chains[c].vertices) push_unique(out.vertices, v);
      const std::size_t n = next_chain[c];
      const PerimeterPosition x = chains[c].exit, e = chains[n].entry;
      int steps = (e.plane - x.plane + m) % m;
      if (steps == 0 && !(x < e)) steps = m;
      for (int s = 1; s <= steps; ++s) push_unique(out.vertices, corner_vertex((x.plane + s) % m));
      c = n;
    }
    while (out.vertices.size() > first + 1 && out.vertices.back().key == out.vertices[first].key)
      out.vertices.pop_back();
    if (out.vertices.size() - first < 3) {
      out.vertices.resize(first);
      continue;
    }
    out.loop_start.push_back(static_cast<std::int64_t>(out.vertices.size()));
  }
  return out;
}

}  // namespace paraquad::cvt_detail
