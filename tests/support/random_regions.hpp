// paraquad tests — random regions for property tests: star-shaped outer rings with star
// holes placed by rejection, deterministic per seed. Shared by the mesher and partition tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "core/context.hpp"
#include "core/error.hpp"
#include "region/region.hpp"
#include "region/validate.hpp"

namespace paraquad::testing {

struct Ring {
  std::vector<Point> pts;
  bool hole = false;
  std::int32_t polygon = 0;  ///< RingSource.polygon: which outer ring a hole belongs to
};

struct Shape {
  std::string name;
  std::vector<Ring> rings;
};

/// The region of `s`, not yet validated.
inline Region to_region(const Shape& s) {
  Region r;
  r.source = s.name;
  std::map<std::int32_t, std::int32_t> ring_in_polygon;
  for (const auto& ring : s.rings) {
    const std::int32_t k = ring_in_polygon[ring.polygon]++;
    r.begin_ring(ring.hole, RingSource{-1, ring.polygon, k});
    for (const Point& p : ring.pts) r.add_point(p);
    r.end_ring();
  }
  return r;
}

/// The validated region of `s`; throws InputError when it is not a valid region.
inline Region validated(const Shape& s) {
  Region r = to_region(s);
  validate_region(r, Context{});
  return r;
}

/// A star-shaped ring of `n` vertices around c with radius about R: spiky (random radii),
/// smooth (a few harmonics) or mixed, with sorted random or jittered angles.
inline std::vector<Point> random_star(std::mt19937_64& rng, Point c, double R, int n) {
  constexpr double kPi = std::numbers::pi;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> angles(n);
  const bool jittered = u(rng) < 0.5;
  for (int i = 0; i < n; ++i)
    angles[i] = jittered ? 2 * kPi * (i + 0.9 * u(rng)) / n : 2 * kPi * u(rng);
  std::sort(angles.begin(), angles.end());
  const int mode = static_cast<int>(u(rng) * 3);  // 0: spiky, 1: smooth harmonics, 2: mixed
  std::vector<double> amp(4), ph(4);
  for (int k = 0; k < 4; ++k) amp[k] = 0.25 * u(rng) / (k + 1), ph[k] = 2 * kPi * u(rng);
  std::vector<Point> out;
  const double phase = 2 * kPi * u(rng);
  for (int i = 0; i < n; ++i) {
    const double a = angles[i];
    double r = 1.0;
    if (mode == 0) {
      r = 0.3 + 0.7 * u(rng);
    } else {
      for (int k = 0; k < 4; ++k) r += amp[k] * std::sin((k + 2) * a + ph[k]);
      if (mode == 2) r *= 0.8 + 0.2 * u(rng);
      r = std::max(r, 0.3);
    }
    out.push_back({c.x + R * r * std::cos(a + phase), c.y + R * r * std::sin(a + phase)});
  }
  return out;
}

/// n points on the circle of centre c and radius r, counter-clockwise or clockwise.
inline std::vector<Point> regular_polygon(Point c, double r, int n, bool clockwise) {
  std::vector<Point> p;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * i / n * (clockwise ? -1 : 1);
    p.push_back({c.x + r * std::cos(a), c.y + r * std::sin(a)});
  }
  return p;
}

/// A disc of radius 40 with three holes of odd vertex counts (21, 29 and 37; with the
/// outer ring's 245 the total is even) far from each other and from the outer ring: at
/// h = 1 the lattice core cuts each hole's band off (validated).
inline Region disc_with_odd_holes() {
  Shape s{"odd-holes", {}};
  s.rings.push_back({regular_polygon({0, 0}, 40, 61 * 4 + 1, false), false, 0});
  s.rings.push_back({regular_polygon({-20, 0}, 3, 5 * 4 + 1, true), true, 0});
  s.rings.push_back({regular_polygon({15, 15}, 4, 7 * 4 + 1, true), true, 0});
  s.rings.push_back({regular_polygon({10, -20}, 5, 9 * 4 + 1, true), true, 0});
  return validated(s);
}

/// A star outer ring of radius R (outer_min..outer_max vertices) with 0..max_holes star
/// holes placed by rejection (each candidate kept only when the region stays valid).
/// Draws from `rng`; the shape is not yet moved or scaled.
inline Shape random_star_shape(std::mt19937_64& rng, const std::string& name, double R = 10.0,
                               int outer_min = 8, int outer_max = 200, int max_holes = 6) {
  constexpr double kPi = std::numbers::pi;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto uniform_int = [&](int lo, int hi) {
    return std::uniform_int_distribution<int>(lo, hi)(rng);
  };
  Shape shape;
  shape.name = name;
  shape.rings.push_back({random_star(rng, {0, 0}, R, uniform_int(outer_min, outer_max)), false, 0});
  const int holes = uniform_int(0, max_holes);
  for (int h = 0; h < holes; ++h)
    for (int attempt = 0; attempt < 12; ++attempt) {
      const double d = 0.6 * R * std::sqrt(u(rng)), phi = 2 * kPi * u(rng);
      const double rh = R * (0.03 + 0.2 * u(rng));
      Shape candidate = shape;
      candidate.rings.push_back(
          {random_star(rng, {d * std::cos(phi), d * std::sin(phi)}, rh, uniform_int(3, 40)), true,
           0});
      try {
        (void)validated(candidate);
      } catch (const InputError&) {
        continue;
      }
      shape = candidate;
      break;
    }
  return shape;
}

}  // namespace paraquad::testing
