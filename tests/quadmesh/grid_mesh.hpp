// A hand-made quad mesh for the tests of the mesher's steps: an n × n grid of unit squares
// numbered as the mesher numbers its meshes (boundary vertices first, tagged).
#pragma once

#include <array>
#include <vector>

#include "quadmesh/quad_mesh.hpp"

namespace paraquad::testing {

/// An n × n grid of unit squares, counter-clockwise quads, boundary vertices tagged 1 and
/// listed first (as the mesher numbers them), boundary edges with the domain on the left.
inline QuadMesh grid(int n) {
  QuadMesh m;
  std::vector<std::int64_t> id((n + 1) * (n + 1), -1);
  auto at = [&](int i, int j) -> std::int64_t& { return id[j * (n + 1) + i]; };
  auto on_edge = [&](int i, int j) { return i == 0 || j == 0 || i == n || j == n; };
  // Boundary counter-clockwise from (0, 0), then the interior row by row.
  std::vector<std::array<int, 2>> ring;
  for (int i = 0; i < n; ++i) ring.push_back({i, 0});
  for (int j = 0; j < n; ++j) ring.push_back({n, j});
  for (int i = n; i > 0; --i) ring.push_back({i, n});
  for (int j = n; j > 0; --j) ring.push_back({0, j});
  for (auto [i, j] : ring) {
    at(i, j) = m.n_vertices();
    m.coords.push_back({double(i), double(j)});
    m.vertex_tag.push_back(1);
  }
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      if (!on_edge(i, j)) {
        at(i, j) = m.n_vertices();
        m.coords.push_back({double(i), double(j)});
        m.vertex_tag.push_back(0);
      }
  for (std::size_t k = 0; k < ring.size(); ++k) {
    const auto [i0, j0] = ring[k];
    const auto [i1, j1] = ring[(k + 1) % ring.size()];
    m.boundary_edges.push_back({at(i0, j0), at(i1, j1)});
    m.boundary_edge_tag.push_back(1);
    m.boundary_edge_ring.push_back(0);
  }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.quads.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
      m.quad_part.push_back(0);
    }
  return m;
}

}  // namespace paraquad::testing
