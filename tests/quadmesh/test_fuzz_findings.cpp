// Regression tests of the findings of fuzz/fuzz_geometry (fuzz/RESULTS.md), each named
// after its finding: the input is the finding's bytes (fuzz/findings/geometry/), decoded by
// the harness's own decoder into a region that validation accepts; the sequential mesher
// must give a valid mesh (or refuse with an InputError), as the harness requires. They are
// DISABLED_ until the mesher is fixed (issue 21, item 5): run them with
// --gtest_also_run_disabled_tests.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "geometry_bytes.hpp"
#include "quadmesh/mesher.hpp"
#include "quadmesh/quality.hpp"
#include "region/validate.hpp"

namespace paraquad {
namespace {

/// Meshes finding `name` as fuzz_geometry does (its default bound, 2 000 quads).
void expect_meshed(const std::string& name) {
  const std::string path = std::string(PARAQUAD_TESTS_ROOT) + "/../fuzz/findings/geometry/" + name;
  std::ifstream in(path, std::ios::binary);
  ASSERT_TRUE(in) << path;
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), {});
  fuzz::Bytes source(bytes.data(), bytes.size());
  fuzz::GeometryCase c = fuzz::geometry_from_bytes(source);
  const Context ctx;
  ASSERT_NO_THROW(validate_region(c.region, ctx)) << "the finding is a valid region";
  const double h = fuzz::geometry_size(c, 2000);
  ASSERT_GT(h, 0);
  try {
    MeshOptions options;
    options.size = h;
    MeshStats stats;
    const PreparedRegion prepared = prepare_boundary(c.region, options, stats);
    const QuadMesh mesh = mesh_prepared_region(prepared, options, ctx, stats);
    const MeshQuality q = assess_quality(mesh, &prepared.region);
    EXPECT_TRUE(q.valid) << (q.problems.empty() ? "" : q.problems.front());
  } catch (const InputError&) {
    // A clean refusal is allowed by the property.
  } catch (const InternalError& e) {
    ADD_FAILURE() << "InternalError on a valid region: " << e.what();
  }
}

// "triangulation: boundary segment N was split": the constrained triangulation splits a
// prepared boundary segment (islands a tiny gap from the outer ring or from each other).
TEST(FuzzGeometryFindings, DISABLED_BoundarySegmentSplitBf6781e5) {
  expect_meshed("segment_split-bf6781e5");
}
TEST(FuzzGeometryFindings, DISABLED_BoundarySegmentSplitD7713749) {
  expect_meshed("segment_split-d7713749");
}

// "triangulation: point N (16777215.39, 8388606.31) coincides with another": a region of
// size ~2 offset by 2^24, where interior points round onto each other.
TEST(FuzzGeometryFindings, DISABLED_FarOffsetPointsCoincideC8a99772) {
  expect_meshed("far_offset_coincide-c8a99772");
}
TEST(FuzzGeometryFindings, DISABLED_FarOffsetPointsCoincideFa0a602c) {
  expect_meshed("far_offset_coincide-fa0a602c");
}
TEST(FuzzGeometryFindings, DISABLED_FarOffsetPointsCoincideFcc77c75) {
  expect_meshed("far_offset_coincide-fcc77c75");
}

// Past libFuzzer's 10 s bound under the sanitizers at ~10 quads (area / h²): regions with
// islands a tiny gap apart. 21 s in a release build (gcc -O3) for this one.
TEST(FuzzGeometryFindings, DISABLED_SlowSmallRegion13141ddb) {
  expect_meshed("timeout-13141ddbcb49b868f724f61af20fe28e827adf0c");
}

}  // namespace
}  // namespace paraquad
