// Mesher step 4: triangles merged in pairs into quads, front by front from the boundary.
#include <algorithm>
#include <deque>

#include "quadmesh/mesher_detail.hpp"
#include "quadmesh/quality.hpp"

namespace paraquad::detail {

MixedMesh merge_triangles(Triangulation&& t, double min_sj) {
  const auto n = static_cast<std::int64_t>(t.tri.size());
  // Every interior edge is a candidate quad; the front nearest the boundary goes first and,
  // within a front, the best quad first (the order is total, so the result is deterministic).
  // 16 bytes each (the edge as f * 3 + i): with ~3 per quad they are this step's largest
  // array, alive beside the whole triangulation.
  struct Candidate {
    std::int32_t layer;
    float sj;
    std::int64_t edge;  // f * 3 + i: edge i of triangle f
  };
  auto quad_of = [&](std::int64_t f, int i) {
    const auto& v = t.tri[f];
    const auto g = t.nbr[f][i];
    const auto a = v[i], b = v[(i + 1) % 3], c = v[(i + 2) % 3];
    std::int64_t d = -1;
    for (auto w : t.tri[g])
      if (w != a && w != b) d = w;
    return std::array<std::int64_t, 4>{a, d, b, c};
  };
  std::vector<Candidate> candidates;
  {
    // Fronts: breadth-first layers of triangles, layer 0 touching the boundary.
    std::vector<std::int32_t> layer(n, -1);
    std::deque<std::int64_t> queue;
    for (std::int64_t f = 0; f < n; ++f)
      for (int i = 0; i < 3; ++i)
        if (t.nbr[f][i] < 0 && layer[f] < 0) {
          layer[f] = 0;
          queue.push_back(f);
        }
    while (!queue.empty()) {
      const auto f = queue.front();
      queue.pop_front();
      for (int i = 0; i < 3; ++i) {
        const auto g = t.nbr[f][i];
        if (g >= 0 && layer[g] < 0) {
          layer[g] = layer[f] + 1;
          queue.push_back(g);
        }
      }
    }
    candidates.reserve(static_cast<std::size_t>(n) * 3 / 2);
    for (std::int64_t f = 0; f < n; ++f)
      for (int i = 0; i < 3; ++i) {
        const auto g = t.nbr[f][i];
        if (g < f) continue;  // each interior edge once; boundary edges (-1) skipped
        const auto q = quad_of(f, i);
        const double sj = scaled_jacobian(t.xy[q[0]], t.xy[q[1]], t.xy[q[2]], t.xy[q[3]]);
        if (sj < min_sj) continue;
        candidates.push_back({std::min(layer[f], layer[g]), static_cast<float>(sj), f * 3 + i});
      }
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) {
    if (x.layer != y.layer) return x.layer < y.layer;
    if (x.sj != y.sj) return x.sj > y.sj;
    return x.edge < y.edge;
  });

  // The greedy choice needs only a flag per triangle; the cell of each triangle and where
  // its edges went (for the links) are filled in once the candidates are freed.
  std::vector<std::int64_t> merged;  // per quad cell, the candidate edge it was made across
  {
    std::vector<std::uint8_t> taken(n, 0);
    merged.reserve(static_cast<std::size_t>(n / 2));
    for (const auto& c : candidates) {
      const auto f = c.edge / 3;
      const auto g = t.nbr[f][c.edge % 3];
      if (taken[f] || taken[g]) continue;
      taken[f] = taken[g] = 1;
      merged.push_back(c.edge);
    }
  }
  release(candidates);
  std::vector<std::int64_t> cell_of(n, -1);
  std::vector<std::array<std::int8_t, 3>> local_edge(n, {-1, -1, -1});
  for (std::size_t id = 0; id < merged.size(); ++id) {
    const auto f = merged[id] / 3;
    const int i = static_cast<int>(merged[id] % 3);
    const auto g = t.nbr[f][i];
    cell_of[f] = cell_of[g] = static_cast<std::int64_t>(id);
    // Quad (a, d, b, c): edges a-d and d-b come from g, b-c and c-a from f.
    local_edge[f][(i + 1) % 3] = 2;  // b -> c
    local_edge[f][(i + 2) % 3] = 3;  // c -> a
    int j = 0;                       // g's edge (b, a)
    while (t.nbr[g][j] != f) ++j;
    local_edge[g][(j + 1) % 3] = 0;  // a -> d
    local_edge[g][(j + 2) % 3] = 1;  // d -> b
  }

  MixedMesh out;
  out.cells.reserve(static_cast<std::size_t>(n) - merged.size());
  for (const auto e : merged) out.cells.push_back(quad_of(e / 3, static_cast<int>(e % 3)));
  release(merged);
  for (std::int64_t f = 0; f < n; ++f)
    if (cell_of[f] < 0) {
      cell_of[f] = static_cast<std::int64_t>(out.cells.size());
      out.cells.push_back({t.tri[f][0], t.tri[f][1], t.tri[f][2], -1});
      local_edge[f] = {0, 1, 2};
    }
  release(t.tri);
  out.link.assign(out.cells.size(), {});
  for (std::int64_t f = 0; f < n; ++f)
    for (int i = 0; i < 3; ++i) {
      const auto k = local_edge[f][i];
      const auto g = t.nbr[f][i];
      if (k < 0 || g < 0) continue;  // the diagonal inside a quad, or the boundary
      int j = 0;
      while (t.nbr[g][j] != f) ++j;
      out.link[cell_of[f]][k] = {cell_of[g], local_edge[g][j]};
    }
  release(t.nbr);
  out.xy = std::move(t.xy);  // with its spare capacity for the closure's split points
  return out;
}

}  // namespace paraquad::detail
