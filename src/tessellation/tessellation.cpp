// build_tessellation_edges: every directed ring edge matched with its twin through a hash map
// keyed by the sorted vertex pair; tessellation_area.
#include "tessellation/tessellation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "core/error.hpp"

namespace paraquad {

namespace {

struct PairHash {
  std::size_t operator()(const std::array<std::int64_t, 2>& k) const {
    // splitmix64 of the two ids: vertex ids of neighbouring edges are close together, so
    // std::hash of an integer (the identity) would cluster the buckets.
    auto mix = [](std::uint64_t z) {
      z += 0x9e3779b97f4a7c15ull;
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
      return z ^ (z >> 31);
    };
    return static_cast<std::size_t>(mix(static_cast<std::uint64_t>(k[0]) * 0x100000001b3ull ^
                                        mix(static_cast<std::uint64_t>(k[1]))));
  }
};

}  // namespace

// Input: a tessellation whose cells' rings (cell_ring_start, ring_start, ring_vertex) and
// vertices are set. Output: edge_vertices and edge_cells, replacing any previous ones.
// Throws InternalError for inconsistent offsets, vertex ids out of range, two equal
// consecutive ring vertices, or an edge with two cells on the same side (overlapping cells
// or a ring with the wrong orientation).
void build_tessellation_edges(Tessellation& t) {
  const std::int64_t n_cells = t.n_cells();
  const auto n_rings = static_cast<std::int64_t>(t.ring_start.size()) - 1;
  if (static_cast<std::int64_t>(t.cell_ring_start.size()) != n_cells + 1 || n_rings < 0 ||
      t.cell_ring_start.front() != 0 || t.cell_ring_start.back() != n_rings ||
      t.ring_start.front() != 0 ||
      t.ring_start.back() != static_cast<std::int64_t>(t.ring_vertex.size()))
    throw InternalError(fmt::format(
        "tessellation: inconsistent offsets ({} cells, {} cell ring offsets, {} ring offsets, "
        "{} ring vertices)",
        n_cells, t.cell_ring_start.size(), t.ring_start.size(), t.ring_vertex.size()));
  t.edge_vertices.clear();
  t.edge_cells.clear();
  t.edge_vertices.reserve(t.ring_vertex.size() / 2 + 16);
  t.edge_cells.reserve(t.ring_vertex.size() / 2 + 16);
  std::unordered_map<std::array<std::int64_t, 2>, std::int64_t, PairHash> index;
  index.reserve(t.ring_vertex.size() / 2 + 16);
  const std::int64_t nv = t.n_vertices();
  for (std::int64_t c = 0; c < n_cells; ++c) {
    for (auto r = t.cell_ring_start[c]; r < t.cell_ring_start[c + 1]; ++r) {
      const auto b = t.ring_start[r], e = t.ring_start[r + 1];
      if (e < b) throw InternalError(fmt::format("tessellation: ring {} has negative size", r));
      for (auto i = b; i < e; ++i) {
        const std::int64_t v0 = t.ring_vertex[i], v1 = t.ring_vertex[i + 1 == e ? b : i + 1];
        if (v0 < 0 || v0 >= nv || v1 < 0 || v1 >= nv)
          throw InternalError(fmt::format(
              "tessellation: cell {} ring {}: vertex id out of range [0, {})", c, r, nv));
        if (v0 == v1)
          throw InternalError(fmt::format(
              "tessellation: cell {} ring {}: vertex {} repeated consecutively", c, r, v0));
        const std::array<std::int64_t, 2> key{std::min(v0, v1), std::max(v0, v1)};
        const auto [it, inserted] = index.try_emplace(key, t.n_edges());
        if (inserted) {
          // A cell's rings keep its interior on their left (outer CCW, holes CW).
          t.edge_vertices.push_back({v0, v1});
          t.edge_cells.push_back({c, -1});
          continue;
        }
        const std::int64_t edge = it->second;
        const int side = t.edge_vertices[edge][0] == v0 ? 0 : 1;
        auto& slot = t.edge_cells[edge][side];
        if (slot != -1)
          throw InternalError(fmt::format(
              "tessellation: edge {} (vertices {} → {}) has cells {} and {} on its {} side: "
              "cells overlap or a ring is wrongly oriented",
              edge, t.edge_vertices[edge][0], t.edge_vertices[edge][1], slot, c,
              side == 0 ? "left" : "right"));
        slot = c;
      }
    }
  }
}

// Input: a tessellation with cell_area set. Output: the sum of the cells' areas, summed
// with Neumaier's compensation so that 10^6 cells lose no more than a rounding or two.
double tessellation_area(const Tessellation& t) {
  double sum = 0.0, comp = 0.0;
  for (const double a : t.cell_area) {
    const double s = sum + a;
    comp += std::fabs(sum) >= std::fabs(a) ? (sum - s) + a : (a - s) + sum;
    sum = s;
  }
  return sum + comp;
}

}  // namespace paraquad
