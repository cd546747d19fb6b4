// The graded size field (sizing/size_field.hpp): the background grid, the rules at its
// nodes, the gradation limit, bilinear evaluation with the distance rule exact.
#include "sizing/size_field.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "core/error.hpp"
#include "sizing/size_field_detail.hpp"

namespace paraquad {

using namespace sizing_detail;

namespace {

/// The most nodes a grid gets: 2^22 (4.2 million; 32 MB of floats for values and distances).
constexpr double kMaxNodes = 4194304.0;
/// The medial axis is where the two nearest boundary points are seen at more than this.
constexpr double kMedialAngleDeg = 100.0;

void check_rules(const SizeRules& rules) {
  if (!(rules.h_min > 0) || !std::isfinite(rules.h_min))
    throw InputError(fmt::format("--size-min must be a positive length (got {})", rules.h_min));
  if (!(rules.h_max > rules.h_min) || !std::isfinite(rules.h_max))
    throw InputError(fmt::format("--size-max ({}) must be a finite length above --size-min ({})",
                                 rules.h_max, rules.h_min));
  if (!(rules.grade > 0) || !std::isfinite(rules.grade))
    throw InputError(fmt::format("--grade must be positive (got {})", rules.grade));
  if (rules.cells_across < 0)
    throw InputError(
        fmt::format("--cells-across must be 0 (off) or positive (got {})", rules.cells_across));
  for (const auto& s : rules.sampled)
    if (!s.sample) throw InputError(fmt::format("size rule '{}' has no sampler", s.name));
}

}  // namespace

struct GridSizeField::Impl {
  std::optional<SegmentIndex> segments;  ///< when the distance rule is on
  std::vector<float> dist;               ///< distance to the boundary at the nodes
};

GridSizeField::GridSizeField() = default;
GridSizeField::~GridSizeField() = default;

double GridSizeField::node(std::int64_t i, std::int64_t j) const {
  const auto k = j * nx_ + i;
  double v = grid_[k];
  if (impl_->segments) v = std::min(v, h_min_ + grade_ * static_cast<double>(impl_->dist[k]));
  return std::max(h_min_, v);
}

double GridSizeField::value(Point p, double above) const {
  // Bilinear on the grid, p clamped to it (a 1-Lipschitz projection: still graded).
  const double fx = std::clamp((p.x - origin_.x) / cell_, 0.0, static_cast<double>(nx_ - 1));
  const double fy = std::clamp((p.y - origin_.y) / cell_, 0.0, static_cast<double>(ny_ - 1));
  const auto i = std::min<std::int64_t>(static_cast<std::int64_t>(fx), nx_ - 2);
  const auto j = std::min<std::int64_t>(static_cast<std::int64_t>(fy), ny_ - 2);
  const double s = fx - static_cast<double>(i), t = fy - static_cast<double>(j);
  const auto k = j * nx_ + i;
  double v = (1 - t) * ((1 - s) * grid_[k] + s * grid_[k + 1]) +
             t * ((1 - s) * grid_[k + nx_] + s * grid_[k + nx_ + 1]);
  if (impl_->segments) {
    // d is 1-Lipschitz: each corner's distance less its distance from p bounds d(p) below,
    // allowing for the float rounding of the stored distances and for the propagation's
    // excess over the exact distance (nearest_site_distance: at most 0.18 cell measured on
    // the Gulf of Mexico; half a cell allowed).
    double lower = 0;
    for (int c = 0; c < 4; ++c) {
      const auto kc = k + (c & 1) + (c >> 1) * nx_;
      const Point q{origin_.x + static_cast<double>(i + (c & 1)) * cell_,
                    origin_.y + static_cast<double>(j + (c >> 1)) * cell_};
      lower = std::max(lower, static_cast<double>(impl_->dist[kc]) * (1 - 1e-6) - distance(p, q));
    }
    lower -= 0.5 * cell_;
    if (h_min_ + grade_ * lower < std::min(v, above))
      v = std::min(v, h_min_ + grade_ * impl_->segments->distance(p));
  }
  return std::max(h_min_, v);
}

double GridSizeField::at(Point p) const { return std::min(h_max_, value(p, h_max_)); }

double GridSizeField::unclipped(Point p) const { return std::min(cap_, value(p, cap_)); }

std::shared_ptr<const GridSizeField> build_size_field(const Region& region, const SizeRules& rules,
                                                      const Context& ctx, SizeFieldStats* stats) {
  const auto start = std::chrono::steady_clock::now();
  check_rules(rules);
  const Box box = region_bounds(region);
  if (box.empty() || region.n_points() < 3)
    throw InputError(fmt::format("{}: no region to build a size field over", region.source));

  auto field = std::make_shared<GridSizeField>();
  GridSizeField& f = *field;
  f.impl_ = std::make_unique<GridSizeField::Impl>();
  f.h_min_ = rules.h_min;
  f.h_max_ = rules.h_max;
  f.grade_ = rules.grade;
  // The grid: half the smallest size (the other rules' detail below it could not show in
  // quads of h_min; the distance rule, exact at queries, needs no grid), coarsened until it
  // has at most kMaxNodes nodes; a margin of one cell around the box.
  double cell = std::max(0.5 * rules.h_min, std::sqrt(box.width() * box.height() / kMaxNodes));
  auto count = [&](double extent) {
    return static_cast<std::int64_t>(std::ceil(extent / cell)) + 3;
  };
  while (static_cast<double>(count(box.width())) * static_cast<double>(count(box.height())) >
         kMaxNodes)
    cell *= 1.05;
  f.cell_ = cell;
  f.nx_ = count(box.width());
  f.ny_ = count(box.height());
  f.origin_ = {box.xmin - cell, box.ymin - cell};
  const std::int64_t nx = f.nx_, ny = f.ny_, n = nx * ny;
  // unclipped()'s cap: 4 h_max (the mesher reads it up to 2 h_max), or less when the grid
  // is too small for the field to grow that far.
  f.cap_ = std::min(4 * rules.h_max, rules.h_max + rules.grade * cell * std::hypot(nx - 1, ny - 1));
  auto node_point = [&](std::int64_t i, std::int64_t j) {
    return Point{f.origin_.x + static_cast<double>(i) * cell,
                 f.origin_.y + static_cast<double>(j) * cell};
  };

  // Which nodes are inside (for the statistics): crossing parity along each row.
  const RegionLocator locator(region);
  std::vector<std::uint8_t> inside(n, 0);
  parallel_rows(ctx.threads, ny, [&](std::int64_t j) {
    std::vector<double> xs;
    locator.crossings(node_point(0, j).y, xs);
    std::size_t m = 0;
    for (std::int64_t i = 0; i < nx; ++i) {
      const double x = node_point(i, j).x;
      while (m < xs.size() && xs[m] <= x) ++m;
      inside[j * nx + i] = m % 2;
    }
  });

  // The distance to the boundary at every node (the distance rule's lower bounds in at(),
  // the feature-size rule's d) and the medial axis, side by side.
  const bool feature = rules.cells_across > 0;
  const GridGeometry geometry{f.origin_, cell, nx, ny};
  std::vector<double> dist;
  std::vector<Point> axis;
  both(
      ctx.threads,
      [&] {
        if (!rules.distance && !feature) return;
        std::vector<std::pair<Point, Point>> segments;
        segments.reserve(region.points.size());
        for (std::int64_t r = 0; r < region.n_rings(); ++r)
          for (auto i = region.ring_start[r]; i < region.ring_start[r + 1]; ++i)
            segments.emplace_back(region.points[i], region.points[region.next_in_ring(r, i)]);
        dist = nearest_site_distance(segments, geometry);
        if (rules.distance) {
          f.impl_->segments.emplace(region);
          f.impl_->dist.assign(dist.begin(), dist.end());
        }
      },
      [&] {
        if (feature) axis = medial_axis_samples(region, locator, cell, kMedialAngleDeg);
      });

  // The rules other than distance, each at every node (+inf: no bound).
  std::vector<std::string> names;
  std::vector<std::vector<double>> values;
  if (!axis.empty()) {
    std::vector<std::pair<Point, Point>> sites;
    sites.reserve(axis.size());
    for (const Point q : axis) sites.emplace_back(q, q);
    const auto to_axis = nearest_site_distance(sites, geometry);
    const double factor = 2.0 / rules.cells_across;
    std::vector<double> h(n);
    for (std::int64_t k = 0; k < n; ++k) h[k] = factor * (dist[k] + to_axis[k]);
    values.push_back(std::move(h));
    names.push_back("feature size");
  }
  for (const auto& rule : rules.sampled) {
    std::vector<double> h(n);
    parallel_rows(ctx.threads, ny, [&](std::int64_t j) {
      std::vector<Point> points(nx);
      for (std::int64_t i = 0; i < nx; ++i) points[i] = node_point(i, j);
      rule.sample(points, std::span<double>(h.data() + j * nx, nx));
      for (std::int64_t i = 0; i < nx; ++i)
        if (!(h[j * nx + i] > 0)) h[j * nx + i] = INFINITY;  // NaN, <= 0: no bound
    });
    values.push_back(std::move(h));
    names.push_back(rule.name);
  }

  // Their minimum in [h_min, cap], limited.
  std::vector<double> g(n, f.cap_);
  for (const auto& h : values)
    for (std::int64_t k = 0; k < n; ++k) g[k] = std::min(g[k], h[k]);
  for (auto& v : g) v = std::max(v, rules.h_min);
  if (!values.empty()) limit_gradation(g, nx, ny, cell, rules.grade);
  f.grid_.assign(g.begin(), g.end());

  if (stats) {
    *stats = {};
    stats->grid_nx = nx;
    stats->grid_ny = ny;
    stats->grid_cell = cell;
    std::vector<std::string> all;
    if (rules.distance) all.push_back("distance");
    all.insert(all.end(), names.begin(), names.end());
    std::vector<std::int64_t> smallest(all.size(), 0);
    std::int64_t n_inside = 0;
    double lo = INFINITY, hi = -INFINITY;
    for (std::int64_t k = 0; k < n; ++k) {
      if (!inside[k]) continue;
      ++n_inside;
      const double v = std::min(rules.h_max, f.node(k % nx, k / nx));
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      // The rule with the smallest raw value, where it binds (below h_max).
      double best = rules.h_max;
      std::size_t which = all.size();
      std::size_t r = 0;
      if (rules.distance) {
        const double d = rules.h_min + rules.grade * dist[k];
        if (d < best) best = d, which = r;
        ++r;
      }
      for (const auto& h : values) {
        if (h[k] < best) best = h[k], which = r;
        ++r;
      }
      if (which < all.size()) ++smallest[which];
    }
    stats->h_min = n_inside ? lo : rules.h_min;
    stats->h_max = n_inside ? hi : rules.h_max;
    for (std::size_t r = 0; r < all.size(); ++r)
      stats->rule_share.emplace_back(
          all[r],
          n_inside ? static_cast<double>(smallest[r]) / static_cast<double>(n_inside) : 0.0);
    stats->estimated_quads = estimated_quads(region, Sizing{rules.h_max, field}, ctx.threads);
    stats->seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return field;
}

}  // namespace paraquad
