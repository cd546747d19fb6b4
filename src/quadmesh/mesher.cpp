// The quad mesher: orchestration of its steps (see mesher.hpp).
#include "quadmesh/mesher.hpp"

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/resources.hpp"
#include "quadmesh/mesher_detail.hpp"
#include "quadmesh/quality.hpp"

namespace paraquad {

QuadMesh mesh_prepared_region(const Region& prepared, const MeshOptions& options,
                              const Context& ctx, MeshStats& stats) {
  const double h = stats.size > 0 ? stats.size
                                  : (options.size > 0 ? options.size : mean_segment_length(prepared));
  stats.size = h;
  stats.n_boundary_segments = prepared.n_points();
  const detail::BoundaryIndex index(prepared);
  Stopwatch clock;
  ctx.progress("meshing: points", 0.0);
  const auto interior = options.force_fallback
                            ? std::vector<Point>{}
                            : detail::place_interior_points(prepared, h, options.boundary_rows, index);
  stats.interior_points = static_cast<std::int64_t>(interior.size());
  stats.t_points = clock.seconds();
  clock = Stopwatch();
  ctx.progress("meshing: triangulation", 0.2);
  const auto triangulation = detail::triangulate(prepared, interior);
  stats.triangles = static_cast<std::int64_t>(triangulation.tri.size());
  stats.t_triangulate = clock.seconds();
  clock = Stopwatch();
  ctx.progress("meshing: fronts", 0.5);
  // With force_fallback nothing is paired: every triangle goes through the closure.
  auto mixed = detail::merge_triangles(triangulation, options.force_fallback ? 2.0 : 0.3);
  stats.leftover_triangles = mixed.n_triangles();
  stats.t_pair = clock.seconds();
  clock = Stopwatch();
  std::int64_t closed = 0;
  auto quads = detail::close_triangles(mixed, closed);
  stats.fallback_fronts = closed;
  stats.t_close = clock.seconds();

  QuadMesh mesh;
  mesh.crs = prepared.crs;
  mesh.coords = std::move(mixed.xy);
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
  ctx.progress("meshing: smoothing", 0.8);
  clock = Stopwatch();
  stats.smoothing_moves = smooth_mesh(mesh, options.smoothing_iterations);
  stats.t_smooth = clock.seconds();
  clock = Stopwatch();

  // The guarantee: no quad with SJ <= 0 leaves the mesher.
  const auto sj = scaled_jacobians(mesh);
  for (std::size_t q = 0; q < sj.size(); ++q)
    if (!(sj[q] > 0))
      throw InternalError(fmt::format("mesher: quad {} has scaled Jacobian {:.3g} after closure "
                                      "and smoothing",
                                      q, sj[q]));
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

