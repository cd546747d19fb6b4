// paraquad — parts that touch themselves at a vertex, found and undone (part_geometry.hpp).
//
// Around every vertex the cells are put in counter-clockwise order (each cell's wedge runs
// from its edge to the next ring vertex round to its edge from the previous one, the cell on
// the left of its rings), with the outside of the region as a gap. A part with two runs in
// that order is pinched there.
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "partition/part_geometry.hpp"

namespace paraquad {
namespace {

/// Per vertex, the cells around it counter-clockwise, -1 standing for the outside (CSR).
struct VertexFans {
  std::vector<std::int64_t> start;  ///< n_vertices + 1 offsets
  std::vector<std::int64_t> cell;   ///< cell per wedge, -1 for a gap to the outside
};

VertexFans vertex_fans(const Tessellation& t) {
  // One wedge per ring occurrence: {vertex, next ring vertex, previous ring vertex, cell}.
  std::vector<std::array<std::int64_t, 4>> wedge;
  for (std::int64_t c = 0; c < t.n_cells(); ++c)
    for (auto r = t.cell_ring_start[c]; r < t.cell_ring_start[c + 1]; ++r) {
      const auto b = t.ring_start[r], n = t.ring_start[r + 1] - b;
      for (std::int64_t i = 0; i < n; ++i)
        wedge.push_back({t.ring_vertex[b + i], t.ring_vertex[b + (i + 1) % n],
                         t.ring_vertex[b + (i + n - 1) % n], c});
    }
  std::sort(wedge.begin(), wedge.end());
  VertexFans fans;
  fans.start.assign(t.n_vertices() + 1, 0);
  std::vector<std::uint8_t> used;
  for (std::size_t g0 = 0; g0 < wedge.size();) {
    std::size_t g1 = g0;
    while (g1 < wedge.size() && wedge[g1][0] == wedge[g0][0]) ++g1;
    const auto v = wedge[g0][0];
    fans.start[v + 1] = static_cast<std::int64_t>(g1 - g0);  // wedges; gaps added below
    const std::size_t m = g1 - g0;
    used.assign(m, 0);
    // The wedge after w (counter-clockwise) starts on the edge where w ends: next == w.prev.
    auto after = [&](std::size_t w) -> std::size_t {
      const auto to = wedge[g0 + w][2];
      auto it = std::lower_bound(
          wedge.begin() + static_cast<std::ptrdiff_t>(g0),
          wedge.begin() + static_cast<std::ptrdiff_t>(g1), std::array<std::int64_t, 4>{v, to, -1, -1});
      if (it != wedge.begin() + static_cast<std::ptrdiff_t>(g1) && (*it)[1] == to)
        return static_cast<std::size_t>(it - wedge.begin()) - g0;
      return m;
    };
    std::vector<std::uint8_t> has_before(m, 0);
    for (std::size_t w = 0; w < m; ++w)
      if (const auto a = after(w); a < m) has_before[a] = 1;
    std::int64_t gaps = 0;
    // Chains after a gap first (boundary vertices), then closed fans.
    for (const bool from_gap : {true, false})
      for (std::size_t s = 0; s < m; ++s) {
        if (used[s] || (from_gap && has_before[s])) continue;
        for (std::size_t w = s; w < m && !used[w]; w = after(w)) {
          used[w] = 1;
          fans.cell.push_back(wedge[g0 + w][3]);
        }
        if (from_gap) {
          fans.cell.push_back(-1);
          ++gaps;
        }
      }
    fans.start[v + 1] += gaps;
    g0 = g1;
  }
  for (std::size_t v = 0; v + 1 < fans.start.size(); ++v) fans.start[v + 1] += fans.start[v];
  return fans;
}

/// Maximal cyclic runs of equal parts in a fan: {first wedge, length, part} (part -1: outside).
std::vector<std::array<std::int64_t, 3>> fan_runs(const std::vector<std::int32_t>& parts) {
  const auto m = static_cast<std::int64_t>(parts.size());
  std::vector<std::array<std::int64_t, 3>> runs;
  if (m == 0) return runs;
  std::int64_t s0 = 0;  // a wedge where a run starts
  while (s0 < m && parts[s0] == parts[(s0 + m - 1) % m]) ++s0;
  if (s0 == m) return {{0, m, parts[0]}};
  for (std::int64_t i = 0; i < m;) {
    const auto at = (s0 + i) % m;
    std::int64_t len = 1;
    while (i + len < m && parts[(s0 + i + len) % m] == parts[at]) ++len;
    runs.push_back({at, len, parts[at]});
    i += len;
  }
  return runs;
}

std::vector<std::int32_t> fan_parts(const VertexFans& fans, std::int64_t v,
                                    const Partition& partition) {
  std::vector<std::int32_t> parts;
  for (auto w = fans.start[v]; w < fans.start[v + 1]; ++w)
    parts.push_back(fans.cell[w] < 0 ? -1 : partition.part[fans.cell[w]]);
  return parts;
}

/// The part pinched at a fan (the smallest id with two runs), or -1.
std::int32_t pinched_part(const std::vector<std::array<std::int64_t, 3>>& runs) {
  std::int32_t best = -1;
  for (std::size_t i = 0; i < runs.size(); ++i)
    for (std::size_t j = i + 1; j < runs.size(); ++j)
      if (runs[i][2] >= 0 && runs[i][2] == runs[j][2] && (best < 0 || runs[i][2] < best))
        best = static_cast<std::int32_t>(runs[i][2]);
  return best;
}

}  // namespace

std::vector<std::int64_t> pinched_part_vertices(const Tessellation& tessellation,
                                                const Partition& partition) {
  const VertexFans fans = vertex_fans(tessellation);
  std::vector<std::int64_t> out;
  for (std::int64_t v = 0; v < tessellation.n_vertices(); ++v)
    if (fans.start[v + 1] - fans.start[v] >= 3 &&
        pinched_part(fan_runs(fan_parts(fans, v, partition))) >= 0)
      out.push_back(v);
  return out;
}

std::int64_t repair_pinched_parts(const Tessellation& t, const DualGraph& graph,
                                  Partition& partition) {
  const VertexFans fans = vertex_fans(t);
  std::vector<std::int64_t> part_size(partition.k, 0);
  for (const auto p : partition.part) ++part_size[p];
  // Scratch for the connectivity test.
  std::vector<std::uint8_t> leaving(t.n_cells(), 0);
  std::vector<std::int32_t> piece(t.n_cells(), -1);
  std::vector<std::int64_t> stack;
  // Part q without `cells`: false when nothing would be left; else `extra` gets the cells of
  // every piece but the largest (by area; ties: the one holding the smallest cell id), cut
  // off from the rest by the move. They go with the move: each touches a moved cell, so the
  // receiver stays one piece, and so does q.
  auto cut_off = [&](std::int32_t q, const std::vector<std::int64_t>& cells,
                     std::vector<std::int64_t>& extra) {
    extra.clear();
    std::int64_t leave = 0;
    for (const auto c : cells)
      if (partition.part[c] == q && !leaving[c]) leaving[c] = 1, ++leave;
    bool ok = part_size[q] > leave;
    if (ok) {
      std::vector<double> piece_area;
      std::vector<std::int64_t> members;
      for (std::int64_t c0 = 0; c0 < t.n_cells(); ++c0) {
        if (partition.part[c0] != q || leaving[c0] || piece[c0] >= 0) continue;
        const auto id = static_cast<std::int32_t>(piece_area.size());
        piece_area.push_back(0.0);
        piece[c0] = id;
        stack.assign(1, c0);
        while (!stack.empty()) {
          const auto c = stack.back();
          stack.pop_back();
          members.push_back(c);
          piece_area[id] += graph.node_weight[c];
          for (auto k = graph.arc_start[c]; k < graph.arc_start[c + 1]; ++k) {
            const auto u = graph.adjacency[k];
            if (partition.part[u] != q || leaving[u] || piece[u] >= 0) continue;
            piece[u] = id;
            stack.push_back(u);
          }
        }
      }
      std::int32_t keep = 0;
      for (std::size_t i = 1; i < piece_area.size(); ++i)
        if (piece_area[i] > piece_area[keep]) keep = static_cast<std::int32_t>(i);
      for (const auto c : members) {
        if (piece[c] != keep) extra.push_back(c);
        piece[c] = -1;
      }
      std::sort(extra.begin(), extra.end());
    }
    for (const auto c : cells) leaving[c] = 0;
    return ok;
  };

  std::int64_t moved = 0;
  for (int pass = 0; pass < 8; ++pass) {
    bool changed = false;
    for (std::int64_t v = 0; v < t.n_vertices(); ++v) {
      const auto m = fans.start[v + 1] - fans.start[v];
      if (m < 3) continue;
      const auto runs = fan_runs(fan_parts(fans, v, partition));
      const std::int32_t p = pinched_part(runs);
      if (p < 0) continue;
      // Candidate moves: {cells, receiving part}.
      struct Move {
        std::vector<std::int64_t> cells;
        std::int32_t to;
      };
      std::vector<Move> moves;
      auto wedge_cell = [&](std::int64_t w) { return fans.cell[fans.start[v] + (w % m)]; };
      const auto nr = static_cast<std::int64_t>(runs.size());
      for (std::int64_t i = 0; i < nr; ++i) {
        if (runs[i][2] != p) continue;
        // The gap after this run, up to p's next run: to p, when it holds no outside.
        {
          Move fill{{}, p};
          bool inside = true;
          for (std::int64_t j = (i + 1) % nr; runs[j][2] != p; j = (j + 1) % nr) {
            if (runs[j][2] < 0) inside = false;
            for (std::int64_t w = runs[j][0]; w < runs[j][0] + runs[j][1]; ++w)
              fill.cells.push_back(wedge_cell(w));
          }
          if (inside && !fill.cells.empty()) moves.push_back(std::move(fill));
        }
        // This run, to the part before it or after it.
        for (const auto side : {(i + nr - 1) % nr, (i + 1) % nr}) {
          if (runs[side][2] < 0) continue;
          Move give{{}, static_cast<std::int32_t>(runs[side][2])};
          for (std::int64_t w = runs[i][0]; w < runs[i][0] + runs[i][1]; ++w)
            give.cells.push_back(wedge_cell(w));
          moves.push_back(std::move(give));
        }
      }
      std::int64_t best = -1;
      double best_area = 0.0;
      std::vector<std::int64_t> extra;
      for (std::size_t i = 0; i < moves.size(); ++i) {
        std::vector<std::int32_t> losers;
        for (const auto c : moves[i].cells)
          if (partition.part[c] != moves[i].to &&
              std::find(losers.begin(), losers.end(), partition.part[c]) == losers.end())
            losers.push_back(partition.part[c]);
        std::sort(losers.begin(), losers.end());
        bool ok = true;
        std::vector<std::int64_t> with = moves[i].cells;
        for (const auto q : losers) {
          ok = ok && cut_off(q, moves[i].cells, extra);
          with.insert(with.end(), extra.begin(), extra.end());
        }
        if (!ok) continue;
        double area = 0.0;
        for (const auto c : with) area += graph.node_weight[c];
        if (best >= 0 && !(area < best_area)) continue;
        moves[i].cells = std::move(with);
        best = static_cast<std::int64_t>(i), best_area = area;
      }
      if (best < 0) continue;
      for (const auto c : moves[best].cells) {
        if (partition.part[c] == moves[best].to) continue;
        --part_size[partition.part[c]];
        partition.part[c] = moves[best].to;
        ++part_size[moves[best].to];
        ++moved;
      }
      changed = true;
    }
    if (!changed) break;
  }
  return moved;
}

}  // namespace paraquad
