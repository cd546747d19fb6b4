// The cvt-gp partitioner (SPEC §1.4, issue 5 item 1): recursive bisection of the dual graph.
//
// Each bisection: METIS multilevel bisection (exhaustive search for tiny subgraphs) →
// region-growing repair so both sides are connected → FM passes that rebalance and then
// lower the cut, never disconnecting a side → recurse. Last, a k-way refinement moves
// boundary nodes between neighbouring parts when that lowers the cut without breaking
// connectivity or balance.
//
// Balance does not compound: a subset that will still be split r more times must keep its
// mean part weight within ±ε·(L − r)/L of the ideal (L = ⌈log2 k⌉ levels in all), so the
// window widens linearly from exact at the root to ±ε at the leaves, and every bisection has
// at least ±ε/L of room around the proportional split.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "partition/connectivity.hpp"
#include "partition/graph_partition.hpp"
#include "partition/graph_partition_detail.hpp"

namespace paraquad {

namespace {

using namespace gp_detail;

int ceil_log2(int k) {
  int r = 0;
  while ((1 << r) < k) ++r;
  return r;
}

/// Balance window of the two sides of one bisection.
struct Band {
  double lo[2], hi[2];
  std::int32_t min_count[2];  ///< each side needs at least as many nodes as parts
  double count_penalty;       ///< weight-equivalent of one missing node (dominates weight)
  double eps;                 ///< weight tolerance
};

double band_violation(const Band& b, const double* w, const std::int32_t* c) {
  double v = 0.0;
  for (int s = 0; s < 2; ++s) {
    v += std::max(0.0, b.lo[s] - w[s]) + std::max(0.0, w[s] - b.hi[s]);
    v += b.count_penalty * std::max(0, b.min_count[s] - c[s]);
  }
  return v;
}

/// Exhaustive bisection of a tiny graph (n ≤ kExhaustive): both sides connected, least
/// violation, then least cut. Returns false when no assignment has two connected sides.
constexpr std::int32_t kExhaustive = 10;

bool exhaustive_bisection(const LocalGraph& g, const Band& band, std::vector<std::int32_t>& side) {
  const std::int32_t n = g.n();
  double best_v = std::numeric_limits<double>::infinity(), best_cut = best_v;
  std::uint32_t best_mask = 0;
  bool found = false;
  std::vector<std::int32_t> label(n), comp;
  for (std::uint32_t mask = 1; mask + 1 < (1u << n); ++mask) {
    double w[2] = {0, 0};
    std::int32_t c[2] = {0, 0};
    for (std::int32_t i = 0; i < n; ++i) {
      const int s = (mask >> i) & 1u;
      w[s] += g.node_w[i];
      ++c[s];
    }
    const double v = band_violation(band, w, c);
    if (v > best_v + band.eps) continue;
    double cut = 0.0;
    for (std::int32_t i = 0; i < n; ++i)
      for (std::int32_t a = g.start[i]; a < g.start[i + 1]; ++a)
        if (g.adj[a] > i && ((mask >> i) & 1u) != ((mask >> g.adj[a]) & 1u)) cut += g.arc_w[a];
    if (v >= best_v - band.eps && cut >= best_cut) continue;
    for (std::int32_t i = 0; i < n; ++i) label[i] = (mask >> i) & 1u;
    if (components(g, label.data(), comp) != 2) continue;
    best_v = v;
    best_cut = cut;
    best_mask = mask;
    found = true;
  }
  if (!found) return false;
  side.resize(n);
  for (std::int32_t i = 0; i < n; ++i) side[i] = (best_mask >> i) & 1u;
  return true;
}

/// Fallback initial bisection: grow side 0 breadth-first from a pseudo-peripheral node
/// until it reaches its target weight (or, by_count, its target number of nodes).
void grow_bisection(const LocalGraph& g, double target0, std::vector<std::int32_t>& side,
                    bool by_count = false) {
  const std::int32_t n = g.n();
  side.assign(n, 1);
  if (n == 0) return;
  std::vector<std::int32_t> order, dist(n);
  const auto bfs = [&](std::int32_t s) {
    std::fill(dist.begin(), dist.end(), -1);
    order.clear();
    order.push_back(s);
    dist[s] = 0;
    for (std::size_t h = 0; h < order.size(); ++h)
      for (std::int32_t a = g.start[order[h]]; a < g.start[order[h] + 1]; ++a)
        if (dist[g.adj[a]] < 0) {
          dist[g.adj[a]] = dist[order[h]] + 1;
          order.push_back(g.adj[a]);
        }
  };
  bfs(0);
  bfs(order.back());
  double w = 0.0;
  for (const std::int32_t v : order) {
    if (w >= target0) break;
    side[v] = 0;
    w += by_count ? 1.0 : g.node_w[v];
  }
}

/// Two-way FM refinement with connectivity kept. Holds side labels, side weights and
/// counts, per-node internal/external arc weight and the number of external neighbours.
class Bisection {
 public:
  Bisection(const LocalGraph& g, const Band& band, std::vector<std::int32_t>& side,
            const std::vector<std::int32_t>& comp, RemovalCheck& check)
      : g_(g), band_(band), side_(side), comp_(comp), check_(check) {
    recompute();
  }

  double violation() const { return band_violation(band_, w_, c_); }
  double cut() const { return cut_; }

  /// Every side keeps, per graph component, its heaviest piece; the other pieces move to
  /// the other side (they touch only it). Side 0 first, then side 1: after the first round
  /// side 0 is one piece per component, and side-1 strays joining it keep it so.
  std::int64_t repair() {
    std::int64_t moved = 0;
    for (int s = 0; s < 2; ++s) {
      std::vector<std::int32_t> piece;
      const std::int32_t np = components(g_, side_.data(), piece);
      std::vector<double> pw(np, 0.0);
      std::vector<std::int32_t> pside(np, -1), pcomp(np, -1);
      for (std::int32_t v = 0; v < g_.n(); ++v) {
        pw[piece[v]] += g_.node_w[v];
        pside[piece[v]] = side_[v];
        pcomp[piece[v]] = comp_[v];
      }
      // Heaviest piece of side s per component (ties: the lower piece id).
      std::vector<std::int32_t> keep;
      std::vector<std::int32_t> best_of(np, -1);  // indexed by component id (≤ n)
      for (std::int32_t p = 0; p < np; ++p) {
        if (pside[p] != s) continue;
        std::int32_t& b = best_of[pcomp[p]];
        if (b < 0 || pw[p] > pw[b]) b = p;
      }
      for (std::int32_t v = 0; v < g_.n(); ++v) {
        const std::int32_t p = piece[v];
        if (pside[p] == s && best_of[pcomp[p]] != p) {
          side_[v] = 1 - s;
          ++moved;
        }
      }
    }
    if (moved > 0) recompute();
    return moved;
  }

  /// FM passes until one brings no gain (at most max_passes). Returns nodes moved (kept).
  std::int64_t refine(int max_passes) {
    std::int64_t kept = 0;
    for (int pass = 0; pass < max_passes; ++pass) {
      const std::int64_t k = fm_pass();
      kept += k;
      if (k == 0) break;
    }
    recompute();  // drop rounding drift of the incremental sums
    return kept;
  }

 private:
  struct Entry {
    double gain;
    std::int32_t v;
    std::uint32_t version;
  };
  static bool entry_less(const Entry& a, const Entry& b) {
    return a.gain != b.gain ? a.gain < b.gain : a.v > b.v;
  }

  void recompute() {
    const std::int32_t n = g_.n();
    w_[0] = w_[1] = 0.0;
    c_[0] = c_[1] = 0;
    ext_.assign(n, 0.0);
    int_.assign(n, 0.0);
    next_.assign(n, 0);
    version_.assign(n, 0);
    cut_ = 0.0;
    for (std::int32_t v = 0; v < n; ++v) {
      w_[side_[v]] += g_.node_w[v];
      ++c_[side_[v]];
      for (std::int32_t a = g_.start[v]; a < g_.start[v + 1]; ++a) {
        if (side_[g_.adj[a]] != side_[v]) {
          ext_[v] += g_.arc_w[a];
          ++next_[v];
          if (g_.adj[a] > v) cut_ += g_.arc_w[a];
        } else {
          int_[v] += g_.arc_w[a];
        }
      }
    }
  }

  double gain(std::int32_t v) const { return ext_[v] - int_[v]; }

  void move(std::int32_t v) {
    const std::int32_t s = side_[v], t = 1 - s;
    side_[v] = t;
    w_[s] -= g_.node_w[v];
    w_[t] += g_.node_w[v];
    --c_[s];
    ++c_[t];
    cut_ -= gain(v);
    std::swap(ext_[v], int_[v]);
    next_[v] = g_.start[v + 1] - g_.start[v] - next_[v];
    ++version_[v];
    for (std::int32_t a = g_.start[v]; a < g_.start[v + 1]; ++a) {
      const std::int32_t u = g_.adj[a];
      const double w = g_.arc_w[a];
      if (side_[u] == s) {
        ext_[u] += w;
        int_[u] -= w;
        ++next_[u];
      } else {
        ext_[u] -= w;
        int_[u] += w;
        --next_[u];
      }
      ++version_[u];
      if (!locked_[u] && next_[u] > 0) push(u);
    }
  }

  void push(std::int32_t v) {
    auto& h = heap_[side_[v]];
    h.push_back({gain(v), v, version_[v]});
    std::push_heap(h.begin(), h.end(), entry_less);
  }

  bool valid(const Entry& e, int s) const {
    return !locked_[e.v] && side_[e.v] == s && version_[e.v] == e.version && next_[e.v] > 0;
  }

  /// Best admissible move out of side s: balance no worse (strictly better while out of
  /// band), side s keeps a node, side s stays connected. Looks at a few valid candidates;
  /// the rejected ones wait in deferred_ until the next move changes things.
  bool candidate(int s, double viol, Entry& out) {
    auto& h = heap_[s];
    int looked = 0;
    while (!h.empty() && looked < 8) {
      std::pop_heap(h.begin(), h.end(), entry_less);
      const Entry e = h.back();
      h.pop_back();
      if (!valid(e, s)) continue;
      ++looked;
      double w[2] = {w_[0], w_[1]};
      std::int32_t c[2] = {c_[0], c_[1]};
      w[s] -= g_.node_w[e.v];
      w[1 - s] += g_.node_w[e.v];
      --c[s];
      ++c[1 - s];
      const double nv = band_violation(band_, w, c);
      const bool balance_ok = viol <= band_.eps ? nv <= band_.eps : nv < viol - band_.eps;
      if (c[s] < 1 || !balance_ok || !check_.safe(g_, side_.data(), e.v)) {
        deferred_.push_back(e);
        continue;
      }
      out = e;
      return true;
    }
    return false;
  }

  /// One FM pass; rolls back to the best prefix (least violation, then least cut).
  /// Returns the number of moves kept.
  std::int64_t fm_pass() {
    const std::int32_t n = g_.n();
    locked_.assign(n, 0);
    heap_[0].clear();
    heap_[1].clear();
    for (std::int32_t v = 0; v < n; ++v)
      if (next_[v] > 0) heap_[side_[v]].push_back({gain(v), v, version_[v]});
    for (auto& h : heap_) std::make_heap(h.begin(), h.end(), entry_less);
    moves_.clear();
    const double cut_eps = 1e-12 * std::max(1.0, cut_);
    double best_viol = violation(), best_cut = cut_;
    std::size_t best_len = 0;
    const std::size_t limit = std::clamp<std::size_t>(n / 20, 25, 150);
    for (;;) {
      const double viol = violation();
      Entry pick{0, -1, 0}, e{0, -1, 0};
      for (int s = 0; s < 2; ++s) {
        const int t = 1 - s;
        const bool source = viol <= band_.eps || w_[s] > band_.hi[s] + band_.eps ||
                            w_[t] < band_.lo[t] - band_.eps || c_[t] < band_.min_count[t];
        if (!source || !candidate(s, viol, e)) continue;
        if (pick.v < 0 || entry_less(pick, e)) {
          if (pick.v >= 0) deferred_.push_back(pick);
          pick = e;
        } else {
          deferred_.push_back(e);
        }
      }
      if (pick.v < 0) break;
      locked_[pick.v] = 1;
      move(pick.v);
      moves_.push_back(pick.v);
      for (const Entry& d : deferred_)
        if (valid(d, side_[d.v])) {
          heap_[side_[d.v]].push_back(d);
          std::push_heap(heap_[side_[d.v]].begin(), heap_[side_[d.v]].end(), entry_less);
        }
      deferred_.clear();
      const double nv = violation();
      if (nv < best_viol - band_.eps ||
          (nv <= best_viol + band_.eps && cut_ < best_cut - cut_eps)) {
        best_viol = nv;
        best_cut = cut_;
        best_len = moves_.size();
      } else if (moves_.size() - best_len >= limit) {
        break;
      }
    }
    deferred_.clear();
    // Undo the tail: each undo restores an earlier (connected) state.
    for (std::size_t i = moves_.size(); i > best_len; --i) {
      locked_[moves_[i - 1]] = 1;  // no re-push during undo
      move(moves_[i - 1]);
    }
    return static_cast<std::int64_t>(best_len);
  }

  const LocalGraph& g_;
  const Band& band_;
  std::vector<std::int32_t>& side_;
  const std::vector<std::int32_t>& comp_;
  RemovalCheck& check_;
  double w_[2] = {0, 0};
  std::int32_t c_[2] = {0, 0};
  double cut_ = 0.0;
  std::vector<double> ext_, int_;
  std::vector<std::int32_t> next_;
  std::vector<std::uint32_t> version_;
  std::vector<char> locked_;
  std::vector<Entry> heap_[2];
  std::vector<Entry> deferred_;
  std::vector<std::int32_t> moves_;
};

/// State of one partitioning run.
struct Run {
  const LocalGraph& g;
  double imbalance;
  std::uint64_t seed;
  PartitionReport& report;
  std::vector<std::int32_t>& part;
  std::vector<std::int32_t> comp;     ///< graph component per node
  std::vector<std::int32_t> scratch;  ///< -1 per node, for induced_subgraph
  RemovalCheck check;
  int trials = 4;                    ///< METIS starts per bisection
  const AngleTerm* angle = nullptr;  ///< folded into bisection arc weights when set
  std::vector<std::int64_t> subset;  ///< current subset per node (angle folding)
  std::int64_t next_subset = 1;
  std::int64_t out_of_band = 0;    ///< bisections that could not meet their window
  std::int64_t too_few_nodes = 0;  ///< subsets with fewer nodes than parts
  std::int64_t parts_moved_between_sides = 0;  ///< bisections whose part counts followed the nodes

  Run(const LocalGraph& graph, double eps, std::uint64_t s, PartitionReport& r,
      std::vector<std::int32_t>& p)
      : g(graph),
        imbalance(eps),
        seed(s),
        report(r),
        part(p),
        scratch(graph.n(), -1),
        check(graph.n()),
        subset(graph.n(), 0) {
    components(g, nullptr, comp);
  }

  /// Splits `nodes` (ascending) into k_s parts numbered offset.., ideal part weight m,
  /// L levels in the whole recursion of this component.
  void split(const std::vector<std::int32_t>& nodes, int k_s, std::int32_t offset, double m,
             int levels) {
    if (k_s == 1) {
      for (const std::int32_t v : nodes) part[v] = offset;
      return;
    }
    if (static_cast<std::int64_t>(nodes.size()) <= k_s) {
      if (static_cast<std::int64_t>(nodes.size()) < k_s) ++too_few_nodes;
      for (std::size_t i = 0; i < nodes.size(); ++i)
        part[nodes[i]] = offset + static_cast<std::int32_t>(i);
      return;
    }
    LocalGraph sub = induced_subgraph(g, nodes, scratch);
    if (angle) {
      for (std::size_t i = 0; i < nodes.size(); ++i)
        scratch[nodes[i]] = static_cast<std::int32_t>(i);
      angle->fold(sub, nodes, scratch, subset);
      for (const std::int32_t v : nodes) scratch[v] = -1;
    }
    // Components of the subset itself: a side must be one piece within each (only a region
    // in more pieces than parts gives a subset of several).
    std::vector<std::int32_t> sub_comp;
    components(sub, nullptr, sub_comp);
    const int k_a = k_s / 2, k_b = k_s - k_a;
    const int r_a = ceil_log2(k_a), r_b = ceil_log2(k_b);
    const double beta_a = imbalance * (levels - r_a) / levels;
    const double beta_b = imbalance * (levels - r_b) / levels;
    const double total = sub.total_node_weight();
    Band band{{k_a * m * (1 - beta_a), k_b * m * (1 - beta_b)},
              {k_a * m * (1 + beta_a), k_b * m * (1 + beta_b)},
              {k_a, k_b},
              std::max(total, 1e-300),
              1e-12 * std::max(total, 1e-300)};
    std::vector<std::int32_t> side;
    if (sub.n() <= kExhaustive && exhaustive_bisection(sub, band, side)) {
      Bisection b(sub, band, side, sub_comp, check);
      if (b.violation() > band.eps) ++out_of_band;
    } else {
      // Several METIS bisections (different seeds), each repaired and refined; the best
      // (least violation, then least cut) is kept. METIS's own cut on a regular grid is
      // often a staircase that FM cannot straighten; more starts fix most of that.
      std::vector<std::int32_t> trial;
      double best_viol = 0.0, best_cut = 0.0;
      for (int t = 0; t < trials; ++t) {
        const std::uint64_t s = seed + static_cast<std::uint64_t>(offset) * 64 + t;
        const double frac = static_cast<double>(k_a) / k_s;
        bool have = metis_partition(sub, 2, {frac, 1.0 - frac}, 1.0 + std::min(beta_a, beta_b),
                                    false, false, s, trial, &report);
        // Both sides must be non-empty for FM to work on a cut.
        const auto ones = have ? std::count(trial.begin(), trial.end(), 1) : 0;
        if (!have || ones == 0 || ones == sub.n()) {
          if (t > 0) continue;
          grow_bisection(sub, total * k_a / k_s, trial);
        }
        Bisection b(sub, band, trial, sub_comp, check);
        std::int64_t repaired = b.repair();
        std::int64_t moved = b.refine(10);
        // FM keeps sides connected; check anyway (region growing after the passes).
        if (const std::int64_t again = b.repair(); again > 0) {
          repaired += again;
          report.late_repairs += again;
          moved += b.refine(10);
        }
        const double v = b.violation(), c = b.cut();
        if (t == 0 || v < best_viol - band.eps ||
            (v <= best_viol + band.eps && c < best_cut * (1 - 1e-12))) {
          best_viol = v;
          best_cut = c;
          side = trial;
          report.repaired_nodes += repaired;
          report.refine_moves += moved;
        }
      }
      if (best_viol > band.eps) ++out_of_band;
    }
    // Both sides must hold cells, each as many as its parts: a bisection that left one
    // empty (cells far heavier than parts) is grown again by cell count.
    if (const auto ones = std::count(side.begin(), side.end(), 1); ones == 0 || ones == sub.n()) {
      grow_bisection(sub, static_cast<double>(sub.n()) * k_a / k_s, side, true);
      ++parts_moved_between_sides;
    }
    std::vector<std::int32_t> a, bn;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      (side[i] == 0 ? a : bn).push_back(nodes[i]);
      subset[nodes[i]] = next_subset + side[i];
    }
    next_subset += 2;
    // A side with fewer nodes than its parts (cells much heavier than a part, as coastal
    // cells are under a graded size field) would leave parts empty: the parts go by the
    // sides' weights instead, as near k_a as each side's node count allows.
    int k_first = k_a;
    if (static_cast<std::int64_t>(a.size()) < k_a || static_cast<std::int64_t>(bn.size()) < k_b) {
      double w_a = 0.0;
      for (const std::int32_t v : a) w_a += g.node_w[v];
      const auto lo = static_cast<int>(
          std::max<std::int64_t>(1, k_s - static_cast<std::int64_t>(bn.size())));
      const auto hi = static_cast<int>(
          std::min<std::int64_t>(static_cast<std::int64_t>(a.size()), k_s - 1));
      const double by_weight = total > 0 ? std::round(k_s * w_a / total) : k_a;
      k_first = std::clamp(static_cast<int>(by_weight), lo, hi);
      ++parts_moved_between_sides;
    }
    split(a, k_first, offset, m, levels);
    split(bn, k_s - k_first, offset + k_first, m, levels);
  }
};

/// Final k-way refinement: boundary nodes move to a neighbouring part when that lowers the
/// cut (or, first, when it brings parts back into their windows), never emptying or
/// disconnecting a part, never taking a part out of its window. Returns nodes moved.
std::int64_t refine_kway(const LocalGraph& g, std::vector<std::int32_t>& part, int k,
                         const std::vector<double>& lo, const std::vector<double>& hi,
                         RemovalCheck& check, const AngleTerm* angle) {
  const std::int32_t n = g.n();
  std::vector<double> w(k, 0.0);
  std::vector<std::int32_t> cnt(k, 0);
  for (std::int32_t v = 0; v < n; ++v) {
    w[part[v]] += g.node_w[v];
    ++cnt[part[v]];
  }
  double wsum = 0.0;
  for (const double x : w) wsum += x;
  const double eps = 1e-12 * std::max(wsum, 1e-300);
  const double gain_tol = 1e-9 * (g.adj.empty() ? 1.0 : g.total_arc_weight() / g.adj.size());
  const auto viol = [&](std::int32_t p, double x) {
    return std::max(0.0, lo[p] - x) + std::max(0.0, x - hi[p]);
  };
  // Arc weight from v to each neighbouring part (small: a node has few neighbours).
  std::vector<std::pair<std::int32_t, double>> conn;
  const auto connections = [&](std::int32_t v) {
    conn.clear();
    for (std::int32_t a = g.start[v]; a < g.start[v + 1]; ++a) {
      const std::int32_t q = part[g.adj[a]];
      auto it = std::find_if(conn.begin(), conn.end(), [q](const auto& c) { return c.first == q; });
      if (it == conn.end()) {
        conn.push_back({q, g.arc_w[a]});
      } else {
        it->second += g.arc_w[a];
      }
    }
  };
  // The best admissible move of v: returns the target part (or -1) and its gain.
  const auto best_move = [&](std::int32_t v, bool balance_phase, double& gain) {
    const std::int32_t p = part[v];
    if (cnt[p] <= 1) return -1;
    connections(v);
    double own = 0.0;
    for (const auto& [q, x] : conn)
      if (q == p) own = x;
    std::int32_t best = -1;
    for (const auto& [q, x] : conn) {
      if (q == p) continue;
      // Cut length saved, plus μ × separator angle deviation saved.
      const double gq = x - own - (angle ? angle->mu() * angle->delta(part.data(), v, q) : 0.0);
      const double before = viol(p, w[p]) + viol(q, w[q]);
      const double after = viol(p, w[p] - g.node_w[v]) + viol(q, w[q] + g.node_w[v]);
      const bool ok = balance_phase ? after < before - eps : gq > gain_tol && after <= before + eps;
      if (!ok) continue;
      if (best < 0 || gq > gain || (gq == gain && q < best)) {
        best = q;
        gain = gq;
      }
    }
    return best;
  };
  std::int64_t moved = 0;
  std::vector<std::pair<double, std::int32_t>> cand;
  for (int phase = 0; phase < 2; ++phase) {
    const bool balance_phase = phase == 0;
    for (int pass = 0; pass < (balance_phase ? 40 : 12); ++pass) {
      if (balance_phase) {
        bool any = false;
        for (std::int32_t p = 0; p < k; ++p) any = any || viol(p, w[p]) > eps;
        if (!any) break;
      }
      cand.clear();
      for (std::int32_t v = 0; v < n; ++v) {
        bool boundary = false;
        for (std::int32_t a = g.start[v]; a < g.start[v + 1] && !boundary; ++a)
          boundary = part[g.adj[a]] != part[v];
        if (!boundary) continue;
        double gain = 0.0;
        if (best_move(v, balance_phase, gain) >= 0) cand.push_back({-gain, v});
      }
      std::sort(cand.begin(), cand.end());
      std::int64_t pass_moves = 0;
      for (const auto& [neg_gain, v] : cand) {
        double gain = 0.0;
        const std::int32_t q = best_move(v, balance_phase, gain);  // state may have changed
        if (q < 0 || !check.safe(g, part.data(), v)) continue;
        const std::int32_t p = part[v];
        w[p] -= g.node_w[v];
        w[q] += g.node_w[v];
        --cnt[p];
        ++cnt[q];
        part[v] = q;
        ++pass_moves;
      }
      moved += pass_moves;
      if (pass_moves == 0) break;
    }
  }
  return moved;
}

/// Both public entry points: recursive bisection, with the angle term folded into the
/// bisections' arc weights when `fold_angle` is set and in the final k-way refinement's
/// gains when `refine_angle` is set.
Partition recursive_bisection(const DualGraph& graph, const LocalGraph& g, int k, double imbalance,
                              const Context& ctx, PartitionReport* report,
                              const AngleTerm* fold_angle, const AngleTerm* refine_angle) {
  if (k < 1) throw InternalError(fmt::format("partition_recursive_bisection: k = {} < 1", k));
  if (!(imbalance >= 0.0) || imbalance >= 1.0)
    throw InternalError(fmt::format("partition_recursive_bisection: imbalance {}", imbalance));
  PartitionReport local;
  PartitionReport& rep = report ? *report : local;
  const std::size_t first_note = rep.notes.size();
  Partition result{k, std::vector<std::int32_t>(g.n(), 0)};
  Run run(g, imbalance, ctx.seed, rep, result.part);
  run.angle = fold_angle;
  const std::int32_t ncomp =
      g.n() == 0 ? 0 : *std::max_element(run.comp.begin(), run.comp.end()) + 1;
  const double total = g.total_node_weight();
  std::vector<double> ideal(k, total / k);  // target weight per part
  if (k > 1 && g.n() > 0) {
    if (ncomp <= k && ncomp > 1) {
      // A region in pieces: parts never span pieces, each piece gets its own share of k.
      std::vector<double> cw(ncomp, 0.0);
      std::vector<std::int32_t> cn(ncomp, 0);
      std::vector<std::vector<std::int32_t>> members(ncomp);
      for (std::int32_t v = 0; v < g.n(); ++v) {
        cw[run.comp[v]] += g.node_w[v];
        ++cn[run.comp[v]];
        members[run.comp[v]].push_back(v);
      }
      const std::vector<std::int32_t> kc = apportion_parts(cw, cn, k);
      std::int32_t offset = 0;
      for (std::int32_t c = 0; c < ncomp; ++c) {
        const double m = cw[c] / kc[c];
        run.split(members[c], kc[c], offset, m, std::max(1, ceil_log2(kc[c])));
        for (std::int32_t i = 0; i < kc[c]; ++i) ideal[offset + i] = m;
        offset += kc[c];
      }
      rep.notes.push_back(fmt::format(
          "graph has {} components: each gets its own parts (targets per component)", ncomp));
      if (offset < k)
        rep.notes.push_back(fmt::format("{} parts left empty: components too small", k - offset));
    } else {
      if (ncomp > k)
        rep.notes.push_back(fmt::format(
            "graph has {} components, more than k = {}: parts connected within components only",
            ncomp, k));
      std::vector<std::int32_t> all(g.n());
      for (std::int32_t v = 0; v < g.n(); ++v) all[v] = v;
      run.split(all, k, 0, total / k, ceil_log2(k));
    }
    std::vector<double> lo(k), hi(k);
    for (int p = 0; p < k; ++p) {
      lo[p] = ideal[p] * (1 - imbalance);
      hi[p] = ideal[p] * (1 + imbalance);
    }
    rep.kway_moves += refine_kway(g, result.part, k, lo, hi, run.check, refine_angle);
    if (run.out_of_band > 0)
      rep.notes.push_back(fmt::format(
          "{} bisections could not meet their balance window (cells too coarse or too heavy)",
          run.out_of_band));
    if (run.parts_moved_between_sides > 0)
      rep.notes.push_back(fmt::format(
          "{} bisections left a side with fewer cells than parts: their parts were divided by "
          "weight instead (more cells, --cells, balance better)",
          run.parts_moved_between_sides));
    if (run.too_few_nodes > 0)
      rep.notes.push_back(fmt::format("{} subsets had fewer nodes than parts: some parts empty",
                                      run.too_few_nodes));
    if (ncomp <= k && !graph_parts_connected(graph, result)) {
      const std::int64_t moved = repair_pieces(g, result.part, k, &rep);
      rep.late_repairs += moved;
      rep.notes.push_back(fmt::format("final region growing moved {} nodes", moved));
    }
  }
  measure_partition(graph, result, imbalance, rep);
  if (refine_angle) rep.angle_penalty = refine_angle->penalty(result.part.data(), &rep.angle_pairs);
  for (std::size_t i = first_note; i < rep.notes.size(); ++i) ctx.log(rep.notes[i]);
  return result;
}

}  // namespace

Partition partition_recursive_bisection(const DualGraph& graph, int k, double imbalance,
                                        const Context& ctx, PartitionReport* report) {
  return recursive_bisection(graph, local_graph(graph), k, imbalance, ctx, report, nullptr,
                             nullptr);
}

Partition partition_recursive_bisection_angle(const DualGraph& graph,
                                              const Tessellation& tessellation, int k,
                                              double imbalance, double angle_weight,
                                              const Context& ctx, PartitionReport* report) {
  if (!(angle_weight >= 0.0) || !std::isfinite(angle_weight))
    throw InternalError(
        fmt::format("partition_recursive_bisection: angle weight {}", angle_weight));
  const LocalGraph g = local_graph(graph);
  // λ is scale-free: the term is measured in mean shared lengths (arc weights).
  const double mean_arc = g.adj.empty() ? 0.0 : g.total_arc_weight() / g.adj.size();
  const AngleTerm angle(tessellation, g, angle_weight * mean_arc);
  PartitionReport folded;
  Partition result = recursive_bisection(graph, g, k, imbalance, ctx, &folded, &angle, &angle);
  if (!folded.balanced) {
    // The folded weights can steer an early bisection to subsets whose own bisections
    // cannot meet their windows (found by RandomRegions.*). Then the plain bisections,
    // with the term only in the k-way refinement (which never leaves a window), are kept
    // when they balance better: the term never costs balance the plain partition meets.
    PartitionReport plain;
    Partition second = recursive_bisection(graph, g, k, imbalance, ctx, &plain, nullptr, &angle);
    if (plain.balanced || plain.max_imbalance < folded.max_imbalance) {
      plain.metis_calls += folded.metis_calls;
      plain.notes.push_back(
          "angle term: the folded bisections missed their balance window; kept the plain "
          "bisections with the term in the k-way refinement only");
      ctx.log(plain.notes.back());
      folded = std::move(plain);
      result = std::move(second);
    }
  }
  if (report) {
    for (std::string& n : folded.notes) report->notes.push_back(std::move(n));
    folded.notes = std::move(report->notes);
    *report = std::move(folded);
  }
  return result;
}

}  // namespace paraquad
