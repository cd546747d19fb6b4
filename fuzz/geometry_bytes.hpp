// paraquad — decoding fuzzer bytes into a coast-like region for the geometry harness
// (fuzz_geometry) and the regression tests of its findings: a star-shaped outer ring
// (always simple) with spikes and collinear runs, and islands (holes) that are squares,
// slivers, near-touching pairs, or triangles pointing at the outer ring from a tiny gap;
// all scaled by a huge or tiny factor and moved by a far offset. Islands may overlap:
// validation refuses those, which is a clean outcome too.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "fuzz_support.hpp"
#include "region/region.hpp"

namespace paraquad::fuzz {

struct GeometryCase {
  Region region;
  double h_factor = 1;  ///< in [0, 1]: h from the work bound (0) to 64 times it (1)
};

inline GeometryCase geometry_from_bytes(Bytes& in) {
  const std::uint8_t scale_byte = in.u8(), offset_byte = in.u8();
  // Scale 2^-40 .. 2^40; the offset up to 2^40 region sizes away from the origin (where
  // a double keeps ~12 bits of the region's own detail).
  const double scale = std::ldexp(1.0, (scale_byte % 81) - 40);
  const double offset_x = (offset_byte & 1 ? -1 : 1) * std::ldexp(1.0, (offset_byte >> 1) % 41) *
                          (offset_byte >= 128 ? 1.0 : 0.0);
  const double offset_y = offset_x * 0.5;
  GeometryCase out;
  out.h_factor = in.u8() / 255.0;
  Region& region = out.region;
  region.source = "fuzz-geometry";
  auto put = [&](double x, double y, std::int32_t tag = 1) {
    region.add_point({offset_x + scale * x, offset_y + scale * y}, tag);
  };

  // Outer ring: n vertices at increasing angles (jittered within their slot, so the ring
  // stays star-shaped around the origin and simple), radius 0.3..1, some spikes (radius up
  // to 3 on a narrow slot), some edges split into collinear runs.
  const int n = 3 + in.u8() % 48;
  const std::uint8_t spikes = in.u8(), runs = in.u8();
  std::vector<std::array<double, 2>> outer;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * (i + 0.9 * in.unit()) / n;
    double r = 0.3 + 0.7 * in.unit();
    if ((spikes >> (i % 8)) & 1 && in.u8() < 64) r *= 1 + 2 * in.unit();
    outer.push_back({r * std::cos(a), r * std::sin(a)});
  }
  region.begin_ring(false);
  for (int i = 0; i < n; ++i) {
    put(outer[i][0], outer[i][1], 1 + i % 3);
    if ((runs >> (i % 8)) & 1) {
      const auto& q = outer[(i + 1) % n];
      const int k = 1 + in.u8() % 6;
      for (int j = 1; j <= k; ++j) {
        const double t = static_cast<double>(j) / (k + 1);
        put(outer[i][0] + t * (q[0] - outer[i][0]), outer[i][1] + t * (q[1] - outer[i][1]));
      }
    }
  }
  region.end_ring();

  // Islands, inside the disk of radius 0.3 the outer ring surely contains (but for the
  // ones placed against the outer ring).
  const int islands = in.u8() % 8;
  for (int k = 0; k < islands && !in.empty(); ++k) {
    const std::uint8_t kind = in.u8();
    const double cx = 0.25 * (2 * in.unit() - 1), cy = 0.25 * (2 * in.unit() - 1);
    const double s = 0.005 + 0.05 * in.unit();
    const double gap = s * std::pow(10.0, -1.0 - 11.0 * in.unit());  // 1e-1 .. 1e-12 of s
    auto square = [&](double x0, double y0, double w, double hgt) {
      region.begin_ring(true);
      put(x0, y0), put(x0, y0 + hgt), put(x0 + w, y0 + hgt), put(x0 + w, y0);  // clockwise
      region.end_ring();
    };
    switch (kind % 4) {
      case 0:  // a plain square island
        square(cx, cy, s, s);
        break;
      case 1:  // a sliver: aspect 1e-2 .. 1e-9
        square(cx, cy, s, s * std::pow(10.0, -2.0 - 7.0 * in.unit()));
        break;
      case 2:  // two squares a tiny gap apart
        square(cx, cy, s, s);
        square(cx + s + gap, cy + 0.3 * s, s, s);
        break;
      default: {  // a triangle pointing at an outer edge from a tiny gap inside it
        const int i = in.u8() % n;
        const auto &p = outer[i], &q = outer[(i + 1) % n];
        const double mx = 0.5 * (p[0] + q[0]), my = 0.5 * (p[1] + q[1]);
        const double len = std::hypot(q[0] - p[0], q[1] - p[1]);
        if (len == 0) break;
        // Inward normal of a counter-clockwise ring: the edge direction turned left.
        const double nx = -(q[1] - p[1]) / len, ny = (q[0] - p[0]) / len;
        const double tx = -ny, ty = nx;
        const double b = std::min(s, 0.2 * len);
        region.begin_ring(true);
        put(mx + gap * nx, my + gap * ny);
        put(mx + (gap + 2 * b) * nx - b * tx, my + (gap + 2 * b) * ny - b * ty);
        put(mx + (gap + 2 * b) * nx + b * tx, my + (gap + 2 * b) * ny + b * ty);
        region.end_ring();
      }
    }
  }
  return out;
}

/// The size fuzz_geometry meshes a validated case at: from sqrt(area / max_quads) (about
/// max_quads quads) up to 16 times it (~max_quads / 256), by h_factor. 0 when the area is
/// not a positive finite number.
inline double geometry_size(const GeometryCase& c, double max_quads) {
  const double area = region_area(c.region);
  if (!(area > 0) || !std::isfinite(area)) return 0;
  const double h = std::sqrt(area / max_quads) * std::exp2(4 * c.h_factor);
  return h > 0 && std::isfinite(h) ? h : 0;
}

}  // namespace paraquad::fuzz
