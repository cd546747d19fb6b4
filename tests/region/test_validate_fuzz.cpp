// Regression tests of the findings of fuzz/fuzz_validate (fuzz/RESULTS.md), each named
// after its finding: validation must refuse these regions with an InputError, and not read
// out of bounds or accept a region whose area is not a number.
#include <gtest/gtest.h>

#include <initializer_list>
#include <string>

#include "core/error.hpp"
#include "region/validate.hpp"

namespace paraquad {
namespace {

std::string refusal(Region region) {
  try {
    validate_region(region, Context{});
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

/// Appends a ring of `points` (none: an empty ring) to `r`.
void add_ring(Region& r, bool hole, std::initializer_list<Point> points) {
  r.begin_ring(hole);
  for (Point p : points) r.add_point(p);
  r.end_ring();
}

/// A region named "fuzz" of one outer ring.
Region one_ring(std::initializer_list<Point> points) {
  Region r;
  r.source = "fuzz";
  add_ring(r, false, points);
  return r;
}

Region square() { return one_ring({{0, 0}, {1, 0}, {1, 1}, {0, 1}}); }

// fuzz_validate crash-059a4d56 (UBSan: reference binding to null pointer in vertex_label):
// a region whose only ring has no point.
TEST(ValidateFuzzFindings, EmptyOnlyRingIsRefusedWithoutNamingAVertex) {
  EXPECT_EQ(refusal(one_ring({})), "fuzz: ring 0: the ring has no points");
}

// fuzz_validate heap-buffer-overflow in vertex_label: an empty ring after a valid one
// (ring_start of the empty ring is one past the last point).
TEST(ValidateFuzzFindings, EmptyLastRingIsRefusedWithoutReadingPastThePoints) {
  Region r = square();
  add_ring(r, true, {});
  EXPECT_EQ(refusal(r), "fuzz: ring 1: the ring has no points");
}

// An empty ring before a valid one is named as the empty ring, not by the next ring's
// first vertex.
TEST(ValidateFuzzFindings, EmptyFirstRingIsNamedItself) {
  Region r = one_ring({});
  add_ring(r, false, {{0, 0}, {1, 0}, {1, 1}});
  EXPECT_EQ(refusal(r), "fuzz: ring 0: the ring has no points");
}

// fuzz_validate crash-079bf5a4 ("ring 0 wrongly oriented"): finite coordinates of 1.4e277
// whose shoelace products overflow were accepted with a NaN area, neither orientation.
TEST(ValidateFuzzFindings, HugeCoordinatesWhoseAreaOverflowsAreRefused) {
  const auto why = refusal(one_ring({{0, 0}, {1.4e277, 0}, {1.4e277, 1.4e277}}));
  EXPECT_NE(why.find("vertex 1 ("), std::string::npos) << why;
  EXPECT_NE(why.find("the coordinates are too large"), std::string::npos) << why;
}

TEST(ValidateFuzzFindings, LargeButSafeCoordinatesAreStillAccepted) {
  EXPECT_EQ(refusal(one_ring({{0, 0}, {1e100, 0}, {1e100, 1e100}})), "accepted");
}

// fuzz_validate crash-c6070840 ("ring 0 wrongly oriented"): a ring whose coordinates span
// 1e-319 to 4.6e80, whose rounded shoelace sums (in the two orders, before and after a
// reversal) disagree in sign. Either it is refused, or it leaves validation with the
// orientation that its rounded area (what every later stage reads) agrees with.
TEST(ValidateFuzzFindings, RingSpanningManyMagnitudesIsOrientedOrRefused) {
  Region r = one_ring({{0x0.000004050500cp-1022, 0x1.f5p+267},
                       {0x0.000000050bfafp-1022, 0x1.f01ff5046p-388},
                       {0x1.0c0af3664af5p+262, 0x1.f30af505050afp+267},
                       {0x1.0505050bfaf3p+194, 0x1.05050505050afp-218},
                       {0x0.000000000505p-1022, 0},
                       {0, 0}});
  try {
    validate_region(r, Context{});
    EXPECT_GT(ring_signed_area(r, 0), 0);
  } catch (const InputError& e) {
    // Refused for its rounded area, or (since the precision checks) because its segments
    // come nearer each other than 2^-36 of its coordinates: never left clockwise.
    const std::string why = e.what();
    EXPECT_TRUE(why.find("lost to rounding") != std::string::npos ||
                why.find("below the precision meshing needs") != std::string::npos)
        << why;
  }
}

// fuzz_geometry boundary-segment-split-d7713749 and far-offset-coincide-fa0a602c: a segment
// of ~1e-6 at an offset of 2^24 (only ~270 doubles long) got a refinement point exactly on it
// and the triangulation split it (exit 3 on a region validation accepted). Segments shorter
// than 2^-36 of their coordinates are refused, naming the vertex; the same shape near the
// origin is accepted.
TEST(ValidateFuzzFindings, SegmentBelowTheCoordinatesPrecisionIsRefused) {
  const double o = 0x1p24;
  const std::string far = refusal(one_ring({{o, o}, {o + 1, o}, {o + 1, o + 1e-6}, {o + 1, o + 1},
                                            {o, o + 1}}));
  EXPECT_EQ(far.rfind("fuzz: ring 0: vertex 1 (", 0), 0u) << far;
  EXPECT_NE(far.find("below the precision meshing needs"), std::string::npos) << far;
  // Far from the origin for its size: moving it there is the advice.
  EXPECT_NE(far.find("move the region nearer the origin (it is 1 across), or remove the vertex"),
            std::string::npos)
      << far;
  EXPECT_EQ(refusal(one_ring({{0, 0}, {1, 0}, {1, 1e-6}, {1, 1}, {0, 1}})), "accepted");
  // Too short even at the origin (fuzz_geometry ded1addec's gap, 8e-14 at 0.38): moving the
  // region would not help, so the message does not say it would.
  const std::string near = refusal(one_ring({{0, 0}, {1, 0}, {1, 1e-12}, {1, 1}, {0, 1}}));
  EXPECT_NE(near.find("below the precision meshing needs (2^-36 of the coordinates); remove "
                      "the vertex"),
            std::string::npos)
      << near;
  // 2^-36 of 2^24 is 2^-12 = 2.4e-4: just above it is accepted.
  EXPECT_EQ(refusal(one_ring({{o, o}, {o + 1, o}, {o + 1, o + 3e-4}, {o + 1, o + 1}, {o, o + 1}})),
            "accepted");
}

// fuzz_geometry far-offset-coincide-c8a99772 and -fcc77c75: an island a few ulps from the
// outer ring at an offset of 2^24 (a pinch foot rounded onto the vertex itself, points
// coincided in the triangulation). Rings nearer each other than 2^-36 of their coordinates
// are refused, naming both; the same gap near the origin is accepted.
TEST(ValidateFuzzFindings, RingsNearerThanTheCoordinatesPrecisionAreRefused) {
  const double o = 0x1p24, gap = 1e-8;
  Region far = one_ring({{o, o}, {o + 4, o}, {o + 4, o + 4}, {o, o + 4}});
  add_ring(far, true, {{o + 1, o + gap}, {o + 1, o + 1}, {o + 2, o + 1}, {o + 2, o + gap}});
  const std::string why = refusal(far);
  EXPECT_NE(why.find("comes within"), std::string::npos) << why;
  EXPECT_NE(why.find("below the precision meshing needs"), std::string::npos) << why;
  EXPECT_NE(why.find("move the region nearer the origin (it is 4 across)"), std::string::npos)
      << why;
  Region near = one_ring({{0, 0}, {4, 0}, {4, 4}, {0, 4}});
  add_ring(near, true, {{1, gap}, {1, 1}, {2, 1}, {2, gap}});
  EXPECT_EQ(refusal(near), "accepted");
  // A gap too narrow even at the origin: widen it (to 2^-36 of the coordinates) or join.
  Region narrow = one_ring({{0, 0}, {4, 0}, {4, 4}, {0, 4}});
  add_ring(narrow, true, {{1, 1e-13}, {1, 1}, {2, 1}, {2, 1e-13}});
  const std::string narrow_why = refusal(narrow);
  EXPECT_NE(narrow_why.find("meshing needs (2^-36 of the coordinates); widen the gap to at "
                            "least 5.82e-11, or join the two"),
            std::string::npos)
      << narrow_why;
}

}  // namespace
}  // namespace paraquad
