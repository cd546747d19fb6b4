// Mesher step 5: closing the triangles left by the pairing, so that the mesh is all-quad.
//
// By parity (an even number of boundary edges per connected component) the leftover
// triangles of a component are even in number. Each is joined to the nearest other leftover
// triangle by a path through quads; every edge the path crosses is split at its midpoint
// (an edge crossed by two paths is not split). Then every element has a template:
//   - a triangle with one split edge is one quad, its split point moved a little into it
//     (so that the quad is convex and the neighbour across, which sees a slight bulge, is
//     still fine);
//   - a quad with two opposite split edges is two quads; with two adjacent ones, three
//     quads around a new interior point; with four, four quads around its centre.
// Two adjacent leftover triangles whose union is convex are simply merged.
#include <fmt/format.h>

#include <algorithm>
#include <deque>
#include <queue>

#include "core/error.hpp"
#include "quadmesh/mesher_detail.hpp"
#include "quadmesh/quality.hpp"

namespace paraquad::detail {

namespace {

struct Link {
  std::int64_t cell = -1;  // neighbour across this edge, -1 on the boundary
  std::int32_t edge = -1;  // its local edge index
};

int size_of(const std::array<std::int64_t, 4>& c) { return c[3] < 0 ? 3 : 4; }

}  // namespace

std::vector<std::array<std::int64_t, 4>> close_triangles(MixedMesh& mesh, std::int64_t& fallback) {
  auto& cells = mesh.cells;
  const auto n = static_cast<std::int64_t>(cells.size());

  // Adjacency through sorted half-edges.
  struct Half {
    std::int64_t lo, hi, cell;
    std::int32_t edge;
  };
  std::vector<Half> half;
  half.reserve(static_cast<std::size_t>(n) * 4);
  for (std::int64_t c = 0; c < n; ++c)
    for (int k = 0, s = size_of(cells[c]); k < s; ++k) {
      const auto a = cells[c][k], b = cells[c][(k + 1) % s];
      half.push_back({std::min(a, b), std::max(a, b), c, k});
    }
  std::sort(half.begin(), half.end(), [](const Half& x, const Half& y) {
    return x.lo != y.lo ? x.lo < y.lo : x.hi != y.hi ? x.hi < y.hi : x.cell < y.cell;
  });
  std::vector<std::array<Link, 4>> link(n);
  for (std::size_t i = 0; i + 1 < half.size(); ++i)
    if (half[i].lo == half[i + 1].lo && half[i].hi == half[i + 1].hi) {
      link[half[i].cell][half[i].edge] = {half[i + 1].cell, half[i + 1].edge};
      link[half[i + 1].cell][half[i + 1].edge] = {half[i].cell, half[i].edge};
    }

  // Pair the leftover triangles along cheapest paths through quads. A path that crosses a
  // quad straight (in one side, out the opposite one) splits it into two regular halves; a
  // turn costs a three-quad template with a valence-3 vertex, so it costs more.
  constexpr double kStraight = 1.0, kTurn = 3.0;
  std::vector<std::array<std::uint8_t, 4>> split(n, {0, 0, 0, 0});
  std::vector<std::uint8_t> paired(n, 0);
  // Search state: (cell, edge it was entered through), 4 per cell.
  std::vector<std::int64_t> stamp(static_cast<std::size_t>(n) * 4, -1);
  std::vector<double> cost(static_cast<std::size_t>(n) * 4, 0.0);
  std::vector<std::int64_t> came_from(static_cast<std::size_t>(n) * 4, -1);
  std::vector<std::array<std::int64_t, 4>> merged;  // adjacent pairs merged outright
  std::vector<std::uint8_t> removed(n, 0);
  using Entry = std::pair<double, std::int64_t>;  // (cost, state)
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
  for (std::int64_t t = 0; t < n; ++t) {
    if (size_of(cells[t]) != 3 || paired[t]) continue;
    // Adjacent leftover triangle whose union with t is a convex quad: merge them.
    bool merged_with_neighbour = false;
    for (int k = 0; k < 3 && !merged_with_neighbour; ++k) {
      const auto d = link[t][k].cell;
      if (d < 0 || size_of(cells[d]) != 3 || paired[d]) continue;
      const auto& v = cells[t];
      const auto a = v[k], b = v[(k + 1) % 3], apex = v[(k + 2) % 3];
      std::int64_t e = -1;
      for (int j = 0; j < 3; ++j)
        if (cells[d][j] != a && cells[d][j] != b) e = cells[d][j];
      const std::array<std::int64_t, 4> q{a, e, b, apex};
      if (scaled_jacobian(mesh.xy[q[0]], mesh.xy[q[1]], mesh.xy[q[2]], mesh.xy[q[3]]) > 0.05) {
        merged.push_back(q);
        removed[t] = removed[d] = 1;
        paired[t] = paired[d] = 1;
        merged_with_neighbour = true;
      }
    }
    if (merged_with_neighbour) continue;

    // Dijkstra from t over (cell, entry edge) states; quads are crossed, a leftover
    // triangle not adjacent to t ends the search.
    heap = {};
    std::int64_t target_state = -1;
    for (int k = 0; k < 3; ++k) {
      const auto [d, dk] = link[t][k];
      if (d < 0 || size_of(cells[d]) != 4) continue;
      const auto s0 = d * 4 + dk;
      if (stamp[s0] == t && cost[s0] <= kStraight) continue;
      stamp[s0] = t;
      cost[s0] = kStraight;
      came_from[s0] = -1 - k;  // entered from t through t's edge k
      heap.push({kStraight, s0});
    }
    while (!heap.empty()) {
      const auto [c0, state] = heap.top();
      heap.pop();
      if (c0 > cost[state]) continue;
      const auto c = state / 4;
      const int in = static_cast<int>(state % 4);
      if (size_of(cells[c]) == 3) {
        target_state = state;
        break;
      }
      for (int k = 0; k < 4; ++k) {
        if (k == in) continue;
        const auto [d, dk] = link[c][k];
        if (d < 0 || d == t) continue;
        if (size_of(cells[d]) == 3 && paired[d]) continue;
        const double next = c0 + (k == (in + 2) % 4 ? kStraight : kTurn);
        const auto s1 = d * 4 + dk;
        if (stamp[s1] == t && cost[s1] <= next) continue;
        stamp[s1] = t;
        cost[s1] = next;
        came_from[s1] = state * 4 + k;  // from `state`, leaving through edge k
        heap.push({next, s1});
      }
    }
    if (target_state < 0)
      throw InternalError(fmt::format("mesher: leftover triangle {} has no partner to close with", t));
    const auto target = target_state / 4;
    paired[t] = paired[target] = 1;
    // Walk back, toggling the split flag of every edge crossed.
    for (auto state = target_state;;) {
      const auto c = state / 4;
      const int in = static_cast<int>(state % 4);
      split[c][in] ^= 1;
      const auto from = came_from[state];
      if (from < 0) {
        split[t][-1 - from] ^= 1;
        break;
      }
      const auto prev_state = from / 4;
      split[prev_state / 4][from % 4] ^= 1;
      state = prev_state;
    }
    ++fallback;
  }

  // Split points, shared by the two sides of an edge.
  std::vector<std::array<std::int64_t, 4>> mid(n, {-1, -1, -1, -1});
  auto& xy = mesh.xy;
  for (std::int64_t c = 0; c < n; ++c) {
    if (removed[c]) continue;
    const int s = size_of(cells[c]);
    for (int k = 0; k < s; ++k) {
      if (!split[c][k] || mid[c][k] >= 0) continue;
      const auto a = cells[c][k], b = cells[c][(k + 1) % s];
      Point m = 0.5 * (xy[a] + xy[b]);
      // Into the triangle side, if one side is a triangle.
      const auto [d, dk] = link[c][k];
      std::int64_t apex = -1;
      if (s == 3) apex = cells[c][(k + 2) % 3];
      else if (d >= 0 && size_of(cells[d]) == 3) apex = cells[d][(dk + 2) % 3];
      if (apex >= 0) m = m + 0.2 * (xy[apex] - m);
      const auto id = static_cast<std::int64_t>(xy.size());
      xy.push_back(m);
      mid[c][k] = id;
      if (d >= 0) mid[d][dk] = id;
    }
  }

  std::vector<std::array<std::int64_t, 4>> quads;
  quads.reserve(static_cast<std::size_t>(n) + merged.size());
  for (std::int64_t c = 0; c < n; ++c) {
    if (removed[c]) continue;
    const auto& v = cells[c];
    const auto& m = mid[c];
    if (size_of(v) == 3) {
      int k = 0;
      while (k < 3 && m[k] < 0) ++k;
      if (k == 3) throw InternalError(fmt::format("mesher: triangle {} was left unclosed", c));
      quads.push_back({v[k], m[k], v[(k + 1) % 3], v[(k + 2) % 3]});
      continue;
    }
    int count = 0;
    for (int k = 0; k < 4; ++k) count += m[k] >= 0;
    if (count == 0) {
      quads.push_back(v);
    } else if (count == 4) {
      const auto x = static_cast<std::int64_t>(xy.size());
      xy.push_back(0.25 * (xy[v[0]] + xy[v[1]] + xy[v[2]] + xy[v[3]]));
      for (int k = 0; k < 4; ++k) quads.push_back({v[k], m[k], x, m[(k + 3) % 4]});
    } else if (m[0] >= 0 && m[2] >= 0) {
      quads.push_back({v[0], m[0], m[2], v[3]});
      quads.push_back({m[0], v[1], v[2], m[2]});
    } else if (m[1] >= 0 && m[3] >= 0) {
      quads.push_back({v[1], m[1], m[3], v[0]});
      quads.push_back({m[1], v[2], v[3], m[3]});
    } else {
      // Two adjacent split edges k (A→B) and k+1 (B→C): three quads around X.
      int k = 0;
      while (!(m[k] >= 0 && m[(k + 1) % 4] >= 0)) ++k;
      const auto A = v[k], B = v[(k + 1) % 4], C = v[(k + 2) % 4], D = v[(k + 3) % 4];
      const auto m1 = m[k], m2 = m[(k + 1) % 4];
      const auto x = static_cast<std::int64_t>(xy.size());
      xy.push_back(0.25 * (xy[A] + xy[B] + xy[C] + xy[D]));
      quads.push_back({m1, B, m2, x});
      quads.push_back({A, m1, x, D});
      quads.push_back({x, m2, C, D});
    }
  }
  quads.insert(quads.end(), merged.begin(), merged.end());
  return quads;
}

}  // namespace paraquad::detail
