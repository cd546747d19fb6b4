// The separator angle term of the cvt-gp partitioner (issue 5 item 2): pairs of interior
// tessellation edges at shared vertices, their angle deviations, exact move deltas and the
// folding of the term into bisection arc weights (SPEC §7.2).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "partition/graph_partition_detail.hpp"

namespace paraquad::gp_detail {

namespace {

/// δ of SPEC §2: the angle θ ∈ [0, π] between two edges leaving the same vertex, minus the
/// nearest multiple of π/2.
double angle_deviation(Point a, Point b) {
  const double theta = std::atan2(std::abs(cross(a, b)), dot(a, b));
  const double h = std::numbers::pi / 2;
  return std::min({theta, std::abs(theta - h), std::abs(theta - 2 * h)});
}

}  // namespace

AngleTerm::AngleTerm(const Tessellation& t, const LocalGraph& g, double mu) : mu_(mu) {
  if (t.n_cells() != g.n())
    throw InternalError(
        fmt::format("angle term: tessellation has {} cells, graph {} nodes", t.n_cells(), g.n()));
  // Interior edges (two different cells, positive length), listed per vertex.
  std::vector<std::int64_t> vstart(t.n_vertices() + 1, 0);
  std::vector<std::int64_t> tess_edge;
  for (std::int64_t e = 0; e < t.n_edges(); ++e) {
    const auto [l, r] = t.edge_cells[e];
    if (l < 0 || r < 0 || l == r || !(t.edge_length(e) > 0)) continue;
    edge_cells_.push_back({static_cast<std::int32_t>(l), static_cast<std::int32_t>(r)});
    tess_edge.push_back(e);
    ++vstart[t.edge_vertices[e][0] + 1];
    ++vstart[t.edge_vertices[e][1] + 1];
  }
  for (std::int64_t v = 0; v < t.n_vertices(); ++v) vstart[v + 1] += vstart[v];
  std::vector<std::int32_t> incident(vstart.back());
  {
    std::vector<std::int64_t> fill(vstart.begin(), vstart.end() - 1);
    for (std::size_t i = 0; i < tess_edge.size(); ++i)
      for (const std::int64_t v : t.edge_vertices[tess_edge[i]])
        incident[fill[v]++] = static_cast<std::int32_t>(i);
  }
  const auto direction = [&](std::int32_t i, std::int64_t v) {
    const auto& ev = t.edge_vertices[tess_edge[i]];
    return t.vertices[ev[0] == v ? ev[1] : ev[0]] - t.vertices[v];
  };
  for (std::int64_t v = 0; v < t.n_vertices(); ++v)
    for (std::int64_t i = vstart[v]; i < vstart[v + 1]; ++i)
      for (std::int64_t j = i + 1; j < vstart[v + 1]; ++j)
        pairs_.push_back({incident[i], incident[j],
                          angle_deviation(direction(incident[i], v), direction(incident[j], v))});
  // Pairs per cell (a pair touches 2 to 4 cells; each listed once per cell).
  cell_pair_start_.assign(g.n() + 1, 0);
  std::vector<std::int32_t> cells;
  const auto pair_cells = [&](const Pair& p) {
    cells = {edge_cells_[p.e][0], edge_cells_[p.e][1], edge_cells_[p.f][0], edge_cells_[p.f][1]};
    std::sort(cells.begin(), cells.end());
    cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  };
  for (const Pair& p : pairs_) {
    pair_cells(p);
    for (const std::int32_t c : cells) ++cell_pair_start_[c + 1];
  }
  for (std::int32_t c = 0; c < g.n(); ++c) cell_pair_start_[c + 1] += cell_pair_start_[c];
  cell_pairs_.resize(cell_pair_start_.back());
  std::vector<std::int32_t> fill(cell_pair_start_.begin(), cell_pair_start_.end() - 1);
  for (std::size_t i = 0; i < pairs_.size(); ++i) {
    pair_cells(pairs_[i]);
    for (const std::int32_t c : cells) cell_pairs_[fill[c]++] = static_cast<std::int32_t>(i);
  }
}

double AngleTerm::penalty(const std::int32_t* part, std::int64_t* n_pairs) const {
  double d = 0.0;
  std::int64_t count = 0;
  const auto sep = [&](std::int32_t e) {
    return part[edge_cells_[e][0]] != part[edge_cells_[e][1]];
  };
  for (const Pair& p : pairs_)
    if (sep(p.e) && sep(p.f)) {
      d += p.phi;
      ++count;
    }
  if (n_pairs) *n_pairs = count;
  return d;
}

double AngleTerm::delta(const std::int32_t* part, std::int32_t v, std::int32_t q) const {
  const auto label = [&](std::int32_t c, bool moved) { return moved && c == v ? q : part[c]; };
  const auto sep = [&](std::int32_t e, bool moved) {
    return label(edge_cells_[e][0], moved) != label(edge_cells_[e][1], moved);
  };
  double d = 0.0;
  for (std::int32_t i = cell_pair_start_[v]; i < cell_pair_start_[v + 1]; ++i) {
    const Pair& p = pairs_[cell_pairs_[i]];
    const bool before = sep(p.e, false) && sep(p.f, false);
    const bool after = sep(p.e, true) && sep(p.f, true);
    if (before != after) d += after ? p.phi : -p.phi;
  }
  return d;
}

void AngleTerm::fold(LocalGraph& sub, const std::vector<std::int32_t>& nodes,
                     const std::vector<std::int32_t>& local,
                     const std::vector<std::int64_t>& subset) const {
  if (mu_ == 0.0) return;
  const std::vector<double> length = sub.arc_w;
  // Adds x to the arc between local nodes a and b, both directions at once (the same
  // sequence of additions on both keeps them bitwise equal). False when there is no arc.
  const auto arc = [&](std::int32_t a, std::int32_t b) {
    const auto first = sub.adj.begin() + sub.start[a], last = sub.adj.begin() + sub.start[a + 1];
    const auto it = std::lower_bound(first, last, b);
    return it != last && *it == b ? static_cast<std::int32_t>(it - sub.adj.begin()) : -1;
  };
  const auto add = [&](std::int32_t a, std::int32_t b, double x) {
    const std::int32_t ab = arc(a, b), ba = arc(b, a);
    if (ab < 0 || ba < 0) return false;
    sub.arc_w[ab] += x;
    sub.arc_w[ba] += x;
    return true;
  };
  // Each pair once: at the first node of `nodes` that it touches.
  std::vector<char> done(pairs_.size(), 0);
  for (const std::int32_t c : nodes) {
    for (std::int32_t i = cell_pair_start_[c]; i < cell_pair_start_[c + 1]; ++i) {
      const std::int32_t pi = cell_pairs_[i];
      if (done[pi]) continue;
      done[pi] = 1;
      const Pair& p = pairs_[pi];
      const auto [a, b] = edge_cells_[p.e];
      const auto [x, y] = edge_cells_[p.f];
      const std::int32_t la = local[a], lb = local[b], lx = local[x], ly = local[y];
      const bool free_e = la >= 0 && lb >= 0, free_f = lx >= 0 && ly >= 0;
      // An edge not inside the subset is a separator for good when its cells are in
      // different subsets; inside another subset it is undecided: counted as not one.
      const bool fixed_e = !free_e && subset[a] != subset[b];
      const bool fixed_f = !free_f && subset[x] != subset[y];
      const double w = mu_ * p.phi;
      if (free_e && fixed_f) {
        add(la, lb, w);
      } else if (free_f && fixed_e) {
        add(lx, ly, w);
      } else if (free_e && free_f) {
        // Same two cells on both edges: the pair is a separator pair iff that arc is cut.
        if ((la == lx && lb == ly) || (la == ly && lb == lx)) {
          add(la, lb, w);
          continue;
        }
        // Shared cell s between outer cells o1, o2: [o1≠s][s≠o2] =
        // ([o1≠s] + [s≠o2] − [o1≠o2]) / 2 for two labels.
        std::int32_t s = -1, o1 = -1, o2 = -1;
        if (la == lx || la == ly) s = la, o1 = lb, o2 = la == lx ? ly : lx;
        if (lb == lx || lb == ly) s = lb, o1 = la, o2 = lb == lx ? ly : lx;
        if (s < 0 || arc(o1, o2) < 0) continue;  // no pairwise form: left out
        add(o1, s, w / 2);
        add(s, o2, w / 2);
        add(o1, o2, -w / 2);
      }
    }
  }
  // Negative folds can outweigh a short shared length: keep every arc cuttable but positive.
  for (std::size_t a = 0; a < sub.arc_w.size(); ++a)
    sub.arc_w[a] = std::max(sub.arc_w[a], 0.01 * length[a]);
}

}  // namespace paraquad::gp_detail
