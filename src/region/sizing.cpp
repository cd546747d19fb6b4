#include "region/sizing.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.hpp"

namespace paraquad {

double estimated_quads_in_ring(const Point* ring, std::size_t n, const Sizing& sizing) {
  if (n < 3) return 0.0;
  const Point o = ring[0];
  if (sizing.uniform()) {
    double twice = 0;
    for (std::size_t i = 1; i + 1 < n; ++i) twice += cross(ring[i] - o, ring[i + 1] - o);
    return 0.5 * twice / (sizing.h * sizing.h);
  }
  struct Tri {
    Point a, b, c;
    double ha, hb, hc;
    int depth;
  };
  double total = 0;
  std::vector<Tri> stack;
  const double h_o = sizing.at(o);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    stack.push_back({o, ring[i], ring[i + 1], h_o, sizing.at(ring[i]), sizing.at(ring[i + 1]), 0});
    while (!stack.empty()) {
      const Tri t = stack.back();
      stack.pop_back();
      // Halved while the size varies across it by more than 20 % and it holds more than
      // one quad at its smallest size: slivers and uniform stretches stop at once.
      const double lo = std::min({t.ha, t.hb, t.hc}), hi = std::max({t.ha, t.hb, t.hc});
      const double area_abs = 0.5 * std::abs(cross(t.b - t.a, t.c - t.a));
      if (t.depth < 12 && hi > 1.2 * lo && area_abs > lo * lo) {
        const Point ab = 0.5 * (t.a + t.b), bc = 0.5 * (t.b + t.c), ca = 0.5 * (t.c + t.a);
        const double hab = sizing.at(ab), hbc = sizing.at(bc), hca = sizing.at(ca);
        const int d = t.depth + 1;
        stack.push_back({t.a, ab, ca, t.ha, hab, hca, d});
        stack.push_back({ab, t.b, bc, hab, t.hb, hbc, d});
        stack.push_back({ca, bc, t.c, hca, hbc, t.hc, d});
        stack.push_back({ab, bc, ca, hab, hbc, hca, d});
        continue;
      }
      const double area = 0.5 * cross(t.b - t.a, t.c - t.a);
      total += area * (1 / (t.ha * t.ha) + 1 / (t.hb * t.hb) + 1 / (t.hc * t.hc)) / 3;
    }
  }
  return total;
}

Sizing settle_sizing(const Region& region, double requested) {
  const double h = requested > 0 ? requested : mean_segment_length(region);
  if (!(h > 0) || !std::isfinite(h))
    throw InputError(fmt::format("{}: no target size: --size {} and a mean segment length of {}",
                                 region.source, requested, mean_segment_length(region)));
  return {h, nullptr};
}

}  // namespace paraquad
