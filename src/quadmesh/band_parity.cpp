// Step 3b's parity test: the band between the region's rings and the lattice core's loops
// needs an even number of triangles in each of its connected components (two per quad).
// Counted on the band's triangulation (odd_components), or foreseen before it from the
// rings' nesting alone (odd_band_components): a component is a face of the nesting of all
// rings, and by Euler's formula a triangulation of a face with V_b boundary vertices, V_i
// inside and H holes has 2 V_i + V_b − 2 + 2 H triangles, as many as V_b modulo 2. Loops
// run along lattice cells and have even length, so a face is odd exactly when the region
// rings that bound it have an odd number of vertices in all.
#include <algorithm>

#include "quadmesh/mesher_detail.hpp"
#include "region/region.hpp"
#include "region/validate.hpp"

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
  // Every ring, the region's first, then the loops (their points numbered from n_b, loop
  // by loop: the band triangulation's ids), and each ring's parent in their nesting.
  Region rings = prepared;
  for (const auto& loop : loops) {
    rings.begin_ring(true, RingSource{-1, 0, static_cast<std::int32_t>(rings.n_rings())});
    for (auto v : loop) rings.add_point(interior[v], 0);
    rings.end_ring();
  }
  const auto parent = ring_parents(rings);
  const auto n_regions = prepared.n_rings(), n_rings = rings.n_rings();
  // The faces of the band: one per ring with band inside it (an outer ring of the region;
  // a loop around a hole of the core, which runs clockwise with the core on its left), with
  // that ring's children; islands and the core's outer loops have land or core inside.
  auto band_inside = [&](std::int64_t r) {
    return r < n_regions ? prepared.ring_is_hole[r] == 0 : ring_signed_area(rings, r) < 0;
  };
  std::vector<std::int64_t> face(n_rings, -1);
  for (std::int64_t r = 0; r < n_rings; ++r) face[r] = band_inside(r) ? r : parent[r];
  // Per face: its region rings' vertex count and its smallest vertex id (a ring's first).
  std::vector<std::int64_t> odd_vertices(n_rings, 0), smallest_id(n_rings, INT64_MAX);
  for (std::int64_t r = 0; r < n_rings; ++r) {
    if (face[r] < 0) continue;
    if (r < n_regions) odd_vertices[face[r]] += rings.ring_size(r);
    smallest_id[face[r]] = std::min(smallest_id[face[r]], rings.ring_start[r]);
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
        for (auto i = rings.ring_start[r]; i < rings.ring_start[r + 1]; ++i) ids.push_back(i);
    out.push_back(std::move(ids));
  }
  return out;
}

}  // namespace paraquad::detail
