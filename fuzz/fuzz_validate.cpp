// libFuzzer harness: region validation (validate_region) on any region the bytes decode
// to (region_bytes.hpp). Property: InputError, or a region that meets what validation
// promises: every ring of 3 or more finite points, outer rings counter-clockwise and holes
// clockwise, ring_parent filled, and validating it again changes nothing.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "region/validate.hpp"
#include "region_bytes.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace paraquad;
  fuzz::Bytes in(data, size);
  Region region = fuzz::region_from_bytes(in);
  bool valid = false;
  fuzz::expect_clean("fuzz_validate", [&] {
    validate_region(region, Context{});
    valid = true;
  });
  if (!valid) return 0;
  if (region.n_rings() < 1) fuzz::finding("fuzz_validate", "a region with no ring accepted");
  if (static_cast<std::int64_t>(region.ring_parent.size()) != region.n_rings())
    fuzz::finding("fuzz_validate", "ring_parent not filled");
  for (std::int64_t r = 0; r < region.n_rings(); ++r) {
    if (region.ring_size(r) < 3)
      fuzz::finding("fuzz_validate", "ring " + std::to_string(r) + " of fewer than 3 points");
    const double a = ring_signed_area(region, r);
    if (!(region.ring_is_hole[r] ? a < 0 : a > 0))
      fuzz::finding("fuzz_validate", "ring " + std::to_string(r) + " wrongly oriented");
  }
  for (const auto& p : region.points)
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      fuzz::finding("fuzz_validate", "a non-finite point accepted");
  // Validation is a normalisation: a second pass must accept and change nothing.
  Region again = region;
  fuzz::expect_clean("fuzz_validate (second pass)", [&] {
    const auto s = validate_region(again, Context{});
    if (s.repeated_points_removed != 0 || s.rings_reversed != 0 || again.points != region.points)
      fuzz::finding("fuzz_validate", "a second validation changed the region");
  });
  return 0;
}
