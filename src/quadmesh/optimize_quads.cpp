// Mesher step 6b: the worst quads, improved by moving their free vertices (pattern search
// on the smallest scaled Jacobian around each vertex). Never lowers any vertex's local
// minimum, so the mesh minimum never falls and nothing is inverted. Also step 6d
// (repair_quads): local changes of the topology around the quads that moving vertices
// cannot lift, each kept only when it raises the smallest SJ around it.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "quadmesh/mesher.hpp"
#include "quadmesh/mesher_detail.hpp"
#include "quadmesh/quality.hpp"

namespace paraquad {

using detail::length;

std::int64_t optimize_quads(QuadMesh& mesh, double below, int sweeps) {
  const auto nv = mesh.n_vertices();
  const auto nq = mesh.n_quads();
  const detail::VertexQuads around = detail::vertex_quads(mesh);
  const auto& start = around.start;
  const auto& inc = around.quad;
  std::vector<std::uint8_t> fixed(nv, 0);
  for (const auto& e : mesh.boundary_edges) fixed[e[0]] = fixed[e[1]] = 1;
  auto quad_sj = [&](std::int64_t q) { return detail::quad_sj(mesh, q); };
  auto local_min = [&](std::int64_t v) { return detail::vertex_min_sj(mesh, around, v); };
  std::vector<double> sj(static_cast<std::size_t>(nq));
  for (std::int64_t q = 0; q < nq; ++q) sj[q] = quad_sj(q);
  // Eight directions of the pattern search.
  std::array<Point, 8> dirs;
  for (int k = 0; k < 8; ++k)
    dirs[k] = {std::cos(k * std::numbers::pi / 4), std::sin(k * std::numbers::pi / 4)};

  std::int64_t moves = 0;
  std::vector<std::int64_t> todo;
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    todo.clear();
    for (std::int64_t q = 0; q < nq; ++q)
      if (sj[q] < below)
        for (auto v : mesh.quads[q])
          if (!fixed[v]) todo.push_back(v);
    std::sort(todo.begin(), todo.end());
    todo.erase(std::unique(todo.begin(), todo.end()), todo.end());
    std::int64_t moved = 0;
    for (auto v : todo) {
      double best = local_min(v);
      if (best >= below) continue;
      double edge = 0;
      int count = 0;
      for (auto i = start[v]; i < start[v + 1]; ++i)
        for (auto w : mesh.quads[inc[i]])
          if (w != v) edge += length(mesh.coords[w], mesh.coords[v]), ++count;
      if (count == 0) continue;
      edge /= count;
      const Point origin = mesh.coords[v];
      Point at = origin;
      for (double step = 0.2 * edge; step > 2e-3 * edge;) {
        Point best_at = at;
        for (const Point& d : dirs) {
          mesh.coords[v] = at + step * d;
          const double f = local_min(v);
          if (f > best + 1e-9) best = f, best_at = mesh.coords[v];
        }
        if (best_at == at) step *= 0.5;
        at = best_at;
      }
      mesh.coords[v] = at;
      if (at == origin) continue;
      ++moved;
      for (auto i = start[v]; i < start[v + 1]; ++i) sj[inc[i]] = quad_sj(inc[i]);
    }
    moves += moved;
    if (moved == 0) break;
  }
  return moves;
}

}  // namespace paraquad

namespace paraquad::detail {

namespace {

/// A trial change of a quad mesh that can be undone: the quads it modified (their old
/// vertices), and the sizes to truncate back to.
struct Trial {
  std::vector<std::pair<std::int64_t, std::array<std::int64_t, 4>>> old_quads;
  std::vector<std::pair<std::int64_t, Point>> old_coords;
  std::int64_t n_vertices = 0, n_quads = 0;
  std::vector<std::int64_t> changed;  ///< quads modified or added
  std::vector<std::int64_t> patch;    ///< vertices whose incident quads may have changed
  double before = 0;                  ///< the smallest SJ around the patch before the change
};

}  // namespace

std::int64_t repair_quads(QuadMesh& mesh, double below, int sweeps) {
  auto& quads = mesh.quads;
  auto& xy = mesh.coords;
  auto quad_sj = [&](std::int64_t q) { return detail::quad_sj(mesh, q); };
  // Nothing to repair (the usual case): none of the arrays below is made.
  bool any_below = false;
  for (std::int64_t q = 0; q < mesh.n_quads() && !any_below; ++q) any_below = quad_sj(q) < below;
  if (!any_below) return 0;
  std::array<Point, 8> dirs;
  for (int k = 0; k < 8; ++k)
    dirs[k] = {std::cos(k * std::numbers::pi / 4), std::sin(k * std::numbers::pi / 4)};
  // A boundary corner sharper than asin(below) caps every quad there (SJ <= sin of its
  // angle): no change can lift a quad whose worst corner it is, so none is tried (the cost
  // of trying is all in the relaxation). sharp[v]: such a corner.
  std::vector<std::uint8_t> sharp(mesh.n_vertices(), 0);
  {
    std::vector<std::int64_t> prev(mesh.n_vertices(), -1), next(mesh.n_vertices(), -1);
    for (const auto& e : mesh.boundary_edges) next[e[0]] = e[1], prev[e[1]] = e[0];
    for (std::int64_t v = 0; v < mesh.n_vertices(); ++v) {
      if (prev[v] < 0 || next[v] < 0) continue;
      const Point u = xy[next[v]] - xy[v], w = xy[prev[v]] - xy[v];
      const double c = cross(u, w);  // > 0 at a convex corner
      sharp[v] = dot(u, w) > 0 && c > 0 && c < below * length(u) * length(w);
    }
  }
  // Quads for which no change helped, until a change near them is kept.
  std::vector<std::uint8_t> failed;
  std::int64_t done = 0;
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    const auto nv0 = mesh.n_vertices(), nq0 = mesh.n_quads();
    failed.resize(nq0, 0);
    sharp.resize(nv0, 0);
    std::vector<std::uint8_t> fixed(nv0, 0);
    for (const auto& e : mesh.boundary_edges) fixed[e[0]] = fixed[e[1]] = 1;
    const VertexQuads around = vertex_quads(mesh);
    auto is_fixed = [&](std::int64_t w) { return w < nv0 && fixed[w]; };
    std::vector<std::pair<double, std::int64_t>> bad;
    for (std::int64_t q = 0; q < nq0; ++q) {
      const double s = quad_sj(q);
      if (!(s < below) || failed[q]) continue;
      // Its worst corner.
      const auto& v = quads[q];
      int worst = 0;
      double worst_sj = INFINITY;
      for (int k = 0; k < 4; ++k) {
        const Point p = xy[v[k]], u = xy[v[(k + 1) % 4]] - p, w = xy[v[(k + 3) % 4]] - p;
        const double c = cross(u, w) / (length(u) * length(w));
        if (c < worst_sj) worst_sj = c, worst = k;
      }
      if (!sharp[v[worst]]) bad.emplace_back(s, q);
    }
    if (bad.empty()) break;
    std::sort(bad.begin(), bad.end());
    // Quads of this sweep's accepted changes and their surroundings: the vertex lists of
    // `around` are stale there, so no second change may touch them in this sweep.
    std::vector<std::uint8_t> dirty(nq0, 0);
    Trial trial;
    // The quads around w now: those around it at the start of the sweep that still have it,
    // and the quads the trial changed or added that have it.
    std::vector<std::int64_t> scratch;
    auto quads_of = [&](std::int64_t w, std::vector<std::int64_t>& out) {
      out.clear();
      auto has = [&](std::int64_t q) {
        const auto& v = quads[q];
        return v[0] == w || v[1] == w || v[2] == w || v[3] == w;
      };
      if (w < nv0)
        for (auto i = around.start[w]; i < around.start[w + 1]; ++i)
          if (has(around.quad[i])) out.push_back(around.quad[i]);
      for (auto q : trial.changed)
        if (has(q) && std::find(out.begin(), out.end(), q) == out.end()) out.push_back(q);
    };
    auto local_min = [&](std::int64_t w) {
      quads_of(w, scratch);
      double m = INFINITY;
      for (auto q : scratch) m = std::min(m, quad_sj(q));
      return m;
    };
    auto patch_min = [&]() {
      double m = INFINITY;
      for (auto w : trial.patch) m = std::min(m, local_min(w));
      return m;
    };
    auto begin_trial = [&](std::vector<std::int64_t> patch) {
      trial.old_quads.clear();
      trial.old_coords.clear();
      trial.changed.clear();
      trial.n_vertices = mesh.n_vertices();
      trial.n_quads = mesh.n_quads();
      std::sort(patch.begin(), patch.end());
      patch.erase(std::unique(patch.begin(), patch.end()), patch.end());
      trial.patch = std::move(patch);
      trial.before = patch_min();
    };
    auto set_quad = [&](std::int64_t q, const std::array<std::int64_t, 4>& v) {
      if (q < trial.n_quads) trial.old_quads.emplace_back(q, quads[q]);
      if (q == mesh.n_quads())
        quads.push_back(v);
      else
        quads[q] = v;
      trial.changed.push_back(q);
    };
    auto undo = [&]() {
      for (auto it = trial.old_coords.rbegin(); it != trial.old_coords.rend(); ++it)
        xy[it->first] = it->second;
      for (auto it = trial.old_quads.rbegin(); it != trial.old_quads.rend(); ++it)
        quads[it->first] = it->second;
      xy.resize(trial.n_vertices);
      quads.resize(trial.n_quads);
      trial.changed.clear();
    };
    // Pattern search of the trial's free vertices (as optimize_quads, on the trial's
    // incidences), `passes` passes in vertex order, down to steps of min_step edges.
    auto relax = [&](int passes, double min_step) {
      for (int pass = 0; pass < passes; ++pass) {
        bool moved = false;
        for (auto w : trial.patch) {
          if (is_fixed(w)) continue;
          quads_of(w, scratch);
          double edge = 0;
          int count = 0;
          for (auto q : scratch)
            for (auto x : quads[q])
              if (x != w) edge += length(xy[x], xy[w]), ++count;
          if (count == 0) continue;
          edge /= count;
          double best = local_min(w);
          const Point origin = xy[w];
          Point at = origin;
          for (double step = 0.2 * edge; step > min_step * edge;) {
            Point best_at = at;
            for (const Point& d : dirs) {
              xy[w] = at + step * d;
              const double f = local_min(w);
              if (f > best + 1e-9) best = f, best_at = xy[w];
            }
            if (best_at == at) step *= 0.5;
            at = best_at;
          }
          xy[w] = origin;
          if (at == origin) continue;
          trial.old_coords.emplace_back(w, origin);
          xy[w] = at;
          moved = true;
        }
        if (!moved) break;
      }
    };
    // The candidate changes of quad q; op < 8: rotation (op / 2 the edge, op % 2 which of
    // the two other diagonals of the hexagon); op 8..11: refinement around corner op - 8;
    // op 12..19: the hexagon of edge (op - 12) / 2 as three quads around a new point.
    // Applies op as a trial; false when it does not apply.
    auto apply = [&](std::int64_t q, int op) {
      if (op < 8 || op >= 12) {
        const int k1 = (op < 8 ? op : op - 12) / 2;
        const auto u = quads[q][k1], v = quads[q][(k1 + 1) % 4];
        quads_of(u, scratch);
        std::int64_t q2 = -1;
        int k2 = -1;
        for (auto o : scratch) {
          if (o == q) continue;
          for (int k = 0; k < 4; ++k)
            if (quads[o][k] == v && quads[o][(k + 1) % 4] == u) q2 = o, k2 = k;
        }
        if (q2 < 0 || (q2 < nq0 && dirty[q2])) return false;
        const auto a = quads[q][(k1 + 2) % 4], b = quads[q][(k1 + 3) % 4];
        const auto c = quads[q2][(k2 + 2) % 4], d = quads[q2][(k2 + 3) % 4];
        if (a == c || a == d || b == c || b == d) return false;
        begin_trial({u, v, a, b, c, d});
        if (op >= 12) {
          // The hexagon (v, a, b, u, c, d) as three quads around a new point joined to every
          // other corner: v, b, c or a, u, d. Where both quads' corners are all on the
          // boundary (a strip one quad wide at an island's tip) no vertex could move; the new
          // point splits the corner that was nearly 180°.
          xy.push_back((1.0 / 6.0) * (xy[u] + xy[v] + xy[a] + xy[b] + xy[c] + xy[d]));
          const auto p = mesh.n_vertices() - 1;
          trial.patch.push_back(p);
          const std::array<std::int64_t, 6> hex{v, a, b, u, c, d};
          const int o = op % 2;
          set_quad(q, {p, hex[o], hex[o + 1], hex[o + 2]});
          set_quad(q2, {p, hex[o + 2], hex[o + 3], hex[o + 4]});
          set_quad(mesh.n_quads(), {p, hex[o + 4], hex[(o + 5) % 6], hex[o]});
          return true;
        }
        // As in rotate_edges: diagonal d-b, or diagonal c-a.
        if (op % 2 == 0) {
          set_quad(q, {d, v, a, b});
          set_quad(q2, {b, u, c, d});
        } else {
          set_quad(q, {c, d, v, a});
          set_quad(q2, {a, b, u, c});
        }
        return true;
      }
      // Every quad around the free vertex c is cut into three around a new point, through
      // the midpoints of its two edges at c: c then has its quads' count, its neighbours
      // one more quad each (a flat boundary vertex that one quad alone covered gets two).
      const auto c = quads[q][op - 8];
      if (is_fixed(c)) return false;
      std::vector<std::int64_t> ring;
      quads_of(c, ring);
      std::vector<std::int64_t> patch{c};
      for (auto o : ring) {
        if (o < nq0 && dirty[o]) return false;
        for (auto x : quads[o]) patch.push_back(x);
      }
      begin_trial(patch);
      std::vector<std::pair<std::int64_t, std::int64_t>> mid;  // (neighbour, midpoint)
      auto midpoint = [&](std::int64_t x) {
        for (const auto& [n, m] : mid)
          if (n == x) return m;
        xy.push_back(0.5 * (xy[c] + xy[x]));
        mid.emplace_back(x, mesh.n_vertices() - 1);
        trial.patch.push_back(mesh.n_vertices() - 1);
        return mesh.n_vertices() - 1;
      };
      for (auto o : ring) {
        const auto v = quads[o];
        int i = 0;
        while (v[i] != c) ++i;
        const auto n1 = v[(i + 1) % 4], opp = v[(i + 2) % 4], n3 = v[(i + 3) % 4];
        const auto m1 = midpoint(n1), m3 = midpoint(n3);
        xy.push_back(0.25 * (xy[c] + xy[m1] + xy[opp] + xy[m3]));
        const auto p = mesh.n_vertices() - 1;
        trial.patch.push_back(p);
        set_quad(o, {c, m1, p, m3});
        set_quad(mesh.n_quads(), {m1, n1, opp, p});
        set_quad(mesh.n_quads(), {p, opp, n3, m3});
      }
      return true;
    };
    std::int64_t accepted = 0;
    for (const auto& [s0, q] : bad) {
      if (dirty[q] || !(quad_sj(q) < below)) continue;
      int best_op = -1;
      double best = -INFINITY;
      for (int op = 0; op < 20; ++op) {
        if (!apply(q, op)) continue;
        // A coarse relaxation to rank the candidates (it is where the time goes).
        relax(1, 2e-2);
        const double after = patch_min();
        undo();
        if (after > trial.before + 1e-6 && after > best) best = after, best_op = op;
      }
      if (best_op < 0) {
        failed[q] = 1;
        continue;
      }
      apply(q, best_op);
      relax(3, 2e-3);
      if (!(patch_min() > trial.before + 1e-6)) {  // never expected: the fine search is better
        undo();
        failed[q] = 1;
        continue;
      }
      for (auto w : trial.patch) {
        quads_of(w, scratch);
        for (auto o : scratch)
          if (o < nq0) dirty[o] = 1, failed[o] = 0;
      }
      for (auto o : trial.changed)
        if (o < nq0) dirty[o] = 1, failed[o] = 0;
      // New vertices are interior; new quads come from quad q's part.
      if (static_cast<std::int64_t>(mesh.vertex_tag.size()) == trial.n_vertices)
        mesh.vertex_tag.resize(xy.size(), 0);
      if (static_cast<std::int64_t>(mesh.quad_part.size()) == trial.n_quads)
        mesh.quad_part.resize(quads.size(), mesh.quad_part[q]);
      ++accepted;
    }
    done += accepted;
    if (accepted == 0) break;
  }
  return done;
}

}  // namespace paraquad::detail
