// libFuzzer harness: bytes → a coast-like region (geometry_bytes.hpp) → validation → the
// sequential mesher (prepare_boundary, mesh_prepared_region, as `paraquad mesh --method
// none` runs them) → assess_quality against the prepared region, and measure_fidelity
// against the region as given. Property: InputError, or a mesh the validity check accepts
// whose every boundary vertex lies on the input boundary (SPEC §2's tolerance). An
// InternalError on a validated region, an invalid mesh, a boundary vertex off the input, a
// crash, a sanitizer report or a run past libFuzzer's -timeout is a finding.
// Work bound: h is never below sqrt(area / max_quads()), so that a mesh has at most about
// max_quads() quads (area / h²) where the boundary does not ask for finer ones; and, as
// `paraquad mesh --max-quads` does, prepare_boundary refuses (InputError, naming the
// narrowest place) a region whose estimate with its narrow places exceeds 4 max_quads():
// two islands 1.9e-11 apart at h = 0.07 need 2.6e9 quads, which the mesher was left to
// refine towards for minutes (16 timeouts of session 20's first run, all refused by the CLI).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_support.hpp"
#include "geometry_bytes.hpp"
#include "quadmesh/fidelity.hpp"
#include "quadmesh/mesher.hpp"
#include "quadmesh/quality.hpp"
#include "region/validate.hpp"

namespace {

/// The work bound: $PARAQUAD_FUZZ_MAX_QUADS, default 2 000. Under the sanitizers a mesh
/// of 20 000 quads takes seconds (the first run at that bound made ~1 execution a second
/// and timed out at 10 s); 2 000 keeps every step of the mesher in play, faster.
double max_quads() {
  static const double bound = [] {
    const char* env = std::getenv("PARAQUAD_FUZZ_MAX_QUADS");
    return env && *env ? std::atof(env) : 2000.0;
  }();
  return bound;
}

/// $PARAQUAD_FUZZ_VERBOSE set: one line per input on stderr (when reproducing a finding).
bool verbose() {
  static const bool v = std::getenv("PARAQUAD_FUZZ_VERBOSE") != nullptr;
  return v;
}

}  // namespace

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
  const double h = fuzz::geometry_size(c, max_quads());
  if (h == 0) return 0;
  if (verbose())
    std::fprintf(stderr, "fuzz_geometry: %lld rings, %lld points, area %g, h %g (~%g quads)\n",
                 static_cast<long long>(region.n_rings()),
                 static_cast<long long>(region.n_points()), region_area(region), h,
                 region_area(region) / (h * h));
  fuzz::expect_clean("fuzz_geometry (meshing)", [&] {
    MeshOptions options;
    options.size = h;
    options.max_quads = 4 * max_quads();
    MeshStats stats;
    const PreparedRegion prepared = prepare_boundary(region, options, stats);
    const QuadMesh mesh = mesh_prepared_region(prepared, options, ctx, stats);
    const MeshQuality q = assess_quality(mesh, &prepared.region);
    if (!q.valid) {
      std::string why;
      for (const auto& p : q.problems) why += "\n  " + p;
      fuzz::finding("fuzz_geometry", "invalid mesh (h = " + std::to_string(h) + "):" + why);
    }
    // Against the region as given, not the prepared one (the brief: never a silent change).
    Sizing sizing;
    sizing.h = h;
    FidelityOptions fo;
    fo.threads = 1;
    const Fidelity f = measure_fidelity(region, mesh_boundary_region(mesh), sizing, fo);
    if (f.boundary_vertices_off_input > 0)
      fuzz::finding("fuzz_geometry",
                    "mesh boundary vertices off the input boundary (h = " + std::to_string(h) +
                        "): " + std::to_string(f.boundary_vertices_off_input) + " of " +
                        std::to_string(f.boundary_vertices) + ", up to " +
                        std::to_string(f.max_vertex_distance) + " (tolerance " +
                        std::to_string(f.tolerance) + ")");
  });
  return 0;
}
