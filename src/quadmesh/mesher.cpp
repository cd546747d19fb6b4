// The quad mesher: orchestration of its steps (see mesher.hpp).
#include "quadmesh/mesher.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cstdlib>

#include "core/error.hpp"
#include "core/resources.hpp"
#include "quadmesh/mesher_detail.hpp"
#include "quadmesh/quality.hpp"

namespace paraquad {

namespace {

/// The QuadMesh of the prepared boundary (vertices 0..n-1, its segments as boundary edges
/// with their tags) and the closed quads.
QuadMesh assemble(const Region& prepared, std::vector<Point> xy,
                  std::vector<std::array<std::int64_t, 4>> quads) {
  QuadMesh mesh;
  mesh.crs = prepared.crs;
  mesh.coords = std::move(xy);
  mesh.quads = std::move(quads);
  mesh.vertex_tag.assign(mesh.coords.size(), 0);
  mesh.quad_part.assign(mesh.quads.size(), 0);
  for (std::int64_t r = 0; r < prepared.n_rings(); ++r)
    for (auto i = prepared.ring_start[r]; i < prepared.ring_start[r + 1]; ++i) {
      mesh.boundary_edges.push_back({i, prepared.next_in_ring(r, i)});
      mesh.boundary_edge_tag.push_back(std::max(1, prepared.segment_tag[i]));
      mesh.boundary_edge_ring.push_back(static_cast<std::int32_t>(r));
      mesh.vertex_tag[i] = std::max(1, prepared.segment_tag[i]);
    }
  return mesh;
}

/// Centroids of the triangles with a corner within `radius` of one of `spots`: where to
/// refine after a failed check.
std::vector<Point> triangles_near(const detail::Triangulation& t, const std::vector<Point>& spots,
                                  const detail::SizeField& size) {
  const double radius = 2.0 * size.h();
  Box box;
  for (const auto& p : spots) box.add(p);
  detail::PointGrid grid(
      Box{box.xmin - radius, box.ymin - radius, box.xmax + radius, box.ymax + radius}, radius,
      static_cast<std::int64_t>(spots.size()));
  for (const auto& p : spots) grid.insert(p);
  std::vector<Point> out;
  for (const auto& v : t.tri) {
    bool near = false;
    for (auto i : v) near = near || grid.any_within(t.xy[i], radius);
    if (!near) continue;
    // Within twice the local size (graded zones refine locally, not by h).
    const Point c = (1.0 / 3.0) * (t.xy[v[0]] + t.xy[v[1]] + t.xy[v[2]]);
    const double r = size.uniform() ? radius : 2.0 * size(c);
    near = false;
    for (auto i : v) near = near || grid.any_within(t.xy[i], r);
    if (near) out.push_back(c);
  }
  return out;
}

}  // namespace

QuadMesh mesh_prepared_region(const Region& prepared, const MeshOptions& options,
                              const Context& ctx, MeshStats& stats) {
  const double h = stats.size > 0
                       ? stats.size
                       : (options.size > 0 ? options.size : mean_segment_length(prepared));
  stats.size = h;
  stats.n_boundary_segments = prepared.n_points();
  const detail::BoundaryIndex index(prepared);
  Stopwatch clock;
  ctx.progress("meshing: points", 0.0);
  const detail::SizeField size(prepared, h);
  // The smallest SJ accepted: 1e-3, or less where the boundary itself has a sharper corner
  // (a quad at a 0.05° tip cannot do better than sin 0.05°).
  double sj_floor = 1e-3;
  for (std::int64_t r = 0; r < prepared.n_rings(); ++r) {
    const auto b = prepared.ring_start[r], e = prepared.ring_start[r + 1];
    for (auto i = b; i < e; ++i) {
      const Point p = prepared.points[i];
      const Point u = prepared.points[prepared.next_in_ring(r, i)] - p;
      const Point w = prepared.points[i == b ? e - 1 : i - 1] - p;
      const double c = cross(u, w) / (norm(u) * norm(w));  // sin of the interior angle
      if (c > 0 && dot(u, w) > 0) sj_floor = std::min(sj_floor, 0.5 * c);
    }
  }
  sj_floor = std::max(sj_floor, 1e-12);
  auto interior = options.force_fallback ? std::vector<Point>{}
                                         : detail::place_interior_points(
                                               prepared, h, options.boundary_rows, index, size);
  if (!options.force_fallback) {
    const auto graded = detail::refine_points(prepared, interior, size, index);
    interior.insert(interior.end(), graded.begin(), graded.end());
  }
  stats.interior_points = static_cast<std::int64_t>(interior.size());
  stats.t_points = clock.seconds();
  // Triangulate, pair, close; where the closure or the final check fails, refine the
  // triangulation there (centroids of the cells at fault) and go again.
  std::vector<Point> points = interior;
  std::vector<std::array<std::int64_t, 4>> quads;
  detail::MixedMesh mixed;
  QuadMesh mesh;
  constexpr int kMaxRefinements = 8;
  for (int attempt = 0;; ++attempt) {
    clock = Stopwatch();
    ctx.progress("meshing: triangulation", 0.2);
    const auto triangulation = detail::triangulate(prepared, points);
    stats.triangles = static_cast<std::int64_t>(triangulation.tri.size());
    stats.t_triangulate += clock.seconds();
    clock = Stopwatch();
    ctx.progress("meshing: fronts", 0.5);
    // With force_fallback nothing is paired: every triangle goes through the closure.
    mixed = detail::merge_triangles(triangulation, options.force_fallback ? 2.0 : 0.3);
    stats.leftover_triangles = mixed.n_triangles();
    stats.t_pair += clock.seconds();
    clock = Stopwatch();
    std::vector<Point> trouble;
    std::int64_t closed = 0;
    const bool closed_all = detail::close_triangles(mixed, quads, closed, trouble);
    stats.t_close += clock.seconds();
    if (closed_all) {
      stats.fallback_fronts += closed;
      mesh = assemble(prepared, std::move(mixed.xy), std::move(quads));
      ctx.progress("meshing: smoothing", 0.8);
      clock = Stopwatch();
      stats.edge_rotations = rotate_edges(mesh, 6);
      stats.smoothing_moves = smooth_mesh(mesh, options.smoothing_iterations);
      stats.t_smooth += clock.seconds();
      // The guarantee: no quad with SJ <= 0 leaves the mesher.
      const auto sj = scaled_jacobians(mesh);
      for (std::size_t q = 0; q < sj.size(); ++q)
        if (!(sj[q] > sj_floor))
          for (auto v : mesh.quads[q]) trouble.push_back(mesh.coords[v]);
      if (trouble.empty()) break;
      trouble = triangles_near(triangulation, trouble, size);
    }
    if (attempt == kMaxRefinements)
      throw InternalError(fmt::format("mesher: {} could not be closed after {} refinements",
                                      prepared.source, kMaxRefinements));
    ++stats.refinements;
    // A spot may be reported twice in one round.
    std::sort(trouble.begin(), trouble.end(),
              [](Point a, Point b) { return a.x != b.x ? a.x < b.x : a.y < b.y; });
    trouble.erase(std::unique(trouble.begin(), trouble.end()), trouble.end());
    points.insert(points.end(), trouble.begin(), trouble.end());
  }
  stats.t_check = clock.seconds();
  ctx.progress("meshing", 1.0);
  return mesh;
}
QuadMesh mesh_region(const Region& region, const MeshOptions& options, const Context& ctx,
                     MeshStats& stats) {
  const Region prepared = prepare_boundary(region, options, stats);
  return mesh_prepared_region(prepared, options, ctx, stats);
}

}  // namespace paraquad
