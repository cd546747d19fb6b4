#include "pipeline/mesh_partitioned.hpp"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <climits>
#include <cmath>
#include <functional>

#ifdef __linux__
#include <sys/mman.h>
#endif

#include "core/error.hpp"
#include "quadmesh/quality.hpp"
#include "region/validate.hpp"

namespace paraquad {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

/// Resizes the empty `v` to n value-initialised elements, first asking (Linux) for
/// transparent huge pages under a large buffer: on a virtual machine every 4 KiB page
/// fault of the first write costs ~15 µs (the merged mesh of 6·10^6 quads: ~1 s).
template <class T>
void resize_huge(std::vector<T>& v, std::size_t n) {
  v.reserve(n);
#ifdef __linux__
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  const auto at = reinterpret_cast<std::uintptr_t>(v.data());
  const auto begin = (at + kHuge - 1) & ~(kHuge - 1), end = (at + n * sizeof(T)) & ~(kHuge - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#endif
  v.resize(n);
}

/// The indices i in [0, n) with pred(i), ascending (blocks counted and filled in parallel).
template <class Pred>
std::vector<std::int64_t> indices_where(std::int64_t n, const Pred& pred) {
  constexpr std::int64_t kBlock = 1 << 14;
  const std::int64_t blocks = (n + kBlock - 1) / kBlock;
  std::vector<std::int64_t> at(blocks + 1, 0);
  tbb::parallel_for(std::int64_t{0}, blocks, [&](std::int64_t b) {
    std::int64_t c = 0;
    for (auto i = b * kBlock, e = std::min(n, i + kBlock); i < e; ++i) c += pred(i) ? 1 : 0;
    at[b + 1] = c;
  });
  for (std::int64_t b = 0; b < blocks; ++b) at[b + 1] += at[b];
  std::vector<std::int64_t> out(at[blocks]);
  tbb::parallel_for(std::int64_t{0}, blocks, [&](std::int64_t b) {
    auto j = at[b];
    for (auto i = b * kBlock, e = std::min(n, i + kBlock); i < e; ++i)
      if (pred(i)) out[j++] = i;
  });
  return out;
}

/// The number of i in [0, n) with pred(i) (in parallel).
template <class Pred>
std::int64_t count_where(std::int64_t n, const Pred& pred) {
  return tbb::parallel_reduce(
      tbb::blocked_range<std::int64_t>(0, n, 4096), std::int64_t{0},
      [&](const auto& r, std::int64_t c) {
        for (auto i = r.begin(); i != r.end(); ++i) c += pred(i) ? 1 : 0;
        return c;
      },
      std::plus<>());
}

}  // namespace

void merged_layout(const Subregions& sub, const std::vector<QuadMesh>& parts,
                   std::vector<std::int64_t>& vertex_at, std::vector<std::int64_t>& quad_at) {
  const auto k = parts.size();
  vertex_at.assign(k + 1, static_cast<std::int64_t>(sub.node.size()));
  quad_at.assign(k + 1, 0);
  for (std::size_t p = 0; p < k; ++p) {
    const auto nb = static_cast<std::int64_t>(sub.part_node[p].size());
    vertex_at[p + 1] = vertex_at[p] + std::max<std::int64_t>(0, parts[p].n_vertices() - nb);
    quad_at[p + 1] = quad_at[p] + parts[p].n_quads();
  }
}

QuadMesh merge_part_meshes(const Subregions& sub, const std::vector<QuadMesh>& parts) {
  const auto k = static_cast<std::int64_t>(parts.size());
  std::vector<std::int64_t> vertex_at, quad_at;
  merged_layout(sub, parts, vertex_at, quad_at);
  QuadMesh out;
  resize_huge(out.coords, vertex_at[k]);
  resize_huge(out.vertex_tag, vertex_at[k]);
  resize_huge(out.quads, quad_at[k]);
  resize_huge(out.quad_part, quad_at[k]);
  std::copy(sub.node.begin(), sub.node.end(), out.coords.begin());
  std::copy(sub.node_tag.begin(), sub.node_tag.end(), out.vertex_tag.begin());
  tbb::parallel_for(std::int64_t{0}, k, [&](std::int64_t p) {
    const QuadMesh& m = parts[p];
    const auto& nodes = sub.part_node[p];
    const auto nb = static_cast<std::int64_t>(nodes.size());
    const auto global = [&](std::int64_t v) { return v < nb ? nodes[v] : vertex_at[p] + (v - nb); };
    for (std::int64_t v = nb; v < m.n_vertices(); ++v) out.coords[global(v)] = m.coords[v];
    for (std::int64_t j = 0; j < m.n_quads(); ++j) {
      const auto& q = m.quads[j];
      out.quads[quad_at[p] + j] = {global(q[0]), global(q[1]), global(q[2]), global(q[3])};
      out.quad_part[quad_at[p] + j] = static_cast<std::int32_t>(p);
    }
  });
  add_merged_boundary(sub, out);
  return out;
}

void add_merged_boundary(const Subregions& sub, QuadMesh& out) {
  // Region-boundary edges of each part: its subregion segments that lie on the region's
  // boundary (separator segments become interior edges of the merged mesh).
  for (std::size_t p = 0; p < sub.part_region.size(); ++p) {
    const auto& nodes = sub.part_node[p];
    const Region& r = sub.part_region[p];
    for (std::int64_t ring = 0; ring < r.n_rings(); ++ring)
      for (auto i = r.ring_start[ring]; i < r.ring_start[ring + 1]; ++i)
        if (sub.part_segment_on_boundary[p][i]) {
          out.boundary_edges.push_back({nodes[i], nodes[r.next_in_ring(ring, i)]});
          out.boundary_edge_tag.push_back(std::max(1, r.segment_tag[i]));
          out.boundary_edge_ring.push_back(std::max(0, sub.part_segment_ring[p][i]));
        }
  }
}

double star_min_sj(std::span<const StarQuad> star, Point p) {
  double m = INFINITY;
  for (const StarQuad& s : star) {
    auto c = s.corner;
    c[s.at] = p;
    m = std::min(m, scaled_jacobian(c[0], c[1], c[2], c[3]));
  }
  return m;
}

Point optimize_star(std::span<const StarQuad> star, double& best) {
  // The eight directions, as constants: the same bits on every machine and in every path.
  static constexpr double kDiag = 0.70710678118654752440;
  static constexpr Point kDirs[8] = {{1, 0},  {kDiag, kDiag},   {0, 1},  {-kDiag, kDiag},
                                     {-1, 0}, {-kDiag, -kDiag}, {0, -1}, {kDiag, -kDiag}};
  const Point origin = star.empty() ? Point{} : star[0].corner[star[0].at];
  best = star_min_sj(star, origin);
  double edge = 0;
  int count = 0;
  for (const StarQuad& s : star) {
    edge += distance(origin, s.corner[(s.at + 1) % 4]) + distance(origin, s.corner[(s.at + 3) % 4]);
    count += 2;
  }
  if (count == 0 || !(edge > 0)) return origin;
  edge /= count;
  Point at = origin;
  for (double step = 0.2 * edge; step > 2e-3 * edge;) {
    Point best_at = at;
    for (const Point& d : kDirs) {
      const Point trial = at + step * d;
      const double f = star_min_sj(star, trial);
      if (f > best + 1e-9) best = f, best_at = trial;
    }
    if (best_at == at) step *= 0.5;
    at = best_at;
  }
  return at;
}

RelaxFigures relax_separators(QuadMesh& mesh, const std::vector<std::uint8_t>& seed_vertex,
                              const PipelineOptions& options) {
  RelaxFigures figures;
  const int rings = options.relax_rings, iterations = options.relax_iterations;
  const double floor = options.relax_floor;
  const auto nv = mesh.n_vertices();
  const auto nq = mesh.n_quads();
  const auto& quads = mesh.quads;
  // 1. Depth: rings of quads around the seeds, level by level (a pass over the quads per
  //    ring; every write of a level stores the same value, so the order does not matter).
  std::vector<std::int32_t> depth;
  resize_huge(depth, nv);
  const auto n_seed = std::min<std::int64_t>(nv, static_cast<std::int64_t>(seed_vertex.size()));
  tbb::parallel_for(std::int64_t{0}, nv,
                    [&](std::int64_t v) { depth[v] = v < n_seed && seed_vertex[v] ? 0 : -1; });
  for (int d = 1; d <= rings; ++d)
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, nq, 4096), [&](const auto& r) {
      for (auto q = r.begin(); q != r.end(); ++q) {
        const auto& c = quads[q];
        bool touches = false;
        for (auto w : c)
          touches = touches || std::atomic_ref(depth[w]).load(std::memory_order_relaxed) == d - 1;
        if (!touches) continue;
        for (auto w : c) {
          std::atomic_ref a(depth[w]);
          if (a.load(std::memory_order_relaxed) < 0) a.store(d, std::memory_order_relaxed);
        }
      }
    });
  // 2. The band (ascending vertex ids) and the quads it touches (ascending quad ids).
  const auto band =
      indices_where(nv, [&](std::int64_t v) { return depth[v] >= 0 && mesh.vertex_tag[v] == 0; });
  const auto nb = static_cast<std::int64_t>(band.size());
  figures.band = nb;
  if (nb >= INT32_MAX / 2) throw InternalError("relaxation: the band is too large");
  // depth becomes the local id: band vertex b is b, the other corners of band quads follow.
  tbb::parallel_for(std::int64_t{0}, nv, [&](std::int64_t v) { depth[v] = -1; });
  tbb::parallel_for(std::int64_t{0}, nb,
                    [&](std::int64_t b) { depth[band[b]] = static_cast<std::int32_t>(b); });
  auto& lid = depth;
  const auto band_quads = indices_where(nq, [&](std::int64_t q) {
    const auto& c = quads[q];
    return lid[c[0]] >= 0 || lid[c[1]] >= 0 || lid[c[2]] >= 0 || lid[c[3]] >= 0;
  });
  const auto nbq = static_cast<std::int64_t>(band_quads.size());
  std::vector<std::int64_t> gid(band.begin(), band.end());  // local → global
  std::vector<std::array<std::int32_t, 4>> lq(nbq);
  for (std::int64_t j = 0; j < nbq; ++j)
    for (int i = 0; i < 4; ++i) {
      const auto w = quads[band_quads[j]][i];
      if (lid[w] < 0) {
        if (gid.size() >= INT32_MAX) throw InternalError("relaxation: the band is too large");
        lid[w] = static_cast<std::int32_t>(gid.size());
        gid.push_back(w);
      }
      lq[j][i] = lid[w];
    }
  const auto nl = static_cast<std::int64_t>(gid.size());
  // Band vertex → its quads (ascending, one entry per corner occurrence, as in a full
  // vertex → quad table), and its edge neighbours in that order.
  std::vector<std::int64_t> start(nb + 1, 0);
  for (const auto& c : lq)
    for (auto w : c)
      if (w < nb) ++start[w + 1];
  for (std::int64_t b = 0; b < nb; ++b) start[b + 1] += start[b];
  std::vector<std::int32_t> vq(start[nb]);
  {
    std::vector<std::int64_t> fill(start.begin(), start.end() - 1);
    for (std::int64_t j = 0; j < nbq; ++j)
      for (auto w : lq[j])
        if (w < nb) vq[fill[w]++] = static_cast<std::int32_t>(j);
  }
  std::vector<std::array<std::int32_t, 2>> nbr(start[nb]);
  tbb::parallel_for(std::int64_t{0}, nb, [&](std::int64_t b) {
    for (auto k = start[b]; k < start[b + 1]; ++k) {
      const auto& c = lq[vq[k]];
      int i = 0;
      while (c[i] != b) ++i;
      nbr[k] = {c[(i + 1) % 4], c[(i + 3) % 4]};
    }
  });
  std::vector<Point> x(nl);
  tbb::parallel_for(std::int64_t{0}, nl, [&](std::int64_t l) { x[l] = mesh.coords[gid[l]]; });

  // 3. The iterations. State kept between iterations (the active set): a band vertex's
  //    Laplacian target and "wants to move" are recomputed only when it or an edge
  //    neighbour moved in the last iteration, a quad's SJ only when a corner moved; every
  //    value is the one a full recomputation from the same positions gives, bitwise.
  std::vector<Point> target(nb), next(x);
  std::vector<std::uint8_t> want(nb, 0), moving(nl, 0), changed(nl, 1), moved_ever(nb, 0);
  std::vector<double> sj_before(nbq, 0.0);
  std::vector<std::uint8_t> sj_known(nbq, 0);  // sj_before holds the SJ at the current x
  std::vector<std::int64_t> stamp(nbq, -1);    // the last round that checked the quad
  std::int64_t rounds = 0;
  constexpr double kStill = 1e-3;
  // distance(target, x) > kStill · (mean edge length), as with hypot: decided from square
  // roots of sums of squares (a few ulp from hypot) unless the two sides are too close to
  // tell or out of range, where hypot decides.
  const auto moves_enough = [&](std::int64_t b, int n) {
    const auto fast = [](Point a, Point c) {
      const Point d = c - a;
      return std::sqrt(d.x * d.x + d.y * d.y);
    };
    double len = 0;
    for (auto k = start[b]; k < start[b + 1]; ++k) len += fast(x[b], x[nbr[k][0]]);
    const double lhs = fast(target[b], x[b]), rhs = kStill * len / (n / 2);
    if (lhs == 0) return false;  // at its target (hypot is 0 too)
    if (lhs > 1e-100 && lhs < 1e100 && rhs > 1e-100 && rhs < 1e100 &&
        std::abs(lhs - rhs) > 1e-9 * rhs)
      return lhs > rhs;
    len = 0;
    for (auto k = start[b]; k < start[b + 1]; ++k) len += distance(x[b], x[nbr[k][0]]);
    return distance(target[b], x[b]) > kStill * len / (n / 2);
  };
  int done = 0;
  for (int it = 0; it < iterations; ++it) {
    // Laplacian targets of the band vertices whose neighbourhood moved.
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, nb, 1024), [&](const auto& r) {
      for (auto b = r.begin(); b != r.end(); ++b) {
        bool dirty = changed[b];
        for (auto k = start[b]; k < start[b + 1] && !dirty; ++k)
          dirty = changed[nbr[k][0]] || changed[nbr[k][1]];
        if (dirty) {
          Point sum{0, 0};
          int n = 0;
          for (auto k = start[b]; k < start[b + 1]; ++k) {
            sum = sum + x[nbr[k][0]] + x[nbr[k][1]];
            n += 2;
          }
          want[b] = 0;
          if (n > 0) {
            target[b] = (1.0 / n) * sum;
            want[b] = moves_enough(b, n);
          }
        }
        moving[b] = want[b];
        next[b] = want[b] ? target[b] : x[b];
      }
    });
    const auto n_moving = count_where(nb, [&](std::int64_t b) { return want[b] != 0; });
    if (n_moving == 0) break;
    // The quads that would fall below min(floor, their SJ before the iteration); that SJ
    // is only needed (and then kept until a corner moves) when the new one is below floor.
    const auto falls = [&](std::int64_t j) {
      const auto& c = lq[j];
      const double sj = scaled_jacobian(next[c[0]], next[c[1]], next[c[2]], next[c[3]]);
      if (!(sj < floor)) return false;
      if (!sj_known[j]) {
        sj_before[j] = scaled_jacobian(x[c[0]], x[c[1]], x[c[2]], x[c[3]]);
        sj_known[j] = 1;
      }
      return sj < std::min(floor, sj_before[j]);
    };
    tbb::enumerable_thread_specific<std::vector<std::int32_t>> bad_local;
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, nbq, 1024), [&](const auto& r) {
      auto& bad = bad_local.local();
      for (auto j = r.begin(); j != r.end(); ++j) {
        const auto& c = lq[j];
        if (changed[c[0]] || changed[c[1]] || changed[c[2]] || changed[c[3]]) sj_known[j] = 0;
        if ((moving[c[0]] || moving[c[1]] || moving[c[2]] || moving[c[3]]) && falls(j))
          bad.push_back(static_cast<std::int32_t>(j));
      }
    });
    std::vector<std::int32_t> bad;
    for (auto& v : bad_local) bad.insert(bad.end(), v.begin(), v.end());
    std::sort(bad.begin(), bad.end());
    // Put back the moving vertices of the bad quads; then only the quads around a vertex
    // put back can change their verdict: check them, until none is bad.
    std::vector<std::int32_t> undone;
    while (!bad.empty()) {
      ++rounds;
      undone.clear();
      for (auto j : bad)
        for (auto w : lq[j])
          if (moving[w]) moving[w] = 0, next[w] = x[w], undone.push_back(w);
      bad.clear();
      for (auto u : undone)
        for (auto k = start[u]; k < start[u + 1]; ++k) {
          const auto j = vq[k];
          if (stamp[j] == rounds) continue;
          stamp[j] = rounds;
          const auto& c = lq[j];
          if ((moving[c[0]] || moving[c[1]] || moving[c[2]] || moving[c[3]]) && falls(j))
            bad.push_back(j);
        }
    }
    tbb::parallel_for(std::int64_t{0}, nb, [&](std::int64_t b) {
      changed[b] = moving[b];
      if (moving[b]) moved_ever[b] = 1, x[b] = next[b];
    });
    if (it == 0) std::fill(changed.begin() + nb, changed.end(), 0);
    const auto kept = count_where(nb, [&](std::int64_t b) { return moving[b] != 0; });
    ++done;
    if (kept == 0) break;
  }
  figures.iterations = done;
  figures.relaxed = count_where(nb, [&](std::int64_t b) { return moved_ever[b] != 0; });

  // 4. The worst-quad optimisation (see the header): rounds of proposals, the winners move.
  //    A proposal depends only on the positions of the corners of the vertex's quads, so
  //    it is kept until one of them moves; a quad's SJ likewise.
  std::vector<double> qsj(nbq), vmin(nb, INFINITY);
  std::vector<Point> proposal(nb);
  std::vector<std::uint8_t> proposes(nb, 0), dirty(nb, 1), wins(nb, 0), optimized(nb, 0);
  tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, nbq, 1024), [&](const auto& r) {
    for (auto j = r.begin(); j != r.end(); ++j) {
      const auto& c = lq[j];
      qsj[j] = scaled_jacobian(x[c[0]], x[c[1]], x[c[2]], x[c[3]]);
    }
  });
  tbb::enumerable_thread_specific<std::vector<StarQuad>> stars;
  for (int round = 0; round < options.optimize_rounds; ++round) {
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, nb, 1024), [&](const auto& r) {
      auto& star = stars.local();
      for (auto b = r.begin(); b != r.end(); ++b) {
        if (!dirty[b]) continue;
        dirty[b] = 0;
        double m = INFINITY;
        for (auto k = start[b]; k < start[b + 1]; ++k) m = std::min(m, qsj[vq[k]]);
        vmin[b] = m;
        proposes[b] = 0;
        if (!(m < options.optimize_below)) continue;
        star.clear();
        for (auto k = start[b]; k < start[b + 1]; ++k) {
          const auto& c = lq[vq[k]];
          StarQuad s{{x[c[0]], x[c[1]], x[c[2]], x[c[3]]}, 0};
          while (c[s.at] != b) ++s.at;
          star.push_back(s);
        }
        double best = 0;
        proposal[b] = optimize_star(star, best);
        proposes[b] = proposal[b] != x[b];
      }
    });
    // Who moves: a proposer that yields to no other proposer of its quads.
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, nb, 1024), [&](const auto& r) {
      for (auto b = r.begin(); b != r.end(); ++b) {
        bool go = proposes[b] != 0;
        for (auto k = start[b]; k < start[b + 1] && go; ++k)
          for (auto w : lq[vq[k]])
            if (w != b && w < nb && proposes[w] &&
                band_vertex_yields(vmin[b], band[b], vmin[w], band[w]))
              go = false;
        wins[b] = go;
      }
    });
    const auto n_wins = count_where(nb, [&](std::int64_t b) { return wins[b] != 0; });
    if (n_wins == 0) break;
    ++figures.optimize_rounds;
    tbb::parallel_for(std::int64_t{0}, nb, [&](std::int64_t b) {
      if (wins[b]) x[b] = proposal[b], optimized[b] = 1;
    });
    // Only the winners' quads changed (each has one winner at most: winners share no
    // quad), and only the band corners of those quads must search again: pushed from the
    // winners, so that a round costs what moved, not the band.
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, nb, 1024), [&](const auto& r) {
      for (auto b = r.begin(); b != r.end(); ++b) {
        if (!wins[b]) continue;
        for (auto k = start[b]; k < start[b + 1]; ++k) {
          const auto& c = lq[vq[k]];
          qsj[vq[k]] = scaled_jacobian(x[c[0]], x[c[1]], x[c[2]], x[c[3]]);
          for (auto w : c)
            if (w < nb) std::atomic_ref(dirty[w]).store(1, std::memory_order_relaxed);
        }
      }
    });
  }
  figures.optimized = count_where(nb, [&](std::int64_t b) { return optimized[b] != 0; });
  tbb::parallel_for(std::int64_t{0}, nb, [&](std::int64_t b) { mesh.coords[band[b]] = x[b]; });
  return figures;
}

PipelineResult plan_partitioned(const Region& region, const PipelineOptions& options,
                                const Context& ctx) {
  PipelineResult out;
  auto t0 = std::chrono::steady_clock::now();
  MeshStats prep;
  out.prepared = prepare_boundary(region, options.mesh, prep);
  out.size = prep.size;
  out.seconds_prepare = seconds_since(t0);

  PartitionOptions partition_options = options.partition;
  partition_options.size = out.size;
  out.partition = partition_region(out.prepared, partition_options, ctx);

  t0 = std::chrono::steady_clock::now();
  out.subregions = build_subregions(out.prepared, out.partition.tessellation,
                                    out.partition.partition, out.size, &region);
  out.seconds_subregions = seconds_since(t0);
  const auto k = out.partition.partition.k;
  out.per_part.resize(k);
  for (std::int32_t p = 0; p < k; ++p) {
    out.per_part[p].part = p;
    out.per_part[p].area = out.partition.figures.areas[p];
    out.per_part[p].n_boundary_vertices = out.subregions.part_region[p].n_points();
  }
  return out;
}

void mesh_parts(PipelineResult& out, const std::vector<std::int32_t>& parts,
                const PipelineOptions& options, const Context& ctx, std::vector<QuadMesh>& meshes) {
  // Largest estimated work (area / h²) first; each task keyed by part id.
  auto t0 = std::chrono::steady_clock::now();
  std::vector<std::int32_t> order = parts;
  std::stable_sort(order.begin(), order.end(),
                   [&](auto a, auto b) { return out.per_part[a].area > out.per_part[b].area; });
  MeshOptions mesh_options = options.mesh;
  mesh_options.size = out.size;
  // Parts are meshed two or more at a time: trimming the heap between their steps costs
  // page faults on every core and saves little of the whole process's peak.
  mesh_options.trim_heap_points = std::max(mesh_options.trim_heap_points, kPartTrimHeapPoints);
  // More threads than cores would only oversubscribe (and make TBB warn).
  const int workers = std::clamp(ctx.threads, 1, tbb::info::default_concurrency());
  tbb::task_arena arena(workers);
  // Each worker takes the next part in that order (a shared counter), so the parts started
  // last are the smallest and no worker waits long at the end (a parallel_for over the
  // order would hand the small half to the second worker from the start).
  std::atomic<std::size_t> next{0};
  const auto mesh_one = [&](std::int32_t p) {
    auto start = std::chrono::steady_clock::now();
    PartMeshReport& rep = out.per_part[p];
    try {
      Region sub = out.subregions.part_region[p];
      const auto n_before = sub.n_points();
      Context quiet;
      const auto summary = validate_region(sub, quiet);
      if (sub.n_points() != n_before || summary.rings_reversed != 0)
        throw InternalError("its boundary needed repair");
      Context part_ctx;
      part_ctx.threads = 1;
      part_ctx.seed = ctx.seed;
      meshes[p] = mesh_prepared_region(sub, mesh_options, part_ctx, rep.stats);
      rep.n_quads = meshes[p].n_quads();
    } catch (const std::exception& e) {
      rep.error = e.what();
    }
    rep.seconds = seconds_since(start);
  };
  arena.execute([&] {
    tbb::parallel_for(
        0, workers,
        [&](int) {
          for (auto i = next++; i < order.size(); i = next++) mesh_one(order[i]);
        },
        tbb::simple_partitioner());
  });
  out.seconds_mesh += seconds_since(t0);
}

void finish_partitioned(PipelineResult& out, std::vector<QuadMesh>& meshes,
                        const PipelineOptions& options, const Context& ctx) {
  std::string failed;
  for (const auto& rep : out.per_part)
    if (!rep.error.empty()) failed += "\n  part " + std::to_string(rep.part) + ": " + rep.error;
  if (!failed.empty())
    throw InternalError(out.prepared.source + ": subregions could not be meshed:" + failed);

  // Merge and relaxation run on ctx.threads oneTBB workers.
  tbb::task_arena arena(std::clamp(ctx.threads, 1, tbb::info::default_concurrency()));
  auto t0 = std::chrono::steady_clock::now();
  merged_layout(out.subregions, meshes, out.part_vertex_at, out.part_quad_at);
  arena.execute([&] { out.mesh = merge_part_meshes(out.subregions, meshes); });
  out.mesh.crs = out.prepared.crs;
  meshes.clear();
  out.seconds_merge = seconds_since(t0);

  t0 = std::chrono::steady_clock::now();
  std::vector<std::uint8_t> seed(out.subregions.node_on_separator.begin(),
                                 out.subregions.node_on_separator.end());
  RelaxFigures figures;
  arena.execute([&] { figures = relax_separators(out.mesh, seed, options); });
  out.relax_band_vertices = figures.band;
  out.relaxed_vertices = figures.relaxed;
  out.relax_iterations_done = figures.iterations;
  out.optimized_vertices = figures.optimized;
  out.optimize_rounds_done = figures.optimize_rounds;
  out.seconds_relax = seconds_since(t0);
}

std::vector<std::vector<std::int32_t>> assign_parts(const PipelineResult& plan, int ranks) {
  const auto k = static_cast<std::int32_t>(plan.per_part.size());
  std::vector<std::int32_t> order(k);
  for (std::int32_t p = 0; p < k; ++p) order[p] = p;
  std::stable_sort(order.begin(), order.end(),
                   [&](auto a, auto b) { return plan.per_part[a].area > plan.per_part[b].area; });
  std::vector<std::vector<std::int32_t>> out(std::max(1, ranks));
  std::vector<double> load(out.size(), 0.0);
  for (const auto p : order) {
    const auto r = std::min_element(load.begin(), load.end()) - load.begin();
    load[r] += plan.per_part[p].area;
    out[r].push_back(p);
  }
  for (auto& v : out) std::sort(v.begin(), v.end());
  return out;
}

PipelineResult mesh_partitioned(const Region& region, const PipelineOptions& options,
                                const Context& ctx) {
  PipelineResult out = plan_partitioned(region, options, ctx);
  std::vector<QuadMesh> meshes(out.per_part.size());
  std::vector<std::int32_t> all(out.per_part.size());
  for (std::size_t p = 0; p < all.size(); ++p) all[p] = static_cast<std::int32_t>(p);
  mesh_parts(out, all, options, ctx, meshes);
  finish_partitioned(out, meshes, options, ctx);
  return out;
}

}  // namespace paraquad
