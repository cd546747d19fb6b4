// Mesher step 6b: the worst quads, improved by moving their free vertices (pattern search
// on the smallest scaled Jacobian around each vertex). Never lowers any vertex's local
// minimum, so the mesh minimum never falls and nothing is inverted.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "quadmesh/mesher.hpp"
#include "quadmesh/mesher_detail.hpp"
#include "quadmesh/quality.hpp"

namespace paraquad {

std::int64_t optimize_quads(QuadMesh& mesh, double below, int sweeps) {
  const auto nv = mesh.n_vertices();
  const auto nq = mesh.n_quads();
  const detail::VertexQuads around = detail::vertex_quads(mesh);
  const std::vector<std::int64_t>&start = around.start, &inc = around.quad;
  std::vector<std::uint8_t> fixed(nv, 0);
  for (const auto& e : mesh.boundary_edges) fixed[e[0]] = fixed[e[1]] = 1;
  auto quad_sj = [&](std::int64_t q) {
    const auto& v = mesh.quads[q];
    return scaled_jacobian(mesh.coords[v[0]], mesh.coords[v[1]], mesh.coords[v[2]],
                           mesh.coords[v[3]]);
  };
  auto local_min = [&](std::int64_t v) {
    double m = INFINITY;
    for (auto i = start[v]; i < start[v + 1]; ++i) m = std::min(m, quad_sj(inc[i]));
    return m;
  };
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
          if (w != v) edge += distance(mesh.coords[w], mesh.coords[v]), ++count;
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
