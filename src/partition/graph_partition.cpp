// The METIS baseline, the region-growing repair and the graph plumbing both partitioners
// share (local graphs, METIS weights, apportionment, local connectivity test).
#include "partition/graph_partition.hpp"

#include <fmt/format.h>
#include <metis.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "core/error.hpp"
#include "partition/connectivity.hpp"
#include "partition/graph_partition_detail.hpp"

namespace paraquad {

namespace gp_detail {

static_assert(sizeof(idx_t) == sizeof(std::int32_t), "METIS built with 32-bit idx_t expected");

double LocalGraph::total_node_weight() const {
  double s = 0.0;
  for (const double w : node_w) s += w;
  return s;
}

double LocalGraph::total_arc_weight() const {
  double s = 0.0;
  for (const double w : arc_w) s += w;
  return s;
}

LocalGraph local_graph(const DualGraph& graph) {
  const std::int64_t n = graph.n_nodes();
  const std::int64_t m = graph.n_arcs();
  constexpr std::int64_t kMax = std::numeric_limits<std::int32_t>::max() / 2;
  if (n > kMax || m > kMax)
    throw InternalError(fmt::format("dual graph too large to partition ({} nodes, {} arcs)", n, m));
  if (n == 0 && graph.arc_start.empty() && m == 0) return LocalGraph{{0}, {}, {}, {}};
  if (static_cast<std::int64_t>(graph.arc_start.size()) != n + 1 || graph.arc_start[0] != 0 ||
      graph.arc_start[n] != m || static_cast<std::int64_t>(graph.arc_weight.size()) != m)
    throw InternalError("dual graph: arc_start / arc_weight do not match the arcs");
  LocalGraph g;
  g.start.resize(n + 1);
  g.adj.resize(m);
  g.arc_w.resize(m);
  g.node_w.resize(n);
  for (std::int64_t u = 0; u < n; ++u) {
    const double w = graph.node_weight[u];
    if (!std::isfinite(w) || w < 0)
      throw InternalError(fmt::format("dual graph: node {} has weight {}", u, w));
    g.node_w[u] = w;
    g.start[u] = static_cast<std::int32_t>(graph.arc_start[u]);
    if (graph.arc_start[u + 1] < graph.arc_start[u])
      throw InternalError(fmt::format("dual graph: arc offsets decrease at node {}", u));
  }
  g.start[n] = static_cast<std::int32_t>(m);
  for (std::int64_t u = 0; u < n; ++u) {
    for (std::int64_t a = graph.arc_start[u]; a < graph.arc_start[u + 1]; ++a) {
      const std::int64_t v = graph.adjacency[a];
      const double w = graph.arc_weight[a];
      if (v < 0 || v >= n || v == u || (a > graph.arc_start[u] && graph.adjacency[a - 1] >= v))
        throw InternalError(fmt::format(
            "dual graph: node {} has neighbour {} out of range, repeated, unsorted or itself", u,
            v));
      if (!std::isfinite(w) || w < 0)
        throw InternalError(fmt::format("dual graph: arc {}–{} has weight {}", u, v, w));
      // The reverse arc, by binary search in v's sorted neighbours.
      const auto first = graph.adjacency.begin() + graph.arc_start[v];
      const auto last = graph.adjacency.begin() + graph.arc_start[v + 1];
      const auto it = std::lower_bound(first, last, u);
      if (it == last || *it != u)
        throw InternalError(fmt::format("dual graph: arc {}–{} has no reverse arc", u, v));
      const double back = graph.arc_weight[it - graph.adjacency.begin()];
      g.adj[a] = static_cast<std::int32_t>(v);
      // Same expression both ways (a + b == b + a in IEEE arithmetic): bitwise symmetric.
      g.arc_w[a] = u < v ? 0.5 * (w + back) : 0.5 * (back + w);
    }
  }
  return g;
}

LocalGraph induced_subgraph(const LocalGraph& g, const std::vector<std::int32_t>& nodes,
                            std::vector<std::int32_t>& scratch) {
  const auto n = static_cast<std::int32_t>(nodes.size());
  for (std::int32_t i = 0; i < n; ++i) scratch[nodes[i]] = i;
  LocalGraph s;
  s.start.reserve(n + 1);
  s.node_w.reserve(n);
  s.start.push_back(0);
  for (std::int32_t i = 0; i < n; ++i) {
    const std::int32_t u = nodes[i];
    s.node_w.push_back(g.node_w[u]);
    // Ascending `nodes` keep local neighbour ids ascending.
    for (std::int32_t a = g.start[u]; a < g.start[u + 1]; ++a) {
      const std::int32_t v = scratch[g.adj[a]];
      if (v < 0) continue;
      s.adj.push_back(v);
      s.arc_w.push_back(g.arc_w[a]);
    }
    s.start.push_back(static_cast<std::int32_t>(s.adj.size()));
  }
  for (const std::int32_t u : nodes) scratch[u] = -1;
  return s;
}

std::int32_t components(const LocalGraph& g, const std::int32_t* label,
                        std::vector<std::int32_t>& component) {
  return csr_label_components(g.start, g.adj, g.n(), label, component);
}

void scale_for_metis(const LocalGraph& g, std::vector<std::int32_t>& node_weight,
                     std::vector<std::int32_t>& arc_weight) {
  // 2^27 for each total: coarsening sums node and arc weights, METIS multiplies the total
  // by target fractions and tolerances, and the +1 floors add at most n (or m) more.
  constexpr double kTotal = 134217728.0;
  const auto scaled = [](double w, double factor) {
    return static_cast<std::int32_t>(std::max<double>(1.0, std::llround(w * factor)));
  };
  const double nw = g.total_node_weight();
  const double nf = nw > 0 ? kTotal / nw : 0.0;
  node_weight.resize(g.n());
  for (std::int32_t u = 0; u < g.n(); ++u) node_weight[u] = scaled(g.node_w[u], nf);
  const double aw = g.total_arc_weight();
  const double af = aw > 0 ? kTotal / aw : 0.0;
  arc_weight.resize(g.adj.size());
  // Equal doubles in both directions give equal integers.
  for (std::size_t a = 0; a < g.adj.size(); ++a) arc_weight[a] = scaled(g.arc_w[a], af);
}

bool metis_partition(const LocalGraph& g, int nparts, const std::vector<double>& tpwgts,
                     double ubfactor, bool kway, bool contig, std::uint64_t seed,
                     std::vector<std::int32_t>& part, PartitionReport* report) {
  std::vector<idx_t> vwgt, adjwgt;
  scale_for_metis(g, vwgt, adjwgt);
  std::vector<idx_t> xadj(g.start.begin(), g.start.end());
  std::vector<idx_t> adjncy(g.adj.begin(), g.adj.end());
  idx_t nvtxs = g.n(), ncon = 1, np = nparts, objval = 0;
  std::vector<real_t> tp;
  for (const double t : tpwgts) tp.push_back(static_cast<real_t>(t));
  if (!tp.empty()) {
    // METIS checks that the fractions sum to 1 within its float tolerance: fix rounding.
    real_t sum = 0;
    for (std::size_t i = 0; i + 1 < tp.size(); ++i) sum += tp[i];
    tp.back() = std::max<real_t>(static_cast<real_t>(1e-6), static_cast<real_t>(1.0) - sum);
  }
  real_t ub = static_cast<real_t>(std::max(1.001, ubfactor));
  idx_t options[METIS_NOPTIONS];
  METIS_SetDefaultOptions(options);
  options[METIS_OPTION_OBJTYPE] = METIS_OBJTYPE_CUT;
  options[METIS_OPTION_NUMBERING] = 0;
  options[METIS_OPTION_SEED] = static_cast<idx_t>(seed % 2147483647u);
  if (kway) options[METIS_OPTION_CONTIG] = contig ? 1 : 0;
  std::vector<idx_t> out(std::max<idx_t>(nvtxs, 1), 0);
  if (report) ++report->metis_calls;
  const int status =
      kway ? METIS_PartGraphKway(&nvtxs, &ncon, xadj.data(), adjncy.data(), vwgt.data(), nullptr,
                                 adjwgt.data(), &np, tp.empty() ? nullptr : tp.data(), &ub, options,
                                 &objval, out.data())
           : METIS_PartGraphRecursive(&nvtxs, &ncon, xadj.data(), adjncy.data(), vwgt.data(),
                                      nullptr, adjwgt.data(), &np, tp.empty() ? nullptr : tp.data(),
                                      &ub, options, &objval, out.data());
  if (status != METIS_OK) return false;
  part.assign(out.begin(), out.begin() + nvtxs);
  for (const std::int32_t p : part)
    if (p < 0 || p >= nparts) return false;
  return true;
}

std::vector<std::int32_t> apportion_parts(const std::vector<double>& weight,
                                          const std::vector<std::int32_t>& count, int k) {
  const std::size_t c = weight.size();
  std::vector<std::int32_t> parts(c, 1);
  // Max-heap on weight per part; ties go to the lower component id.
  using Entry = std::pair<double, std::int32_t>;
  const auto less = [](const Entry& a, const Entry& b) {
    return a.first != b.first ? a.first < b.first : a.second > b.second;
  };
  std::priority_queue<Entry, std::vector<Entry>, decltype(less)> heap(less);
  for (std::size_t i = 0; i < c; ++i)
    if (count[i] > 1) heap.push({weight[i], static_cast<std::int32_t>(i)});
  for (std::int64_t left = k - static_cast<std::int64_t>(c); left > 0 && !heap.empty(); --left) {
    const auto [w, i] = heap.top();
    heap.pop();
    ++parts[i];
    if (parts[i] < count[i]) heap.push({weight[i] / parts[i], i});
  }
  return parts;
}

bool RemovalCheck::safe(const LocalGraph& g, const std::int32_t* label, std::int32_t v) {
  const std::int32_t own = label[v];
  if (stamp_ > std::numeric_limits<std::uint32_t>::max() - 4) {
    std::fill(mark_.begin(), mark_.end(), 0u);
    stamp_ = 0;
  }
  const std::uint32_t target = ++stamp_, visited = ++stamp_;
  std::int32_t targets = 0, first = -1;
  for (std::int32_t a = g.start[v]; a < g.start[v + 1]; ++a) {
    const std::int32_t u = g.adj[a];
    if (label[u] != own) continue;
    if (first < 0) {
      first = u;
    } else if (mark_[u] != target) {
      mark_[u] = target;
      ++targets;
    }
  }
  if (targets == 0) return true;  // at most one neighbour of its part: v is a leaf
  mark_[v] = visited;
  mark_[first] = visited;
  queue_.clear();
  queue_.push_back(first);
  for (std::size_t head = 0; head < queue_.size(); ++head) {
    if (static_cast<int>(head) >= budget_) return false;
    const std::int32_t x = queue_[head];
    for (std::int32_t a = g.start[x]; a < g.start[x + 1]; ++a) {
      const std::int32_t u = g.adj[a];
      if (label[u] != own || mark_[u] == visited) continue;
      if (mark_[u] == target && --targets == 0) return true;
      mark_[u] = visited;
      queue_.push_back(u);
    }
  }
  return false;  // the part minus v splits around v
}

std::int64_t repair_pieces(const LocalGraph& g, std::vector<std::int32_t>& part, int k,
                           PartitionReport* report) {
  std::int64_t moved_nodes = 0, moved_pieces = 0;
  std::vector<std::int32_t> piece;
  for (;;) {
    const std::int32_t np = components(g, part.data(), piece);
    // Nodes of each piece (CSR) and its weight; main piece per part = heaviest, ties to the
    // piece with the smaller first node.
    std::vector<std::int32_t> first(np + 1, 0), members(g.n());
    std::vector<double> weight(np, 0.0);
    for (std::int32_t v = 0; v < g.n(); ++v) {
      ++first[piece[v] + 1];
      weight[piece[v]] += g.node_w[v];
    }
    for (std::int32_t p = 0; p < np; ++p) first[p + 1] += first[p];
    {
      std::vector<std::int32_t> fill(first.begin(), first.end() - 1);
      for (std::int32_t v = 0; v < g.n(); ++v) members[fill[piece[v]]++] = v;
    }
    std::vector<std::int32_t> main_piece(k, -1);
    for (std::int32_t p = 0; p < np; ++p) {
      const std::int32_t q = part[members[first[p]]];
      if (main_piece[q] < 0 || weight[p] > weight[main_piece[q]]) main_piece[q] = p;
    }
    std::vector<char> is_main(np, 0);
    for (const std::int32_t p : main_piece)
      if (p >= 0) is_main[p] = 1;
    if (np == static_cast<std::int32_t>(std::count(is_main.begin(), is_main.end(), 1))) break;
    bool progress = false;
    std::vector<double> shared(k, 0.0);
    std::vector<std::int32_t> touched;
    for (std::int32_t p = 0; p < np; ++p) {
      if (is_main[p]) continue;
      const std::int32_t own = part[members[first[p]]];
      // Arc weight shared with the main piece of every neighbouring part.
      touched.clear();
      for (std::int32_t i = first[p]; i < first[p + 1]; ++i) {
        const std::int32_t v = members[i];
        for (std::int32_t a = g.start[v]; a < g.start[v + 1]; ++a) {
          const std::int32_t u = g.adj[a];
          const std::int32_t q = part[u];
          if (q == own || !is_main[piece[u]]) continue;
          if (shared[q] == 0.0) touched.push_back(q);
          shared[q] += std::max(g.arc_w[a], 1e-300);
        }
      }
      if (touched.empty()) continue;  // only touches strays so far (or nothing at all)
      std::int32_t best = touched[0];
      for (const std::int32_t q : touched)
        if (shared[q] > shared[best] || (shared[q] == shared[best] && q < best)) best = q;
      for (const std::int32_t q : touched) shared[q] = 0.0;
      for (std::int32_t i = first[p]; i < first[p + 1]; ++i) {
        part[members[i]] = best;
        piece[members[i]] = main_piece[best];
      }
      is_main[p] = 1;  // now part of best's main piece
      moved_nodes += first[p + 1] - first[p];
      ++moved_pieces;
      progress = true;
    }
    if (!progress) break;  // the rest touch no main piece: separate graph components
  }
  if (report) {
    report->repaired_nodes += moved_nodes;
    report->repaired_pieces += moved_pieces;
  }
  return moved_nodes;
}

}  // namespace gp_detail

using namespace gp_detail;

MetisWeights metis_scaled_weights(const DualGraph& graph) {
  const LocalGraph g = local_graph(graph);
  MetisWeights w;
  scale_for_metis(g, w.node_weight, w.arc_weight);
  return w;
}

std::int64_t repair_part_connectivity(const DualGraph& graph, Partition& partition,
                                      PartitionReport* report) {
  const LocalGraph g = local_graph(graph);
  if (static_cast<std::int32_t>(partition.part.size()) != g.n())
    throw InternalError("repair_part_connectivity: partition does not match the graph");
  const std::int64_t moved = repair_pieces(g, partition.part, partition.k, report);
  if (moved > 0 && report)
    report->notes.push_back(
        fmt::format("region growing moved {} nodes to make parts connected", moved));
  return moved;
}

void measure_partition(const DualGraph& graph, const Partition& partition, double imbalance,
                       PartitionReport& report) {
  const std::vector<double> w = graph_part_weights(graph, partition);
  double total = 0.0;
  for (const double x : w) total += x;
  const double ideal = partition.k > 0 ? total / partition.k : 0.0;
  const auto [lo, hi] = std::minmax_element(w.begin(), w.end());
  report.R_W = w.empty() ? 0.0 : (*lo > 0 ? *hi / *lo : std::numeric_limits<double>::infinity());
  report.max_imbalance = 0.0;
  report.balanced = true;
  for (const double x : w) {
    const double dev = ideal > 0 ? std::abs(x / ideal - 1.0) : 0.0;
    report.max_imbalance = std::max(report.max_imbalance, dev);
    if (dev > imbalance * (1 + 1e-9) + 1e-12) report.balanced = false;
  }
  report.cut = graph_cut_weight(graph, partition);
  report.connected = graph_parts_connected(graph, partition);
  std::vector<std::int32_t> comp;
  report.graph_components = graph_components(graph, &comp);
}

Partition partition_metis_kway(const DualGraph& graph, int k, double imbalance,
                               PartitionReport* report, std::uint64_t seed) {
  if (k < 1) throw InternalError(fmt::format("partition_metis_kway: k = {} < 1", k));
  const LocalGraph g = local_graph(graph);
  PartitionReport local;
  PartitionReport& rep = report ? *report : local;
  Partition result{k, std::vector<std::int32_t>(g.n(), 0)};
  const double ub = 1.0 + imbalance;
  std::vector<std::int32_t> comp;
  const std::int32_t ncomp = components(g, nullptr, comp);
  std::vector<std::int32_t> part;
  const auto whole_without_contig = [&] {
    if (!metis_partition(g, k, {}, ub, true, false, seed, part, &rep))
      throw InternalError(fmt::format("METIS_PartGraphKway failed (k = {})", k));
    result.part = part;
  };
  if (k == 1 || g.n() == 0) {
    // one part: nothing to cut
  } else if (ncomp == 1) {
    if (metis_partition(g, k, {}, ub, true, true, seed, part, &rep)) {
      result.part = part;
    } else {
      rep.notes.push_back("METIS refused contiguity; partitioned without it");
      whole_without_contig();
    }
  } else if (ncomp <= k) {
    // Contiguity fails on a disconnected graph: one METIS call per component, with parts
    // apportioned by weight.
    std::vector<double> cw(ncomp, 0.0);
    std::vector<std::int32_t> cn(ncomp, 0);
    std::vector<std::vector<std::int32_t>> members(ncomp);
    for (std::int32_t v = 0; v < g.n(); ++v) {
      cw[comp[v]] += g.node_w[v];
      ++cn[comp[v]];
      members[comp[v]].push_back(v);
    }
    const std::vector<std::int32_t> kc = apportion_parts(cw, cn, k);
    rep.notes.push_back(fmt::format("graph has {} components: partitioned one by one", ncomp));
    std::vector<std::int32_t> scratch(g.n(), -1);
    std::int32_t offset = 0;
    for (std::int32_t c = 0; c < ncomp; ++c) {
      if (kc[c] > 1) {
        const LocalGraph s = induced_subgraph(g, members[c], scratch);
        if (!metis_partition(s, kc[c], {}, ub, true, true, seed, part, &rep) &&
            !metis_partition(s, kc[c], {}, ub, true, false, seed, part, &rep))
          throw InternalError(fmt::format("METIS_PartGraphKway failed (k = {})", kc[c]));
        for (std::size_t i = 0; i < members[c].size(); ++i)
          result.part[members[c][i]] = offset + part[i];
      } else {
        for (const std::int32_t v : members[c]) result.part[v] = offset;
      }
      offset += kc[c];
    }
    if (offset < k)
      rep.notes.push_back(
          fmt::format("{} parts left empty: components have too few nodes", k - offset));
  } else {
    rep.notes.push_back(fmt::format(
        "graph has {} components, more than k = {}: parts cannot all be connected", ncomp, k));
    whole_without_contig();
  }
  const std::int64_t moved = repair_pieces(g, result.part, k, &rep);
  if (moved > 0)
    rep.notes.push_back(
        fmt::format("METIS left parts in pieces: region growing moved {} nodes", moved));
  measure_partition(graph, result, imbalance, rep);
  return result;
}

}  // namespace paraquad
