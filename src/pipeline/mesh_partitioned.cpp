#include "pipeline/mesh_partitioned.hpp"

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_for_each.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>

#include "core/error.hpp"
#include "quadmesh/quality.hpp"
#include "region/validate.hpp"

namespace paraquad {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

double quad_sj(const std::array<std::int64_t, 4>& q, const std::vector<Point>& x) {
  return scaled_jacobian(x[q[0]], x[q[1]], x[q[2]], x[q[3]]);
}

}  // namespace

QuadMesh merge_part_meshes(const Subregions& sub, const std::vector<QuadMesh>& parts) {
  QuadMesh out;
  out.coords = sub.node;
  out.vertex_tag.assign(sub.node.size(), 0);
  for (std::size_t v = 0; v < sub.node.size(); ++v) out.vertex_tag[v] = sub.node_tag[v];
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const QuadMesh& m = parts[p];
    const auto& nodes = sub.part_node[p];
    const auto nb = static_cast<std::int64_t>(nodes.size());
    std::vector<std::int64_t> global(m.n_vertices());
    for (std::int64_t v = 0; v < m.n_vertices(); ++v) {
      if (v < nb) {
        global[v] = nodes[v];
      } else {
        global[v] = out.n_vertices();
        out.coords.push_back(m.coords[v]);
        out.vertex_tag.push_back(0);
      }
    }
    for (const auto& q : m.quads) {
      out.quads.push_back({global[q[0]], global[q[1]], global[q[2]], global[q[3]]});
      out.quad_part.push_back(static_cast<std::int32_t>(p));
    }
  }
  add_merged_boundary(sub, out);
  return out;
}

void add_merged_boundary(const Subregions& sub, QuadMesh& out) {
  // Region-boundary edges of each part: its subregion segments that lie on the region's
  // boundary (separator segments become interior edges of the merged mesh).
  for (std::size_t p = 0; p < sub.part_region.size(); ++p) {
    const auto& nodes = sub.part_node[p];
    const Region& r = sub.part_region[p];
    for (std::int64_t ring = 0; ring < r.n_rings(); ++ring)
      for (auto i = r.ring_start[ring]; i < r.ring_start[ring + 1]; ++i)
        if (sub.part_segment_on_boundary[p][i]) {
          out.boundary_edges.push_back({nodes[i], nodes[r.next_in_ring(ring, i)]});
          out.boundary_edge_tag.push_back(std::max(1, r.segment_tag[i]));
          out.boundary_edge_ring.push_back(std::max(0, sub.part_segment_ring[p][i]));
        }
  }
}

std::int64_t relax_separators(QuadMesh& mesh, const std::vector<std::uint8_t>& seed_vertex,
                              int rings, int iterations, std::int64_t* band_size,
                              int* iterations_done) {
  const auto nv = mesh.n_vertices();
  const auto nq = mesh.n_quads();
  // Vertex → quads.
  std::vector<std::int64_t> vq_start(nv + 1, 0), vq;
  for (const auto& q : mesh.quads)
    for (auto v : q) ++vq_start[v + 1];
  for (std::int64_t v = 0; v < nv; ++v) vq_start[v + 1] += vq_start[v];
  vq.resize(vq_start[nv]);
  {
    auto fill = vq_start;
    for (std::int64_t q = 0; q < nq; ++q)
      for (auto v : mesh.quads[q]) vq[fill[v]++] = q;
  }
  // The band: `rings` rings of quads around the seed vertices (breadth-first).
  std::vector<int> depth(nv, -1);
  std::vector<std::int64_t> frontier;
  for (std::int64_t v = 0; v < nv && v < static_cast<std::int64_t>(seed_vertex.size()); ++v)
    if (seed_vertex[v]) depth[v] = 0, frontier.push_back(v);
  for (int d = 1; d <= rings; ++d) {
    std::vector<std::int64_t> next;
    for (auto v : frontier)
      for (auto k = vq_start[v]; k < vq_start[v + 1]; ++k)
        for (auto w : mesh.quads[vq[k]])
          if (depth[w] < 0) depth[w] = d, next.push_back(w);
    frontier.swap(next);
  }
  std::vector<std::int64_t> band;
  for (std::int64_t v = 0; v < nv; ++v)
    if (depth[v] >= 0 && mesh.vertex_tag[v] == 0) band.push_back(v);
  if (band_size) *band_size = static_cast<std::int64_t>(band.size());
  // The quads the band touches (only they can change).
  std::vector<std::int64_t> band_quads;
  {
    std::vector<std::uint8_t> touched(nq, 0);
    for (auto v : band)
      for (auto k = vq_start[v]; k < vq_start[v + 1]; ++k) touched[vq[k]] = 1;
    for (std::int64_t q = 0; q < nq; ++q)
      if (touched[q]) band_quads.push_back(q);
  }
  // Every step below is a function of the previous positions evaluated element by element,
  // so the result does not depend on the number of threads or on any order.
  std::vector<Point> next = mesh.coords;
  std::vector<std::uint8_t> moving(nv, 0), moved_ever(nv, 0), bad(band_quads.size(), 0);
  std::vector<double> sj_before(band_quads.size(), 0.0);
  int done = 0;
  // A band converged when no vertex moves more than this (relative to its edge lengths).
  constexpr double kStill = 1e-3;
  for (int it = 0; it < iterations; ++it) {
    const std::vector<Point>& x = mesh.coords;
    std::atomic<std::int64_t> n_moving{0};
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, band.size(), 1024), [&](const auto& r) {
      std::int64_t local = 0;
      for (auto b = r.begin(); b != r.end(); ++b) {
        const auto v = band[b];
        Point sum{0, 0};
        double len = 0;
        int n = 0;
        for (auto k = vq_start[v]; k < vq_start[v + 1]; ++k) {
          const auto& q = mesh.quads[vq[k]];
          int i = 0;
          while (q[i] != v) ++i;
          sum = sum + x[q[(i + 1) % 4]] + x[q[(i + 3) % 4]];
          len += distance(x[v], x[q[(i + 1) % 4]]);
          n += 2;
        }
        moving[v] = 0;
        next[v] = x[v];
        if (n == 0) continue;
        const Point p = (1.0 / n) * sum;
        if (distance(p, x[v]) <= kStill * len / (n / 2)) continue;
        next[v] = p;
        moving[v] = 1;
        ++local;
      }
      n_moving += local;
    });
    if (n_moving == 0) break;
    // Put back every vertex of a quad that would fall below min(0.2, its SJ before), until
    // no quad does (each round: mark the bad quads, then undo their moving vertices).
    for (int round = 0;; ++round) {
      std::atomic<bool> any{false};
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, band_quads.size(), 1024),
                        [&](const auto& r) {
                          for (auto j = r.begin(); j != r.end(); ++j) {
                            const auto& q = mesh.quads[band_quads[j]];
                            bad[j] = 0;
                            if (round == 0) sj_before[j] = quad_sj(q, x);
                            if (!(moving[q[0]] || moving[q[1]] || moving[q[2]] || moving[q[3]]))
                              continue;
                            if (quad_sj(q, next) < std::min(0.2, sj_before[j]))
                              bad[j] = 1, any = true;
                          }
                        });
      if (!any) break;
      for (std::size_t j = 0; j < band_quads.size(); ++j)
        if (bad[j])
          for (auto w : mesh.quads[band_quads[j]])
            if (moving[w]) moving[w] = 0, next[w] = x[w];
    }
    std::int64_t kept = 0;
    for (auto v : band)
      if (moving[v]) {
        ++kept;
        moved_ever[v] = 1;
      }
    for (auto v : band) mesh.coords[v] = next[v];
    ++done;
    if (kept == 0) break;
  }
  if (iterations_done) *iterations_done = done;
  std::int64_t moved = 0;
  for (auto m : moved_ever) moved += m;
  return moved;
}

PipelineResult plan_partitioned(const Region& region, const PipelineOptions& options,
                                const Context& ctx) {
  PipelineResult out;
  auto t0 = std::chrono::steady_clock::now();
  MeshStats prep;
  out.prepared = prepare_boundary(region, options.mesh, prep);
  out.size = prep.size;
  out.seconds_prepare = seconds_since(t0);

  PartitionOptions partition_options = options.partition;
  partition_options.size = out.size;
  out.partition = partition_region(out.prepared, partition_options, ctx);

  t0 = std::chrono::steady_clock::now();
  out.subregions =
      build_subregions(out.prepared, out.partition.tessellation, out.partition.partition, out.size,
                       &region);
  out.seconds_subregions = seconds_since(t0);
  const auto k = out.partition.partition.k;
  out.per_part.resize(k);
  for (std::int32_t p = 0; p < k; ++p) {
    out.per_part[p].part = p;
    out.per_part[p].area = out.partition.figures.areas[p];
    out.per_part[p].n_boundary_vertices = out.subregions.part_region[p].n_points();
  }
  return out;
}

void mesh_parts(PipelineResult& out, const std::vector<std::int32_t>& parts,
                const PipelineOptions& options, const Context& ctx, std::vector<QuadMesh>& meshes) {
  // Largest estimated work (area / h²) first; each task keyed by part id.
  auto t0 = std::chrono::steady_clock::now();
  std::vector<std::int32_t> order = parts;
  std::stable_sort(order.begin(), order.end(),
                   [&](auto a, auto b) { return out.per_part[a].area > out.per_part[b].area; });
  MeshOptions mesh_options = options.mesh;
  mesh_options.size = out.size;
  // More threads than cores would only oversubscribe (and make TBB warn).
  tbb::task_arena arena(std::clamp(ctx.threads, 1, tbb::info::default_concurrency()));
  arena.execute([&] {
    tbb::parallel_for_each(order.begin(), order.end(), [&](std::int32_t p) {
      auto start = std::chrono::steady_clock::now();
      PartMeshReport& rep = out.per_part[p];
      try {
        Region sub = out.subregions.part_region[p];
        const auto n_before = sub.n_points();
        Context quiet;
        const auto summary = validate_region(sub, quiet);
        if (sub.n_points() != n_before || summary.rings_reversed != 0)
          throw InternalError("its boundary needed repair");
        Context part_ctx;
        part_ctx.threads = 1;
        part_ctx.seed = ctx.seed;
        meshes[p] = mesh_prepared_region(sub, mesh_options, part_ctx, rep.stats);
        rep.n_quads = meshes[p].n_quads();
      } catch (const std::exception& e) {
        rep.error = e.what();
      }
      rep.seconds = seconds_since(start);
    });
  });
  out.seconds_mesh += seconds_since(t0);
}

void finish_partitioned(PipelineResult& out, std::vector<QuadMesh>& meshes,
                        const PipelineOptions& options, const Context& ctx) {
  std::string failed;
  for (const auto& rep : out.per_part)
    if (!rep.error.empty()) failed += "\n  part " + std::to_string(rep.part) + ": " + rep.error;
  if (!failed.empty())
    throw InternalError(out.prepared.source + ": subregions could not be meshed:" + failed);

  auto t0 = std::chrono::steady_clock::now();
  out.mesh = merge_part_meshes(out.subregions, meshes);
  out.mesh.crs = out.prepared.crs;
  meshes.clear();
  out.seconds_merge = seconds_since(t0);

  t0 = std::chrono::steady_clock::now();
  std::vector<std::uint8_t> seed(out.mesh.n_vertices(), 0);
  for (std::size_t v = 0; v < out.subregions.node.size(); ++v)
    seed[v] = out.subregions.node_on_separator[v];
  tbb::task_arena arena(std::clamp(ctx.threads, 1, tbb::info::default_concurrency()));
  arena.execute([&] {
    out.relaxed_vertices =
        relax_separators(out.mesh, seed, options.relax_rings, options.relax_iterations,
                         &out.relax_band_vertices, &out.relax_iterations_done);
  });
  out.seconds_relax = seconds_since(t0);
}

std::vector<std::vector<std::int32_t>> assign_parts(const PipelineResult& plan, int ranks) {
  const auto k = static_cast<std::int32_t>(plan.per_part.size());
  std::vector<std::int32_t> order(k);
  for (std::int32_t p = 0; p < k; ++p) order[p] = p;
  std::stable_sort(order.begin(), order.end(),
                   [&](auto a, auto b) { return plan.per_part[a].area > plan.per_part[b].area; });
  std::vector<std::vector<std::int32_t>> out(std::max(1, ranks));
  std::vector<double> load(out.size(), 0.0);
  for (const auto p : order) {
    const auto r = std::min_element(load.begin(), load.end()) - load.begin();
    load[r] += plan.per_part[p].area;
    out[r].push_back(p);
  }
  for (auto& v : out) std::sort(v.begin(), v.end());
  return out;
}

PipelineResult mesh_partitioned(const Region& region, const PipelineOptions& options,
                                const Context& ctx) {
  PipelineResult out = plan_partitioned(region, options, ctx);
  std::vector<QuadMesh> meshes(out.per_part.size());
  std::vector<std::int32_t> all(out.per_part.size());
  for (std::size_t p = 0; p < all.size(); ++p) all[p] = static_cast<std::int32_t>(p);
  mesh_parts(out, all, options, ctx, meshes);
  finish_partitioned(out, meshes, options, ctx);
  return out;
}

}  // namespace paraquad
