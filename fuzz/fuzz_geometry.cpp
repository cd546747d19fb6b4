// libFuzzer harness: bytes → a coast-like region (geometry_bytes.hpp) → validation → the
// sequential mesher (prepare_boundary, mesh_prepared_region, as `paraquad mesh --method
// none` runs them) → assess_quality against the prepared region. Property: InputError, or
// a mesh the validity check accepts. An InternalError on a validated region, an invalid
// mesh, a crash, a sanitizer report or a run past libFuzzer's -timeout is a finding.
// Work bound: h is never below sqrt(area / kMaxQuads), so a mesh has about kMaxQuads quads
// at most (area / h²) where the boundary does not ask for finer ones.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "geometry_bytes.hpp"
#include "quadmesh/mesher.hpp"
#include "quadmesh/quality.hpp"
#include "region/validate.hpp"

namespace {
constexpr double kMaxQuads = 20000;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace paraquad;
  fuzz::Bytes in(data, size);
  fuzz::GeometryCase c = fuzz::geometry_from_bytes(in);
  Region& region = c.region;
  const Context ctx;
  bool valid = false;
  fuzz::expect_clean("fuzz_geometry (validation)", [&] {
    validate_region(region, ctx);
    valid = true;
  });
  if (!valid) return 0;
  const double area = region_area(region);
  if (!(area > 0) || !std::isfinite(area)) return 0;
  // h from the bound up to 64 times it, i.e. 20 000 quads down to ~5: most inputs mesh
  // in milliseconds, some test the bound.
  const double h = std::sqrt(area / kMaxQuads) * std::exp2(6 * c.h_factor);
  if (!(h > 0) || !std::isfinite(h)) return 0;
  fuzz::expect_clean("fuzz_geometry (meshing)", [&] {
    MeshOptions options;
    options.size = h;
    MeshStats stats;
    const PreparedRegion prepared = prepare_boundary(region, options, stats);
    const QuadMesh mesh = mesh_prepared_region(prepared, options, ctx, stats);
    const MeshQuality q = assess_quality(mesh, &prepared.region);
    if (!q.valid) {
      std::string why;
      for (const auto& p : q.problems) why += "\n  " + p;
      fuzz::finding("fuzz_geometry", "invalid mesh (h = " + std::to_string(h) + "):" + why);
    }
  });
  return 0;
}
