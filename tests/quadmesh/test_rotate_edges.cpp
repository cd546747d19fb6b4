// Tests of rotate_edges (rotate_edges.cpp): its sweeps after the first, which test only
// the edges near the last sweep's rotations (and those its own rotations reach further on),
// make exactly the rotations of full sweeps over every edge (its first sweep, called again
// and again) on meshes made irregular by random rotations.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "../support/random_regions.hpp"
#include "core/context.hpp"
#include "quadmesh/mesher.hpp"
#include "quadmesh/quality.hpp"

namespace paraquad {
namespace {

/// Full sweeps: rotate_edges with one sweep (every interior edge, in the order of a sort of
/// (smaller vertex, larger vertex, half-edge) made at its start), again until one rotates
/// nothing: what every sweep was before the sweeps near changes.
std::int64_t rotate_edges_full_sweeps(QuadMesh& mesh, int sweeps) {
  std::int64_t total = 0;
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    const auto done = rotate_edges(mesh, 1);
    total += done;
    if (done == 0) break;
  }
  return total;
}

/// `count` random rotations of interior edges (quads (u, v, a, b), (v, u, c, d) become
/// (d, v, a, b), (b, u, c, d)), with no test of quality: irregular vertices everywhere,
/// some quads inverted, the topology still conforming.
void scramble(QuadMesh& mesh, int count, std::mt19937_64& rng) {
  std::map<std::pair<std::int64_t, std::int64_t>, std::vector<std::pair<std::int64_t, int>>> at;
  auto rebuild = [&] {
    at.clear();
    for (std::int64_t q = 0; q < mesh.n_quads(); ++q)
      for (int k = 0; k < 4; ++k) {
        const auto a = mesh.quads[q][k], b = mesh.quads[q][(k + 1) % 4];
        at[{std::min(a, b), std::max(a, b)}].push_back({q, k});
      }
  };
  std::vector<std::int32_t> count_of(mesh.n_vertices(), 0);
  for (const auto& q : mesh.quads)
    for (auto v : q) ++count_of[v];
  for (int done = 0, tries = 0; done < count && tries < 100 * count; ++tries) {
    if (done % 50 == 0) rebuild();
    auto it = at.begin();
    std::advance(it, std::uniform_int_distribution<std::size_t>(0, at.size() - 1)(rng));
    if (it->second.size() != 2) continue;
    auto [q1, k1] = it->second[0];
    auto [q2, k2] = it->second[1];
    auto& A = mesh.quads[q1];
    auto& B = mesh.quads[q2];
    const auto u = A[k1], v = A[(k1 + 1) % 4], a = A[(k1 + 2) % 4], b = A[(k1 + 3) % 4];
    if (B[k2] != v || B[(k2 + 1) % 4] != u) continue;
    const auto c = B[(k2 + 2) % 4], d = B[(k2 + 3) % 4];
    if (a == c || a == d || b == c || b == d || count_of[u] <= 3 || count_of[v] <= 3) continue;
    if (mesh.vertex_tag[u] != 0 || mesh.vertex_tag[v] != 0) continue;
    A = {d, v, a, b};
    B = {b, u, c, d};
    --count_of[u], --count_of[v], ++count_of[b], ++count_of[d];
    ++done;
    rebuild();
  }
}

TEST(RotateEdges, SweepsNearChangesMakeTheRotationsOfFullSweeps) {
  std::mt19937_64 rng(17);
  int later_sweeps_rotated = 0;
  for (int k = 0; k < 12; ++k) {
    const Region region = testing::validated(
        testing::random_star_shape(rng, "star" + std::to_string(k), 10.0, 40, 160, 4));
    MeshOptions options;
    options.size = 0.4;
    MeshStats stats;
    QuadMesh mesh = mesh_region(region, options, Context{}, stats);
    scramble(mesh, static_cast<int>(mesh.n_quads() / 6), rng);
    QuadMesh full = mesh, once = mesh;
    const auto expected = rotate_edges_full_sweeps(full, 6);
    const auto got = rotate_edges(mesh, 6);
    EXPECT_EQ(got, expected) << region.source;
    EXPECT_EQ(mesh.quads, full.quads) << region.source;
    // Meshes where the sweeps after the first rotated (what is tested here).
    later_sweeps_rotated += expected > rotate_edges_full_sweeps(once, 1);
  }
  EXPECT_GE(later_sweeps_rotated, 6);
}

}  // namespace
}  // namespace paraquad
