// Regression tests of the findings of fuzz/fuzz_geometry (fuzz/RESULTS.md), each named
// after its finding: the input is the finding's bytes (fuzz/findings/geometry/), decoded by
// the harness's own decoder into a region; the sequential mesher must give a valid mesh with
// every boundary vertex on the input boundary, or validation or the mesher refuse it with an
// InputError, as the harness requires.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "geometry_bytes.hpp"
#include "quadmesh/fidelity.hpp"
#include "quadmesh/mesher.hpp"
#include "quadmesh/quality.hpp"
#include "region/validate.hpp"

namespace paraquad {
namespace {

/// Meshes finding `name` as fuzz_geometry does (its default bound, 2 000 quads by area and
/// 8 000 with the narrow places): the mesh must be valid, or the region refused with an
/// InputError (validation's or the mesher's), whose message is returned ("" when meshed).
std::string mesh_finding(const std::string& name, const std::string& folder = "findings") {
  const std::string path =
      std::string(PARAQUAD_TESTS_ROOT) + "/../fuzz/" + folder + "/geometry/" + name;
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
    options.max_quads = 4 * 2000;  // the harness's refusal, as `paraquad mesh --max-quads`
    MeshStats stats;
    const PreparedRegion prepared = prepare_boundary(c.region, options, stats);
    const QuadMesh mesh = mesh_prepared_region(prepared, options, ctx, stats);
    const MeshQuality q = assess_quality(mesh, &prepared.region);
    EXPECT_TRUE(q.valid) << (q.problems.empty() ? "" : q.problems.front());
    Sizing sizing;
    sizing.h = h;
    const Fidelity f = measure_fidelity(c.region, mesh_boundary_region(mesh), sizing);
    EXPECT_EQ(f.boundary_vertices_off_input, 0) << "up to " << f.max_vertex_distance;
  } catch (const InputError& e) {
    return e.what();  // a clean refusal is allowed by the property
  } catch (const InternalError& e) {
    ADD_FAILURE() << "InternalError on a valid region: " << e.what();
  }
  return "";
}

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

// Past libFuzzer's 10 s bound under the sanitizers at ~10 quads (area / h²): islands a tiny
// gap from each other or from the outer ring (13141ddb took 21 s in a release build; ded1addec,
// the seed random_6, over 5 minutes under the sanitizers). Each gap is below 2^-36 of its
// coordinates (four at an offset of 2^24, ded1addec 8.2e-14 at 0.38), so validation now
// refuses them at once (src/region/validate.cpp) instead of the mesher refining towards them.
TEST(FuzzGeometryFindings, SlowSmallRegion13141ddb) {
  expect_refused_for_precision("timeout-13141ddbcb49b868f724f61af20fe28e827adf0c");
}
TEST(FuzzGeometryFindings, SlowSmallRegion787300da) {
  expect_refused_for_precision("timeout-787300da8114862690827800d3017fe55ad07251");
}
TEST(FuzzGeometryFindings, SlowSmallRegionAe74c153) {
  expect_refused_for_precision("timeout-ae74c153ca9c7cfc5a997ee074434ba9a33822dc");
}
TEST(FuzzGeometryFindings, SlowSmallRegionDed1addec) {
  expect_refused_for_precision("timeout-ded1addecea3dc53b4a2302f1e90e144c9f270b2");
}
TEST(FuzzGeometryFindings, SlowSmallRegionE41a7be1) {
  expect_refused_for_precision("timeout-e41a7be1eb59064037d38552e2452e11f652338c");
}

// Past the 10 s bound in session 20's run (nine inputs, four kept): islands or a sliver a
// hair's breadth apart (1.9e-11 to 8.3e-7) at h = 0.01 to 0.09, or at h = 3e5 one 2.5e-5
// wide, which need 7.7e4 to 2.6e9 quads across the gap. `paraquad mesh` refuses them at
// once (--max-quads, naming the narrowest place); the harness called the mesher without
// that bound, and the mesher refined towards the gap for minutes (127cb78b: over 5 minutes
// in a release build). The harness now sets MeshOptions::max_quads as the CLI does.
void expect_refused_for_narrow_places(const std::string& name, const std::string& width) {
  const std::string why = mesh_finding(name);
  EXPECT_NE(why.find("quads needed at this size, more than --max-quads 8e+03"), std::string::npos)
      << why;
  EXPECT_NE(why.find("the narrowest place is at"), std::string::npos) << why;
  EXPECT_NE(why.find(width + " wide"), std::string::npos) << why;
}
TEST(FuzzGeometryFindings, NarrowPlaces127cb78b) {
  expect_refused_for_narrow_places("narrow_places-127cb78b", "1.91e-11");
}
TEST(FuzzGeometryFindings, NarrowPlaces3b6cdee1) {
  expect_refused_for_narrow_places("narrow_places-3b6cdee1", "8.3e-07");
}
TEST(FuzzGeometryFindings, NarrowPlaces789629e0) {
  expect_refused_for_narrow_places("narrow_places-789629e0", "2.52e-05");
}
TEST(FuzzGeometryFindings, NarrowPlaces85a7d2aa) {
  expect_refused_for_narrow_places("narrow_places-85a7d2aa", "1.34e-07");
}

// The harness's seeds (fuzz/corpus/geometry, written by fuzz/make_seeds.py), each meshed or
// refused as the harness requires: random_6 ran over 5 minutes under the sanitizers in CI's
// short run (it is ded1addec's region, refused since); the others mesh (5 of 8).
TEST(FuzzGeometryFindings, EverySeedMeshesOrIsRefused) {
  int meshed = 0;
  for (int i = 0; i < 8; ++i) {
    const std::string why = mesh_finding("random_" + std::to_string(i), "corpus");
    if (why.empty()) ++meshed;
    if (i == 6) {
      EXPECT_NE(why.find("below the precision meshing needs"), std::string::npos) << why;
    }
  }
  EXPECT_EQ(meshed, 5);
}

}  // namespace
}  // namespace paraquad
