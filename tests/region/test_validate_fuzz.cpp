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
    EXPECT_NE(std::string(e.what()).find("lost to rounding"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace paraquad
