// Regression tests of the findings of fuzz/fuzz_geometry (fuzz/RESULTS.md), each named
// after its finding: the input is the finding's bytes (fuzz/findings/geometry/), decoded by
// the harness's own decoder into a region; the sequential mesher must give a valid mesh, or
// validation or the mesher refuse it with an InputError, as the harness requires. The slow
// one is DISABLED_ until the mesher is fixed (issue 21, item 5): run it with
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

/// Meshes finding `name` as fuzz_geometry does (its default bound, 2 000 quads): the mesh
/// must be valid, or the region refused with an InputError (validation's or the mesher's),
/// whose message is returned ("" when meshed).
std::string mesh_finding(const std::string& name) {
  const std::string path = std::string(PARAQUAD_TESTS_ROOT) + "/../fuzz/findings/geometry/" + name;
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << path;
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), {});
  fuzz::Bytes source(bytes.data(), bytes.size());
  fuzz::GeometryCase c = fuzz::geometry_from_bytes(source);
  const Context ctx;
  try {
    validate_region(c.region, ctx);
    const double h = fuzz::geometry_size(c, 2000);
    EXPECT_GT(h, 0);
    MeshOptions options;
    options.size = h;
    MeshStats stats;
    const PreparedRegion prepared = prepare_boundary(c.region, options, stats);
    const QuadMesh mesh = mesh_prepared_region(prepared, options, ctx, stats);
    const MeshQuality q = assess_quality(mesh, &prepared.region);
    EXPECT_TRUE(q.valid) << (q.problems.empty() ? "" : q.problems.front());
  } catch (const InputError& e) {
    return e.what();  // a clean refusal is allowed by the property
  } catch (const InternalError& e) {
    ADD_FAILURE() << "InternalError on a valid region: " << e.what();
  }
  return "";
}

void expect_meshed(const std::string& name) { mesh_finding(name); }

/// The far-offset findings: regions of size ~2 at an offset of 2^24 whose segments or gaps
/// are a few hundred ulps (validation accepted them, the mesher failed with exit 3); now
/// refused by validation as below the coordinates' precision (src/region/validate.cpp).
void expect_refused_for_precision(const std::string& name) {
  const std::string why = mesh_finding(name);
  EXPECT_NE(why.find("below the precision meshing needs"), std::string::npos) << why;
}

// "triangulation: boundary segment N was split": the constrained triangulation split a
// prepared boundary segment ~1e-6 long at an offset of 2^24, a refinement point rounded onto
// it.
TEST(FuzzGeometryFindings, BoundarySegmentSplitBf6781e5) {
  expect_refused_for_precision("segment_split-bf6781e5");
}
TEST(FuzzGeometryFindings, BoundarySegmentSplitD7713749) {
  expect_refused_for_precision("segment_split-d7713749");
}

// "triangulation: point N (16777215.39, 8388606.31) coincides with another": a region of
// size ~2 offset by 2^24, boundary points a few ulps apart (a pinch foot rounded onto its
// vertex).
TEST(FuzzGeometryFindings, FarOffsetPointsCoincideC8a99772) {
  expect_refused_for_precision("far_offset_coincide-c8a99772");
}
TEST(FuzzGeometryFindings, FarOffsetPointsCoincideFa0a602c) {
  expect_refused_for_precision("far_offset_coincide-fa0a602c");
}
TEST(FuzzGeometryFindings, FarOffsetPointsCoincideFcc77c75) {
  expect_refused_for_precision("far_offset_coincide-fcc77c75");
}

// Past libFuzzer's 10 s bound under the sanitizers at ~10 quads (area / h²): regions with
// islands a tiny gap apart. 21 s in a release build (gcc -O3) for this one.
TEST(FuzzGeometryFindings, DISABLED_SlowSmallRegion13141ddb) {
  expect_meshed("timeout-13141ddbcb49b868f724f61af20fe28e827adf0c");
}

}  // namespace
}  // namespace paraquad
