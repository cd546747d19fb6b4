// Mesher step 3b: the lattice's core, meshed without the triangulation. Deep inside a
// region the lattice of step 2 is a grid of squares that the triangulation would only cut
// into two triangles each for the pairing to join again; at 2·10^5 quads the CGAL CDT is
// most of the mesher's peak memory (56-byte faces, two per point) and a third of its time.
// Cells of the lattice that nothing else touches are taken as quads directly; the
// triangulation gets only the band between their boundary loops and the region boundary.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "quadmesh/mesher_detail.hpp"

namespace paraquad::detail {
namespace {

using Key = std::int64_t;
Key key(std::int64_t i, std::int64_t j) { return lattice_cell_key(i, j); }
std::int64_t key_i(Key k) { return lattice_key_i(k); }
std::int64_t key_j(Key k) { return lattice_key_j(k); }
/// A set of lattice cells by key: a byte per cell of the keys' box (with a margin of one
/// cell) where that box is dense for the set (LatticeBox::dense_for), else the sorted keys
/// themselves, searched. `sorted` must outlive it and change only through erase.
class CellSet {
 public:
  explicit CellSet(const std::vector<Key>& sorted)
      : sorted_(sorted),
        box_(LatticeBox::of_keys(
            sorted, [](Key k) { return k; }, 1)) {
    if (!box_.dense_for(sorted.size())) return;
    dense_.assign(box_.nodes(), 0);
    for (const Key k : sorted) dense_[box_.slot(key_i(k), key_j(k))] = 1;
  }
  bool has(Key k) const {
    if (dense_.empty()) return std::binary_search(sorted_.begin(), sorted_.end(), k);
    const auto i = key_i(k), j = key_j(k);
    return box_.contains(i, j) && dense_[box_.slot(i, j)] != 0;
  }
  /// Call for each key removed from `sorted`.
  void erase(Key k) {
    if (!dense_.empty()) dense_[box_.slot(key_i(k), key_j(k))] = 0;
  }

 private:
  const std::vector<Key>& sorted_;
  LatticeBox box_;
  std::vector<std::uint8_t> dense_;
};

}  // namespace

LatticePoints::LatticePoints(const LatticeOut& lattice) {
  at_.reserve(static_cast<std::size_t>(
      std::count_if(lattice.index.begin(), lattice.index.end(),
                    [](const LatticeIndex& ij) { return ij != kNotLattice; })));
  for (std::size_t p = 0; p < lattice.index.size(); ++p)
    if (const auto& ij = lattice.index[p]; ij != kNotLattice)
      at_.emplace_back(key(ij[0], ij[1]), static_cast<std::int64_t>(p));
  std::sort(at_.begin(), at_.end());
  box_ = LatticeBox::of_keys(at_, [](const auto& kp) { return kp.first; });
  if (lattice.index.size() >= static_cast<std::size_t>(INT32_MAX) || !box_.dense_for(at_.size()))
    return;
  dense_.assign(box_.nodes(), -1);
  for (const auto& [k, p] : at_)
    dense_[box_.slot(key_i(k), key_j(k))] = static_cast<std::int32_t>(p);
}

std::int64_t LatticePoints::sparse(std::int64_t i, std::int64_t j) const {
  const auto it = std::lower_bound(at_.begin(), at_.end(), std::pair{key(i, j), std::int64_t{-1}});
  return it != at_.end() && it->first == key(i, j) ? it->second : -1;
}

std::vector<std::int64_t> lattice_core_cells(const std::vector<Point>& interior,
                                             const LatticeOut& lattice,
                                             const LatticePoints& point_at,
                                             const BoundaryIndex& index, const SizeField& size) {
  std::vector<Key> cells;
  const auto& f = lattice.frame;
  const double h = f.h;
  if (!(h > 0) || lattice.index.size() != interior.size() ||
      interior.size() >= (std::size_t{1} << 31))
    return cells;
  // Cells with a non-lattice point within kCoreClearance cells of their centre: marked in a
  // byte per cell of the lattice points' box (every candidate cell is keyed by one of its
  // points) where that box is dense, else listed and sorted (the list had 24 keys per band
  // point: 38 MB and a sort of 4.8 million on the Gulf of Mexico at 2 km).
  constexpr double kR = kCoreClearance;
  const LatticeBox& box = point_at.box();
  const bool dense = box.dense_for(point_at.all().size());
  std::vector<std::uint8_t> blocked_cell(dense ? box.nodes() : 0, 0);
  std::vector<Key> blocked;
  // |(di, dj)| < kR as std::hypot decides it: on the squares, away from the circle by far
  // more than rounding, else by hypot itself.
  constexpr double kR2 = kR * kR;
  auto within = [&](double di, double dj) {
    const double s2 = di * di + dj * dj;
    if (s2 < kR2 * (1 - 1e-12)) return true;
    if (s2 > kR2 * (1 + 1e-12)) return false;
    return std::hypot(di, dj) < kR;
  };
  for (std::size_t p = 0; p < interior.size(); ++p) {
    if (lattice.index[p] != kNotLattice) continue;
    const Point u = f.to_frame(interior[p]);
    const double ci = (u.x - f.u0) / h - 0.5, cj = (u.y - f.v0) / h - 0.5;  // in cell units
    for (auto i = static_cast<std::int64_t>(std::floor(ci - kR));
         i <= static_cast<std::int64_t>(std::ceil(ci + kR)); ++i)
      for (auto j = static_cast<std::int64_t>(std::floor(cj - kR));
           j <= static_cast<std::int64_t>(std::ceil(cj + kR)); ++j) {
        if (!within(ci - static_cast<double>(i), cj - static_cast<double>(j))) continue;
        if (!dense)
          blocked.push_back(key(i, j));
        else if (box.contains(i, j))
          blocked_cell[box.slot(i, j)] = 1;
      }
  }
  std::sort(blocked.begin(), blocked.end());
  blocked.erase(std::unique(blocked.begin(), blocked.end()), blocked.end());
  auto is_blocked = [&](Key k) {
    return dense ? blocked_cell[box.slot(key_i(k), key_j(k))] != 0
                 : std::binary_search(blocked.begin(), blocked.end(), k);
  };
  // The graded margin's eight directions, once.
  std::array<Point, 8> around{};
  for (int t = 0; t < 8; ++t) {
    const double a = t * std::numbers::pi / 4;
    around[t] = Point{std::cos(a), std::sin(a)};
  }
  cells.reserve(point_at.all().size());
  for (const auto& [k, p] : point_at.all()) {
    const auto i = key_i(k), j = key_j(k);
    const auto far = point_at(i + 1, j + 1);
    if (point_at(i + 1, j) < 0 || far < 0 || point_at(i, j + 1) < 0) continue;
    if (is_blocked(k)) continue;
    // Any segment that meets the cell passes within half its diagonal (0.71 h) of it.
    const Point c = interior[p] + 0.5 * (interior[far] - interior[p]);
    if (!index.clear_of(c, 0.75 * h)) continue;
    if (!size.uniform()) {
      bool coarse = !size.below(c, h);
      for (int t = 0; t < 8 && coarse; ++t)
        coarse = !size.below(c + kCoreGradedMargin * h * around[t], h);
      if (!coarse) continue;
    }
    cells.push_back(k);
  }
  return cells;
}

void cut_lattice_corridor(std::vector<std::int64_t>& cells, LatticeIndex a, LatticeIndex b) {
  std::vector<Key> cut;
  auto around = [&](std::int64_t i, std::int64_t j) {
    for (const auto& [di, dj] : {std::pair{0, 0}, {-1, 0}, {0, -1}, {-1, -1}})
      cut.push_back(key(i + di, j + dj));
  };
  const int si = b[0] >= a[0] ? 1 : -1, sj = b[1] >= a[1] ? 1 : -1;
  for (std::int64_t i = a[0];; i += si) {
    around(i, a[1]);
    if (i == b[0]) break;
  }
  for (std::int64_t j = a[1];; j += sj) {
    around(b[0], j);
    if (j == b[1]) break;
  }
  std::sort(cut.begin(), cut.end());
  std::vector<Key> kept;
  std::set_difference(cells.begin(), cells.end(), cut.begin(), cut.end(), std::back_inserter(kept));
  cells.swap(kept);
}

LatticeCore lattice_core(std::vector<std::int64_t>& cells, const std::vector<Point>& interior,
                         const LatticePoints& point_at) {
  LatticeCore core;
  CellSet in_core(cells);
  // Drop cells that meet another only at a corner, until none does (a loop through such a
  // corner would pass the same point twice).
  for (;;) {
    std::vector<Key> drop;
    for (const Key k : cells) {
      const auto i = key_i(k), j = key_j(k);
      // Corner (i + 1, j + 1) of cell (i, j): cell (i + 1, j + 1) without (i + 1, j) and
      // (i, j + 1); corner (i + 1, j): cell (i + 1, j − 1) without (i + 1, j) and (i, j − 1).
      if (in_core.has(key(i + 1, j + 1)) && !in_core.has(key(i + 1, j)) &&
          !in_core.has(key(i, j + 1)))
        drop.push_back(key(i + 1, j + 1));
      if (in_core.has(key(i + 1, j - 1)) && !in_core.has(key(i + 1, j)) &&
          !in_core.has(key(i, j - 1)))
        drop.push_back(key(i + 1, j - 1));
    }
    if (drop.empty()) break;
    std::sort(drop.begin(), drop.end());
    std::vector<Key> kept;
    std::set_difference(cells.begin(), cells.end(), drop.begin(), drop.end(),
                        std::back_inserter(kept));
    cells.swap(kept);
    for (const Key k : drop) in_core.erase(k);
  }
  if (cells.empty()) return core;
  // Quads, and the core's boundary edges with the core on their left, as (from, to).
  std::vector<std::pair<std::int64_t, std::int64_t>> next;
  core.quads.reserve(cells.size());
  for (const Key k : cells) {
    const auto i = key_i(k), j = key_j(k);
    const std::array<std::int64_t, 4> q{point_at(i, j), point_at(i + 1, j), point_at(i + 1, j + 1),
                                        point_at(i, j + 1)};
    core.quads.push_back({static_cast<std::int32_t>(q[0]), static_cast<std::int32_t>(q[1]),
                          static_cast<std::int32_t>(q[2]), static_cast<std::int32_t>(q[3])});
    // Edge e joins q[e] to q[e + 1]; the cell across it:
    const std::array<Key, 4> across{key(i, j - 1), key(i + 1, j), key(i, j + 1), key(i - 1, j)};
    for (int e = 0; e < 4; ++e)
      if (!in_core.has(across[e])) next.emplace_back(q[e], q[(e + 1) % 4]);
  }
  std::sort(next.begin(), next.end());
  // Every point on the core's boundary starts exactly one edge (no corner-only contacts).
  std::vector<std::uint8_t> on_loop(interior.size(), 0), used(next.size(), 0);
  for (std::size_t e = 0; e < next.size(); ++e) {
    if (e > 0 && next[e].first == next[e - 1].first) return LatticeCore{};  // never expected
    on_loop[next[e].first] = 1;
  }
  for (std::size_t e = 0; e < next.size(); ++e) {
    if (used[e]) continue;
    std::vector<std::int64_t> loop;
    for (std::size_t g = e; !used[g];) {
      used[g] = 1;
      loop.push_back(next[g].first);
      const auto it =
          std::lower_bound(next.begin(), next.end(), std::pair{next[g].second, std::int64_t{-1}});
      if (it == next.end() || it->first != next[g].second) return LatticeCore{};  // open
      g = static_cast<std::size_t>(it - next.begin());
    }
    core.loops.push_back(std::move(loop));
  }
  std::vector<std::uint8_t> corner(interior.size(), 0);
  for (const auto& q : core.quads)
    for (auto v : q) corner[v] = 1;
  for (std::size_t p = 0; p < interior.size(); ++p)
    if (corner[p] && !on_loop[p]) core.inside.push_back(static_cast<std::int64_t>(p));
  return core;
}

}  // namespace paraquad::detail
