// build_dual_graph: the CSR dual graph of a tessellation, by sorting one (node, neighbour,
// edge) record per direction of every interior edge.
#include "tessellation/dual_graph.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>

#include "core/error.hpp"

namespace paraquad {

// Input: a tessellation with its edges built (build_tessellation_edges). Output: its dual
// graph (see DualGraph). The result depends only on the tessellation: arcs come out in
// (node, neighbour) order and each arc's weight is summed over its edges in increasing edge
// id, the same order for both directions, so the two directions carry bitwise equal weights.
// Throws InternalError when edge_cells refers to a cell that does not exist.
DualGraph build_dual_graph(const Tessellation& t) {
  const std::int64_t n = t.n_cells(), ne = t.n_edges();
  if (static_cast<std::int64_t>(t.edge_cells.size()) != ne)
    throw InternalError(
        fmt::format("dual graph: {} edges but {} edge cell pairs", ne, t.edge_cells.size()));
  DualGraph g;
  g.node_weight = t.cell_area;
  g.node_boundary_length.assign(static_cast<std::size_t>(n), 0.0);

  // (node, neighbour, edge) for both directions of every edge between two distinct cells.
  std::vector<std::array<std::int64_t, 3>> half;
  half.reserve(static_cast<std::size_t>(2 * ne));
  for (std::int64_t e = 0; e < ne; ++e) {
    const auto [a, b] = t.edge_cells[e];
    if (a < -1 || a >= n || b < -1 || b >= n || (a == -1 && b == -1))
      throw InternalError(
          fmt::format("dual graph: edge {} has cells ({}, {}), outside [0, {})", e, a, b, n));
    const double len = t.edge_length(e);
    if (!(len > 0.0)) continue;  // a zero-length edge joins nothing and bounds nothing
    if (a == -1 || b == -1) {
      g.node_boundary_length[a == -1 ? b : a] += len;
      continue;
    }
    if (a == b) continue;  // a slit inside one cell: no self-loops
    half.push_back({a, b, e});
    half.push_back({b, a, e});
  }
  std::sort(half.begin(), half.end());

  g.arc_start.assign(static_cast<std::size_t>(n) + 1, 0);
  g.arc_edge_start.push_back(0);
  for (std::size_t i = 0; i < half.size();) {
    const auto u = half[i][0], v = half[i][1];
    double w = 0.0;
    for (; i < half.size() && half[i][0] == u && half[i][1] == v; ++i) {
      w += t.edge_length(half[i][2]);
      g.arc_edges.push_back(half[i][2]);
    }
    g.adjacency.push_back(v);
    g.arc_weight.push_back(w);
    g.arc_edge_start.push_back(static_cast<std::int64_t>(g.arc_edges.size()));
    ++g.arc_start[u + 1];
  }
  for (std::int64_t u = 0; u < n; ++u) g.arc_start[u + 1] += g.arc_start[u];
  return g;
}

}  // namespace paraquad
