// Step 3b's parity test: the band between the region's rings and the lattice core's loops
// needs an even number of triangles in each of its connected components (two per quad).
// Counted on the band's triangulation (odd_components), or foreseen before it from the
// rings' nesting alone (odd_band_components): a component is a face of the nesting of all
// rings, and by Euler's formula a triangulation of a face with V_b boundary vertices, V_i
// inside and H holes has 2 V_i + V_b − 2 + 2 H triangles, as many as V_b modulo 2. Loops
// run along lattice cells and have even length, so a face is odd exactly when the region
// rings that bound it have an odd number of vertices in all.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <cmath>
#include <limits>

#include "quadmesh/mesher_detail.hpp"
#include "region/region.hpp"

namespace paraquad::detail {

std::vector<std::vector<std::int64_t>> odd_components(const Triangulation& t, std::int64_t first,
                                                      std::int64_t count) {
  const auto n = static_cast<std::int64_t>(t.tri.size());
  std::vector<std::uint8_t> seen(n, 0);
  std::vector<std::int64_t> stack, members;
  std::vector<std::vector<std::int64_t>> out;
  for (std::int64_t f = 0; f < n; ++f) {
    if (seen[f]) continue;
    members.clear();
    seen[f] = 1;
    stack.push_back(f);
    while (!stack.empty()) {
      const auto g = stack.back();
      stack.pop_back();
      members.push_back(g);
      for (auto o : t.nbr[g])
        if (o >= 0 && !seen[o]) seen[o] = 1, stack.push_back(o);
    }
    if (members.size() % 2 == 0) continue;
    std::vector<std::int64_t> loop_points;
    for (auto g : members)
      for (auto v : t.tri[g])
        if (v >= first && v < first + count) loop_points.push_back(v);
    std::sort(loop_points.begin(), loop_points.end());
    loop_points.erase(std::unique(loop_points.begin(), loop_points.end()), loop_points.end());
    out.push_back(std::move(loop_points));
  }
  return out;
}

std::vector<std::vector<std::int64_t>> odd_band_components(
    const Region& prepared, const std::vector<std::vector<std::int64_t>>& loops,
    const std::vector<Point>& interior) {
  namespace bg = boost::geometry;
  namespace bgi = boost::geometry::index;
  using BPoint = bg::model::point<double, 2, bg::cs::cartesian>;
  using BBox = bg::model::box<BPoint>;
  using Value = std::pair<BBox, std::int64_t>;  // (segment box, segment id)
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  const auto n_regions = prepared.n_rings();
  const auto n_rings = n_regions + static_cast<std::int64_t>(loops.size());
  // Every ring's segments: the region's first (their point ids), then the loops'.
  std::vector<Point> from, to;
  std::vector<std::int64_t> ring_of;
  std::vector<std::int64_t> first_id(n_rings);  // its smallest vertex id in the triangulation
  std::vector<double> area(n_rings, 0.0);
  const auto n_b = prepared.n_points();
  std::int64_t loop_id = n_b;
  for (std::int64_t r = 0; r < n_rings; ++r) {
    const bool is_loop = r >= n_regions;
    const auto size = is_loop ? static_cast<std::int64_t>(loops[r - n_regions].size())
                              : prepared.ring_start[r + 1] - prepared.ring_start[r];
    auto at = [&](std::int64_t k) {
      return is_loop ? interior[loops[r - n_regions][k]]
                     : prepared.points[prepared.ring_start[r] + k];
    };
    first_id[r] = is_loop ? loop_id : prepared.ring_start[r];
    if (is_loop) loop_id += size;
    double twice = 0;
    for (std::int64_t k = 0; k < size; ++k) {
      const Point a = at(k), b = at(k + 1 == size ? 0 : k + 1);
      from.push_back(a);
      to.push_back(b);
      ring_of.push_back(r);
      twice += cross(a, b);
    }
    area[r] = 0.5 * twice;
  }
  std::vector<Value> values;
  values.reserve(from.size());
  double xmax = -std::numeric_limits<double>::infinity();
  for (std::size_t s = 0; s < from.size(); ++s) {
    const Point a = from[s], b = to[s];
    xmax = std::max({xmax, a.x, b.x});
    values.emplace_back(BBox(BPoint(std::min(a.x, b.x), std::min(a.y, b.y)),
                             BPoint(std::max(a.x, b.x), std::max(a.y, b.y))),
                        static_cast<std::int64_t>(s));
  }
  const bgi::rtree<Value, bgi::rstar<16>> tree(values.begin(), values.end());
  // Each ring's parent: the smallest ring around its first vertex (a ray to the right
  // crosses it an odd number of times; rings neither cross nor touch).
  std::vector<std::int64_t> parent(n_rings, -1), crossings(n_rings, 0), touched;
  std::vector<Value> hits;
  for (std::int64_t r = 0; r < n_rings; ++r) {
    const Point p =
        r < n_regions ? prepared.points[prepared.ring_start[r]] : interior[loops[r - n_regions][0]];
    hits.clear();
    tree.query(bgi::intersects(BBox(BPoint(p.x, p.y), BPoint(xmax, p.y))),
               std::back_inserter(hits));
    touched.clear();
    for (const auto& [box, s] : hits) {
      const auto o = ring_of[s];
      if (o == r) continue;
      const Point a = from[s], b = to[s];
      const bool up = a.y <= p.y && p.y < b.y, down = b.y <= p.y && p.y < a.y;
      if (!up && !down) continue;
      const auto turn =
          CGAL::orientation(K::Point_2(a.x, a.y), K::Point_2(b.x, b.y), K::Point_2(p.x, p.y));
      if ((up && turn == CGAL::LEFT_TURN) || (down && turn == CGAL::RIGHT_TURN))
        if (crossings[o]++ == 0) touched.push_back(o);
    }
    double smallest = std::numeric_limits<double>::infinity();
    for (const auto o : touched) {
      if (crossings[o] % 2 == 1 && std::abs(area[o]) < smallest)
        smallest = std::abs(area[o]), parent[r] = o;
      crossings[o] = 0;
    }
  }
  // The faces of the band: one per ring with band inside it (an outer ring of the region;
  // a loop around a hole of the core, which runs clockwise with the core on its left), with
  // that ring's children; islands and the core's outer loops have land or core inside.
  auto band_inside = [&](std::int64_t r) {
    return r < n_regions ? prepared.ring_is_hole[r] == 0 : area[r] < 0;
  };
  std::vector<std::int64_t> face(n_rings, -1);
  for (std::int64_t r = 0; r < n_rings; ++r) face[r] = band_inside(r) ? r : parent[r];
  std::vector<std::int64_t> odd_vertices(n_rings, 0), smallest_id(n_rings, INT64_MAX);
  for (std::int64_t r = 0; r < n_rings; ++r) {
    if (face[r] < 0) continue;
    if (r < n_regions) odd_vertices[face[r]] += prepared.ring_start[r + 1] - prepared.ring_start[r];
    smallest_id[face[r]] = std::min(smallest_id[face[r]], first_id[r]);
  }
  std::vector<std::int64_t> odd_faces;
  for (std::int64_t r = 0; r < n_rings; ++r)
    if (face[r] == r && odd_vertices[r] % 2 == 1) odd_faces.push_back(r);
  std::sort(odd_faces.begin(), odd_faces.end(),
            [&](std::int64_t a, std::int64_t b) { return smallest_id[a] < smallest_id[b]; });
  std::vector<std::vector<std::int64_t>> out;
  for (const auto f : odd_faces) {
    std::vector<std::int64_t> ids;
    for (std::int64_t r = n_regions; r < n_rings; ++r)  // loops in order: ids ascending
      if (face[r] == f)
        for (std::size_t k = 0; k < loops[r - n_regions].size(); ++k)
          ids.push_back(first_id[r] + static_cast<std::int64_t>(k));
    out.push_back(std::move(ids));
  }
  return out;
}

}  // namespace paraquad::detail
