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

namespace paraquad {

Point point_inside_hole(const Region& region, std::int64_t h) {
  // O'Rourke's interior point: at a convex vertex v with neighbours a, b, the midpoint of
  // v and the vertex inside triangle (a, v, b) nearest to v across ab — or the triangle's
  // centroid when none is inside. Vertices of the rings nested in h count too.
  const auto b0 = region.ring_start[h], e0 = region.ring_start[h + 1];
  auto lowest = b0;
  for (auto i = b0; i < e0; ++i) {
    const Point p = region.points[i], q = region.points[lowest];
    if (p.y < q.y || (p.y == q.y && p.x < q.x)) lowest = i;
  }
  const Point v = region.points[lowest];
  const Point a = region.points[lowest == b0 ? e0 - 1 : lowest - 1];
  const Point b = region.points[lowest + 1 == e0 ? b0 : lowest + 1];
  const Point ab = b - a;
  const double side_v = cross(ab, v - a);
  auto inside_triangle = [&](Point p) {
    const double s1 = cross(v - a, p - a), s2 = cross(b - v, p - v), s3 = cross(a - b, p - b);
    return (s1 > 0 && s2 > 0 && s3 > 0) || (s1 < 0 && s2 < 0 && s3 < 0);
  };
  bool found = false;
  Point best{};
  double best_depth = 0;
  auto consider_ring = [&](std::int64_t r) {
    for (auto i = region.ring_start[r]; i < region.ring_start[r + 1]; ++i) {
      const Point p = region.points[i];
      if (p == a || p == b || p == v || !inside_triangle(p)) continue;
      const double depth = std::abs(side_v - cross(ab, p - a));  // distance to v across ab
      if (!found || depth < best_depth) found = true, best = p, best_depth = depth;
    }
  };
  consider_ring(h);
  for (std::int64_t r = 0; r < region.n_rings(); ++r)
    if (static_cast<std::size_t>(r) < region.ring_parent.size() && region.ring_parent[r] == h)
      consider_ring(r);
  if (found) return {0.5 * (v.x + best.x), 0.5 * (v.y + best.y)};
  return {(a.x + v.x + b.x) / 3.0, (a.y + v.y + b.y) / 3.0};
}

}  // namespace paraquad
