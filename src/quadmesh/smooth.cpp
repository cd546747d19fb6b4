// Mesher step 6b: Laplacian smoothing that never inverts a quad and never lowers the minimum SJ.
#include <algorithm>
#include <cmath>

#include "quadmesh/mesher.hpp"
#include "quadmesh/mesher_detail.hpp"
#include "quadmesh/quality.hpp"

namespace paraquad {

using detail::length;

std::int64_t smooth_mesh(QuadMesh& mesh, int iterations) {
  const auto nv = mesh.n_vertices();
  const detail::VertexQuads around = detail::vertex_quads(mesh);
  const auto& start = around.start;
  const auto& inc = around.quad;
  // Fixed vertices: those on the boundary.
  std::vector<std::uint8_t> fixed(nv, 0);
  if (!mesh.boundary_edges.empty()) {
    for (const auto& e : mesh.boundary_edges) fixed[e[0]] = fixed[e[1]] = 1;
  } else {
    std::vector<std::array<std::int64_t, 2>> edges;
    for (const auto& q : mesh.quads)
      for (int i = 0; i < 4; ++i)
        edges.push_back({std::min(q[i], q[(i + 1) % 4]), std::max(q[i], q[(i + 1) % 4])});
    std::sort(edges.begin(), edges.end());
    for (std::size_t i = 0; i < edges.size();) {
      std::size_t j = i;
      while (j < edges.size() && edges[j] == edges[i]) ++j;
      if (j - i == 1) fixed[edges[i][0]] = fixed[edges[i][1]] = 1;
      i = j;
    }
  }
  auto local_min = [&](std::int64_t v) { return detail::vertex_min_sj(mesh, around, v); };

  // Active set: the first pass visits every free vertex, later passes only the neighbours
  // of vertices that moved by more than a thousandth of their local edge length.
  std::vector<std::uint8_t> active(nv, 1), next_active(nv, 0);
  std::int64_t moves = 0;
  for (int it = 0; it < iterations; ++it) {
    std::int64_t moved_this_pass = 0;
    std::fill(next_active.begin(), next_active.end(), 0);
    for (std::int64_t v = 0; v < nv; ++v) {
      if (!active[v] || fixed[v] || start[v] == start[v + 1]) continue;
      // Edge neighbours of v: in each incident quad, the two vertices next to v.
      Point sum{};
      int count = 0;
      double edge = 0;
      for (auto i = start[v]; i < start[v + 1]; ++i) {
        const auto& q = mesh.quads[inc[i]];
        int k = 0;
        while (q[k] != v) ++k;
        const Point a = mesh.coords[q[(k + 1) % 4]], b = mesh.coords[q[(k + 3) % 4]];
        sum = sum + a + b;
        edge += length(a, mesh.coords[v]) + length(b, mesh.coords[v]);
        count += 2;
      }
      const Point old = mesh.coords[v];
      const Point target = (1.0 / count) * sum;
      if (length(old, target) < 1e-3 * edge / count) continue;
      const double before = local_min(v);
      const double floor = std::min(before, 0.5);
      bool kept = false;
      for (double step : {1.0, 0.5, 0.25}) {
        mesh.coords[v] = old + step * (target - old);
        const double after = local_min(v);
        if (after >= floor && after > 0) {
          kept = true;
          break;
        }
      }
      if (!kept) {
        mesh.coords[v] = old;
        continue;
      }
      ++moved_this_pass;
      for (auto i = start[v]; i < start[v + 1]; ++i)
        for (auto w : mesh.quads[inc[i]]) next_active[w] = 1;
    }
    moves += moved_this_pass;
    active.swap(next_active);
    if (moved_this_pass == 0) break;
  }
  return moves;
}

}  // namespace paraquad
