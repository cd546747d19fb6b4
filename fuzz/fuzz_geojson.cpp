// libFuzzer harness: the GeoJSON path as the command line takes it: read_ogr on a
// .geojson file (which dlopens the OGR module, libparaquad_ogr.so, built with the same
// instrumentation), then validation. GDAL itself is Debian's, not instrumented: the
// coverage figures are those of paraquad's side (the module and read_ogr), and a GDAL
// crash would still be caught by the sanitizers' signal handler. Property: a region, or
// InputError (fuzz_support.hpp).
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "fuzz_support.hpp"
#include "io/region_io.hpp"
#include "region/validate.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // GDAL's own error lines for every malformed input would drown libFuzzer's output.
  setenv("CPL_LOG", "/dev/null", 0);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace paraquad;
  const auto& path = fuzz::input_file(data, size, ".geojson");
  fuzz::expect_clean("fuzz_geojson", [&] {
    const Context ctx;
    Region region = read_ogr(path, {}, ctx);
    validate_region(region, ctx);
  });
  return 0;
}
