// libFuzzer harness: the Triangle .poly reader (read_poly), then validation as the command
// line runs it. Property: a region, or InputError (fuzz_support.hpp).
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "io/region_io.hpp"
#include "region/validate.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace paraquad;
  const auto& path = fuzz::input_file(data, size, ".poly");
  fuzz::expect_clean("fuzz_poly", [&] {
    const Context ctx;
    Region region = read_poly(path, ctx);
    validate_region(region, ctx);
  });
  return 0;
}
