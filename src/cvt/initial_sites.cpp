// paraquad — the CVT's initial sites: a regular grid inside the region.
#include <cmath>
#include <random>

#include "core/error.hpp"
#include "cvt/clipped_voronoi.hpp"
#include "cvt/cvt.hpp"

namespace paraquad {

std::vector<Point> initial_sites(const Region& region, std::int64_t n, double jitter,
                                 std::uint64_t seed) {
  if (n < 1) throw InputError("the number of CVT cells must be at least 1");
  const cvt_detail::RegionClipper clipper(region);
  const Box box = clipper.bounds();
  const double area = region_area(region);
  // The grid points inside the region for a spacing (centred on the box, so that a
  // symmetric region gets a symmetric grid; jittered from the seed).
  auto grid_inside = [&](double spacing, std::vector<Point>& inside) {
    inside.clear();
    const auto nx = static_cast<std::int64_t>(std::ceil(box.width() / spacing)) + 1;
    const auto ny = static_cast<std::int64_t>(std::ceil(box.height() / spacing)) + 1;
    if (static_cast<double>(nx) * static_cast<double>(ny) > 4e8) return false;
    const double x0 = 0.5 * (box.xmin + box.xmax) - 0.5 * (nx - 1) * spacing;
    const double y0 = 0.5 * (box.ymin + box.ymax) - 0.5 * (ny - 1) * spacing;
    std::mt19937_64 rng(seed);
    // Uniform in [0, 1) from the generator's raw bits (portable, unlike the distributions).
    auto uniform = [&rng] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
    for (std::int64_t iy = 0; iy < ny; ++iy)
      for (std::int64_t ix = 0; ix < nx; ++ix) {
        Point p{x0 + ix * spacing, y0 + iy * spacing};
        if (jitter > 0) {
          p.x += (uniform() - 0.5) * jitter * spacing;
          p.y += (uniform() - 0.5) * jitter * spacing;
        }
        if (clipper.inside(p)) inside.push_back(p);
      }
    return true;
  };
  // Spacing √(A/n) first; when that finds fewer than n points (thin parts, islands), the
  // largest spacing that finds at least n, by bisection (so that as few points as possible
  // must be dropped: every dropped point is a defect the optimisation must heal).
  double spacing = std::sqrt(area / static_cast<double>(n));
  std::vector<Point> inside;
  grid_inside(spacing, inside);
  if (static_cast<std::int64_t>(inside.size()) < n) {
    double hi = spacing, lo = spacing;
    std::vector<Point> trial;
    for (int k = 0; k < 60; ++k) {
      lo *= 0.7;
      if (!grid_inside(lo, trial)) break;
      if (static_cast<std::int64_t>(trial.size()) >= n) break;
    }
    if (static_cast<std::int64_t>(trial.size()) >= n) {
      inside = trial;
      for (int k = 0; k < 30; ++k) {
        const double mid = 0.5 * (lo + hi);
        grid_inside(mid, trial);
        if (static_cast<std::int64_t>(trial.size()) >= n)
          lo = mid, inside = trial;
        else
          hi = mid;
        if (static_cast<std::int64_t>(inside.size()) == n) break;
      }
    } else {
      inside = trial;
    }
  }
  const auto found = static_cast<std::int64_t>(inside.size());
  if (found < n)
    throw InputError("the region is too thin for " + std::to_string(n) +
                     " CVT cells: a fine grid finds only " + std::to_string(found) +
                     " points inside");
  if (found == n) return inside;
  std::vector<Point> sites;
  sites.reserve(n);
  // n of them, evenly spread over the grid order.
  for (std::int64_t k = 0; k < n; ++k)
    sites.push_back(inside[static_cast<std::size_t>((static_cast<__int128>(k) * found) / n)]);
  return sites;
}

}  // namespace paraquad
