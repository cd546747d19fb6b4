// paraquad — decoding fuzzer bytes into a Region with no promise of validity, for the
// validation harness (fuzz_validate) and the regression tests of its findings.
#pragma once

#include <cmath>
#include <cstdint>

#include "fuzz_support.hpp"
#include "region/region.hpp"

namespace paraquad::fuzz {

/// Byte 0: bit 0 = roles from nesting (.poly-like), bits 1..7 = scale exponent; bytes 1..2
/// an offset exponent and sign. Then rings while bytes last (at most 12): a header byte
/// (bit 0 hole, bits 1..4 point count 0..15, bits 5..6 coordinate mode), then the points.
/// Modes 0..2: signed 8-bit grid coordinates (small grids make the collinear, touching
/// and repeated points validation must catch), mode 3: raw doubles (NaN, Inf, denormals).
inline Region region_from_bytes(Bytes& in) {
  Region region;
  region.source = "fuzz";
  const std::uint8_t head = in.u8();
  region.ring_roles_from_nesting = head & 1;
  const double scale = std::ldexp(1.0, static_cast<int>(head >> 1) - 64);
  const std::uint8_t off = in.u8();
  const double offset =
      (off & 1 ? -1.0 : 1.0) * std::ldexp(static_cast<double>(off >> 1), in.u8() % 64);
  for (int r = 0; r < 12 && !in.empty(); ++r) {
    const std::uint8_t h = in.u8();
    const int n = (h >> 1) & 15;
    const int mode = (h >> 5) & 3;
    region.begin_ring(h & 1, {-1, 0, r});
    for (int i = 0; i < n; ++i) {
      Point p;
      if (mode == 3) {
        p = {in.raw_double(), in.raw_double()};
      } else {
        const auto x = static_cast<std::int8_t>(in.u8()), y = static_cast<std::int8_t>(in.u8());
        p = {offset + scale * x, offset + scale * y};
      }
      region.add_point(p, 1 + (i & 1), i);
    }
    region.end_ring();
  }
  return region;
}

}  // namespace paraquad::fuzz
