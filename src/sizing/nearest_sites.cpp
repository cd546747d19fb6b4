// Distances from every grid node to the nearest of a set of sites (sizing/
// size_field_detail.hpp): seeded next to each site, then propagated by raster sweeps.
#include <algorithm>
#include <cmath>

#include "sizing/size_field_detail.hpp"

namespace paraquad::sizing_detail {

std::vector<double> nearest_site_distance(const std::vector<std::pair<Point, Point>>& sites,
                                          const GridGeometry& grid) {
  const std::int64_t nx = grid.nx, ny = grid.ny;
  std::vector<double> best(nx * ny, INFINITY);
  std::vector<std::int64_t> site(nx * ny, -1);
  auto node = [&](std::int64_t i, std::int64_t j) {
    return Point{grid.origin.x + static_cast<double>(i) * grid.cell,
                 grid.origin.y + static_cast<double>(j) * grid.cell};
  };
  auto offer = [&](std::int64_t k, std::int64_t i, std::int64_t j, std::int64_t s) {
    if (s < 0) return false;
    const double d = distance_to_segment(node(i, j), sites[s].first, sites[s].second);
    if (d < best[k]) {
      best[k] = d;
      site[k] = s;
      return true;
    }
    return false;
  };
  // Seeds: every node within about a cell of each site, by steps of half a cell along it.
  for (std::int64_t s = 0; s < static_cast<std::int64_t>(sites.size()); ++s) {
    const auto [a, b] = sites[s];
    const auto steps = static_cast<std::int64_t>(std::ceil(2 * distance(a, b) / grid.cell));
    for (std::int64_t t = 0; t <= steps; ++t) {
      const Point q =
          steps ? a + (static_cast<double>(t) / static_cast<double>(steps)) * (b - a) : a;
      const auto iq = static_cast<std::int64_t>(std::lround((q.x - grid.origin.x) / grid.cell));
      const auto jq = static_cast<std::int64_t>(std::lround((q.y - grid.origin.y) / grid.cell));
      for (auto j = std::max<std::int64_t>(0, jq - 1); j <= std::min(ny - 1, jq + 1); ++j)
        for (auto i = std::max<std::int64_t>(0, iq - 1); i <= std::min(nx - 1, iq + 1); ++i)
          offer(j * nx + i, i, j, s);
    }
  }
  // Sweeps (8SSEDT order: down the rows looking back and up, then up looking ahead and
  // down), each node offered its neighbours' sites, until a round changes nothing.
  for (int round = 0; round < 4; ++round) {
    bool changed = false;
    for (std::int64_t j = 0; j < ny; ++j) {
      for (std::int64_t i = 0; i < nx; ++i) {
        const auto k = j * nx + i;
        if (i > 0) changed |= offer(k, i, j, site[k - 1]);
        if (j > 0) {
          changed |= offer(k, i, j, site[k - nx]);
          if (i > 0) changed |= offer(k, i, j, site[k - nx - 1]);
          if (i + 1 < nx) changed |= offer(k, i, j, site[k - nx + 1]);
        }
      }
      for (std::int64_t i = nx - 2; i >= 0; --i)
        changed |= offer(j * nx + i, i, j, site[j * nx + i + 1]);
    }
    for (std::int64_t j = ny - 1; j >= 0; --j) {
      for (std::int64_t i = nx - 1; i >= 0; --i) {
        const auto k = j * nx + i;
        if (i + 1 < nx) changed |= offer(k, i, j, site[k + 1]);
        if (j + 1 < ny) {
          changed |= offer(k, i, j, site[k + nx]);
          if (i > 0) changed |= offer(k, i, j, site[k + nx - 1]);
          if (i + 1 < nx) changed |= offer(k, i, j, site[k + nx + 1]);
        }
      }
      for (std::int64_t i = 1; i < nx; ++i)
        changed |= offer(j * nx + i, i, j, site[j * nx + i - 1]);
    }
    if (!changed) break;
  }
  return best;
}

}  // namespace paraquad::sizing_detail
