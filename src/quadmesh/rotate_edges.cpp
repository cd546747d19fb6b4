// Mesher step 6a: topological clean-up of a quad mesh by edge rotation (fewer irregular vertices).
#include <algorithm>
#include <boost/container/small_vector.hpp>
#include <cmath>
#include <numbers>
#include <queue>
#include <stdexcept>
#include <unordered_map>

#include "quadmesh/mesher.hpp"
#include "quadmesh/mesher_detail.hpp"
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

  // One interior edge, as its two half-edges (quad * 4 + k, the smaller first): rotated
  // when that lowers the squared deviation of the six hexagon vertices' counts from their
  // ideal and leaves both quads at least min(their SJ, 0.35). Its six vertices then go to
  // `changed`.
  std::vector<std::uint8_t> touched(nq, 0);
  std::vector<std::int64_t> touched_quads, changed;
  auto try_rotate = [&](std::uint32_t h1, std::uint32_t h2) {
    const auto q1 = h1 / 4, q2 = h2 / 4;
    // Q1 = (u, v, a, b) and Q2 = (v, u, c, d), both counter-clockwise.
    const int k1 = static_cast<int>(h1 % 4), k2 = static_cast<int>(h2 % 4);
    const auto u = quads[q1][k1], v = quads[q1][(k1 + 1) % 4];
    const auto a = quads[q1][(k1 + 2) % 4], b = quads[q1][(k1 + 3) % 4];
    if (quads[q2][k2] != v || quads[q2][(k2 + 1) % 4] != u) return false;  // orientation
    const auto c = quads[q2][(k2 + 2) % 4], d = quads[q2][(k2 + 3) % 4];
    if (a == c || a == d || b == c || b == d) return false;  // degenerate hexagon
    const double before = dev(u, 0) + dev(v, 0) + dev(a, 0) + dev(b, 0) + dev(c, 0) + dev(d, 0);
    // Rotation A: diagonal d-b, quads (d, v, a, b), (b, u, c, d).
    // Rotation B: diagonal c-a, quads (c, d, v, a), (a, b, u, c).
    const double ea = dev(u, -1) + dev(v, -1) + dev(a, 0) + dev(b, 1) + dev(c, 0) + dev(d, 1);
    const double eb = dev(u, -1) + dev(v, -1) + dev(a, 1) + dev(b, 0) + dev(c, 1) + dev(d, 0);
    if (!(ea < before) && !(eb < before)) return false;  // no gain: skip the quality tests
    const double old_min = std::min(sj(quads[q1]), sj(quads[q2]));
    const double floor = std::min(old_min, 0.35);
    const std::array<std::int64_t, 4> a1{d, v, a, b}, a2{b, u, c, d};
    const std::array<std::int64_t, 4> b1{c, d, v, a}, b2{a, b, u, c};
    const double sa = std::min(sj(a1), sj(a2)), sb = std::min(sj(b1), sj(b2));
    // Interior vertices keep at least 3 quads (a vertex of two quads is a reflex corner).
    auto keeps = [&](std::int64_t w) { return ideal[w] != 4 || count[w] - 1 >= 3; };
    if (!keeps(u) || !keeps(v)) return false;
    int choice = 0;
    double best = before;
    if (ea < best && sa >= floor && sa > 0) choice = 1, best = ea;
    if (eb < best && sb >= floor && sb > 0) choice = 2, best = eb;
    if (choice == 0) return false;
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
    touched_quads.push_back(q1);
    touched_quads.push_back(q2);
    changed.insert(changed.end(), {u, v, a, b, c, d});
    return true;
  };

  // Sweep 1 over every edge. The half-edges (quad * 4 + k) bucketed by their smaller
  // vertex (CSR), each bucket sorted by (larger vertex, quad): the order of a sort of
  // (lo, hi, quad) triples in 8 bytes per half-edge instead of 32 (4 since the lattice core
  // made it the peak). A half-edge's larger vertex is read from its quad: for a quad
  // rotated in this sweep it may differ from the sweep's start, but such a pair is skipped
  // (touched) either way. Half-edge ids q * 4 + k in 32 bits (the smoothing stage's
  // largest array).
  if (nq >= (std::int64_t{1} << 30))
    throw std::length_error("mesher: 2^30 quads or more in one region (mesh it in parts, -k)");
  std::int64_t rotations = 0;
  if (sweeps < 1) return 0;
  {
    std::vector<std::int64_t> start(nv + 1, 0);
    std::vector<std::uint32_t> half(static_cast<std::size_t>(nq) * 4);
    auto lo_of = [&](std::int64_t q, int k) {
      return std::min(quads[q][k], quads[q][(k + 1) % 4]);
    };
    auto hi_of = [&](std::int64_t qk) {
      const auto& q = quads[qk / 4];
      return std::max(q[qk % 4], q[(qk % 4 + 1) % 4]);
    };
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
    std::int64_t x = 0;  // the bucket of half[i]
    for (std::int64_t i = 0; i + 1 < nq * 4; ++i) {
      while (start[x + 1] <= i) ++x;
      if (i + 1 >= start[x + 1] || hi_of(half[i]) != hi_of(half[i + 1])) continue;
      if (touched[half[i] / 4] || touched[half[i + 1] / 4]) continue;
      rotations += try_rotate(half[i], half[i + 1]);
    }
  }
  if (rotations == 0 || sweeps == 1) return rotations;
  // The sweep's half-edges back to the system before the quads around each vertex are made
  // (else they are made beside the freed pages, above the clean-up's peak).
  detail::trim_heap(nv, kMeshTrimHeapPoints);

  // Sweeps 2 and on, over the edges whose outcome can differ from the sweep before: an
  // edge's test reads its two quads and the counts of their corners, so only the edges of
  // the quads around a vertex of a rotation (since that edge was last tested) can change.
  // They are tested in the full sweep's order (by smaller, then larger vertex, then
  // half-edge), those that a rotation of this sweep reaches further on in it as well: the
  // same rotations as full sweeps (the Gulf of Mexico at 2 km: 9 000 rotations in sweep 1,
  // 500 in the four after, which rebuilt and sorted 2.3 million half-edges each).
  // The quads around each vertex: as after sweep 1, and the quads each vertex joined since.
  const auto base = detail::vertex_quads(mesh);
  // Sweep 1's new quads are in `base` already: only later sweeps' go to `joined`.
  for (const auto q : touched_quads) touched[q] = 0;
  touched_quads.clear();
  std::unordered_map<std::int64_t, boost::container::small_vector<std::int32_t, 4>> joined;
  auto has = [&](std::int64_t q, std::int64_t w) {
    const auto& quad = quads[q];
    return quad[0] == w || quad[1] == w || quad[2] == w || quad[3] == w;
  };
  boost::container::small_vector<std::int32_t, 16> around;
  auto quads_around = [&](std::int64_t w) {
    around.clear();
    for (auto i = base.start[w]; i < base.start[w + 1]; ++i)
      if (has(base.quad[i], w)) around.push_back(base.quad[i]);
    if (const auto it = joined.find(w); it != joined.end())
      for (auto q : it->second)
        if (has(q, w) && std::find(around.begin(), around.end(), q) == around.end())
          around.push_back(q);
  };
  // An edge as (smaller vertex) << 32 | larger vertex: the full sweep's order (8 bytes).
  using Edge = std::uint64_t;
  auto lo_of_edge = [](Edge e) { return static_cast<std::int64_t>(e >> 32); };
  auto hi_of_edge = [](Edge e) { return static_cast<std::int64_t>(e & 0xffffffffu); };
  auto edges_of = [&](std::int64_t q, auto&& emit) {
    for (int k = 0; k < 4; ++k) {
      const auto p = quads[q][k], r = quads[q][(k + 1) % 4];
      emit(static_cast<Edge>(std::min(p, r)) << 32 | static_cast<Edge>(std::max(p, r)));
    }
  };
  std::priority_queue<Edge, std::vector<Edge>, std::greater<>> pending;
  std::vector<std::int64_t> reach;  // the vertices of the last sweep's rotations
  std::vector<std::uint8_t> dirty(nq, 0);
  std::vector<std::int64_t> dirty_quads;
  std::vector<Edge> sorted;
  boost::container::small_vector<std::uint32_t, 4> halves;
  for (int sweep = 1; sweep < sweeps; ++sweep) {
    // The new quads of the last sweep's rotations, for quads_around.
    for (std::size_t r = 0; r < touched_quads.size(); ++r) {
      const auto q = touched_quads[r];
      for (auto w : quads[q]) {
        auto& list = joined[w];
        if (std::find(list.begin(), list.end(), q) == list.end())
          list.push_back(static_cast<std::int32_t>(q));
      }
      touched[q] = 0;
    }
    touched_quads.clear();
    reach.swap(changed);
    changed.clear();
    std::sort(reach.begin(), reach.end());
    reach.erase(std::unique(reach.begin(), reach.end()), reach.end());
    // The sweep's edges: those of the quads around them (each quad once), sorted; those
    // that its own rotations reach come through `pending` (few), merged in order.
    for (auto w : reach) {
      quads_around(w);
      for (auto q : around)
        if (!dirty[q]) dirty[q] = 1, dirty_quads.push_back(q);
    }
    sorted.clear();
    for (const auto q : dirty_quads) {
      edges_of(q, [&](Edge e) { sorted.push_back(e); });
      dirty[q] = 0;
    }
    dirty_quads.clear();
    std::sort(sorted.begin(), sorted.end());
    sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
    std::size_t next_sorted = 0;
    std::int64_t done = 0;
    Edge last = ~Edge{0};
    while (next_sorted < sorted.size() || !pending.empty()) {
      Edge e = 0;
      if (pending.empty() || (next_sorted < sorted.size() && sorted[next_sorted] < pending.top())) {
        e = sorted[next_sorted++];
      } else {
        e = pending.top();
        pending.pop();
      }
      if (e == last) continue;
      last = e;
      // Its half-edges, ascending, from the quads around its smaller vertex.
      halves.clear();
      quads_around(lo_of_edge(e));
      for (auto q : around)
        for (int k = 0; k < 4; ++k) {
          const auto p = quads[q][k], r = quads[q][(k + 1) % 4];
          if (std::min(p, r) == lo_of_edge(e) && std::max(p, r) == hi_of_edge(e))
            halves.push_back(static_cast<std::uint32_t>(q * 4 + k));
        }
      std::sort(halves.begin(), halves.end());
      for (std::size_t i = 0; i + 1 < halves.size(); ++i) {
        if (touched[halves[i] / 4] || touched[halves[i + 1] / 4]) continue;
        const auto before = changed.size();
        if (!try_rotate(halves[i], halves[i + 1])) continue;
        ++done;
        // The edges further on in this sweep that the rotation reaches (a full sweep tests
        // them after it; rare: neither the Gulf of Mexico nor RotateEdges' scrambled meshes
        // rotate one of them, but without them the order would be the full sweeps' only
        // in practice).
        // The quads around w: quads_around's (`around` is free again here) and the two
        // just rotated, which join `joined` only at the next sweep.
        auto push_later = [&](std::int64_t q) {
          edges_of(q, [&](Edge f) {
            if (f > e) pending.push(f);
          });
        };
        for (auto j = before; j < changed.size(); ++j) {
          const auto w = changed[j];
          quads_around(w);
          for (auto q : around) push_later(q);
          for (const auto q : {halves[i] / 4, halves[i + 1] / 4})
            if (has(q, w)) push_later(q);
        }
      }
    }
    rotations += done;
    if (done == 0) break;
  }
  return rotations;
}

}  // namespace paraquad
