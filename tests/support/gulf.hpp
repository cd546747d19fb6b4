// The bundled Gulf of Mexico (data/gulf_of_mexico.poly.gz, GSHHG, see data/README.md),
// read and validated, for the tests that need a real coastline.
#pragma once

#include <string>

#include "io/region_io.hpp"
#include "pipeline/mesh_partitioned.hpp"
#include "region/validate.hpp"

namespace paraquad::test {

inline Region gulf_region() {
  Context ctx;
  Region region = read_region(std::string(PARAQUAD_DATA_DIR) + "/gulf_of_mexico.poly.gz", {}, ctx);
  validate_region(region, ctx);
  return region;
}

/// Pipeline options for a run on it: the partition method, k parts, target size h.
inline PipelineOptions gulf_options(const std::string& method, int k, double h) {
  PipelineOptions o;
  o.partition.method = method;
  o.partition.k = k;
  o.mesh.size = h;
  return o;
}

}  // namespace paraquad::test
