// water_region (--domain): the water inside a domain, minus land polygons, exactly.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "region/water_region.hpp"

namespace paraquad {
namespace {

using ::testing::HasSubstr;

/// One ring per polygon (outer rings counter-clockwise as given), named "land".
Region land_of(const std::vector<std::vector<Point>>& rings) {
  Region r;
  r.source = "land";
  r.crs = "EPSG:6372";
  for (const auto& ring : rings) {
    r.begin_ring(false);
    for (const auto p : ring) r.add_point(p);
    r.end_ring();
  }
  return r;
}

std::int64_t tagged(const Region& r, std::int32_t tag) {
  std::int64_t n = 0;
  for (const auto t : r.segment_tag) n += t == tag;
  return n;
}

// An island inside the box: the water is the box with a hole; the box's 4 sides open, the
// island's 4 sides land.
TEST(WaterRegion, IslandInsideTheBoxBecomesAHole) {
  const Region land = land_of({{{2, 2}, {4, 2}, {4, 4}, {2, 4}}});
  const WaterRegion w = water_region(land, box_region(Box{0, 0, 10, 10}, land.crs));
  EXPECT_EQ(w.pieces, 1);
  EXPECT_EQ(w.pieces_dropped, 0);
  EXPECT_DOUBLE_EQ(w.area_kept, 96.0);
  ASSERT_EQ(w.region.n_rings(), 2);
  EXPECT_EQ(w.region.ring_is_hole, (std::vector<std::uint8_t>{0, 1}));
  EXPECT_EQ(w.region.ring_size(0), 4);
  EXPECT_EQ(w.region.ring_size(1), 4);
  EXPECT_EQ(w.open_segments, 4);
  EXPECT_EQ(tagged(w.region, kDomainEdgeTag), 4);
  EXPECT_EQ(tagged(w.region, 1), 4);
  EXPECT_EQ(w.region.crs, "EPSG:6372");
  EXPECT_LT(ring_signed_area(w.region, 1), 0.0);  // the hole clockwise
}

// A strip of land across the box, x in [3, 5]: two pieces of water, 30 and 50; the larger
// kept unless a seed point picks the other; the coast that crosses the box's side cuts it.
TEST(WaterRegion, StripAcrossTheBoxKeepsTheLargestOrTheSeedsPiece) {
  const Region land = land_of({{{3, -1}, {5, -1}, {5, 11}, {3, 11}}});
  const Region domain = box_region(Box{0, 0, 10, 10}, land.crs);
  const WaterRegion w = water_region(land, domain);
  EXPECT_EQ(w.pieces, 2);
  EXPECT_EQ(w.pieces_dropped, 1);
  EXPECT_DOUBLE_EQ(w.area_kept, 50.0);
  EXPECT_DOUBLE_EQ(w.area_dropped, 30.0);
  ASSERT_EQ(w.region.n_rings(), 1);
  EXPECT_EQ(w.region.ring_size(0), 4);
  EXPECT_EQ(tagged(w.region, kDomainEdgeTag), 3);  // bottom, right, top
  EXPECT_EQ(tagged(w.region, 1), 1);               // the strip's side x = 5
  ASSERT_EQ(w.notes.size(), 1u);
  EXPECT_THAT(w.notes[0], HasSubstr("1 water pieces not connected to the largest one dropped"));
  const WaterRegion left = water_region(land, domain, Point{1, 1});
  EXPECT_DOUBLE_EQ(left.area_kept, 30.0);
  EXPECT_THAT([&] { water_region(land, domain, Point{4, 5}); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("--seed-point 4,5: not in the water")));
}

// Land covering the domain: no water, said; a self-crossing land ring named.
TEST(WaterRegion, NoWaterOrABadRingIsAnInputError) {
  const Region all = land_of({{{-1, -1}, {11, -1}, {11, 11}, {-1, 11}}});
  EXPECT_THAT([&] { water_region(all, box_region(Box{0, 0, 10, 10}, "")); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("no water inside the domain")));
  const Region bow = land_of({{{2, 2}, {4, 4}, {4, 2}, {2, 4}}});
  EXPECT_THAT([&] { water_region(bow, box_region(Box{0, 0, 10, 10}, "")); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("land: ring 0 is not a simple polygon")));
}

}  // namespace
}  // namespace paraquad
