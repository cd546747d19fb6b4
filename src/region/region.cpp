#include "region/region.hpp"

#include <cassert>

namespace paraquad {

void Region::begin_ring(bool is_hole, RingSource src) {
  if (ring_start.empty()) ring_start.push_back(0);
  assert(ring_start.back() == n_points() && "end_ring() was not called");
  ring_is_hole.push_back(is_hole ? 1 : 0);
  ring_source.push_back(src);
}

void Region::add_point(Point p, std::int32_t tag, std::int64_t source_index) {
  points.push_back(p);
  segment_tag.push_back(tag);
  vertex_source.push_back(source_index >= 0
                              ? source_index
                              : n_points() - 1 - (ring_start.empty() ? 0 : ring_start.back()));
}

void Region::end_ring() { ring_start.push_back(n_points()); }

double ring_signed_area(const Region& region, std::int64_t r) {
  const auto b = region.ring_start[r], e = region.ring_start[r + 1];
  if (e - b < 3) return 0.0;
  const Point o = region.points[b];
  // Kahan-free but origin-shifted shoelace: projected coordinates (10^6 m) would
  // otherwise lose about eight digits.
  double twice = 0.0;
  for (auto i = b + 1; i + 1 < e; ++i)
    twice += cross(region.points[i] - o, region.points[i + 1] - o);
  return 0.5 * twice;
}

double region_area(const Region& region) {
  double a = 0.0;
  for (std::int64_t r = 0; r < region.n_rings(); ++r) a += ring_signed_area(region, r);
  return a;
}

double region_perimeter(const Region& region) {
  double len = 0.0;
  for (std::int64_t r = 0; r < region.n_rings(); ++r)
    for (auto i = region.ring_start[r]; i < region.ring_start[r + 1]; ++i)
      len += distance(region.points[i], region.points[region.next_in_ring(r, i)]);
  return len;
}

double mean_segment_length(const Region& region) {
  return region.n_points() ? region_perimeter(region) / static_cast<double>(region.n_points())
                           : 0.0;
}

Box region_bounds(const Region& region) {
  Box b;
  for (const auto& p : region.points) b.add(p);
  return b;
}

}  // namespace paraquad
