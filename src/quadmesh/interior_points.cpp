// Mesher step 2: interior points by an advancing front of rows, then a lattice core.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <stdexcept>

#include "quadmesh/mesher_detail.hpp"

namespace paraquad::detail {

PointGrid::PointGrid(const Box& box, double cell, std::int64_t expected_points)
    : box_(box), cell_(cell) {
  // At most about four cells per expected point (and never fewer than 1 x 1).
  const double area = std::max(box.width(), cell) * std::max(box.height(), cell);
  const double max_cells = 4.0 * static_cast<double>(std::max<std::int64_t>(expected_points, 1024));
  if (area / (cell_ * cell_) > max_cells) cell_ = std::sqrt(area / max_cells);
  nx_ = static_cast<std::int64_t>(std::floor(box.width() / cell_)) + 1;
  ny_ = static_cast<std::int64_t>(std::floor(box.height() / cell_)) + 1;
  head_.assign(static_cast<std::size_t>(nx_ * ny_), -1);
}

std::int64_t PointGrid::cell_of(Point p) const {
  const auto ix =
      std::clamp<std::int64_t>(static_cast<std::int64_t>((p.x - box_.xmin) / cell_), 0, nx_ - 1);
  const auto iy =
      std::clamp<std::int64_t>(static_cast<std::int64_t>((p.y - box_.ymin) / cell_), 0, ny_ - 1);
  return iy * nx_ + ix;
}

void PointGrid::insert(Point p) {
  const auto c = cell_of(p);
  const auto id = static_cast<std::int32_t>(points_.size());
  points_.push_back(p);
  next_.push_back(head_[c]);
  head_[c] = id;
}

bool PointGrid::any_within(Point q, double r) const {
  const auto c = cell_of(q);
  const auto cx = c % nx_, cy = c / nx_;
  const auto reach = static_cast<std::int64_t>(std::ceil(r / cell_));
  const double r2 = r * r;
  for (auto iy = std::max<std::int64_t>(cy - reach, 0); iy <= std::min(cy + reach, ny_ - 1); ++iy)
    for (auto ix = std::max<std::int64_t>(cx - reach, 0); ix <= std::min(cx + reach, nx_ - 1); ++ix)
      for (auto i = head_[iy * nx_ + ix]; i >= 0; i = next_[i])
        if (dot(points_[i] - q, points_[i] - q) < r2) return true;
  return false;
}

SizeField::SizeField(const Region& boundary, double h) : h_(h) {
  std::vector<std::pair<Point, double>> fine;
  for (std::int64_t r = 0; r < boundary.n_rings(); ++r) {
    const auto b = boundary.ring_start[r], e = boundary.ring_start[r + 1];
    for (auto i = b; i < e; ++i) {
      const Point p = boundary.points[i];
      const double l = 0.5 * (length(boundary.points[i == b ? e - 1 : i - 1], p) +
                              length(p, boundary.points[boundary.next_in_ring(r, i)]));
      if (l < 0.5 * h) fine.emplace_back(p, l);
    }
  }
  if (fine.empty()) return;
  l_min_ = INFINITY;
  for (const auto& [p, l] : fine) box_.add(p), l_min_ = std::min(l_min_, l);
  cell_ = 0.25 * h;
  // Never more cells than about four per fine vertex.
  const double area = std::max(box_.width(), cell_) * std::max(box_.height(), cell_);
  const double max_cells = 4.0 * static_cast<double>(std::max<std::size_t>(fine.size(), 1024));
  if (area / (cell_ * cell_) > max_cells) cell_ = std::sqrt(area / max_cells);
  nx_ = static_cast<std::int64_t>(std::floor(box_.width() / cell_)) + 1;
  ny_ = static_cast<std::int64_t>(std::floor(box_.height() / cell_)) + 1;
  auto cell_of = [&](Point p) {
    const auto ix =
        std::clamp<std::int64_t>(static_cast<std::int64_t>((p.x - box_.xmin) / cell_), 0, nx_ - 1);
    const auto iy =
        std::clamp<std::int64_t>(static_cast<std::int64_t>((p.y - box_.ymin) / cell_), 0, ny_ - 1);
    return iy * nx_ + ix;
  };
  if (fine.size() >= static_cast<std::size_t>(INT32_MAX))
    throw std::length_error("mesher: 2^31 fine boundary vertices or more in one region");
  start_.assign(static_cast<std::size_t>(nx_ * ny_ + 1), 0);
  for (const auto& f : fine) ++start_[cell_of(f.first) + 1];
  for (std::int64_t c = 0; c < nx_ * ny_; ++c) start_[c + 1] += start_[c];
  fine_.resize(fine.size());
  auto fill = start_;
  for (const auto& f : fine) fine_[fill[cell_of(f.first)]++] = f;
  // A lower bound of the field over each cell, so that a query far from every fine vertex
  // returns at once instead of scanning rings of empty cells (the size field was the
  // mesher's largest single cost on the Gulf of Mexico at 2 km). A vertex in a cell k cells
  // away (Chebyshev) is at least (k - 1) cells from any point of this one, and k is at
  // least half the cells' L1 distance; the L1 transform is exact by sweeps along rows, then
  // columns.
  const double step = 0.5 * growth_ * cell_;  // per cell of L1 distance
  std::vector<double> floor(static_cast<std::size_t>(nx_ * ny_), INFINITY);
  for (std::int64_t c = 0; c < nx_ * ny_; ++c)
    for (auto i = start_[c]; i < start_[c + 1]; ++i) floor[c] = std::min(floor[c], fine_[i].second);
  // Both bounds are kept as floats rounded down (still bounds; 411 000 cells at the Gulf
  // of Mexico's 2 km, alive through the triangulations).
  auto down = [](double x) {
    auto f = static_cast<float>(x);
    if (static_cast<double>(f) > x) f = std::nextafter(f, -INFINITY);
    return f;
  };
  cell_l_min_.resize(floor.size());
  std::transform(floor.begin(), floor.end(), cell_l_min_.begin(), down);
  auto sweep = [&](std::int64_t first, std::int64_t stride, std::int64_t count) {
    for (std::int64_t k = 1; k < count; ++k)
      floor[first + k * stride] =
          std::min(floor[first + k * stride], floor[first + (k - 1) * stride] + step);
    for (std::int64_t k = count - 2; k >= 0; --k)
      floor[first + k * stride] =
          std::min(floor[first + k * stride], floor[first + (k + 1) * stride] + step);
  };
  for (std::int64_t iy = 0; iy < ny_; ++iy) sweep(iy * nx_, 1, nx_);
  for (std::int64_t ix = 0; ix < nx_; ++ix) sweep(ix, nx_, ny_);
  floor_.resize(floor.size());
  std::transform(floor.begin(), floor.end(), floor_.begin(),
                 [&](double f) { return down(f - growth_ * cell_); });
}

SizeField::SizeField(const Region& boundary, const Sizing& sizing) : SizeField(boundary, sizing.h) {
  user_ = sizing.field;
}

double SizeField::operator()(Point p) const { return capped(p, h_); }

double SizeField::capped(Point p, double cap) const {
  const double b = scan(p, cap, false);
  return user_ ? std::min(b, kGradedRefinementScale * user_->unclipped(p)) : b;
}

bool SizeField::below(Point p, double cap) const {
  if (user_ && kGradedRefinementScale * user_->unclipped(p) < cap) return true;
  return scan(p, cap, true) < cap;
}

double SizeField::scan(Point p, double cap, bool first_below) const {
  if (fine_.empty()) return cap;
  // Rings of cells around p's (clamped) cell; a vertex in ring k is at least (k - 1) cells
  // away, so the search stops when that alone cannot beat the best size found.
  const double fx = (p.x - box_.xmin) / cell_, fy = (p.y - box_.ymin) / cell_;
  // Distance from p to the grid's box, in cells: no vertex is nearer.
  const double outside = std::hypot(std::max({-fx, fx - static_cast<double>(nx_), 0.0}),
                                    std::max({-fy, fy - static_cast<double>(ny_), 0.0}));
  if (l_min_ + growth_ * outside * cell_ >= cap) return cap;
  const auto cx = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(fx)), 0, nx_ - 1);
  const auto cy = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(fy)), 0, ny_ - 1);
  // Inside the grid, the cell's lower bound (with a margin far above rounding): nothing
  // there can come below the cap, and the answer is the cap, as the scan would find.
  if (outside == 0 && floor_[cy * nx_ + cx] > cap * (1 + 1e-9)) return cap;
  double best = cap;
  for (std::int64_t k = 0;; ++k) {
    if (l_min_ + growth_ * cell_ * std::max(static_cast<double>(k) - 1.0, outside) >= best) break;
    if (cx - k < 0 && cy - k < 0 && cx + k >= nx_ && cy + k >= ny_) break;
    for (auto iy = cy - k; iy <= cy + k; ++iy) {
      if (iy < 0 || iy >= ny_) continue;
      const bool edge_row = iy == cy - k || iy == cy + k;
      for (auto ix = cx - k; ix <= cx + k; ix += (edge_row || k == 0) ? 1 : 2 * k) {
        if (ix < 0 || ix >= nx_) continue;
        const auto c = iy * nx_ + ix;
        if (start_[c] == start_[c + 1]) continue;
        // The cell's vertices when none can lower the best: each is at least the cell's
        // distance from p (less a margin far above rounding), with at least its smallest
        // spacing (the cells near p's are 2.4 km at the Gulf of Mexico's 2 km, with dozens
        // of fine vertices each, most too far for the size found).
        const double gap_x =
            std::max({static_cast<double>(ix) - fx, fx - static_cast<double>(ix + 1), 0.0});
        const double gap_y =
            std::max({static_cast<double>(iy) - fy, fy - static_cast<double>(iy + 1), 0.0});
        const double gap = std::max(std::sqrt(gap_x * gap_x + gap_y * gap_y) - 1e-6, 0.0) * cell_;
        if (cell_l_min_[c] + growth_ * gap >= best) continue;
        for (auto i = start_[c]; i < start_[c + 1]; ++i) {
          const auto& [v, l] = fine_[i];
          // Only a vertex nearer than (best − l) / growth can lower the best: the others
          // are passed on their squared distance, without the root (with a margin far
          // above rounding, so that the result is the same as computing every one).
          const double reach = (best - l) / growth_;
          if (!(reach > 0)) continue;
          const Point e = v - p;
          if (dot(e, e) > reach * reach * (1 + 1e-9)) continue;
          best = std::min(best, l + growth_ * length(p, v));
          if (first_below && best < cap) return best;
        }
      }
    }
  }
  return best;
}

namespace {

/// A candidate of one row: where it is, the boundary vertex it was offset from and the
/// row spacing there (h, or the user's graded field at that vertex).
struct Candidate {
  Point q;
  std::int64_t origin;
  double t;
  double clear;  // the clearance from the boundary it needs (graded rows)
};

/// Row k of the front from ring r: every vertex offset inward by k t — along the miter at
/// ends and sides, along an arc of nodes at corners and reversals — then the row is
/// resampled so that no gap is wider than 1.5 t. t is h, or with a user's graded field
/// (`graded`) that field at the vertex, so that graded coasts get rows of their own size.
void row_candidates(const Region& b, std::int64_t r, int k, double h, const SizeField* graded,
                    std::vector<Candidate>& out) {
  const auto s = b.ring_start[r], e = b.ring_start[r + 1];
  std::vector<Candidate> row;
  for (auto i = s; i < e; ++i) {
    const Point prev = b.points[i == s ? e - 1 : i - 1], p = b.points[i],
                next = b.points[b.next_in_ring(r, i)];
    const Point d1 = p - prev, d2 = next - p;
    const Point n1 = (1.0 / length(d1)) * Point{-d1.y, d1.x};  // inward: domain on the left
    const Point n2 = (1.0 / length(d2)) * Point{-d2.y, d2.x};
    const double turn = std::atan2(cross(d1, d2), dot(d1, d2));  // > 0: convex vertex
    double t = h, dist = k * h;
    if (graded) {
      // Row j + 1 one step of the field beyond row j, the step read at its middle along
      // the vertex's normal (the field grows away from a fine coast); t: the last step.
      const Point nm = length(n1 + n2) > 1e-9 ? (1.0 / length(n1 + n2)) * (n1 + n2) : n1;
      dist = 0;
      for (int j = 0; j < k; ++j) {
        const double t0 = graded->target(p + dist * nm);
        t = graded->target(p + (dist + 0.5 * t0) * nm);
        dist += t;
      }
    }
    if (turn > -std::numbers::pi / 4) {
      // End or side: the miter point, its length capped at sharp ends.
      const double c = std::max(std::cos(0.5 * turn), 0.5);
      Point m = n1 + n2;
      const double lm = length(m);
      m = lm > 0 ? (1.0 / (lm * c)) * m : n1;
      row.push_back({p + dist * m, i, t, dist - 0.4 * t});
    } else {
      // Corner or reversal: nodes on the arc of radius k t from n1 to n2 (paving's 3 nodes
      // at a corner and 5 at a reversal on the first row).
      const double sweep = -turn;  // the arc turns right, from n1 to n2
      const int parts = std::max(2, static_cast<int>(std::ceil(sweep * dist / t - 0.25)));
      const double a1 = std::atan2(n1.y, n1.x);
      for (int j = 0; j <= parts; ++j) {
        const double a = a1 - sweep * j / parts;
        row.push_back({p + dist * Point{std::cos(a), std::sin(a)}, i, t, dist - 0.4 * t});
      }
    }
  }
  const auto n = row.size();
  for (std::size_t j = 0; j < n; ++j) {
    const auto& a = row[j];
    const auto& c = row[(j + 1) % n];
    out.push_back(a);
    const double gap = length(a.q, c.q);
    const double t = std::min(a.t, c.t);
    const int extra = static_cast<int>(std::ceil(gap / t - 1.5));
    for (int u = 1; u <= extra; ++u)
      out.push_back({a.q + (double(u) / (extra + 1)) * (c.q - a.q), a.origin, a.t, a.clear});
  }
}

}  // namespace

std::vector<Point> place_interior_points(const Region& boundary, double h, int rows,
                                         const BoundaryIndex& index, const SizeField& size,
                                         LatticeOut* lattice, bool graded_rows,
                                         const LatticeFrame* frame,
                                         const std::vector<std::uint8_t>* rowless,
                                         bool phase_from_sides) {
  // Rows and lattice only where the size field is h; the graded zone is refined later.
  auto coarse = [&](Point q) { return !size.below(q, h); };
  const double spacing = 0.7 * h;  // no two points closer than this
  const Box bounds = region_bounds(boundary);
  const auto expected =
      static_cast<std::int64_t>(std::abs(region_area(boundary)) / (h * h)) + boundary.n_points();
  PointGrid placed(bounds, spacing, expected);
  for (const Point& p : boundary.points) placed.insert(p);
  // Cells of size h within two cells of a boundary vertex: only lattice points there need
  // the (costlier) clearance test against boundary segments, which are at most 2h long.
  PointGrid near_boundary(bounds, h, expected);
  for (const Point& p : boundary.points) near_boundary.insert(p);
  std::vector<Point> interior;
  std::vector<Candidate> candidates;
  // Whether q lies in the domain's wedge at boundary point i of ring r (the crossing test
  // skips i's own segments, so a point outside that wedge would pass it).
  auto into_domain = [&](std::int64_t r, std::int64_t i, Point q) {
    const auto s = boundary.ring_start[r], e = boundary.ring_start[r + 1];
    const Point p = boundary.points[i];
    const Point d1 = p - boundary.points[i == s ? e - 1 : i - 1];
    const Point d2 = boundary.points[boundary.next_in_ring(r, i)] - p;
    const Point v = q - p;
    const bool left1 = cross(d1, v) > 0, left2 = cross(d2, v) > 0;
    return cross(d1, d2) >= 0 ? left1 && left2 : left1 || left2;
  };

  // With a user's graded field the rows follow it (spacing, collisions and clearance at
  // the field's size at their boundary vertex) into the graded zone too; without one, rows
  // stay where the size field is h (the graded zone of a fine boundary is refined).
  const SizeField* graded = size.user_graded() && graded_rows ? &size : nullptr;
  // Graded rows are steps of the local size, finer than h: twice as many of them
  // (builtin:key 2 to 20: 2 rows SJ mean 0.943, 4 rows 0.946, 6 rows 0.948 but median
  // edge / h 0.90).
  const int n_rows_front = graded ? 2 * rows : rows;
  // With a given lattice, the node each boundary point is, if any (its frame coordinates
  // are taken exactly below).
  std::vector<std::array<std::int64_t, 2>> ij;
  std::vector<std::uint8_t> is_node;
  if (frame) {
    const auto n = static_cast<std::size_t>(boundary.n_points());
    ij.resize(n);
    is_node.assign(n, 0);
    for (std::size_t i = 0; i < n; ++i)
      is_node[i] = frame->is_node(boundary.points[i], ij[i][0], ij[i][1]) ? 1 : 0;
  }
  // Vertices no row is offset from (a part's separators, which the shared lattice meets).
  const std::vector<std::uint8_t>* no_rows =
      rowless && rowless->size() == static_cast<std::size_t>(boundary.n_points()) ? rowless
                                                                                  : nullptr;
  for (int k = 1; k <= n_rows_front; ++k) {
    std::int64_t accepted = 0;
    for (std::int64_t r = 0; r < boundary.n_rings(); ++r) {
      candidates.clear();
      row_candidates(boundary, r, k, h, graded, candidates);
      for (const auto& c : candidates) {
        if (no_rows && (*no_rows)[c.origin]) continue;
        if (graded) {
          const double t = std::min(c.t, graded->target(c.q));
          if (placed.any_within(c.q, 0.7 * t)) continue;
          if (!index.clear_of(c.q, c.clear)) continue;
        } else {
          if (placed.any_within(c.q, spacing)) continue;      // collision with another front
          if (!coarse(c.q)) continue;                         // the graded zone
          if (!index.clear_of(c.q, (k - 0.4) * h)) continue;  // too near the boundary
        }
        if (!into_domain(r, c.origin, c.q)) continue;  // leaves its origin outward
        if (index.crosses(boundary.points[c.origin], c.q, c.origin)) continue;  // left the domain
        placed.insert(c.q);
        interior.push_back(c.q);
        ++accepted;
      }
    }
    if (accepted == 0) break;
  }

  // The core: a square lattice along the dominant boundary direction, clipped to the
  // domain by scanlines (even-odd over every ring).
  const LatticeFrame f = frame ? *frame : lattice_frame_of(boundary, h, phase_from_sides);
  Box box;
  std::vector<Point> uv(boundary.points.size());
  for (std::size_t i = 0; i < uv.size(); ++i) {
    // A boundary point that is a node of the given lattice at its node's frame coordinates
    // exactly: a separator along a lattice line is then exactly on the scanline (to_frame
    // of the node may be an ulp off it, and a segment along the line would count as a
    // crossing and flip the rest of that line outside).
    uv[i] = !is_node.empty() && is_node[i] ? Point{f.u0 + static_cast<double>(ij[i][0]) * h,
                                                   f.v0 + static_cast<double>(ij[i][1]) * h}
                                           : f.to_frame(boundary.points[i]);
    box.add(uv[i]);
  }
  if (lattice) lattice->index.assign(interior.size(), kNotLattice);
  if (box.empty()) return interior;
  const double u0 = f.u0, v0 = f.v0;
  if (lattice) lattice->frame = f;
  // Lattice rows j_first … j_first + n_rows − 1 cross the box (the region's own frame starts
  // inside it, less than a cell from its corner: j_first = 0).
  const std::int64_t j_first =
      frame ? static_cast<std::int64_t>(std::ceil((box.ymin - v0) / h)) : 0;
  const auto n_rows = static_cast<std::int64_t>(std::floor((box.ymax - v0) / h)) + 1 - j_first;
  std::vector<std::vector<double>> crossings(std::max<std::int64_t>(n_rows, 0));
  for (std::int64_t r = 0; r < boundary.n_rings(); ++r)
    for (auto i = boundary.ring_start[r]; i < boundary.ring_start[r + 1]; ++i) {
      const Point a = uv[i], c = uv[boundary.next_in_ring(r, i)];
      const double lo = std::min(a.y, c.y), hi = std::max(a.y, c.y);
      auto j0 = static_cast<std::int64_t>(std::ceil((lo - v0) / h));
      // A vertex exactly on a lattice line (a node of the given lattice, or a straight side
      // the region's own lattice is in phase with): (lo − v0) / h may round above its row,
      // which would lose the crossing there (the test below decides).
      --j0;
      for (auto j = std::max<std::int64_t>(j0, j_first); j < j_first + n_rows && v0 + j * h < hi;
           ++j) {
        const double v = v0 + j * h;
        if (v < lo) continue;  // half-open [lo, hi): a vertex on the line counts once
        crossings[j - j_first].push_back(a.x + (v - a.y) * (c.x - a.x) / (c.y - a.y));
      }
    }
  for (std::int64_t j = j_first; j < j_first + n_rows; ++j) {
    auto& xs = crossings[j - j_first];
    std::sort(xs.begin(), xs.end());
    for (std::size_t t = 0; t + 1 < xs.size(); t += 2) {
      const auto i0 = static_cast<std::int64_t>(std::ceil((xs[t] - u0) / h));
      for (auto i = i0; u0 + i * h < xs[t + 1]; ++i) {
        const Point q = f.node(i, j);
        if (placed.any_within(q, 0.75 * h)) continue;
        if (!coarse(q)) continue;
        if (near_boundary.any_within(q, 2.0 * h) && !index.clear_of(q, 0.5 * h)) continue;
        placed.insert(q);
        interior.push_back(q);
        if (lattice)
          lattice->index.push_back({static_cast<std::int32_t>(i), static_cast<std::int32_t>(j)});
      }
    }
  }
  return interior;
}

}  // namespace paraquad::detail
