// paraquad — relaxation near the separators (relax_distributed, distributed.hpp), for any
// number of processes.
//
// The band: the vertices within options.relax_rings rings of quads of a separator node,
// region-boundary vertices excluded. Each process works on a band problem of its own: the
// band vertices it owns (local ids 0 .. nb-1, ascending global id), the quads around them
// (its parts' quads, and the quads of other processes' parts at the nodes it owns, sent
// once), in ascending global quad id, and the other corners of those quads. A corner that
// is a band vertex of another process is a ghost: its owner sends its state at every step.
// In one process there are no ghosts and every exchange is a no-op.
//
// 1. Laplacian iterations (Jacobi): every band vertex whose neighbourhood moved computes
//    its target, the mean of its edge neighbours; it wants to move when that is more than
//    1e-3 of its mean edge length away. The moves of every quad that would end below
//    min(relax_floor, its SJ before the iteration) are undone, in rounds, until no quad is
//    bad on any process. Work is kept to what changed (an active set); every value equals
//    a full recomputation from the same positions, bitwise.
// 2. Worst-quad optimisation: rounds in which every band vertex whose smallest quad SJ is
//    below optimize_below proposes the position a pattern search finds (optimize_star), and
//    a proposer moves only when it yields to no other proposer sharing a quad with it
//    (band_vertex_yields), so the movers of a round share no quad.
// Neither an order, a thread count nor a process count changes a bit of the result.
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
#include <cstring>
#include <functional>
#include <numeric>
#include <tuple>
#include <unordered_map>

#include "core/error.hpp"
#include "core/resources.hpp"
#include "pipeline/distributed.hpp"

namespace paraquad {
namespace {

constexpr std::int32_t kUnset = INT32_MAX;

/// The indices i in [0, n) with pred(i), ascending (blocks counted and filled in parallel).
template <class Pred>
std::vector<std::int32_t> indices_where(std::int64_t n, const Pred& pred) {
  constexpr std::int64_t kBlock = 1 << 14;
  const std::int64_t blocks = (n + kBlock - 1) / kBlock;
  std::vector<std::int64_t> at(blocks + 1, 0);
  tbb::parallel_for(std::int64_t{0}, blocks, [&](std::int64_t b) {
    std::int64_t c = 0;
    for (auto i = b * kBlock, e = std::min(n, i + kBlock); i < e; ++i) c += pred(i) ? 1 : 0;
    at[b + 1] = c;
  });
  for (std::int64_t b = 0; b < blocks; ++b) at[b + 1] += at[b];
  std::vector<std::int32_t> out(at[blocks]);
  tbb::parallel_for(std::int64_t{0}, blocks, [&](std::int64_t b) {
    auto j = at[b];
    for (auto i = b * kBlock, e = std::min(n, i + kBlock); i < e; ++i)
      if (pred(i)) out[j++] = static_cast<std::int32_t>(i);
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

/// The global numbering and the ownership rule every process applies the same way.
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
  /// The part whose interior vertex global id `g` is (g >= n_nodes).
  std::int32_t part_of(std::int64_t g) const {
    const auto it = std::upper_bound(dm.vertex_offset.begin(), dm.vertex_offset.end(), g);
    return static_cast<std::int32_t>((it - dm.vertex_offset.begin()) - 1);
  }
  /// The process owning global vertex g: its part's, for a node the lowest part's.
  int owner(std::int64_t g) const {
    if (g < dm.n_nodes) return node_part[g] == INT32_MAX ? 0 : dm.part_rank[node_part[g]];
    return dm.part_rank[part_of(g)];
  }
  /// Global id of vertex i of part p's mesh.
  std::int64_t global(std::int32_t p, std::int64_t i) const {
    const auto nb = static_cast<std::int64_t>(sub.part_node[p].size());
    return i < nb ? sub.part_node[p][i] : dm.vertex_offset[p] + (i - nb);
  }
};

/// Graph depth (rings of quads) from the separator nodes, up to `rings`: per node (every
/// process the same, combined by a minimum after every level) and per interior vertex of
/// this process's parts. kUnset beyond.
struct Depths {
  std::vector<std::int32_t> node;
  std::vector<std::vector<std::int32_t>> interior;  // per part (this process's)
};

Depths band_depths(Exchange& ex, const Numbering& num, int rings) {
  const auto& sub = num.sub;
  const auto& dm = num.dm;
  const auto& mine = dm.assignment[ex.rank()];
  Depths d;
  d.node.assign(dm.n_nodes, kUnset);
  for (std::int64_t n = 0; n < dm.n_nodes; ++n)
    if (sub.node_on_separator[n]) d.node[n] = 0;
  d.interior.resize(dm.part_rank.size());
  for (const auto p : mine) d.interior[p].assign(dm.part_interior[p], kUnset);
  // Level by level: every write of a level stores the same value, so the order of the
  // quads (and threads) does not matter.
  for (int level = 1; level <= rings; ++level) {
    tbb::parallel_for(std::size_t{0}, mine.size(), [&](std::size_t at) {
      const auto p = mine[at];
      const auto& quads = dm.meshes[p].quads;
      const auto nb = static_cast<std::int64_t>(sub.part_node[p].size());
      const auto depth = [&](std::int64_t c) -> std::int32_t& {
        return c < nb ? d.node[sub.part_node[p][c]] : d.interior[p][c - nb];
      };
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, quads.size(), 4096), [&](const auto& r) {
        for (auto j = r.begin(); j != r.end(); ++j) {
          bool touches = false;
          for (auto c : quads[j])
            touches =
                touches || std::atomic_ref(depth(c)).load(std::memory_order_relaxed) == level - 1;
          if (!touches) continue;
          for (auto c : quads[j]) {
            std::atomic_ref a(depth(c));
            if (a.load(std::memory_order_relaxed) == kUnset)
              a.store(level, std::memory_order_relaxed);
          }
        }
      });
    });
    ex.min(d.node);
  }
  return d;
}

/// A quad of another process's part at a band node this process owns.
struct HaloQuad {
  std::int64_t quad;     // global quad id
  std::int64_t v[4];     // global vertex ids
  Point x[4];            // their positions
  std::int64_t band[4];  // 1 when the corner is a band vertex (of its owner)
};

/// This process's band problem (see the file comment).
struct BandProblem {
  std::int64_t nb = 0;                              // owned band vertices: local ids 0 .. nb-1
  std::vector<std::int64_t> gid;                    // per local vertex: global id
  std::vector<Point> x;                             // per local vertex: position
  std::vector<std::array<std::int32_t, 4>> lq;      // band quads (ascending global id)
  std::vector<std::int64_t> start;                  // local vertex → its quads (CSR, nl + 1)
  std::vector<std::int32_t> vq;                     //   ... band quad ids, ascending
  std::vector<std::array<std::int32_t, 2>> nbr;     // per entry of vq below start[nb]: the edge
                                                    // neighbours of the vertex in that quad
  std::vector<std::int32_t> node_lid;               // per node: its local id or -1
  std::vector<std::vector<std::int32_t>> part_lid;  // per part, interior vertex: local id or -1
  // The halo: send[r], owned band vertices rank r holds as ghosts; recv[r], this process's
  // ghosts owned by rank r (movable there), in the order rank r sends them.
  std::vector<std::vector<std::int32_t>> send, recv;

  std::int64_t n_local() const { return static_cast<std::int64_t>(gid.size()); }
  /// A new local vertex (global id g at p); returns its local id.
  std::int32_t add(std::int64_t g, Point p) {
    if (gid.size() >= INT32_MAX / 2) throw InternalError("relaxation: the band is too large");
    gid.push_back(g);
    x.push_back(p);
    return static_cast<std::int32_t>(gid.size() - 1);
  }
  std::int64_t n_quads() const { return static_cast<std::int64_t>(lq.size()); }
};

/// A band quad as the band problem takes it in: global ids, positions, and which corners
/// are band vertices (of their owners). Sent as is to the owner of a band node it holds.
struct BandQuad {
  std::int64_t gid;
  std::array<std::int64_t, 4> v;
  std::array<Point, 4> x;
  std::array<std::uint8_t, 4> band;
};

/// The band quads of this process's parts (a corner an owned band vertex: bp.node_lid or
/// bp.part_lid set) and those other processes send of theirs at its band nodes, in
/// ascending global quad id; its own quads at other processes' band nodes sent to them.
std::vector<BandQuad> band_quads(Exchange& ex, const Numbering& num, const Depths& depth,
                                 const BandProblem& bp) {
  const auto& sub = num.sub;
  const auto& dm = num.dm;
  const int me = ex.rank();
  const auto& mine = dm.assignment[me];
  const auto node_in_band = [&](std::int64_t n) {
    return depth.node[n] != kUnset && sub.node_tag[n] == 0;
  };
  std::vector<BandQuad> quads;
  std::vector<std::vector<char>> out(ex.size());
  for (const auto p : mine) {
    const auto& m = dm.meshes[p];
    const auto nb = static_cast<std::int64_t>(sub.part_node[p].size());
    const auto lid = [&](std::int64_t c) {
      return c < nb ? bp.node_lid[sub.part_node[p][c]] : bp.part_lid[p][c - nb];
    };
    const auto in_band = [&](std::int64_t c) {
      return c < nb ? node_in_band(sub.part_node[p][c]) : depth.interior[p][c - nb] != kUnset;
    };
    const auto quad = [&](std::int64_t j) {
      BandQuad q{dm.quad_offset[p] + j, {}, {}, {}};
      for (int c = 0; c < 4; ++c) {
        const auto v = m.quads[j][c];
        q.v[c] = num.global(p, v), q.x[c] = m.coords[v], q.band[c] = in_band(v);
      }
      return q;
    };
    const auto band_quads = indices_where(m.n_quads(), [&](std::int64_t j) {
      const auto& q = m.quads[j];
      return lid(q[0]) >= 0 || lid(q[1]) >= 0 || lid(q[2]) >= 0 || lid(q[3]) >= 0;
    });
    for (const auto j : band_quads) quads.push_back(quad(j));
    if (ex.size() == 1) continue;
    for (std::int64_t j = 0; j < m.n_quads(); ++j) {
      const auto& q = m.quads[j];
      int sent[4], n_sent = 0;
      for (int c = 0; c < 4; ++c) {
        if (q[c] >= nb || !node_in_band(sub.part_node[p][q[c]])) continue;
        const int r = num.owner(sub.part_node[p][q[c]]);
        if (r == me || std::find(sent, sent + n_sent, r) != sent + n_sent) continue;
        sent[n_sent++] = r;
        const BandQuad h = quad(j);
        const char* b = reinterpret_cast<const char*>(&h);
        out[r].insert(out[r].end(), b, b + sizeof h);
      }
    }
  }
  if (ex.size() > 1) {
    const auto in = ex.alltoall(out);
    for (const auto& bytes : in) {
      if (bytes.size() % sizeof(BandQuad))
        throw InternalError("halo exchange: unexpected message size");
      for (std::size_t at = 0; at < bytes.size(); at += sizeof(BandQuad)) {
        BandQuad q;
        std::memcpy(&q, bytes.data() + at, sizeof q);
        quads.push_back(q);
      }
    }
    std::sort(quads.begin(), quads.end(),
              [](const BandQuad& a, const BandQuad& b) { return a.gid < b.gid; });
  }

  return quads;
}

/// Local ids for the corners of `quads` that are not owned band vertices, in quad order,
/// and the quads in local ids (bp.lq); the ghosts by owner (bp.recv).
void number_corners(Exchange& ex, const Numbering& num, const std::vector<BandQuad>& quads,
                    BandProblem& bp) {
  const auto& dm = num.dm;
  const int me = ex.rank();
  const auto N = dm.n_nodes;
  // Local ids of the other corners, in quad order; a ghost is a corner that is a band
  // vertex of another process.
  std::unordered_map<std::int64_t, std::int32_t> ghost_lid;  // interior vertices of others
  std::vector<std::vector<std::int32_t>> ghosts(ex.size());  // per owner: ghost local ids
  const auto local = [&](std::int64_t g, Point p, bool band) {
    std::int32_t* slot = nullptr;
    if (g < N) {
      slot = &bp.node_lid[g];
    } else {
      const auto part = num.part_of(g);
      slot = dm.part_rank[part] == me ? &bp.part_lid[part][g - dm.vertex_offset[part]]
                                      : &ghost_lid.emplace(g, -1).first->second;
    }
    if (*slot < 0) {
      *slot = bp.add(g, p);
      const int owner = num.owner(g);
      if (owner != me && band) ghosts[owner].push_back(*slot);
    }
    return *slot;
  };
  bp.lq.resize(quads.size());
  for (std::size_t j = 0; j < quads.size(); ++j)
    for (int c = 0; c < 4; ++c) bp.lq[j][c] = local(quads[j].v[c], quads[j].x[c], quads[j].band[c]);
  bp.recv = std::move(ghosts);
}

/// bp.start / bp.vq: every local vertex's quads; bp.nbr: the band vertices' neighbours.
void index_band(BandProblem& bp) {
  // Vertex → its quads (ascending, one entry per corner occurrence), for every local
  // vertex; the band vertices' edge neighbours in that order.
  const auto nl = bp.n_local();
  bp.start.assign(nl + 1, 0);
  for (const auto& c : bp.lq)
    for (auto w : c) ++bp.start[w + 1];
  for (std::int64_t v = 0; v < nl; ++v) bp.start[v + 1] += bp.start[v];
  bp.vq.resize(bp.start[nl]);
  {
    std::vector<std::int64_t> fill(bp.start.begin(), bp.start.end() - 1);
    for (std::size_t j = 0; j < bp.lq.size(); ++j)
      for (auto w : bp.lq[j]) bp.vq[fill[w]++] = static_cast<std::int32_t>(j);
  }
  bp.nbr.resize(bp.start[bp.nb]);
  tbb::parallel_for(std::int64_t{0}, bp.nb, [&](std::int64_t b) {
    for (auto k = bp.start[b]; k < bp.start[b + 1]; ++k) {
      const auto& c = bp.lq[bp.vq[k]];
      int i = 0;
      while (c[i] != b) ++i;
      bp.nbr[k] = {c[(i + 1) % 4], c[(i + 3) % 4]};
    }
  });
}

/// bp.send: what each process asks this one for, the owned band vertices it holds as
/// ghosts (bp.recv asked of their owners, once).
void ask_owners(Exchange& ex, const Numbering& num, BandProblem& bp) {
  const auto& dm = num.dm;
  const int me = ex.rank();
  const auto N = dm.n_nodes;
  // The halo: ask each ghost's owner for it once; the owner answers in that order.
  bp.send.resize(ex.size());
  if (ex.size() > 1) {
    std::vector<std::vector<char>> ask(ex.size());
    for (int r = 0; r < ex.size(); ++r)
      for (const auto l : bp.recv[r]) {
        const char* b = reinterpret_cast<const char*>(&bp.gid[l]);
        ask[r].insert(ask[r].end(), b, b + sizeof(std::int64_t));
      }
    const auto asked = ex.alltoall(ask);
    for (int r = 0; r < ex.size(); ++r)
      for (std::size_t at = 0; at + sizeof(std::int64_t) <= asked[r].size();
           at += sizeof(std::int64_t)) {
        std::int64_t g;
        std::memcpy(&g, asked[r].data() + at, sizeof g);
        std::int32_t l = -1;
        if (g < N) {
          l = bp.node_lid[g];
        } else {
          const auto part = num.part_of(g);
          if (dm.part_rank[part] == me) l = bp.part_lid[part][g - dm.vertex_offset[part]];
        }
        if (l < 0 || l >= bp.nb)
          throw InternalError(
              "halo exchange: a vertex was asked of a process that does not own it");
        bp.send[r].push_back(l);
      }
  }
}

/// This process's band problem (file comment): its owned band vertices, then the rest.
BandProblem band_problem(Exchange& ex, const Numbering& num, const Depths& depth) {
  const auto& sub = num.sub;
  const auto& dm = num.dm;
  const int me = ex.rank();
  const auto& mine = dm.assignment[me];
  const auto N = dm.n_nodes;
  const auto node_in_band = [&](std::int64_t n) {
    return depth.node[n] != kUnset && sub.node_tag[n] == 0;
  };
  BandProblem bp;
  bp.node_lid.assign(N, -1);
  bp.part_lid.resize(dm.part_rank.size());
  // Owned band vertices, ascending global id: nodes, then the parts' interior vertices.
  const auto add = [&](std::int64_t g, Point p) { return bp.add(g, p); };
  for (std::int64_t n = 0; n < N; ++n)
    if (node_in_band(n) && num.owner(n) == me) bp.node_lid[n] = add(n, sub.node[n]);
  for (const auto p : mine) {
    const auto nb = static_cast<std::int64_t>(sub.part_node[p].size());
    bp.part_lid[p].assign(dm.part_interior[p], -1);
    for (std::int64_t i = 0; i < dm.part_interior[p]; ++i)
      if (depth.interior[p][i] != kUnset)
        bp.part_lid[p][i] = add(dm.vertex_offset[p] + i, dm.meshes[p].coords[nb + i]);
  }
  bp.nb = static_cast<std::int64_t>(bp.gid.size());

  number_corners(ex, num, band_quads(ex, num, depth, bp), bp);
  index_band(bp);
  if (ex.size() > 1) ask_owners(ex, num, bp);
  return bp;
}

/// Sends the values of the owned band vertices other processes hold as ghosts and stores
/// theirs in this process's ghosts (no-op in one process).
template <class A, class B>
void exchange_ghosts(Exchange& ex, const BandProblem& bp, std::vector<A>& a, std::vector<B>& b) {
  if (ex.size() == 1) return;
  constexpr std::size_t kRecord = sizeof(A) + sizeof(B);
  std::vector<std::vector<char>> out(ex.size());
  for (int r = 0; r < ex.size(); ++r) {
    out[r].resize(bp.send[r].size() * kRecord);
    for (std::size_t i = 0; i < bp.send[r].size(); ++i) {
      std::memcpy(out[r].data() + i * kRecord, &a[bp.send[r][i]], sizeof(A));
      std::memcpy(out[r].data() + i * kRecord + sizeof(A), &b[bp.send[r][i]], sizeof(B));
    }
  }
  const auto in = ex.alltoall(out);
  for (int r = 0; r < ex.size(); ++r) {
    if (in[r].size() != bp.recv[r].size() * kRecord)
      throw InternalError("halo exchange: unexpected message size");
    for (std::size_t i = 0; i < bp.recv[r].size(); ++i) {
      std::memcpy(&a[bp.recv[r][i]], in[r].data() + i * kRecord, sizeof(A));
      std::memcpy(&b[bp.recv[r][i]], in[r].data() + i * kRecord + sizeof(A), sizeof(B));
    }
  }
}

/// Step 1 (file comment): the Laplacian iterations on bp.x. Returns the iterations done;
/// `relaxed` gets the owned band vertices that moved.
int laplacian_iterations(Exchange& ex, BandProblem& bp, const PipelineOptions& options,
                         std::int64_t& relaxed) {
  const auto nb = bp.nb, nl = bp.n_local(), nbq = bp.n_quads();
  const auto& [lq, start, vq] = std::tie(bp.lq, bp.start, bp.vq);
  const auto& nbr = bp.nbr;
  auto& x = bp.x;
  const double floor = options.relax_floor;
  // State kept between iterations (the active set): a band vertex's Laplacian target and
  // "wants to move" are recomputed only when it or an edge neighbour moved in the last
  // iteration, a quad's SJ only when a corner moved; `changed` covers ghosts too.
  std::vector<Point> target(nb), next(x);
  std::vector<std::uint8_t> want(nb, 0), moving(nl, 0), changed(nl, 1), moved_ever(nb, 0);
  std::vector<double> sj_before(nbq, 0.0);
  std::vector<std::uint8_t> sj_known(nbq, 0);  // sj_before holds the SJ at the current x
  std::vector<std::int64_t> stamp(nbq, -1);    // the last round that checked the quad
  std::vector<std::uint8_t> was_moving(nl, 0);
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
  const auto any_moving = [&](std::int64_t j) {
    const auto& c = lq[j];
    return moving[c[0]] || moving[c[1]] || moving[c[2]] || moving[c[3]];
  };
  int done = 0;
  for (int it = 0; it < options.relax_iterations; ++it) {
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
    if (ex.sum(count_where(nb, [&](std::int64_t b) { return want[b] != 0; })) == 0) break;
    exchange_ghosts(ex, bp, next, moving);
    tbb::enumerable_thread_specific<std::vector<std::int32_t>> bad_local;
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, nbq, 1024), [&](const auto& r) {
      auto& bad = bad_local.local();
      for (auto j = r.begin(); j != r.end(); ++j) {
        const auto& c = lq[j];
        if (changed[c[0]] || changed[c[1]] || changed[c[2]] || changed[c[3]]) sj_known[j] = 0;
        if (any_moving(j) && falls(j)) bad.push_back(static_cast<std::int32_t>(j));
      }
    });
    std::vector<std::int32_t> bad;
    for (auto& v : bad_local) bad.insert(bad.end(), v.begin(), v.end());
    std::sort(bad.begin(), bad.end());
    // Put back the moving corners of the bad quads (a ghost's owner holds the same quad
    // and puts it back too); then only the quads around a vertex put back, here or by its
    // owner, can change their verdict: check them, until no process has a bad quad.
    std::vector<std::int32_t> undone;
    while (ex.any(!bad.empty())) {
      ++rounds;
      undone.clear();
      for (auto j : bad)
        for (auto w : lq[j])
          if (moving[w]) moving[w] = 0, next[w] = x[w], undone.push_back(w);
      if (ex.size() > 1) {
        for (const auto& g : bp.recv)
          for (auto l : g) was_moving[l] = moving[l];
        exchange_ghosts(ex, bp, next, moving);
        for (const auto& g : bp.recv)
          for (auto l : g)
            if (was_moving[l] && !moving[l]) undone.push_back(l);
      }
      bad.clear();
      for (auto u : undone)
        for (auto k = start[u]; k < start[u + 1]; ++k) {
          const auto j = vq[k];
          if (stamp[j] == rounds) continue;
          stamp[j] = rounds;
          if (any_moving(j) && falls(j)) bad.push_back(j);
        }
    }
    tbb::parallel_for(std::int64_t{0}, nb, [&](std::int64_t b) {
      changed[b] = moving[b];
      if (moving[b]) moved_ever[b] = 1, x[b] = next[b];
    });
    if (it == 0) std::fill(changed.begin() + nb, changed.end(), 0);
    // Ghosts take their owners' final state of this iteration.
    for (const auto& g : bp.recv)
      for (auto l : g) {
        changed[l] = moving[l];
        if (moving[l]) x[l] = next[l];
      }
    ++done;
    if (ex.sum(count_where(nb, [&](std::int64_t b) { return moving[b] != 0; })) == 0) break;
  }
  relaxed = count_where(nb, [&](std::int64_t b) { return moved_ever[b] != 0; });
  return done;
}

/// Step 2 (file comment): the worst-quad optimisation rounds on bp.x. Returns the rounds
/// in which a vertex moved; `optimized` gets the owned band vertices that moved.
int optimize_band(Exchange& ex, BandProblem& bp, const PipelineOptions& options,
                  std::int64_t& optimized) {
  const auto nb = bp.nb, nl = bp.n_local(), nbq = bp.n_quads();
  const auto& [lq, start, vq] = std::tie(bp.lq, bp.start, bp.vq);
  auto& x = bp.x;
  // A proposal depends only on the positions of the corners of the vertex's quads, so it
  // is kept until one of them moves; a quad's SJ likewise.
  std::vector<double> qsj(nbq), vmin(nl, INFINITY);
  std::vector<Point> proposal(nb);
  std::vector<std::uint8_t> proposes(nl, 0), dirty(nb, 1), wins(nl, 0), moved(nb, 0);
  tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, nbq, 1024), [&](const auto& r) {
    for (auto j = r.begin(); j != r.end(); ++j) {
      const auto& c = lq[j];
      qsj[j] = scaled_jacobian(x[c[0]], x[c[1]], x[c[2]], x[c[3]]);
    }
  });
  tbb::enumerable_thread_specific<std::vector<StarQuad>> stars;
  int rounds = 0;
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
    exchange_ghosts(ex, bp, vmin, proposes);
    // Who moves: a proposer that yields to no other proposer of its quads.
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, nb, 1024), [&](const auto& r) {
      for (auto b = r.begin(); b != r.end(); ++b) {
        bool go = proposes[b] != 0;
        for (auto k = start[b]; k < start[b + 1] && go; ++k)
          for (auto w : lq[vq[k]])
            if (w != b && proposes[w] && band_vertex_yields(vmin[b], bp.gid[b], vmin[w], bp.gid[w]))
              go = false;
        wins[b] = go;
      }
    });
    if (ex.sum(count_where(nb, [&](std::int64_t b) { return wins[b] != 0; })) == 0) break;
    ++rounds;
    tbb::parallel_for(std::int64_t{0}, nb, [&](std::int64_t b) {
      if (wins[b]) x[b] = proposal[b], moved[b] = 1;
    });
    exchange_ghosts(ex, bp, x, wins);
    // Only the winners' quads changed (each has one winner at most: winners share no
    // quad), and only the band corners of those quads must search again: pushed from the
    // winners (this process's and ghosts), so that a round costs what moved.
    const auto push = [&](std::int64_t w) {
      for (auto k = start[w]; k < start[w + 1]; ++k) {
        const auto& c = lq[vq[k]];
        qsj[vq[k]] = scaled_jacobian(x[c[0]], x[c[1]], x[c[2]], x[c[3]]);
        for (auto u : c)
          if (u < nb) std::atomic_ref(dirty[u]).store(1, std::memory_order_relaxed);
      }
    };
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, nb, 1024), [&](const auto& r) {
      for (auto b = r.begin(); b != r.end(); ++b)
        if (wins[b]) push(b);
    });
    for (const auto& g : bp.recv)
      for (auto l : g)
        if (wins[l]) push(l);
  }
  optimized = count_where(nb, [&](std::int64_t b) { return moved[b] != 0; });
  return rounds;
}

}  // namespace

void relax_distributed(Exchange& ex, PipelineResult& plan, const PipelineOptions& options,
                       const Context& ctx, DistributedMesh& dm) {
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = process_cpu_seconds();
  const auto& sub = plan.subregions;
  tbb::task_arena arena(std::clamp(ctx.threads, 1, tbb::info::default_concurrency()));
  arena.execute([&] {
    const Numbering num(sub, dm);
    BandProblem bp;
    {
      const Depths depth = band_depths(ex, num, options.relax_rings);
      bp = band_problem(ex, num, depth);
    }
    for (const auto& g : bp.recv) dm.own.halo_vertices += static_cast<std::int64_t>(g.size());
    plan.relax_band_vertices = ex.sum(bp.nb);
    std::int64_t relaxed = 0, optimized = 0;
    plan.relax_iterations_done = laplacian_iterations(ex, bp, options, relaxed);
    plan.relaxed_vertices = ex.sum(relaxed);
    plan.optimize_rounds_done = optimize_band(ex, bp, options, optimized);
    plan.optimized_vertices = ex.sum(optimized);

    // Final positions: this process's interior vertices into its parts' meshes; the nodes
    // it owns to every process, and from there into every part holding them.
    ByteWriter w;
    for (std::int64_t n = 0; n < dm.n_nodes; ++n) {
      const auto l = bp.node_lid[n];
      if (l >= 0 && l < bp.nb) w.put(n), w.put(bp.x[l]);
    }
    for (const auto& bytes : ex.allgather(w.bytes)) {
      ByteReader in{bytes};
      while (!in.done()) {
        const auto n = in.get<std::int64_t>();
        if (n < 0 || n >= dm.n_nodes) throw InternalError("exchange: a node id out of range");
        dm.node_coords[n] = in.get<Point>();
      }
    }
    const auto& mine = dm.assignment[ex.rank()];
    tbb::parallel_for(std::size_t{0}, mine.size(), [&](std::size_t at) {
      const auto p = mine[at];
      auto& coords = dm.meshes[p].coords;
      const auto& nodes = sub.part_node[p];
      for (std::size_t i = 0; i < nodes.size(); ++i) coords[i] = dm.node_coords[nodes[i]];
      for (std::size_t i = 0; i < bp.part_lid[p].size(); ++i)
        if (const auto l = bp.part_lid[p][i]; l >= 0 && l < bp.nb)
          coords[nodes.size() + i] = bp.x[l];
    });
  });
  dm.own.relax_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  plan.seconds_relax = dm.own.relax_s;
  dm.own.relax_cpu_s = process_cpu_seconds() - cpu0;
  plan.cpu_seconds_relax = dm.own.relax_cpu_s;
}

}  // namespace paraquad
