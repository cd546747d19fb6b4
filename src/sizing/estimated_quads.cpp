// The estimated quad count of a sizing (sizing/size_field.hpp): ∫ h⁻² dA over the region.
#include <algorithm>
#include <cmath>

#include "sizing/size_field.hpp"
#include "sizing/size_field_detail.hpp"

namespace paraquad {

double estimated_quads(const Region& region, const Sizing& sizing, int threads) {
  if (sizing.uniform()) return region_area(region) / (sizing.h * sizing.h);
  const SizeFunction& field = *sizing.field;
  const Box box = region_bounds(region);
  if (box.empty()) return 0.0;
  const double w = box.width(), h = box.height();
  const double side = std::max(0.5 * field.h_min(), std::sqrt(w * h / 4194304.0));
  const auto nx = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(w / side)));
  const auto ny = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(h / side)));
  const double dx = w / static_cast<double>(nx), dy = h / static_cast<double>(ny);
  const sizing_detail::RegionLocator locator(region);
  // Row j: the line through the middle of its cells, cut at the boundary's crossings; each
  // inside piece of each cell weighs its length · dy at its midpoint.
  std::vector<double> rows(ny, 0.0);
  sizing_detail::parallel_rows(threads, ny, [&](std::int64_t j) {
    const double y = box.ymin + (static_cast<double>(j) + 0.5) * dy;
    std::vector<double> xs;
    locator.crossings(y, xs);
    double sum = 0;
    for (std::size_t m = 0; m + 1 < xs.size(); m += 2) {
      const double l = xs[m], r = xs[m + 1];
      auto c = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor((l - box.xmin) / dx)),
                                        0, nx - 1);
      for (; c < nx; ++c) {
        const double x0 = box.xmin + static_cast<double>(c) * dx;
        const double a = std::max(l, x0), b = std::min(r, x0 + dx);
        if (a >= r) break;
        if (b > a) {
          const double v = field.at({0.5 * (a + b), y});
          sum += (b - a) / (v * v);
        }
      }
    }
    rows[j] = sum * dy;
  });
  double total = 0;
  for (const double s : rows) total += s;
  return total;
}

}  // namespace paraquad
