// The exact partitioner (exact_partition.hpp): one mixed-integer model per bisection,
// solved to proven optimality with COIN-OR CBC, connectivity cuts added lazily.
#include "partition/exact_partition.hpp"

// CBC / CGL / OSI (Debian coinor-lib*-dev; include directory from pkg-config).
#include <CbcModel.hpp>  // first: the other Cbc headers rely on its declarations
// clang-format off
#include <CbcHeuristic.hpp>
#include <CbcHeuristicLocal.hpp>
// clang-format on
#include <fmt/format.h>

#include <CglCutGenerator.hpp>
#include <CoinMessageHandler.hpp>
#include <CoinPackedMatrix.hpp>
#include <OsiClpSolverInterface.hpp>
#include <OsiCuts.hpp>
#include <OsiRowCut.hpp>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <queue>
#include <utility>

#include "core/error.hpp"
#include "partition/connectivity.hpp"
#include "partition/graph_partition_detail.hpp"

namespace paraquad {

namespace {

using gp_detail::LocalGraph;

/// Balance tolerance of a side's weight, relative to the total (the brute-force tests use
/// the same figure).
constexpr double kBandTolerance = 1e-12;

/// δ of SPEC §2 for two edges leaving the same vertex along a and b.
double angle_deviation(Point a, Point b) {
  const double theta = std::atan2(std::abs(cross(a, b)), dot(a, b));
  const double h = std::numbers::pi / 2;
  return std::min({theta, std::abs(theta - h), std::abs(theta - 2 * h), std::abs(theta - 3 * h)});
}

// ---------------------------------------------------------------------------------------
// Angle pairs of the whole tessellation

/// Every unordered pair of interior edges (cells on both sides, different, positive length)
/// at a shared vertex — the pairs SPEC §2 counts when both edges are separators — with its
/// deviation φ, listed per cell (each pair once per distinct cell of its two edges).
struct AnglePairs {
  struct Pair {
    std::array<std::int32_t, 2> e, f;  ///< the cells of the two edges
    double phi;
  };
  std::vector<Pair> pairs;
  std::vector<std::int32_t> cell_start, cell_pair;

  AnglePairs(const Tessellation& t) {
    std::vector<std::int64_t> vstart(t.n_vertices() + 1, 0);
    std::vector<std::int64_t> edges;
    for (std::int64_t e = 0; e < t.n_edges(); ++e) {
      const auto [l, r] = t.edge_cells[e];
      if (l < 0 || r < 0 || l == r || !(t.edge_length(e) > 0.0)) continue;
      edges.push_back(e);
      ++vstart[t.edge_vertices[e][0] + 1];
      ++vstart[t.edge_vertices[e][1] + 1];
    }
    for (std::int64_t v = 0; v < t.n_vertices(); ++v) vstart[v + 1] += vstart[v];
    std::vector<std::int64_t> incident(vstart.back());
    {
      std::vector<std::int64_t> fill(vstart.begin(), vstart.end() - 1);
      for (const std::int64_t e : edges)
        for (const std::int64_t v : t.edge_vertices[e]) incident[fill[v]++] = e;
    }
    const auto direction = [&](std::int64_t e, std::int64_t v) {
      const auto& ev = t.edge_vertices[e];
      return t.vertices[ev[0] == v ? ev[1] : ev[0]] - t.vertices[v];
    };
    const auto cells = [&](std::int64_t e) {
      return std::array<std::int32_t, 2>{static_cast<std::int32_t>(t.edge_cells[e][0]),
                                         static_cast<std::int32_t>(t.edge_cells[e][1])};
    };
    for (std::int64_t v = 0; v < t.n_vertices(); ++v)
      for (std::int64_t i = vstart[v]; i < vstart[v + 1]; ++i)
        for (std::int64_t j = i + 1; j < vstart[v + 1]; ++j) {
          const std::int64_t e = incident[i], f = incident[j];
          pairs.push_back({cells(e), cells(f), angle_deviation(direction(e, v), direction(f, v))});
        }
    cell_start.assign(t.n_cells() + 1, 0);
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<std::int32_t> fill;
      if (pass == 1) {
        for (std::int64_t c = 0; c < t.n_cells(); ++c) cell_start[c + 1] += cell_start[c];
        cell_pair.resize(cell_start.back());
        fill.assign(cell_start.begin(), cell_start.end() - 1);
      }
      for (std::size_t p = 0; p < pairs.size(); ++p) {
        std::array<std::int32_t, 4> c{pairs[p].e[0], pairs[p].e[1], pairs[p].f[0], pairs[p].f[1]};
        std::sort(c.begin(), c.end());
        for (int i = 0; i < 4; ++i) {
          if (i > 0 && c[i] == c[i - 1]) continue;
          if (pass == 0)
            ++cell_start[c[i] + 1];
          else
            cell_pair[fill[c[i]]++] = static_cast<std::int32_t>(p);
        }
      }
    }
  }

  /// D_θ of a partition (Σ φ over pairs whose two edges are both separators) and N_C.
  double penalty(const std::vector<std::int32_t>& part, std::int64_t* count) const {
    double d = 0.0;
    std::int64_t n = 0;
    for (const Pair& p : pairs)
      if (part[p.e[0]] != part[p.e[1]] && part[p.f[0]] != part[p.f[1]]) {
        d += p.phi;
        ++n;
      }
    if (count) *count = n;
    return d;
  }
};

// ---------------------------------------------------------------------------------------
// The model of one bisection

/// Weight window and node counts of the two sides of one bisection.
struct Band {
  double lo[2], hi[2];
  std::int32_t min_count[2];
};

struct Model {
  const LocalGraph* g = nullptr;
  std::int32_t n = 0, m = 0;                     ///< nodes, undirected arcs
  std::vector<std::array<std::int32_t, 2>> arc;  ///< (u < v), local ids
  std::vector<std::int32_t> csr_arc;             ///< per CSR entry of g: its undirected arc
  std::vector<double> length;                    ///< per arc: shared length (cut cost)
  std::vector<double> angle;                     ///< per arc: Σ φ of the pairs priced on it
  struct Product {
    std::int32_t e, f, g;  ///< arcs of the two edges; arc between the outer cells or -1
    double phi;
  };
  std::vector<Product> products;                       ///< pair terms φ·y_e·y_f
  std::vector<std::array<std::int32_t, 3>> triangles;  ///< arcs of 3-cliques
  double lambda = 0.0;
  double total = 0.0;                 ///< W
  double side1_lo = 0, side1_hi = 0;  ///< allowed weight of side 1 (tolerance included)
  std::int32_t count1_lo = 0, count1_hi = 0;
  bool symmetric = false;  ///< sides interchangeable: node 0 fixed to side 0
  double scale = 1.0;      ///< objective unit (mean arc length)

  std::int32_t n_cols() const { return n + m + static_cast<std::int32_t>(products.size()); }
  std::int32_t find_arc(std::int32_t u, std::int32_t v) const {
    const auto first = g->adj.begin() + g->start[u], last = g->adj.begin() + g->start[u + 1];
    const auto it = std::lower_bound(first, last, v);
    return it != last && *it == v ? csr_arc[it - g->adj.begin()] : -1;
  }
  double cost(std::int32_t a) const { return length[a] + lambda * angle[a]; }

  /// L_S + λ·D_θ of the pairs this bisection decides (unscaled).
  double objective(const std::vector<char>& side) const {
    double s = 0.0;
    const auto cut = [&](std::int32_t a) { return side[arc[a][0]] != side[arc[a][1]]; };
    for (std::int32_t a = 0; a < m; ++a)
      if (cut(a)) s += cost(a);
    for (const Product& p : products)
      if (cut(p.e) && cut(p.f)) s += lambda * p.phi;
    return s;
  }
  bool balanced(const std::vector<char>& side) const {
    double w = 0.0;
    std::int32_t c = 0;
    for (std::int32_t v = 0; v < n; ++v)
      if (side[v]) w += g->node_w[v], ++c;
    return w >= side1_lo && w <= side1_hi && c >= count1_lo && c <= count1_hi &&
           !(symmetric && side[0]);
  }
  /// The full column vector (x, y, z) of a labelling.
  std::vector<double> columns(const std::vector<char>& side) const {
    std::vector<double> x(n_cols(), 0.0);
    for (std::int32_t v = 0; v < n; ++v) x[v] = side[v];
    for (std::int32_t a = 0; a < m; ++a) x[n + a] = side[arc[a][0]] != side[arc[a][1]];
    for (std::size_t p = 0; p < products.size(); ++p)
      x[n + m + p] = x[n + products[p].e] * x[n + products[p].f];
    return x;
  }
};

/// The model of bisecting the subgraph `g` of local nodes `nodes` (global ids).
/// local: global → local id (−1 outside); subset: global → current subset id.
Model build_model(const LocalGraph& g, const std::vector<std::int32_t>& nodes,
                  const std::vector<std::int32_t>& local, const std::vector<std::int64_t>& subset,
                  const AnglePairs& pairs, double lambda, const Band& band, bool symmetric) {
  Model md;
  md.g = &g;
  md.n = g.n();
  md.lambda = lambda;
  md.symmetric = symmetric;
  md.csr_arc.assign(g.adj.size(), -1);
  for (std::int32_t u = 0; u < g.n(); ++u)
    for (std::int32_t i = g.start[u]; i < g.start[u + 1]; ++i) {
      const std::int32_t v = g.adj[i];
      if (v < u) continue;
      md.csr_arc[i] = static_cast<std::int32_t>(md.arc.size());
      md.arc.push_back({u, v});
      md.length.push_back(g.arc_w[i]);
    }
  for (std::int32_t u = 0; u < g.n(); ++u)
    for (std::int32_t i = g.start[u]; i < g.start[u + 1]; ++i)
      if (g.adj[i] < u) {
        const auto first = g.adj.begin() + g.start[g.adj[i]];
        const auto last = g.adj.begin() + g.start[g.adj[i] + 1];
        md.csr_arc[i] = md.csr_arc[std::lower_bound(first, last, u) - g.adj.begin()];
      }
  md.m = static_cast<std::int32_t>(md.arc.size());
  md.angle.assign(md.m, 0.0);

  // Angle pairs: each pair once, classified by where its two edges lie.
  if (lambda > 0.0) {
    std::map<std::pair<std::int32_t, std::int32_t>, std::size_t> product_of;
    std::vector<char> done(pairs.pairs.size(), 0);
    for (const std::int32_t c : nodes)
      for (std::int32_t i = pairs.cell_start[c]; i < pairs.cell_start[c + 1]; ++i) {
        const std::int32_t pi = pairs.cell_pair[i];
        if (done[pi]) continue;
        done[pi] = 1;
        const auto& p = pairs.pairs[pi];
        if (!(p.phi > 0.0)) continue;
        const auto [a, b] = p.e;
        const auto [c1, d1] = p.f;
        const bool free_e = local[a] >= 0 && local[b] >= 0;
        const bool free_f = local[c1] >= 0 && local[d1] >= 0;
        const bool fixed_e = !free_e && subset[a] != subset[b];
        const bool fixed_f = !free_f && subset[c1] != subset[d1];
        if (free_e && fixed_f) {
          md.angle[md.find_arc(local[a], local[b])] += p.phi;
        } else if (free_f && fixed_e) {
          md.angle[md.find_arc(local[c1], local[d1])] += p.phi;
        } else if (free_e && free_f) {
          const std::int32_t la = local[a], lb = local[b], lc = local[c1], ld = local[d1];
          const std::int32_t ae = md.find_arc(la, lb), af = md.find_arc(lc, ld);
          if (ae < 0 || af < 0) throw InternalError("exact partition: angle pair without an arc");
          if (ae == af) {
            md.angle[ae] += p.phi;
            continue;
          }
          std::int32_t o1 = -1, o2 = -1;
          if (la == lc || la == ld) o1 = lb, o2 = la == lc ? ld : lc;
          if (lb == lc || lb == ld) o1 = la, o2 = lb == lc ? ld : lc;
          const std::int32_t ag = o1 >= 0 ? md.find_arc(o1, o2) : -1;
          if (ag >= 0) {
            // [o1 ≠ s][s ≠ o2] = (y_e + y_f − y_g)/2 for two labels: linear, and with the
            // triangle rows of (e, f, g) as tight as the product's own linearisation.
            md.angle[ae] += p.phi / 2;
            md.angle[af] += p.phi / 2;
            md.angle[ag] -= p.phi / 2;
            continue;
          }
          const auto key = std::minmax(ae, af);
          const auto [it, inserted] = product_of.try_emplace(key, md.products.size());
          if (inserted)
            md.products.push_back({key.first, key.second, ag, p.phi});
          else
            md.products[it->second].phi += p.phi;
        }
      }
  }

  // 3-cliques of the graph (every Voronoi vertex of three cells gives one).
  for (std::int32_t a = 0; a < md.m; ++a) {
    const auto [u, v] = md.arc[a];
    for (std::int32_t i = g.start[u]; i < g.start[u + 1]; ++i) {
      const std::int32_t w = g.adj[i];
      if (w <= v) continue;
      if (const std::int32_t vw = md.find_arc(v, w); vw >= 0)
        md.triangles.push_back({a, md.csr_arc[i], vw});
    }
  }

  md.total = g.total_node_weight();
  const double tol = kBandTolerance * md.total;
  md.side1_lo = std::max(band.lo[1], md.total - band.hi[0]) - tol;
  md.side1_hi = std::min(band.hi[1], md.total - band.lo[0]) + tol;
  md.count1_lo = band.min_count[1];
  md.count1_hi = md.n - band.min_count[0];
  double len = 0.0;
  for (const double l : md.length) len += l;
  md.scale = md.m > 0 && len > 0.0 ? len / md.m : 1.0;
  return md;
}

// ---------------------------------------------------------------------------------------
// Connectivity

/// Pieces of side q: component id per node of side q (−1 elsewhere); returns their number.
std::int32_t side_pieces(const LocalGraph& g, const std::vector<char>& side, char q,
                         std::vector<std::int32_t>& piece) {
  piece.assign(g.n(), -1);
  std::int32_t count = 0;
  std::vector<std::int32_t> stack;
  for (std::int32_t s = 0; s < g.n(); ++s) {
    if (side[s] != q || piece[s] >= 0) continue;
    piece[s] = count;
    stack.push_back(s);
    while (!stack.empty()) {
      const std::int32_t u = stack.back();
      stack.pop_back();
      for (std::int32_t i = g.start[u]; i < g.start[u + 1]; ++i)
        if (const std::int32_t v = g.adj[i]; side[v] == q && piece[v] < 0) {
          piece[v] = count;
          stack.push_back(v);
        }
    }
    ++count;
  }
  return count;
}

bool both_sides_connected(const LocalGraph& g, const std::vector<char>& side) {
  std::vector<std::int32_t> piece;
  return side_pieces(g, side, 0, piece) == 1 && side_pieces(g, side, 1, piece) == 1;
}

/// A linear row lo ≤ Σ coef·col ≤ hi.
struct Row {
  std::vector<int> index;
  std::vector<double> coef;
  double lo, hi;
};

/// Node-cut constraints violated by a labelling whose side q is in pieces: for every
/// ordered pair of pieces (A, B), S = the neighbours of the component R of B's first node
/// in G − N(A) (a minimal separator of A from R), a = A's first node, b = B's first; both
/// x_a + x_b − Σ_S x_s ≤ 1 and its complement −x_a − x_b + Σ_S x_s ≤ |S| − 1.
void connectivity_rows(const LocalGraph& g, const std::vector<char>& side, std::vector<Row>& rows) {
  std::vector<std::int32_t> piece, first, mark(g.n(), 0), stack;
  for (char q = 0; q < 2; ++q) {
    const std::int32_t count = side_pieces(g, side, q, piece);
    if (count < 2) continue;
    first.assign(count, -1);
    for (std::int32_t v = g.n() - 1; v >= 0; --v)
      if (piece[v] >= 0) first[piece[v]] = v;
    const std::int32_t limit = std::min<std::int32_t>(count, 8);  // pieces paired: ≤ 56 cuts
    for (std::int32_t pa = 0; pa < limit; ++pa)
      for (std::int32_t pb = 0; pb < limit; ++pb) {
        if (pa == pb) continue;
        // mark: 1 = N(A), 2 = R.
        std::fill(mark.begin(), mark.end(), 0);
        for (std::int32_t u = 0; u < g.n(); ++u)
          if (piece[u] == pa)
            for (std::int32_t i = g.start[u]; i < g.start[u + 1]; ++i)
              if (piece[g.adj[i]] != pa) mark[g.adj[i]] = 1;
        const std::int32_t b = first[pb];
        mark[b] = 2;
        stack.assign(1, b);
        std::vector<std::int32_t> sep;
        while (!stack.empty()) {
          const std::int32_t u = stack.back();
          stack.pop_back();
          for (std::int32_t i = g.start[u]; i < g.start[u + 1]; ++i) {
            const std::int32_t v = g.adj[i];
            if (mark[v] == 1) {
              mark[v] = 3;  // in S
              sep.push_back(v);
            } else if (mark[v] == 0 && piece[v] != pa) {
              mark[v] = 2;
              stack.push_back(v);
            }
          }
        }
        std::sort(sep.begin(), sep.end());
        const std::int32_t a = first[pa];
        Row r1{{a, b}, {1.0, 1.0}, -COIN_DBL_MAX, 1.0};
        Row r0{{a, b}, {-1.0, -1.0}, -COIN_DBL_MAX, static_cast<double>(sep.size()) - 1.0};
        for (const std::int32_t s : sep) {
          r1.index.push_back(s), r1.coef.push_back(-1.0);
          r0.index.push_back(s), r0.coef.push_back(1.0);
        }
        rows.push_back(std::move(r1));
        rows.push_back(std::move(r0));
      }
  }
}

// ---------------------------------------------------------------------------------------
// The cut generator: knapsack-tree inequalities from the LP's y, connectivity cuts at
// integral LP solutions.

struct Counters {
  std::int64_t lazy_cuts = 0;  ///< connectivity rows (in the tree and in the outer loop)
  std::int64_t tree_cuts = 0;  ///< knapsack-tree cuts
  std::int64_t calls = 0;
  double seconds = 0.0;  ///< time spent separating
};

class BisectionCuts : public CglCutGenerator {
 public:
  BisectionCuts(const Model& model, Counters* counters) : md_(&model), counters_(counters) {}
  CglCutGenerator* clone() const override { return new BisectionCuts(*this); }

  void generateCuts(const OsiSolverInterface& si, OsiCuts& cs,
                    const CglTreeInfo info = CglTreeInfo()) override {
    const auto t0 = std::chrono::steady_clock::now();
    struct Timer {
      std::chrono::steady_clock::time_point t0;
      Counters* c;
      ~Timer() {
        c->seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      }
    } timer{t0, counters_};
    const Model& md = *md_;
    const double* sol = si.getColSolution();
    ++counters_->calls;
    // Connectivity of an integral solution.
    bool integral = true;
    for (std::int32_t v = 0; v < md.n && integral; ++v)
      integral = std::abs(sol[v] - std::round(sol[v])) < 1e-6;
    if (integral) {
      std::vector<char> side;
      side.reserve(md.n);
      for (std::int32_t v = 0; v < md.n; ++v) side.push_back(sol[v] > 0.5);
      std::vector<Row> rows;
      connectivity_rows(*md.g, side, rows);
      for (Row& r : rows) insert(r, cs);
      counters_->lazy_cuts += static_cast<std::int64_t>(rows.size());
      if (!rows.empty()) return;
    }
    tree_cuts(sol, info.level == 0 ? 1 : std::max(1, md.n / 16), cs);
  }

 private:
  static void insert(const Row& r, OsiCuts& cs) {
    OsiRowCut cut;
    cut.setRow(static_cast<int>(r.index.size()), r.index.data(), r.coef.data());
    cut.setLb(r.lo);
    cut.setUb(r.hi);
    cut.setGloballyValid(true);
    cs.insertIfNotDuplicate(cut);
  }

  /// Σ_e min(W(T_e), R) y_e ≥ R for shortest-path trees T (lengths y*) from every
  /// `stride`-th root; R = W − (heaviest side allowed). Adds the most violated few.
  void tree_cuts(const double* sol, std::int32_t stride, OsiCuts& cs) {
    const Model& md = *md_;
    const LocalGraph& g = *md.g;
    const double heaviest = std::max(md.side1_hi, md.total - md.side1_lo);
    const double rhs = (md.total - heaviest) / md.total;  // scaled: W = 1
    if (!(rhs > 1e-9)) return;
    struct Candidate {
      double violation;
      Row row;
    };
    std::vector<Candidate> found;
    std::vector<double> dist(md.n);
    std::vector<std::int32_t> parent_arc(md.n), order;
    std::vector<double> below(md.n);
    using Item = std::pair<double, std::int32_t>;
    for (std::int32_t r = 0; r < md.n; r += stride) {
      std::fill(dist.begin(), dist.end(), std::numeric_limits<double>::infinity());
      std::fill(parent_arc.begin(), parent_arc.end(), -1);
      order.clear();
      std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
      dist[r] = 0.0;
      heap.push({0.0, r});
      while (!heap.empty()) {
        const auto [d, u] = heap.top();
        heap.pop();
        if (d > dist[u]) continue;
        order.push_back(u);
        for (std::int32_t i = g.start[u]; i < g.start[u + 1]; ++i) {
          const std::int32_t v = g.adj[i], a = md.csr_arc[i];
          const double nd = d + std::max(0.0, sol[md.n + a]);
          if (nd < dist[v]) {
            dist[v] = nd;
            parent_arc[v] = a;
            heap.push({nd, v});
          }
        }
      }
      for (std::int32_t v = 0; v < md.n; ++v) below[v] = g.node_w[v] / md.total;
      Row row{{}, {}, rhs, COIN_DBL_MAX};
      double lhs = 0.0;
      for (auto it = order.rbegin(); it != order.rend(); ++it) {
        const std::int32_t v = *it;
        const std::int32_t a = parent_arc[v];
        if (a < 0) continue;
        const std::int32_t p = md.arc[a][0] == v ? md.arc[a][1] : md.arc[a][0];
        below[p] += below[v];
        const double c = std::min(below[v], rhs);
        row.index.push_back(md.n + a);
        row.coef.push_back(c);
        lhs += c * std::max(0.0, sol[md.n + a]);
      }
      if (lhs < rhs - 1e-6) found.push_back({rhs - lhs, std::move(row)});
    }
    std::stable_sort(found.begin(), found.end(), [](const Candidate& a, const Candidate& b) {
      return a.violation > b.violation;
    });
    const std::size_t keep = std::min<std::size_t>(found.size(), 8);
    for (std::size_t i = 0; i < keep; ++i) insert(found[i].row, cs);
    counters_->tree_cuts += static_cast<std::int64_t>(keep);
  }

  const Model* md_;
  Counters* counters_;
};

// ---------------------------------------------------------------------------------------
// The incumbent: greedy connected growth from every seed

/// Local search from a feasible labelling: single-node moves, then swaps of two boundary
/// nodes of different sides, first improvement, while the labelling stays balanced with
/// both sides connected; until no move improves the objective.
void improve(const Model& md, std::vector<char>& side) {
  const LocalGraph& g = *md.g;
  double obj = md.objective(side);
  const auto better = [&](std::vector<char>& lab) {
    if (!md.balanced(lab)) return false;
    const double o = md.objective(lab);
    if (!(o < obj - 1e-12 * std::max(1.0, std::abs(obj))) || !both_sides_connected(g, lab))
      return false;
    obj = o;
    return true;
  };
  std::vector<std::int32_t> border[2];
  for (bool improved = true; improved;) {
    improved = false;
    for (std::int32_t v = 0; v < md.n; ++v) {
      side[v] = !side[v];
      if (better(side))
        improved = true;
      else
        side[v] = !side[v];
    }
    if (improved) continue;
    border[0].clear();
    border[1].clear();
    for (std::int32_t v = 0; v < md.n; ++v)
      for (std::int32_t i = g.start[v]; i < g.start[v + 1]; ++i)
        if (side[g.adj[i]] != side[v]) {
          border[static_cast<int>(side[v])].push_back(v);
          break;
        }
    for (const std::int32_t u : border[0]) {
      for (const std::int32_t v : border[1]) {
        if (side[u] != 0 || side[v] != 1) continue;
        side[u] = 1;
        side[v] = 0;
        if (better(side)) {
          improved = true;
        } else {
          side[u] = 0;
          side[v] = 1;
        }
      }
    }
  }
}

/// The best labelling found by growing a side from every node (each time adding the
/// frontier node most attached to the side), among the prefixes that are balanced with
/// both sides connected, the best few of them improved by local search. Empty when none is.
std::vector<char> greedy_start(const Model& md) {
  const LocalGraph& g = *md.g;
  std::vector<char> best, side(md.n);
  double best_obj = std::numeric_limits<double>::infinity();
  std::vector<std::pair<double, std::vector<char>>> starts;  // best prefix of every seed
  std::vector<double> attach(md.n);
  std::vector<char> frontier(md.n);
  for (std::int32_t s = 0; s < md.n; ++s) {
    best_obj = std::numeric_limits<double>::infinity();
    best.clear();
    std::fill(side.begin(), side.end(), 0);
    std::fill(attach.begin(), attach.end(), 0.0);
    std::fill(frontier.begin(), frontier.end(), 0);
    double w = 0.0;
    std::int32_t v = s;
    for (std::int32_t step = 0; step + 1 < md.n && v >= 0; ++step) {
      side[v] = 1;
      w += g.node_w[v];
      frontier[v] = 0;
      for (std::int32_t i = g.start[v]; i < g.start[v + 1]; ++i) {
        const std::int32_t u = g.adj[i];
        attach[u] += g.arc_w[i];
        if (!side[u]) frontier[u] = 1;
      }
      // Try this prefix as side 1, and (if the sides differ) its complement.
      for (int flip = 0; flip < 2; ++flip) {
        std::vector<char> lab = side;
        if (flip)
          for (auto& c : lab) c = !c;
        if (!md.balanced(lab)) continue;
        const double obj = md.objective(lab);
        if (obj < best_obj && both_sides_connected(g, lab)) {
          best_obj = obj;
          best = lab;
        }
      }
      v = -1;
      double best_attach = -1.0;
      for (std::int32_t u = 0; u < md.n; ++u) {
        if (!frontier[u]) continue;
        double out = 0.0;
        for (std::int32_t i = g.start[u]; i < g.start[u + 1]; ++i)
          if (!side[g.adj[i]]) out += g.arc_w[i];
        const double score = attach[u] - out;
        if (v < 0 || score > best_attach) v = u, best_attach = score;
      }
    }
    if (!best.empty()) starts.emplace_back(best_obj, best);
  }
  std::stable_sort(starts.begin(), starts.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  starts.erase(std::unique(starts.begin(), starts.end(),
                           [](const auto& a, const auto& b) { return a.second == b.second; }),
               starts.end());
  best.clear();
  best_obj = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < starts.size() && i < 4; ++i) {
    std::vector<char> lab = starts[i].second;
    improve(md, lab);
    if (const double o = md.objective(lab); o < best_obj) best_obj = o, best = lab;
  }
  return best;
}

// ---------------------------------------------------------------------------------------
// Solving one bisection

struct SolveStats {
  std::int64_t bb_nodes = 0;
  std::int64_t resolves = 0;  ///< branch-and-bound runs (1 when no cut was needed after)
  std::int64_t no_goods = 0;  ///< solutions cut off for missing the band by LP tolerance
  Counters counters;
  double seconds = 0.0;
};

/// Optimal labelling of the model (side[v] ∈ {0, 1}); false when none is feasible.
bool solve_bisection(const Model& md, std::vector<char>& side, SolveStats& stats) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::int32_t n = md.n, m = md.m, ncols = md.n_cols();
  std::vector<Row> rows;
  const auto X = [](std::int32_t v) { return v; };
  const auto Y = [&](std::int32_t a) { return n + a; };
  for (std::int32_t a = 0; a < m; ++a) {
    const auto [u, v] = md.arc[a];
    rows.push_back({{Y(a), X(u), X(v)}, {1.0, -1.0, 1.0}, 0.0, COIN_DBL_MAX});
    rows.push_back({{Y(a), X(u), X(v)}, {1.0, 1.0, -1.0}, 0.0, COIN_DBL_MAX});
    rows.push_back({{Y(a), X(u), X(v)}, {1.0, -1.0, -1.0}, -COIN_DBL_MAX, 0.0});
    rows.push_back({{Y(a), X(u), X(v)}, {1.0, 1.0, 1.0}, -COIN_DBL_MAX, 2.0});
  }
  for (std::size_t p = 0; p < md.products.size(); ++p) {
    const auto& pr = md.products[p];
    const int z = n + m + static_cast<int>(p);
    rows.push_back({{z, Y(pr.e), Y(pr.f)}, {1.0, -1.0, -1.0}, -1.0, COIN_DBL_MAX});
    if (pr.g >= 0)
      rows.push_back({{z, Y(pr.e), Y(pr.f), Y(pr.g)}, {2.0, -1.0, -1.0, 1.0}, 0.0, COIN_DBL_MAX});
  }
  for (const auto& t : md.triangles) {
    for (int i = 0; i < 3; ++i)
      rows.push_back(
          {{Y(t[i]), Y(t[(i + 1) % 3]), Y(t[(i + 2) % 3])}, {1.0, -1.0, -1.0}, -COIN_DBL_MAX, 0.0});
    rows.push_back({{Y(t[0]), Y(t[1]), Y(t[2])}, {1.0, 1.0, 1.0}, -COIN_DBL_MAX, 2.0});
  }
  {
    Row bal{{}, {}, md.side1_lo / md.total, md.side1_hi / md.total};
    Row cnt{{}, {}, static_cast<double>(md.count1_lo), static_cast<double>(md.count1_hi)};
    for (std::int32_t v = 0; v < n; ++v) {
      bal.index.push_back(v), bal.coef.push_back(md.g->node_w[v] / md.total);
      cnt.index.push_back(v), cnt.coef.push_back(1.0);
    }
    rows.push_back(std::move(bal));
    rows.push_back(std::move(cnt));
  }
  // A side that must hold more than node u holds a neighbour of u too.
  const LocalGraph& g = *md.g;
  for (std::int32_t u = 0; u < n; ++u) {
    const std::int32_t deg = g.start[u + 1] - g.start[u];
    Row r1{{u}, {1.0}, -COIN_DBL_MAX, 0.0}, r0{{u}, {-1.0}, -COIN_DBL_MAX, deg - 1.0};
    for (std::int32_t i = g.start[u]; i < g.start[u + 1]; ++i) {
      r1.index.push_back(g.adj[i]), r1.coef.push_back(-1.0);
      r0.index.push_back(g.adj[i]), r0.coef.push_back(1.0);
    }
    if (md.side1_lo > g.node_w[u] || md.count1_lo >= 2) rows.push_back(r1);
    if (md.total - md.side1_hi > g.node_w[u] || n - md.count1_hi >= 2) rows.push_back(r0);
  }

  std::vector<double> obj(ncols, 0.0), collb(ncols, 0.0), colub(ncols, 1.0);
  for (std::int32_t a = 0; a < m; ++a) obj[Y(a)] = md.cost(a) / md.scale;
  for (std::size_t p = 0; p < md.products.size(); ++p)
    obj[n + m + p] = md.lambda * md.products[p].phi / md.scale;
  if (md.symmetric) colub[0] = 0.0;

  CoinPackedMatrix matrix(false, 0, 0);
  matrix.setDimensions(0, ncols);
  std::vector<double> rowlb, rowub;
  const auto add_rows = [&](const std::vector<Row>& rs) {
    for (const Row& r : rs) {
      matrix.appendRow(static_cast<int>(r.index.size()), r.index.data(), r.coef.data());
      rowlb.push_back(r.lo);
      rowub.push_back(r.hi);
    }
  };
  add_rows(rows);
  OsiClpSolverInterface base;
  base.messageHandler()->setLogLevel(0);
  base.loadProblem(matrix, collb.data(), colub.data(), obj.data(), rowlb.data(), rowub.data());
  for (std::int32_t v = 0; v < n; ++v) base.setInteger(v);
  base.setHintParam(OsiDoReducePrint, true, OsiHintTry);

  std::vector<char> incumbent = greedy_start(md);
  bool solved = false, feasible = false;
  for (int round = 0; !solved; ++round) {
    // Every round cuts off the labelling it found, so this ends; the cap is a safety net.
    if (round == 10000)
      throw InternalError("exact partition: 10000 re-solves without a connected optimum");
    CbcModel model(base);
    model.setLogLevel(0);
    model.messageHandler()->setLogLevel(0);
    model.solver()->messageHandler()->setLogLevel(0);
    model.setNumberThreads(0);
    model.setAllowableGap(1e-9);
    model.setAllowableFractionGap(0.0);
    model.setAllowablePercentageGap(0.0);
    model.setCutoffIncrement(1e-9);
    // Only our own cuts (CGL's generic ones did not pay for themselves on these models),
    // no strong branching, one cut pass per node: the LP with dense tree cuts is what costs.
    BisectionCuts own(md, &stats.counters);
    model.addCutGenerator(&own, 1, "paraquad", true, true);
    model.setNumberStrong(0);
    model.setMaximumCutPasses(1);
    CbcRounding rounding(model);
    model.addHeuristic(&rounding);
    CbcHeuristicLocal local(model);
    model.addHeuristic(&local);
    if (!incumbent.empty()) {
      const std::vector<double> cols = md.columns(incumbent);
      model.setBestSolution(cols.data(), ncols, md.objective(incumbent) / md.scale, true);
    }
    model.branchAndBound();
    ++stats.resolves;
    stats.bb_nodes += model.getNodeCount();
    if (model.isProvenInfeasible() && model.bestSolution() == nullptr) {
      solved = true;
      feasible = false;
      break;
    }
    if (!model.isProvenOptimal() || model.bestSolution() == nullptr)
      throw InternalError(
          fmt::format("exact partition: CBC stopped without a proven optimum (status {}, {} nodes)",
                      model.status(), model.getNodeCount()));
    const double* sol = model.bestSolution();
    std::vector<char> lab(n);
    for (std::int32_t v = 0; v < n; ++v) lab[v] = sol[v] > 0.5;
    std::vector<Row> more;
    connectivity_rows(g, lab, more);
    if (!more.empty()) {
      stats.counters.lazy_cuts += static_cast<std::int64_t>(more.size());
    } else if (!md.balanced(lab)) {
      // Within CBC's tolerance but outside the band: cut off exactly this labelling.
      Row r{{}, {}, 0.0, COIN_DBL_MAX};
      double ones = 0;
      for (std::int32_t v = 0; v < n; ++v) {
        r.index.push_back(v);
        r.coef.push_back(lab[v] ? -1.0 : 1.0);
        ones += lab[v];
      }
      r.lo = 1.0 - ones;
      more.push_back(std::move(r));
      ++stats.no_goods;
    } else {
      side = lab;
      solved = feasible = true;
      break;
    }
    for (const Row& r : more)
      base.addRow(static_cast<int>(r.index.size()), r.index.data(), r.coef.data(), r.lo, r.hi);
  }
  stats.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return feasible;
}

int ceil_log2(int k) {
  int r = 0;
  while ((1 << r) < k) ++r;
  return r;
}

// ---------------------------------------------------------------------------------------
// Recursive bisection

struct Run {
  const LocalGraph& g;
  const AnglePairs& pairs;
  double imbalance, lambda;
  int levels;
  double mean_part;  ///< W / k
  std::vector<std::int32_t>& part;
  std::vector<std::int64_t> subset;
  std::int64_t next_subset = 1;
  std::vector<std::int32_t> scratch;
  SolveStats stats;
  std::int64_t bisections = 0, widened = 0;
  Run(const LocalGraph& graph, const AnglePairs& p, double eps, double lam, int l, double mean,
      std::vector<std::int32_t>& out)
      : g(graph), pairs(p), imbalance(eps), lambda(lam), levels(l), mean_part(mean), part(out) {}

  void split(const std::vector<std::int32_t>& nodes, int k_s, std::int32_t offset) {
    if (k_s == 1) {
      for (const std::int32_t v : nodes) part[v] = offset;
      return;
    }
    const LocalGraph sub = gp_detail::induced_subgraph(g, nodes, scratch);
    const int k_a = k_s / 2, k_b = k_s - k_a;
    std::vector<char> side;
    bool ok = false;
    for (int attempt = 0; attempt < 2 && !ok; ++attempt) {
      const double beta_a =
          attempt == 1 ? imbalance : imbalance * (levels - ceil_log2(k_a)) / levels;
      const double beta_b =
          attempt == 1 ? imbalance : imbalance * (levels - ceil_log2(k_b)) / levels;
      if (attempt == 1 && beta_a == imbalance && beta_b == imbalance) break;
      const Band band{{k_a * mean_part * (1 - beta_a), k_b * mean_part * (1 - beta_b)},
                      {k_a * mean_part * (1 + beta_a), k_b * mean_part * (1 + beta_b)},
                      {k_a, k_b}};
      for (std::size_t i = 0; i < nodes.size(); ++i)
        scratch[nodes[i]] = static_cast<std::int32_t>(i);
      const Model md = build_model(sub, nodes, scratch, subset, pairs, lambda, band, k_a == k_b);
      for (const std::int32_t v : nodes) scratch[v] = -1;
      ok = solve_bisection(md, side, stats);
      if (ok) widened += attempt;
    }
    if (!ok)
      throw InputError(fmt::format(
          "--method exact: no bisection of {} cells into {} + {} parts keeps both sides "
          "connected and within ±{}% of their target weights",
          nodes.size(), k_a, k_b, 100 * imbalance));
    ++bisections;
    std::vector<std::int32_t> a, b;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      (side[i] ? b : a).push_back(nodes[i]);
      subset[nodes[i]] = next_subset + side[i];
    }
    next_subset += 2;
    split(a, k_a, offset);
    split(b, k_b, offset + k_a);
  }
};

}  // namespace

Partition partition_exact(const DualGraph& graph, const Tessellation& tessellation, int k,
                          double imbalance, double angle_weight, PartitionReport* report) {
  const std::int64_t n = graph.n_nodes();
  if (n > kExactMaxNodes)
    throw InputError(fmt::format(
        "--method exact: the dual graph has {} cells; the exact model is solved only for up to "
        "{} (use fewer --cells, or --method cvt-gp)",
        n, kExactMaxNodes));
  if (n == 0) throw InputError("--method exact: the dual graph is empty");
  if (k < 1 || k > n)
    throw InputError(
        fmt::format("--method exact: k = {} parts for {} cells (need 1 ≤ k ≤ cells)", k, n));
  if (!(imbalance >= 0.0 && imbalance < 1.0))
    throw InputError(fmt::format("--method exact: imbalance {} (need 0 ≤ ε < 1)", imbalance));
  if (!(angle_weight >= 0.0) || !std::isfinite(angle_weight))
    throw InputError(fmt::format("--method exact: angle weight {} (need λ ≥ 0)", angle_weight));
  if (tessellation.n_cells() != n)
    throw InternalError(fmt::format("exact partition: tessellation has {} cells, graph {} nodes",
                                    tessellation.n_cells(), n));
  const LocalGraph g = gp_detail::local_graph(graph);
  PartitionReport local_report;
  PartitionReport& rep = report ? *report : local_report;
  Partition result{k, std::vector<std::int32_t>(n, 0)};
  const AnglePairs pairs(tessellation);

  Run run(g, pairs, imbalance, angle_weight, std::max(1, ceil_log2(k)), g.total_node_weight() / k,
          result.part);
  if (k > 1) {
    std::vector<std::int32_t> comp;
    const std::int32_t ncomp = gp_detail::components(g, nullptr, comp);
    if (ncomp != 1)
      throw InputError(fmt::format(
          "--method exact: the dual graph has {} components; the exact model needs a connected "
          "region (every part must be one connected piece)",
          ncomp));
    run.subset.assign(n, 0);
    run.scratch.assign(n, -1);
    std::vector<std::int32_t> all(n);
    for (std::int32_t v = 0; v < n; ++v) all[v] = v;
    run.split(all, k, 0);
  }

  measure_partition(graph, result, imbalance, rep);
  rep.angle_penalty = pairs.penalty(result.part, &rep.angle_pairs);
  const double total = rep.cut + angle_weight * rep.angle_penalty;
  rep.notes.push_back(fmt::format(
      "exact: objective L_S + λ·D_θ = {:.12g} (L_S = {:.12g}, D_θ = {:.12g} over {} pairs, "
      "λ = {:g}); {} bisection(s) solved to proven optimality{}",
      total, rep.cut, rep.angle_penalty, rep.angle_pairs, angle_weight, run.bisections,
      k > 2 ? " (recursive bisection: each cut optimal given the cuts above it)" : ""));
  rep.notes.push_back(fmt::format(
      "exact: CBC {} branch-and-bound nodes over {} solves, {} connectivity cuts added lazily, "
      "{} knapsack-tree cuts, {:.3f} s ({} separation calls, {:.3f} s)",
      run.stats.bb_nodes, run.stats.resolves, run.stats.counters.lazy_cuts,
      run.stats.counters.tree_cuts, run.stats.seconds, run.stats.counters.calls,
      run.stats.counters.seconds));
  if (run.widened > 0)
    rep.notes.push_back(fmt::format(
        "exact: {} bisection(s) had no connected solution in their per-level window and were "
        "solved in the full ±{}% window",
        run.widened, 100 * imbalance));
  if (run.stats.no_goods > 0)
    rep.notes.push_back(fmt::format(
        "exact: {} solution(s) within CBC's tolerance but outside the balance window cut off",
        run.stats.no_goods));
  return result;
}

}  // namespace paraquad
