// The bundled Gulf of Mexico (data/gulf_of_mexico.poly.gz, GSHHG, see data/README.md),
// read and validated, for the tests that need a real coastline.
#pragma once

#include <string>

#include "io/region_io.hpp"
#include "region/validate.hpp"

namespace paraquad::test {

inline Region gulf_region() {
  Context ctx;
  Region region = read_region(std::string(PARAQUAD_DATA_DIR) + "/gulf_of_mexico.poly.gz", {}, ctx);
  validate_region(region, ctx);
  return region;
}

}  // namespace paraquad::test
