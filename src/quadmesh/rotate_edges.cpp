// Topological clean-up of a quad mesh by edge rotation (fewer irregular vertices).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "quadmesh/mesher.hpp"
#include "quadmesh/quality.hpp"

namespace paraquad {

std::int64_t rotate_edges(QuadMesh& mesh, int sweeps) {
  const auto nv = mesh.n_vertices();
  const auto nq = mesh.n_quads();
  auto& quads = mesh.quads;
  auto& xy = mesh.coords;

  // The regular quad count of every vertex: 4 inside, from the angle on the boundary.
  std::vector<std::int32_t> ideal(nv, 4), count(nv, 0);
  for (const auto& q : quads)
    for (auto v : q) ++count[v];
  {
    std::vector<std::int64_t> prev(nv, -1), next(nv, -1);
    for (const auto& e : mesh.boundary_edges) {
      next[e[0]] = e[1];
      prev[e[1]] = e[0];
    }
    for (std::int64_t v = 0; v < nv; ++v) {
      if (next[v] < 0 || prev[v] < 0) continue;
      const Point d1 = xy[prev[v]] - xy[v], d2 = xy[next[v]] - xy[v];
      const double ang = std::atan2(cross(d1, d2), dot(d1, d2));
      const double alpha = 2 * std::numbers::pi - (ang > 0 ? ang : ang + 2 * std::numbers::pi);
      ideal[v] = std::max(1, static_cast<int>(std::lround(alpha / (std::numbers::pi / 2))));
    }
  }
  auto sj = [&](const std::array<std::int64_t, 4>& q) {
    return scaled_jacobian(xy[q[0]], xy[q[1]], xy[q[2]], xy[q[3]]);
  };
  auto dev = [&](std::int64_t v, int delta) {
    const double d = count[v] + delta - ideal[v];
    return d * d;
  };

  // The half-edges (quad * 4 + k) bucketed by their smaller vertex (CSR), each bucket
  // sorted by (larger vertex, quad): the order of a sort of (lo, hi, quad) triples in 8
  // bytes per half-edge instead of 32 (4 since the lattice core made it the peak).
  // A half-edge's larger vertex is read from its quad: for a quad rotated in this sweep it
  // may differ from the sweep's start, but such a pair is skipped (touched) either way.
  // Half-edge ids q * 4 + k in 32 bits (the smoothing stage's largest array).
  if (nq >= (std::int64_t{1} << 30))
    throw std::length_error("mesher: 2^30 quads or more in one region (mesh it in parts, -k)");
  std::vector<std::int64_t> start(nv + 1);
  std::vector<std::uint32_t> half(static_cast<std::size_t>(nq) * 4);
  auto lo_of = [&](std::int64_t q, int k) { return std::min(quads[q][k], quads[q][(k + 1) % 4]); };
  auto hi_of = [&](std::int64_t qk) {
    const auto& q = quads[qk / 4];
    return std::max(q[qk % 4], q[(qk % 4 + 1) % 4]);
  };
  std::vector<std::uint8_t> touched(nq, 0);
  std::int64_t rotations = 0;
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    std::fill(start.begin(), start.end(), 0);
    for (std::int64_t q = 0; q < nq; ++q)
      for (int k = 0; k < 4; ++k) ++start[lo_of(q, k) + 1];
    for (std::int64_t x = 0; x < nv; ++x) start[x + 1] += start[x];
    for (std::int64_t q = 0; q < nq; ++q)
      for (int k = 0; k < 4; ++k)
        half[start[lo_of(q, k)]++] = static_cast<std::uint32_t>(q * 4 + k);
    for (std::int64_t x = nv; x > 0; --x) start[x] = start[x - 1];  // back to each first
    start[0] = 0;
    for (std::int64_t x = 0; x < nv; ++x)
      std::sort(half.begin() + start[x], half.begin() + start[x + 1],
                [&](std::uint32_t p, std::uint32_t r) {
                  const auto hp = hi_of(p), hr = hi_of(r);
                  return hp != hr ? hp < hr : p < r;
                });
    std::fill(touched.begin(), touched.end(), 0);
    std::int64_t done = 0;
    std::int64_t x = 0;  // the bucket of half[i]
    for (std::int64_t i = 0; i + 1 < nq * 4; ++i) {
      while (start[x + 1] <= i) ++x;
      if (i + 1 >= start[x + 1] || hi_of(half[i]) != hi_of(half[i + 1])) continue;
      const auto q1 = half[i] / 4, q2 = half[i + 1] / 4;
      if (touched[q1] || touched[q2]) continue;
      // Q1 = (u, v, a, b) and Q2 = (v, u, c, d), both counter-clockwise.
      const int k1 = static_cast<int>(half[i] % 4), k2 = static_cast<int>(half[i + 1] % 4);
      const auto u = quads[q1][k1], v = quads[q1][(k1 + 1) % 4];
      const auto a = quads[q1][(k1 + 2) % 4], b = quads[q1][(k1 + 3) % 4];
      if (quads[q2][k2] != v || quads[q2][(k2 + 1) % 4] != u) continue;  // orientation
      const auto c = quads[q2][(k2 + 2) % 4], d = quads[q2][(k2 + 3) % 4];
      if (a == c || a == d || b == c || b == d) continue;  // degenerate hexagon
      const double before = dev(u, 0) + dev(v, 0) + dev(a, 0) + dev(b, 0) + dev(c, 0) + dev(d, 0);
      // Rotation A: diagonal d-b, quads (d, v, a, b), (b, u, c, d).
      // Rotation B: diagonal c-a, quads (c, d, v, a), (a, b, u, c).
      const double ea = dev(u, -1) + dev(v, -1) + dev(a, 0) + dev(b, 1) + dev(c, 0) + dev(d, 1);
      const double eb = dev(u, -1) + dev(v, -1) + dev(a, 1) + dev(b, 0) + dev(c, 1) + dev(d, 0);
      if (!(ea < before) && !(eb < before)) continue;  // no gain: skip the quality tests
      const double old_min = std::min(sj(quads[q1]), sj(quads[q2]));
      const double floor = std::min(old_min, 0.35);
      const std::array<std::int64_t, 4> a1{d, v, a, b}, a2{b, u, c, d};
      const std::array<std::int64_t, 4> b1{c, d, v, a}, b2{a, b, u, c};
      const double sa = std::min(sj(a1), sj(a2)), sb = std::min(sj(b1), sj(b2));
      // Interior vertices keep at least 3 quads (a vertex of two quads is a reflex corner).
      auto keeps = [&](std::int64_t w) { return ideal[w] != 4 || count[w] - 1 >= 3; };
      if (!keeps(u) || !keeps(v)) continue;
      int choice = 0;
      double best = before;
      if (ea < best && sa >= floor && sa > 0) choice = 1, best = ea;
      if (eb < best && sb >= floor && sb > 0) choice = 2, best = eb;
      if (choice == 0) continue;
      if (choice == 1) {
        quads[q1] = a1;
        quads[q2] = a2;
        ++count[b];
        ++count[d];
      } else {
        quads[q1] = b1;
        quads[q2] = b2;
        ++count[a];
        ++count[c];
      }
      --count[u];
      --count[v];
      touched[q1] = touched[q2] = 1;
      ++done;
    }
    rotations += done;
    if (done == 0) break;
  }
  return rotations;
}

}  // namespace paraquad
