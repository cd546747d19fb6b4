// Mesher step 5: closing the triangles left by the pairing, so that the mesh is all-quad.
//
// This is a T-join on the mixed mesh: choose interior edges to split so that every
// triangle has an odd number of split edges (1 or 3) and every quad an even number (0, 2
// or 4); then every cell has a template. By parity (an even number of boundary edges per
// connected component) the leftover triangles of a component are even in number, and
// joining them in pairs by paths of split edges (the XOR of the paths) is such a T-join.
// Paths are cheapest paths (Dijkstra) across cells: straight through a quad costs least
// (it splits the quad into two regular halves), a turn in a quad more (three quads and a
// valence-3 vertex), through a triangle most (three quads around its centroid).
// Templates:
//   - triangle, one split edge: one quad; the split point is moved a little out of the
//     triangle (into the neighbour), so that the quad is convex;
//   - triangle, three split edges: three quads around its centroid;
//   - quad, two opposite split edges: two quads; two adjacent: three quads around a new
//     point; four: four quads around its centre.
// Two leftover triangles facing each other across an edge are merged outright when their
// union is convex.
#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>

#include "core/error.hpp"
#include "quadmesh/mesher_detail.hpp"
#include "quadmesh/quality.hpp"

namespace paraquad::detail {

namespace {

int size_of(const std::array<std::int64_t, 4>& c) { return c[3] < 0 ? 3 : 4; }

Point centroid(const MixedMesh& mesh, std::int64_t c) {
  const auto& v = mesh.cells[c];
  const int s = size_of(v);
  Point p{};
  for (int k = 0; k < s; ++k) p = p + mesh.xy[v[k]];
  return (1.0 / s) * p;
}

/// The quad made of triangle t and its neighbour d across t's edge k, or nullopt-like
/// {-1,...} if d is not a triangle.
std::array<std::int64_t, 4> union_quad(const MixedMesh& mesh, std::int64_t t, int k,
                                       std::int64_t d) {
  const auto& v = mesh.cells[t];
  const auto a = v[k], b = v[(k + 1) % 3], apex = v[(k + 2) % 3];
  std::int64_t e = -1;
  for (int j = 0; j < 3; ++j)
    if (mesh.cells[d][j] != a && mesh.cells[d][j] != b) e = mesh.cells[d][j];
  return {a, e, b, apex};
}

double sj_of(const MixedMesh& mesh, const std::array<std::int64_t, 4>& q) {
  return scaled_jacobian(mesh.xy[q[0]], mesh.xy[q[1]], mesh.xy[q[2]], mesh.xy[q[3]]);
}

/// The labels (cost, predecessor) of the states one shortest-path search reached, in an
/// open-addressing table: searches are bounded (at most kMaxPops pops, a few states each) and
/// local, so dense per-state arrays (24 bytes for each of the four states of every cell,
/// about a fifth of the closure's memory) would hold labels that no search ever sets.
/// clear() is O(1): a slot belongs to the current search only if it carries its stamp.
class Labels {
 public:
  struct Slot {
    std::int64_t state = -1;
    std::int64_t came_from = -1;
    double cost = 0;
    std::uint32_t search = 0;
  };
  /// `max_states`: the most states one search can label.
  explicit Labels(std::int64_t max_states) {
    std::size_t size = 64;
    while (size < 2 * static_cast<std::size_t>(max_states)) size *= 2;  // load at most 1/2
    slots_.resize(size);
    mask_ = size - 1;
  }
  void clear() { ++search_; }
  /// The slot of `state` if this search labelled it, else nullptr.
  const Slot* find(std::int64_t state) const {
    for (auto i = hash(state);; i = (i + 1) & mask_) {
      const Slot& s = slots_[i];
      if (s.search != search_) return nullptr;
      if (s.state == state) return &s;
    }
  }
  /// The slot of `state`, labelled for this search (new ones: state set, the rest stale).
  Slot& get(std::int64_t state, bool& fresh) {
    for (auto i = hash(state);; i = (i + 1) & mask_) {
      Slot& s = slots_[i];
      if (s.search != search_) {
        s.search = search_;
        s.state = state;
        fresh = true;
        return s;
      }
      if (s.state == state) {
        fresh = false;
        return s;
      }
    }
  }

 private:
  std::size_t hash(std::int64_t state) const {
    return static_cast<std::size_t>((static_cast<std::uint64_t>(state) * 0x9E3779B97F4A7C15ULL) >>
                                    20) &
           mask_;
  }
  std::vector<Slot> slots_;
  std::size_t mask_ = 0;
  std::uint32_t search_ = 1;
};

}  // namespace

bool close_triangles(MixedMesh& mesh, std::vector<std::array<std::int64_t, 4>>& quads,
                     std::int64_t& closures, std::vector<Point>& trouble, bool merge_stuck_pairs) {
  auto& cells = mesh.cells;
  auto& link = mesh.link;
  const auto n = static_cast<std::int64_t>(cells.size());
  constexpr double kStraight = 1.0, kTurn = 3.0, kThroughTriangle = 4.0;
  constexpr std::int64_t kMaxPops = 1 << 15, kMaxFacingPops = 1 << 10;
  constexpr double kMergeSj = 0.05;  // two triangles merge when their quad is at least this good

  std::vector<std::uint8_t> paired(n, 0), removed(n, 0);
  // Merges triangle d into triangle t across t's edge k: t becomes the quad
  // (a, e, b, apex), d is removed, and the neighbours' links follow.
  auto merge = [&](std::int64_t t, int k, std::int64_t d) {
    const int dk = link[t][k].edge;
    const std::array<Link, 4> around{link[d][(dk + 1) % 3], link[d][(dk + 2) % 3],
                                     link[t][(k + 1) % 3], link[t][(k + 2) % 3]};
    cells[t] = union_quad(mesh, t, k, d);
    link[t] = around;
    for (int i = 0; i < 4; ++i)
      if (around[i].cell >= 0) link[around[i].cell][around[i].edge] = {t, i};
    removed[d] = 1;
    paired[t] = paired[d] = 1;
  };

  // 1. Adjacent leftover triangles with a convex union: merge them, best pairs first.
  {
    struct Pair {
      double sj;
      std::int64_t t;
      int k;
    };
    std::vector<Pair> pairs;
    for (std::int64_t t = 0; t < n; ++t) {
      if (size_of(cells[t]) != 3) continue;
      for (int k = 0; k < 3; ++k) {
        const auto d = link[t][k].cell;
        if (d <= t || size_of(cells[d]) != 3) continue;
        const double sj = sj_of(mesh, union_quad(mesh, t, k, d));
        if (sj > kMergeSj) pairs.push_back({sj, t, k});
      }
    }
    std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
      return a.sj != b.sj ? a.sj > b.sj : a.t != b.t ? a.t < b.t : a.k < b.k;
    });
    for (const auto& p : pairs) {
      const auto d = link[p.t][p.k].cell;
      if (!paired[p.t] && !paired[d]) merge(p.t, p.k, d);
    }
  }

  // 2. Paths between the remaining leftovers: Dijkstra over (cell, entry edge) states.
  std::vector<std::array<std::uint8_t, 4>> split(n, {0, 0, 0, 0});
  // A search labels its 3 start states and at most 3 more per pop.
  Labels labels(std::min<std::int64_t>(n * 4, 3 * kMaxPops + 8));
  auto came_from = [&](std::int64_t state) { return labels.find(state)->came_from; };
  using Entry = std::pair<double, std::int64_t>;
  // A binary heap in a vector that keeps its capacity from search to search (a
  // priority_queue reset by assignment gave its memory back every time).
  std::vector<Entry> heap;
  const auto later = std::greater<>();
  // Cheapest path from triangle `t` (not leaving through edge `skip`) to a cell that
  // `is_target(cell, state)` accepts; returns the target state or -1.
  // With `cycle`, the path may come back into t (through an edge other than `skip`): a
  // cycle through t.
  // With `quads_only`, the path crosses no triangle (it may end in one): crossing a
  // triangle changes its split count by two, which can make a new facing pair.
  // With `exit_only` >= 0 the path leaves t by that edge alone.
  // With the merge of stuck pairs (and step 7 after it), a facing pair's searches stop
  // sooner: a pair in a channel one triangle wide has no path short of a whole island's
  // coast, and 112 such pairs on the Gulf of Mexico at 2 km spent 4.8 million pops (1.5 s)
  // on searches that found nothing.
  const std::int64_t facing_pops = merge_stuck_pairs ? kMaxFacingPops : kMaxPops;
  auto shortest_path = [&](std::int64_t t, int skip, auto&& is_target, bool cycle = false,
                           bool quads_only = false, int exit_only = -1,
                           std::int64_t max_pops = 0) -> std::int64_t {
    if (max_pops <= 0) max_pops = kMaxPops;
    heap.clear();
    labels.clear();
    auto relax = [&](std::int64_t s1, double c1, std::int64_t from) {
      bool fresh = false;
      auto& label = labels.get(s1, fresh);
      if (!fresh && label.cost <= c1) return;
      label.cost = c1;
      label.came_from = from;
      heap.push_back({c1, s1});
      std::push_heap(heap.begin(), heap.end(), later);
    };
    for (int k = 0; k < 3; ++k) {
      const auto [d, dk] = link[t][k];
      if (k == skip || d < 0 || removed[d] || (exit_only >= 0 && k != exit_only)) continue;
      relax(d * 4 + dk, size_of(cells[d]) == 4 ? kStraight : kThroughTriangle, -1 - k);
    }
    // Bounded: a search that finds nothing nearby gives up (the T-join below, or the
    // caller's next option, takes over) instead of sweeping the whole mesh each time.
    std::int64_t pops = 0;
    while (!heap.empty() && ++pops <= max_pops) {
      std::pop_heap(heap.begin(), heap.end(), later);
      const auto [c0, state] = heap.back();
      heap.pop_back();
      if (c0 > labels.find(state)->cost) continue;
      const auto c = state / 4;
      const int in = static_cast<int>(state % 4);
      const int s = size_of(cells[c]);
      if (is_target(c, state)) return state;
      if (c == t) continue;  // back in t (a cycle search) by the wrong edge
      if (quads_only && s == 3) continue;
      for (int k = 0; k < s; ++k) {
        if (k == in) continue;
        const auto [d, dk] = link[c][k];
        if (d < 0 || removed[d] || (d == t && (!cycle || dk == skip))) continue;
        const double step = size_of(cells[d]) == 3        ? kThroughTriangle
                            : s == 4 && k == (in + 2) % 4 ? kStraight
                                                          : kTurn;
        relax(d * 4 + dk, c0 + step, state * 4 + k);
      }
    }
    return -1;
  };
  // Toggles the split flag of every edge on the path found from t to `target_state`.
  auto toggle_path = [&](std::int64_t t, std::int64_t target_state) {
    for (auto state = target_state;;) {
      split[state / 4][state % 4] ^= 1;
      const auto from = came_from(state);
      if (from < 0) {
        split[t][-1 - from] ^= 1;
        return;
      }
      split[(from / 4) / 4][from % 4] ^= 1;
      state = from / 4;
    }
  };
  bool ok = true;
  std::vector<std::int64_t> unmatched;
  for (std::int64_t t = 0; t < n; ++t) {
    if (size_of(cells[t]) != 3 || paired[t]) continue;
    // A leftover triangle ends the path, unless it is t's direct neighbour: the two would
    // both be one-split triangles facing each other (they did not merge).
    const auto target_state = shortest_path(t, -1, [&](std::int64_t c, std::int64_t state) {
      return size_of(cells[c]) == 3 && !paired[c] && came_from(state) >= 0;
    });
    if (target_state < 0) {
      unmatched.push_back(t);  // joined below, by a T-join over a spanning forest
      paired[t] = 1;
      continue;
    }
    paired[t] = paired[target_state / 4] = 1;
    toggle_path(t, target_state);
    ++closures;
  }
  // The triangles that found no partner (an ear whose only neighbour is the last leftover,
  // partners cut off by paired triangles): a T-join over a spanning forest of the cells —
  // the edge from a cell to its parent is split when the cell's subtree holds an odd number
  // of them. By parity (an even number per connected component) this always exists, and
  // XOR-ed with the paths it keeps every triangle odd and every quad even.
  if (!unmatched.empty()) {
    std::vector<std::uint8_t> odd(n, 0);
    for (auto t : unmatched) odd[t] = 1;
    std::vector<std::int64_t> order, parent(n, -2);
    std::vector<std::int8_t> parent_edge(n, -1);
    order.reserve(n);
    for (std::int64_t root = 0; root < n; ++root) {
      if (removed[root] || parent[root] != -2) continue;
      parent[root] = -1;
      std::size_t head = order.size();
      order.push_back(root);
      while (head < order.size()) {
        const auto c = order[head++];
        for (int k = 0; k < size_of(cells[c]); ++k) {
          const auto d = link[c][k].cell;
          if (d < 0 || removed[d] || parent[d] != -2) continue;
          parent[d] = c;
          parent_edge[d] = static_cast<std::int8_t>(link[c][k].edge);
          order.push_back(d);
        }
      }
    }
    for (auto it = order.rbegin(); it != order.rend(); ++it) {
      const auto c = *it;
      if (!odd[c]) continue;
      if (parent[c] < 0) {  // an odd component: impossible by parity
        trouble.push_back(centroid(mesh, c));
        ok = false;
        continue;
      }
      const int k = parent_edge[c];
      const auto [p, pk] = link[c][k];
      split[c][k] ^= 1;
      split[p][pk] ^= 1;
      odd[p] ^= 1;
    }
    closures += static_cast<std::int64_t>(unmatched.size() / 2);
  }
  if (!ok) return false;

  // 3. Two one-split triangles facing each other across their split edge (paths that
  // cancelled): merge them when convex; otherwise route a cycle through that edge (a path
  // from one to the other around it), after which neither is split there.
  auto splits_of = [&](std::int64_t c) {
    int m = 0;
    for (int k = 0; k < size_of(cells[c]); ++k) m += split[c][k];
    return m;
  };
  constexpr int kRounds = 16;
  for (int round = 0; round < kRounds; ++round) {
    bool conflict = false;
    for (std::int64_t t = 0; t < n; ++t) {
      if (removed[t] || size_of(cells[t]) != 3 || splits_of(t) != 1) continue;
      int k = 0;
      while (!split[t][k]) ++k;
      // Not a structured binding: clang before 16 (the fuzz preset's Debian clang 14)
      // cannot capture one in a lambda.
      const std::int64_t d = link[t][k].cell;
      const std::int64_t dk = link[t][k].edge;
      if (d < 0 || size_of(cells[d]) != 3 || splits_of(d) != 1) continue;
      conflict = true;
      // The last round merges what is left (when asked): a quad that is not convex, for
      // step 7 to re-mesh around.
      if (sj_of(mesh, union_quad(mesh, t, k, d)) > 0 ||
          (merge_stuck_pairs && round == kRounds - 1)) {
        split[t] = {0, 0, 0, 0};
        split[d] = {0, 0, 0, 0};
        merge(t, k, d);  // their other edges are not split: the quad has no split edge
        continue;
      }
      // A cycle through edge (t, d), or one through the other two edges of d (or of t),
      // which then has three split edges (three quads). Crossing no triangle first: that
      // can make a new facing pair, and the rounds would not converge.
      const auto is_d = [&](std::int64_t c, std::int64_t) { return c == d; };
      // Out of triangle c by one of its edges other than `e`, back in by the third.
      const auto cycle_through = [&](std::int64_t c, int e, bool quads_only) -> std::int64_t {
        const int e1 = (e + 1) % 3, e2 = (e + 2) % 3;
        return shortest_path(
            c, e, [&](std::int64_t x, std::int64_t st) { return x == c && st % 4 == e2; }, true,
            quads_only, e1, facing_pops);
      };
      bool done = false;
      // Odd rounds from the third on try the three-split cycles first: conflicts that recreate
      // each other by cycles through their shared edges is broken that way.
      auto try_to_d = [&](bool quads_only) {
        const auto to_d = shortest_path(t, k, is_d, false, quads_only, -1, facing_pops);
        if (to_d < 0) return false;
        split[t][k] ^= 1;
        split[d][dk] ^= 1;
        toggle_path(t, to_d);
        return true;
      };
      auto try_around = [&](bool quads_only) {
        for (const auto& [c, e] : {std::pair{d, static_cast<int>(dk)}, std::pair{t, k}})
          if (const auto around = cycle_through(c, e, quads_only); around >= 0) {
            toggle_path(c, around);
            return true;
          }
        return false;
      };
      for (const bool quads_only : {true, false}) {
        done = round < 2 || round % 2 == 0 ? try_to_d(quads_only) || try_around(quads_only)
                                           : try_around(quads_only) || try_to_d(quads_only);
        if (done) break;
      }
      if (!done && merge_stuck_pairs) {
        // No path (a channel one triangle wide whose only way round is a whole island's
        // coast, beyond the search's bound): merged as it is, for step 7.
        split[t] = {0, 0, 0, 0};
        split[d] = {0, 0, 0, 0};
        merge(t, k, d);
        continue;
      }
      if (!done) {
        trouble.push_back(centroid(mesh, t));
        trouble.push_back(centroid(mesh, d));
        ok = false;
      }
    }
    if (!ok) return false;
    if (!conflict) break;
    if (round == kRounds - 1 && !merge_stuck_pairs) {
      // Still facing pairs: those are the trouble spots (not every one-split triangle).
      ok = false;
      for (std::int64_t t = 0; t < n; ++t) {
        if (removed[t] || size_of(cells[t]) != 3 || splits_of(t) != 1) continue;
        int k = 0;
        while (!split[t][k]) ++k;
        const auto d = link[t][k].cell;
        if (d >= 0 && size_of(cells[d]) == 3 && splits_of(d) == 1)
          trouble.push_back(centroid(mesh, t));
      }
    }
  }
  if (!ok) return false;

  // 4. Split points, shared by both sides. Beside a one-split triangle the point moves out
  // of it, into the neighbour, by a fifth of the smaller of the two heights over the edge.
  std::vector<std::array<std::int64_t, 4>> mid(n, {-1, -1, -1, -1});
  auto& xy = mesh.xy;
  for (std::int64_t c = 0; c < n; ++c) {
    if (removed[c]) continue;
    const int s = size_of(cells[c]);
    for (int k = 0; k < s; ++k) {
      if (!split[c][k] || mid[c][k] >= 0) continue;
      const auto a = cells[c][k], b = cells[c][(k + 1) % s];
      Point m = 0.5 * (xy[a] + xy[b]);
      const auto [d, dk] = link[c][k];
      std::int64_t tri = -1, tri_edge = -1, other = -1;
      if (s == 3 && splits_of(c) == 1)
        tri = c, tri_edge = k, other = d;
      else if (d >= 0 && size_of(cells[d]) == 3 && splits_of(d) == 1)
        tri = d, tri_edge = dk, other = c;
      if (tri >= 0 && other >= 0) {
        const Point apex = xy[cells[tri][(tri_edge + 2) % 3]];
        const Point e = xy[b] - xy[a];
        const double len = length(e);
        const Point normal = (1.0 / len) * Point{-e.y, e.x};
        const double h_tri = std::abs(dot(apex - m, normal));
        double h_other = INFINITY;
        for (int j = 0; j < size_of(cells[other]); ++j) {
          const auto w = cells[other][j];
          if (w != a && w != b) h_other = std::min(h_other, std::abs(dot(xy[w] - m, normal)));
        }
        const double side = dot(apex - m, normal) > 0 ? -1.0 : 1.0;  // away from the apex
        m = m + (side * 0.2 * std::min(h_tri, h_other)) * normal;
      }
      const auto id = static_cast<std::int64_t>(xy.size());
      xy.push_back(m);
      mid[c][k] = id;
      if (d >= 0) mid[d][dk] = id;
    }
  }

  // 5. Templates. The links are no longer needed; the quads are counted first so that
  // their array is allocated once, at its size.
  release(link);
  std::size_t n_quads = 0;
  for (std::int64_t c = 0; c < n; ++c) {
    if (removed[c]) continue;
    const auto& m = mid[c];
    const int count = (m[0] >= 0) + (m[1] >= 0) + (m[2] >= 0) + (m[3] >= 0);
    n_quads += size_of(cells[c]) == 3 ? static_cast<std::size_t>(count)  // 1 or 3
               : count == 0           ? 1
               : count == 4           ? 4
               : (m[0] >= 0 && m[2] >= 0) || (m[1] >= 0 && m[3] >= 0) ? 2
                                                                      : 3;
  }
  quads.clear();
  quads.reserve(n_quads);
  auto new_point = [&](Point p) {
    xy.push_back(p);
    return static_cast<std::int64_t>(xy.size()) - 1;
  };
  for (std::int64_t c = 0; c < n; ++c) {
    if (removed[c]) continue;
    const auto& v = cells[c];
    const auto& m = mid[c];
    if (size_of(v) == 3) {
      const int count = (m[0] >= 0) + (m[1] >= 0) + (m[2] >= 0);
      if (count == 1) {
        int k = 0;
        while (m[k] < 0) ++k;
        quads.push_back({v[k], m[k], v[(k + 1) % 3], v[(k + 2) % 3]});
      } else if (count == 3) {
        const auto x = new_point(centroid(mesh, c));
        for (int k = 0; k < 3; ++k) quads.push_back({v[k], m[k], x, m[(k + 2) % 3]});
      } else {
        throw InternalError(fmt::format("mesher: triangle {} has {} split edges", c, count));
      }
      continue;
    }
    const int count = (m[0] >= 0) + (m[1] >= 0) + (m[2] >= 0) + (m[3] >= 0);
    if (count == 0) {
      quads.push_back(v);
    } else if (count == 4) {
      const auto x = new_point(centroid(mesh, c));
      for (int k = 0; k < 4; ++k) quads.push_back({v[k], m[k], x, m[(k + 3) % 4]});
    } else if (count == 2 && m[0] >= 0 && m[2] >= 0) {
      quads.push_back({v[0], m[0], m[2], v[3]});
      quads.push_back({m[0], v[1], v[2], m[2]});
    } else if (count == 2 && m[1] >= 0 && m[3] >= 0) {
      quads.push_back({v[1], m[1], m[3], v[0]});
      quads.push_back({m[1], v[2], v[3], m[3]});
    } else if (count == 2) {
      // Two adjacent split edges k (A→B) and k+1 (B→C): three quads around X.
      int k = 0;
      while (!(m[k] >= 0 && m[(k + 1) % 4] >= 0)) ++k;
      const auto A = v[k], B = v[(k + 1) % 4], C = v[(k + 2) % 4], D = v[(k + 3) % 4];
      const auto m1 = m[k], m2 = m[(k + 1) % 4];
      const auto x = new_point(centroid(mesh, c));
      quads.push_back({m1, B, m2, x});
      quads.push_back({A, m1, x, D});
      quads.push_back({x, m2, C, D});
    } else {
      throw InternalError(fmt::format("mesher: quad {} has {} split edges", c, count));
    }
  }
  return true;
}

}  // namespace paraquad::detail
