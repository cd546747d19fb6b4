// The partition figures (SPEC §2) and the edge-connected pieces of the parts.
#include "partition/figures.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>

#include "core/error.hpp"

namespace paraquad {

namespace {

/// Neumaier-compensated running sum: part areas of 10^6 cells stay exact to an ulp or two,
/// so that R_W of a perfectly balanced partition reads 1, not 1 ± 1e-13.
struct CompensatedSum {
  double sum = 0.0, comp = 0.0;
  void add(double a) {
    const double s = sum + a;
    comp += std::fabs(sum) >= std::fabs(a) ? (sum - s) + a : (a - s) + sum;
    sum = s;
  }
  double value() const { return sum + comp; }
};

/// Union–find with path halving; the representative of a set is its smallest element, so
/// that labels read off in cell order come out in increasing order of smallest cell.
struct DisjointSets {
  std::vector<std::int64_t> parent;
  explicit DisjointSets(std::int64_t n) : parent(static_cast<std::size_t>(n)) {
    std::iota(parent.begin(), parent.end(), std::int64_t{0});
  }
  std::int64_t find(std::int64_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(std::int64_t a, std::int64_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (a > b) std::swap(a, b);
    parent[b] = a;
  }
};

/// Labels the sets of `sets` in increasing order of their smallest element.
PartPieces label_pieces(DisjointSets& sets, const Partition& partition) {
  const auto n = static_cast<std::int64_t>(sets.parent.size());
  PartPieces pieces;
  pieces.cell_piece.assign(static_cast<std::size_t>(n), -1);
  pieces.part_n_pieces.assign(static_cast<std::size_t>(partition.k), 0);
  for (std::int64_t c = 0; c < n; ++c) {
    const std::int64_t root = sets.find(c);
    if (root == c) {
      pieces.cell_piece[c] = pieces.n_pieces();
      pieces.piece_part.push_back(partition.part[c]);
      ++pieces.part_n_pieces[partition.part[c]];
    } else {
      pieces.cell_piece[c] = pieces.cell_piece[root];  // root < c: already labelled
    }
  }
  return pieces;
}

void require_parts_in_range(const Partition& partition, std::int64_t n, const char* what) {
  if (partition.k < 1)
    throw InternalError(fmt::format("partition: k = {} (must be at least 1)", partition.k));
  if (static_cast<std::int64_t>(partition.part.size()) != n)
    throw InternalError(
        fmt::format("partition: {} part ids for {} {}", partition.part.size(), n, what));
  for (std::int64_t c = 0; c < n; ++c)
    if (partition.part[c] < 0 || partition.part[c] >= partition.k)
      throw InternalError(fmt::format("partition: {} {} has part {}, outside [0, {})", what, c,
                                      partition.part[c], partition.k));
}

}  // namespace

// Input: a tessellation and a partition. Output: none; throws InternalError naming the first
// problem (k < 1, wrong number of part ids, a part id outside [0, k)).
void require_valid_partition(const Tessellation& t, const Partition& partition) {
  require_parts_in_range(partition, t.n_cells(), "cells");
}

// Input: tessellation with edges, valid partition. Output: the pieces (see figures.hpp).
PartPieces part_pieces(const Tessellation& t, const Partition& partition) {
  require_valid_partition(t, partition);
  DisjointSets sets(t.n_cells());
  for (std::int64_t e = 0; e < t.n_edges(); ++e) {
    const auto [a, b] = t.edge_cells[e];
    if (a >= 0 && b >= 0 && a != b && partition.part[a] == partition.part[b] &&
        t.edge_length(e) > 0.0)
      sets.unite(a, b);
  }
  return label_pieces(sets, partition);
}

// Input: tessellation with edges, valid partition. Output: pieces per part (k entries).
std::vector<std::int64_t> part_components(const Tessellation& t, const Partition& partition) {
  return part_pieces(t, partition).part_n_pieces;
}

// Input: tessellation with edges, valid partition. Output: the SPEC §2 figures (figures.hpp).
PartitionFigures partition_figures(const Tessellation& t, const Partition& partition) {
  require_valid_partition(t, partition);
  const std::int32_t k = partition.k;
  PartitionFigures f;

  std::vector<CompensatedSum> area(static_cast<std::size_t>(k));
  for (std::int64_t c = 0; c < t.n_cells(); ++c) area[partition.part[c]].add(t.cell_area[c]);
  f.areas.resize(static_cast<std::size_t>(k));
  for (std::int32_t p = 0; p < k; ++p) f.areas[p] = area[p].value();
  const auto [lo, hi] = std::minmax_element(f.areas.begin(), f.areas.end());
  f.R_W = *lo > 0.0 ? *hi / *lo : std::numeric_limits<double>::infinity();

  // Separators, and per vertex the separator edges of positive length at it (CSR).
  CompensatedSum separator_length;
  std::vector<std::int64_t> start(static_cast<std::size_t>(t.n_vertices()) + 1, 0);
  std::vector<std::int64_t> separators;
  for (std::int64_t e = 0; e < t.n_edges(); ++e) {
    const auto [a, b] = t.edge_cells[e];
    if (a < 0 || b < 0 || partition.part[a] == partition.part[b]) continue;
    const double len = t.edge_length(e);
    separator_length.add(len);
    if (!(len > 0.0)) continue;  // no direction, no angle
    separators.push_back(e);
    ++start[t.edge_vertices[e][0] + 1];
    ++start[t.edge_vertices[e][1] + 1];
  }
  f.L_S = separator_length.value();
  f.R_C = f.L_S / (k * tessellation_area(t));
  for (std::size_t v = 0; v + 1 < start.size(); ++v) start[v + 1] += start[v];
  std::vector<std::int64_t> other(static_cast<std::size_t>(start.back()));
  {
    std::vector<std::int64_t> fill(start.begin(), start.end() - 1);
    for (const auto e : separators) {
      const auto v0 = t.edge_vertices[e][0], v1 = t.edge_vertices[e][1];
      other[fill[v0]++] = v1;
      other[fill[v1]++] = v0;
    }
  }

  // δθ over every unordered pair of separator edges at every vertex.
  std::vector<double> deviation;
  constexpr double kHalfPi = std::numbers::pi / 2;
  for (std::int64_t v = 0; v < t.n_vertices(); ++v) {
    const Point pv = t.vertices[v];
    for (auto i = start[v]; i < start[v + 1]; ++i)
      for (auto j = i + 1; j < start[v + 1]; ++j) {
        const Point d1 = t.vertices[other[i]] - pv, d2 = t.vertices[other[j]] - pv;
        const double theta = std::atan2(std::fabs(cross(d1, d2)), dot(d1, d2));
        double delta = std::numeric_limits<double>::infinity();
        for (int m = 0; m < 4; ++m) delta = std::min(delta, std::fabs(theta - m * kHalfPi));
        deviation.push_back(delta);
      }
  }
  f.N_C = static_cast<std::int64_t>(deviation.size());
  if (!deviation.empty()) {
    // Two passes, as numpy's mean and std do.
    CompensatedSum s;
    for (const double d : deviation) s.add(d);
    f.delta_theta = s.value() / static_cast<double>(deviation.size());
    CompensatedSum s2;
    for (const double d : deviation) s2.add((d - f.delta_theta) * (d - f.delta_theta));
    f.delta_theta_std = std::sqrt(s2.value() / static_cast<double>(deviation.size()));
  }

  const auto n_pieces = part_components(t, partition);
  f.connected = std::all_of(n_pieces.begin(), n_pieces.end(), [](auto n) { return n == 1; });
  return f;
}

}  // namespace paraquad
