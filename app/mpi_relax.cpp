// paraquad CLI — relaxation near the separators over MPI ranks, with a halo exchange every
// iteration; bitwise the single-process relax_separators (see mpi_driver.hpp).
#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <climits>
#include <numeric>
#include <unordered_map>

#include "mpi_driver.hpp"
#include "mpi_util.hpp"

namespace paraquad::cli {
namespace {

/// A quad of another rank's part that uses a node this rank owns.
struct HaloQuad {
  std::int64_t quad;  // global quad id
  std::int64_t v[4];  // global vertex ids
  Point x[4];         // their positions
};

/// What an owner sends of a vertex every exchange.
struct GhostState {
  Point next;
  std::int64_t moving;
};

/// This rank's vertices and quads: its parts' and the halo quads, with global ids.
struct LocalMesh {
  std::vector<std::int64_t> gid;  // per local vertex
  std::unordered_map<std::int64_t, std::int64_t> lid;
  std::vector<Point> x;
  std::vector<std::uint8_t> owned;
  std::vector<std::int32_t> tag;
  std::vector<std::int64_t> quad_gid;
  std::vector<std::array<std::int64_t, 4>> quads;  // local vertex ids
  std::int64_t add(std::int64_t g, Point p, std::int32_t t) {
    const auto [it, fresh] = lid.emplace(g, static_cast<std::int64_t>(gid.size()));
    if (fresh) {
      gid.push_back(g);
      x.push_back(p);
      tag.push_back(t);
    }
    return it->second;
  }
};

/// Sends the states of requested vertices to the ranks that asked (send[r]: local ids) and
/// stores what comes back in the ghosts (recv[r]: local ids, in the order asked).
void exchange(const std::vector<std::vector<std::int64_t>>& send,
              const std::vector<std::vector<std::int64_t>>& recv, std::vector<Point>& next,
              std::vector<std::uint8_t>& moving) {
  std::vector<std::vector<char>> out(send.size());
  for (std::size_t r = 0; r < send.size(); ++r) {
    out[r].resize(send[r].size() * sizeof(GhostState));
    for (std::size_t i = 0; i < send[r].size(); ++i) {
      const GhostState s{next[send[r][i]], moving[send[r][i]]};
      std::memcpy(out[r].data() + i * sizeof s, &s, sizeof s);
    }
  }
  const auto in = mpi::alltoall_bytes(out);
  for (std::size_t r = 0; r < recv.size(); ++r) {
    if (in[r].size() != recv[r].size() * sizeof(GhostState))
      throw InternalError("halo exchange: unexpected message size");
    for (std::size_t i = 0; i < recv[r].size(); ++i) {
      GhostState s;
      std::memcpy(&s, in[r].data() + i * sizeof s, sizeof s);
      next[recv[r][i]] = s.next;
      moving[recv[r][i]] = static_cast<std::uint8_t>(s.moving);
    }
  }
}

/// The same for any per-vertex value: values[send[r][i]] to rank r, values[recv[r][i]]
/// from it.
template <class T>
void exchange_values(const std::vector<std::vector<std::int64_t>>& send,
                     const std::vector<std::vector<std::int64_t>>& recv, std::vector<T>& values) {
  std::vector<std::vector<char>> out(send.size());
  for (std::size_t r = 0; r < send.size(); ++r) {
    out[r].resize(send[r].size() * sizeof(T));
    for (std::size_t i = 0; i < send[r].size(); ++i)
      std::memcpy(out[r].data() + i * sizeof(T), &values[send[r][i]], sizeof(T));
  }
  const auto in = mpi::alltoall_bytes(out);
  for (std::size_t r = 0; r < recv.size(); ++r) {
    if (in[r].size() != recv[r].size() * sizeof(T))
      throw InternalError("halo exchange: unexpected message size");
    for (std::size_t i = 0; i < recv[r].size(); ++i)
      std::memcpy(&values[recv[r][i]], in[r].data() + i * sizeof(T), sizeof(T));
  }
}

double quad_sj(const std::array<std::int64_t, 4>& q, const std::vector<Point>& x) {
  return scaled_jacobian(x[q[0]], x[q[1]], x[q[2]], x[q[3]]);
}

/// The global numbering and the ownership rule every rank applies the same way.
struct Numbering {
  const Subregions& sub;
  const DistributedMesh& dm;
  std::vector<std::int32_t> node_part;  // per node: the lowest part holding it

  Numbering(const Subregions& s, const DistributedMesh& d) : sub(s), dm(d) {
    node_part.assign(d.n_nodes, INT32_MAX);
    for (std::size_t p = 0; p < s.part_node.size(); ++p)
      for (const auto n : s.part_node[p])
        node_part[n] = std::min(node_part[n], static_cast<std::int32_t>(p));
  }
  /// The rank owning global vertex g: its part's, for a node the lowest part's.
  int owner(std::int64_t g) const {
    if (g < dm.n_nodes) return node_part[g] == INT32_MAX ? 0 : dm.part_rank[node_part[g]];
    const auto it = std::upper_bound(dm.vertex_offset.begin(), dm.vertex_offset.end(), g);
    return dm.part_rank[(it - dm.vertex_offset.begin()) - 1];
  }
  /// Global id of vertex i of part p's mesh.
  std::int64_t global(std::int32_t p, std::int64_t i) const {
    const auto nb = static_cast<std::int64_t>(sub.part_node[p].size());
    return i < nb ? sub.part_node[p][i] : dm.vertex_offset[p] + (i - nb);
  }
};

/// The quads of this rank's parts and the halo quads other ranks send (their quads at the
/// nodes this rank owns), in global quad order; part_lid[p][i]: local id of part p's
/// vertex i.
LocalMesh local_mesh(const MpiWorld& world, const Numbering& num,
                     std::vector<std::vector<std::int64_t>>& part_lid) {
  const auto& sub = num.sub;
  const auto& dm = num.dm;
  const auto N = dm.n_nodes;
  const auto& mine = dm.assignment[world.rank];
  const int me = world.rank;
  LocalMesh lm;
  part_lid.assign(dm.part_rank.size(), {});
  for (const auto p : mine) {
    const auto& m = dm.meshes[p];
    const auto nb = static_cast<std::int64_t>(sub.part_node[p].size());
    part_lid[p].resize(m.n_vertices());
    for (std::int64_t i = 0; i < m.n_vertices(); ++i) {
      const auto g = num.global(p, i);
      part_lid[p][i] = i < nb ? lm.add(g, sub.node[g], sub.node_tag[g]) : lm.add(g, m.coords[i], 0);
    }
    for (std::int64_t j = 0; j < m.n_quads(); ++j) {
      const auto& q = m.quads[j];
      lm.quad_gid.push_back(dm.quad_offset[p] + j);
      lm.quads.push_back(
          {part_lid[p][q[0]], part_lid[p][q[1]], part_lid[p][q[2]], part_lid[p][q[3]]});
    }
  }
  std::vector<std::vector<char>> out(world.size);
  for (const auto p : mine) {
    const auto& m = dm.meshes[p];
    const auto nb = static_cast<std::int64_t>(sub.part_node[p].size());
    for (std::int64_t j = 0; j < m.n_quads(); ++j) {
      const auto& q = m.quads[j];
      int sent[4], n_sent = 0;
      for (int c = 0; c < 4; ++c) {
        if (q[c] >= nb) continue;
        const int r = num.owner(sub.part_node[p][q[c]]);
        if (r == me || std::find(sent, sent + n_sent, r) != sent + n_sent) continue;
        sent[n_sent++] = r;
        HaloQuad h{};
        h.quad = dm.quad_offset[p] + j;
        for (int d = 0; d < 4; ++d) {
          h.v[d] = num.global(p, q[d]);
          h.x[d] = lm.x[part_lid[p][q[d]]];
        }
        const char* b = reinterpret_cast<const char*>(&h);
        out[r].insert(out[r].end(), b, b + sizeof h);
      }
    }
  }
  const auto in = mpi::alltoall_bytes(out);
  for (int r = 0; r < world.size; ++r)
    for (std::size_t at = 0; at + sizeof(HaloQuad) <= in[r].size(); at += sizeof(HaloQuad)) {
      HaloQuad h;
      std::memcpy(&h, in[r].data() + at, sizeof h);
      std::array<std::int64_t, 4> q{};
      for (int d = 0; d < 4; ++d)
        q[d] = lm.add(h.v[d], h.x[d], h.v[d] < N ? sub.node_tag[h.v[d]] : 0);
      lm.quad_gid.push_back(h.quad);
      lm.quads.push_back(q);
    }
  const auto nl = static_cast<std::int64_t>(lm.gid.size());
  const auto nq = static_cast<std::int64_t>(lm.quads.size());
  // Quads in global order, so that every vertex sums its quads in the single-process order.
  std::vector<std::int64_t> perm(nq);
  std::iota(perm.begin(), perm.end(), 0);
  std::sort(perm.begin(), perm.end(),
            [&](auto a, auto b) { return lm.quad_gid[a] < lm.quad_gid[b]; });
  std::vector<std::array<std::int64_t, 4>> quads(nq);
  std::vector<std::int64_t> gids(nq);
  for (std::int64_t j = 0; j < nq; ++j)
    quads[j] = lm.quads[perm[j]], gids[j] = lm.quad_gid[perm[j]];
  lm.quads.swap(quads);
  lm.quad_gid.swap(gids);
  lm.owned.resize(nl);
  for (std::int64_t l = 0; l < nl; ++l) lm.owned[l] = num.owner(lm.gid[l]) == me;
  return lm;
}

/// Who sends what every exchange: send[r], the local ids of owned vertices rank r uses;
/// recv[r], the local ids of this rank's ghosts owned by rank r (in the order asked).
struct Halo {
  std::vector<std::vector<std::int64_t>> send, recv;
};

/// The ghosts of `lm` asked once from their owners.
Halo halo_of(const MpiWorld& world, const Numbering& num, const LocalMesh& lm) {
  Halo h;
  h.send.resize(world.size);
  h.recv.resize(world.size);
  std::vector<std::vector<char>> ask(world.size);
  for (std::size_t l = 0; l < lm.gid.size(); ++l)
    if (!lm.owned[l]) {
      const int r = num.owner(lm.gid[l]);
      h.recv[r].push_back(static_cast<std::int64_t>(l));
      const char* b = reinterpret_cast<const char*>(&lm.gid[l]);
      ask[r].insert(ask[r].end(), b, b + sizeof(std::int64_t));
    }
  const auto asked = mpi::alltoall_bytes(ask);
  for (int r = 0; r < world.size; ++r)
    for (std::size_t at = 0; at < asked[r].size(); at += sizeof(std::int64_t)) {
      std::int64_t g;
      std::memcpy(&g, asked[r].data() + at, sizeof g);
      const auto it = lm.lid.find(g);
      if (it == lm.lid.end() || !lm.owned[it->second])
        throw InternalError("halo exchange: a vertex was asked of a process that does not own it");
      h.send[r].push_back(it->second);
    }
  return h;
}

/// The band vertices this rank owns: graph distance ≤ rings to a separator node, level by
/// level over this rank's parts, the nodes' levels combined over all ranks (minimum) after
/// every level; region-boundary vertices excluded.
std::vector<std::int64_t> band_of(const MpiWorld& world, const Numbering& num, const LocalMesh& lm,
                                  const std::vector<std::vector<std::int64_t>>& part_lid,
                                  int rings) {
  const auto N = num.dm.n_nodes;
  const auto nl = static_cast<std::int64_t>(lm.gid.size());
  constexpr int kUnset = INT_MAX;
  std::vector<int> depth(nl, kUnset);
  for (std::int64_t l = 0; l < nl; ++l)
    if (lm.gid[l] < N && num.sub.node_on_separator[lm.gid[l]]) depth[l] = 0;
  for (int d = 1; d <= rings; ++d) {
    for (const auto p : num.dm.assignment[world.rank])
      for (const auto& q : num.dm.meshes[p].quads) {
        bool touches = false;
        for (auto c : q) touches = touches || depth[part_lid[p][c]] == d - 1;
        if (!touches) continue;
        for (auto c : q)
          if (depth[part_lid[p][c]] == kUnset) depth[part_lid[p][c]] = d;
      }
    std::vector<int> node_depth(N, kUnset);
    for (std::int64_t l = 0; l < nl; ++l)
      if (lm.gid[l] < N) node_depth[lm.gid[l]] = depth[l];
    mpi::allreduce(node_depth, MPI_INT, MPI_MIN);
    for (std::int64_t l = 0; l < nl; ++l)
      if (lm.gid[l] < N) depth[l] = node_depth[lm.gid[l]];
  }
  std::vector<std::int64_t> band;
  for (std::int64_t l = 0; l < nl; ++l)
    if (lm.owned[l] && depth[l] != kUnset && lm.tag[l] == 0) band.push_back(l);
  return band;
}

/// Vertex → quads of a LocalMesh (local quads, in global quad order: the order of the
/// single-process vertex → quad table).
struct VertexQuads {
  std::vector<std::int64_t> start, quad;
  explicit VertexQuads(const LocalMesh& lm) {
    const auto nl = static_cast<std::int64_t>(lm.gid.size());
    const auto nq = static_cast<std::int64_t>(lm.quads.size());
    start.assign(nl + 1, 0);
    for (const auto& q : lm.quads)
      for (auto v : q) ++start[v + 1];
    for (std::int64_t v = 0; v < nl; ++v) start[v + 1] += start[v];
    quad.resize(start[nl]);
    auto fill = start;
    for (std::int64_t q = 0; q < nq; ++q)
      for (auto v : lm.quads[q]) quad[fill[v]++] = q;
  }
};

/// The iterations of relax_separators, step for step, on this rank's band (lm.x moves).
/// Returns the iterations done; `moved` gets the band vertices that moved.
int iterate(LocalMesh& lm, const Halo& halo, const VertexQuads& around,
            const std::vector<std::int64_t>& band, const PipelineOptions& options,
            tbb::task_arena& arena, std::int64_t& moved) {
  const auto nl = static_cast<std::int64_t>(lm.gid.size());
  const auto nq = static_cast<std::int64_t>(lm.quads.size());
  const auto& send = halo.send;
  const auto& recv = halo.recv;
  const auto& vq_start = around.start;
  const auto& vq = around.quad;
  const int iterations = options.relax_iterations;
  const double floor = options.relax_floor;

  std::vector<Point>& x = lm.x;
  std::vector<Point> next = x;
  std::vector<std::uint8_t> moving(nl, 0), moved_ever(nl, 0);
  // The quads a band vertex (this rank's or a ghost) touches: only they can change.
  std::vector<std::int64_t> band_quads;
  {
    for (auto v : band) moving[v] = 1;
    exchange(send, recv, next, moving);
    for (std::int64_t j = 0; j < nq; ++j) {
      const auto& q = lm.quads[j];
      if (moving[q[0]] || moving[q[1]] || moving[q[2]] || moving[q[3]]) band_quads.push_back(j);
    }
    std::fill(moving.begin(), moving.end(), 0);
  }
  std::vector<std::uint8_t> bad(band_quads.size(), 0);
  std::vector<double> sj_before(band_quads.size(), 0.0);
  // The active set, as the threaded relaxation keeps it: a band vertex's Laplacian target
  // (and whether it wants to move) is computed again only when it or an edge neighbour
  // moved in the last iteration, a quad's SJ before only when a corner moved. `changed`
  // covers ghosts too (their owners' final moves, received with them), so every value is
  // the one a full recomputation gives, bitwise.
  std::vector<Point> target(nl);
  std::vector<std::uint8_t> want(nl, 0), changed(nl, 1), sj_known(band_quads.size(), 0);
  std::vector<std::int64_t> changed_list;
  int done = 0;
  constexpr double kStill = 1e-3;
  for (int it = 0; it < iterations; ++it) {
    std::atomic<std::int64_t> n_moving{0};
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, band.size(), 1024), [&](const auto& r) {
        std::int64_t local = 0;
        for (auto b = r.begin(); b != r.end(); ++b) {
          const auto v = band[b];
          bool dirty = changed[v];
          for (auto kq = vq_start[v]; kq < vq_start[v + 1] && !dirty; ++kq) {
            const auto& q = lm.quads[vq[kq]];
            int i = 0;
            while (q[i] != v) ++i;
            dirty = changed[q[(i + 1) % 4]] || changed[q[(i + 3) % 4]];
          }
          if (dirty) {
            Point sum{0, 0};
            double len = 0;
            int n = 0;
            for (auto kq = vq_start[v]; kq < vq_start[v + 1]; ++kq) {
              const auto& q = lm.quads[vq[kq]];
              int i = 0;
              while (q[i] != v) ++i;
              sum = sum + x[q[(i + 1) % 4]] + x[q[(i + 3) % 4]];
              len += distance(x[v], x[q[(i + 1) % 4]]);
              n += 2;
            }
            want[v] = 0;
            if (n > 0) {
              const Point p = (1.0 / n) * sum;
              if (!(distance(p, x[v]) <= kStill * len / (n / 2))) want[v] = 1, target[v] = p;
            }
          }
          moving[v] = want[v];
          next[v] = want[v] ? target[v] : x[v];
          local += want[v];
        }
        n_moving += local;
      });
    });
    if (mpi::sum(n_moving) == 0) break;
    exchange(send, recv, next, moving);
    for (int round = 0;; ++round) {
      std::atomic<bool> any{false};
      arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, band_quads.size(), 1024),
                          [&](const auto& r) {
                            for (auto j = r.begin(); j != r.end(); ++j) {
                              const auto& q = lm.quads[band_quads[j]];
                              bad[j] = 0;
                              if (round == 0 && (!sj_known[j] || changed[q[0]] || changed[q[1]] ||
                                                 changed[q[2]] || changed[q[3]]))
                                sj_before[j] = quad_sj(q, x), sj_known[j] = 1;
                              if (!(moving[q[0]] || moving[q[1]] || moving[q[2]] || moving[q[3]]))
                                continue;
                              if (quad_sj(q, next) < std::min(floor, sj_before[j]))
                                bad[j] = 1, any = true;
                            }
                          });
      });
      if (!mpi::any(any)) break;
      // Each vertex is put back by its owner, which holds every quad around it.
      for (std::size_t j = 0; j < band_quads.size(); ++j)
        if (bad[j])
          for (auto w : lm.quads[band_quads[j]])
            if (lm.owned[w] && moving[w]) moving[w] = 0, next[w] = x[w];
      exchange(send, recv, next, moving);
    }
    std::int64_t kept = 0;
    for (auto v : band)
      if (moving[v]) {
        ++kept;
        moved_ever[v] = 1;
      }
    // Ghosts hold their owners' final state of this iteration: they take it as well.
    for (auto v : band) x[v] = next[v];
    for (const auto& ghosts : recv)
      for (auto v : ghosts) x[v] = next[v];
    // What moved in this iteration (band vertices and ghosts), for the next one.
    if (it == 0)
      std::fill(changed.begin(), changed.end(), 0);
    else
      for (auto v : changed_list) changed[v] = 0;
    changed_list.clear();
    for (auto v : band)
      if (moving[v]) changed[v] = 1, changed_list.push_back(v);
    for (const auto& ghosts : recv)
      for (auto v : ghosts)
        if (moving[v] && !changed[v]) changed[v] = 1, changed_list.push_back(v);
    ++done;
    if (mpi::sum(kept) == 0) break;
  }
  moved = 0;
  for (auto v : band) moved += moved_ever[v];
  return done;
}

/// The worst-quad optimisation of relax_separators, round for round, on this rank's band:
/// the owner of a band vertex holds every quad around it, so it computes the vertex's
/// proposal; who wins needs the proposals of the other corners of those quads, which are
/// this rank's or ghosts (every corner of a local quad is one or the other), so one halo
/// exchange of (smallest SJ, proposes) per round decides it and a second one sends the
/// winners' new positions. Returns the rounds in which a vertex moved; `optimized` gets
/// this rank's band vertices that moved.
int optimize(LocalMesh& lm, const Halo& halo, const VertexQuads& around,
             const std::vector<std::int64_t>& band, const PipelineOptions& options,
             tbb::task_arena& arena, std::int64_t& optimized) {
  const auto nl = static_cast<std::int64_t>(lm.gid.size());
  const auto nq = static_cast<std::int64_t>(lm.quads.size());
  const auto nb = static_cast<std::int64_t>(band.size());
  std::vector<Point>& x = lm.x;
  /// What a vertex's owner tells the ranks that hold it as a ghost, each round.
  struct Offer {
    double sj;              // its smallest quad SJ
    std::int64_t proposes;  // 1 when it proposes a move
  };
  std::vector<Offer> offer(nl, Offer{INFINITY, 0});
  std::vector<Point> proposal(nl);
  std::vector<std::uint8_t> dirty(nb, 1), wins(nb, 0), moved_ever(nb, 0), changed(nl, 0);
  // A quad's SJ is needed only around this rank's band vertices; kept until a corner moves.
  std::vector<double> qsj(nq, INFINITY);
  std::vector<std::uint8_t> needed(nq, 0);
  std::vector<std::int64_t> band_index(nl, -1);  // local vertex → its index in `band`
  for (std::int64_t b = 0; b < nb; ++b) band_index[band[b]] = b;
  for (const auto v : band)
    for (auto k = around.start[v]; k < around.start[v + 1]; ++k) needed[around.quad[k]] = 1;
  arena.execute([&] {
    tbb::parallel_for(std::int64_t{0}, nq, [&](std::int64_t j) {
      if (needed[j]) qsj[j] = quad_sj(lm.quads[j], x);
    });
  });
  int rounds = 0;
  for (int round = 0; round < options.optimize_rounds; ++round) {
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, nb, 1024), [&](const auto& r) {
        std::vector<StarQuad> star;
        for (auto b = r.begin(); b != r.end(); ++b) {
          if (!dirty[b]) continue;
          dirty[b] = 0;
          const auto v = band[b];
          double m = INFINITY;
          for (auto k = around.start[v]; k < around.start[v + 1]; ++k)
            m = std::min(m, qsj[around.quad[k]]);
          offer[v] = {m, 0};
          if (!(m < options.optimize_below)) continue;
          star.clear();
          for (auto k = around.start[v]; k < around.start[v + 1]; ++k) {
            const auto& c = lm.quads[around.quad[k]];
            StarQuad s{{x[c[0]], x[c[1]], x[c[2]], x[c[3]]}, 0};
            while (c[s.at] != v) ++s.at;
            star.push_back(s);
          }
          double best = 0;
          proposal[v] = optimize_star(star, best);
          offer[v].proposes = proposal[v] != x[v];
        }
      });
    });
    exchange_values(halo.send, halo.recv, offer);
    std::int64_t n_wins = 0;
    for (std::int64_t b = 0; b < nb; ++b) {
      const auto v = band[b];
      bool go = offer[v].proposes != 0;
      for (auto k = around.start[v]; k < around.start[v + 1] && go; ++k)
        for (auto w : lm.quads[around.quad[k]])
          if (w != v && offer[w].proposes &&
              band_vertex_yields(offer[v].sj, lm.gid[v], offer[w].sj, lm.gid[w]))
            go = false;
      wins[b] = go;
      n_wins += go;
    }
    if (mpi::sum(n_wins) == 0) break;
    ++rounds;
    // The winners move; their ghosts elsewhere learn the new positions and that they moved.
    std::vector<Point> next = x;
    std::fill(changed.begin(), changed.end(), 0);
    for (std::int64_t b = 0; b < nb; ++b)
      if (wins[b]) {
        const auto v = band[b];
        next[v] = proposal[v];
        changed[v] = 1;
        moved_ever[b] = 1;
      }
    exchange(halo.send, halo.recv, next, changed);
    x.swap(next);
    // Only the quads of a winner (this rank's or a ghost) changed, each has one winner at
    // most, and only this rank's band corners of those quads must search again: pushed
    // from the winners, so that a round costs what moved, not the band.
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, nl, 1024), [&](const auto& r) {
        for (auto w = r.begin(); w != r.end(); ++w) {
          if (!changed[w]) continue;
          for (auto k = around.start[w]; k < around.start[w + 1]; ++k) {
            const auto j = around.quad[k];
            if (!needed[j]) continue;
            qsj[j] = quad_sj(lm.quads[j], x);
            for (auto u : lm.quads[j])
              if (band_index[u] >= 0)
                std::atomic_ref(dirty[band_index[u]]).store(1, std::memory_order_relaxed);
          }
        }
      });
    });
  }
  optimized = 0;
  for (std::int64_t b = 0; b < nb; ++b) optimized += moved_ever[b];
  return rounds;
}

}  // namespace

void relax_distributed(const MpiWorld& world, PipelineResult& plan, const PipelineOptions& options,
                       const Context& ctx, DistributedMesh& dm) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto& sub = plan.subregions;
  const Numbering num(sub, dm);
  std::vector<std::vector<std::int64_t>> part_lid;
  LocalMesh lm = local_mesh(world, num, part_lid);
  const Halo halo = halo_of(world, num, lm);
  for (const auto& v : halo.recv) dm.own.halo_vertices += static_cast<std::int64_t>(v.size());
  const auto band = band_of(world, num, lm, part_lid, options.relax_rings);
  plan.relax_band_vertices = mpi::sum(static_cast<std::int64_t>(band.size()));
  const VertexQuads around(lm);
  tbb::task_arena arena(std::clamp(ctx.threads, 1, tbb::info::default_concurrency()));
  std::int64_t moved = 0, optimized = 0;
  plan.relax_iterations_done = iterate(lm, halo, around, band, options, arena, moved);
  plan.relaxed_vertices = mpi::sum(moved);
  plan.optimize_rounds_done = optimize(lm, halo, around, band, options, arena, optimized);
  plan.optimized_vertices = mpi::sum(optimized);

  // Final positions: into this rank's part meshes, and every node's to rank 0.
  const auto& x = lm.x;
  for (const auto p : dm.assignment[world.rank])
    for (std::int64_t i = 0; i < dm.meshes[p].n_vertices(); ++i)
      dm.meshes[p].coords[i] = x[part_lid[p][i]];
  mpi::Writer w;
  for (std::size_t l = 0; l < lm.gid.size(); ++l)
    if (lm.owned[l] && lm.gid[l] < dm.n_nodes) w.put(lm.gid[l]), w.put(x[l]);
  if (world.rank != 0) {
    mpi::send_bytes(w.bytes, 0);
  } else {
    dm.node_coords = sub.node;
    const auto take = [&](const std::vector<char>& bytes) {
      mpi::Reader in{bytes};
      while (in.at < bytes.size()) {
        const auto g = in.get<std::int64_t>();
        dm.node_coords[g] = in.get<Point>();
      }
    };
    take(w.bytes);
    for (int r = 1; r < world.size; ++r) take(mpi::receive_bytes(r));
  }
  dm.own.relax_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  plan.seconds_relax = dm.own.relax_s;
}

}  // namespace paraquad::cli
