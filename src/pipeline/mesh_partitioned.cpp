#include "pipeline/mesh_partitioned.hpp"

#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>

#include "core/resources.hpp"

#ifdef __linux__
#include <sys/mman.h>
#endif

#include "core/error.hpp"
#include "pipeline/distributed.hpp"
#include "quadmesh/quality.hpp"
#include "region/validate.hpp"

namespace paraquad {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

/// Resizes the empty `v` to n value-initialised elements, first asking (Linux) for
/// transparent huge pages under a large buffer: on a virtual machine every 4 KiB page
/// fault of the first write costs ~15 µs (the merged mesh of 6·10^6 quads: ~1 s).
template <class T>
void resize_huge(std::vector<T>& v, std::size_t n) {
  v.reserve(n);
#ifdef __linux__
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  const auto at = reinterpret_cast<std::uintptr_t>(v.data());
  const auto begin = (at + kHuge - 1) & ~(kHuge - 1), end = (at + n * sizeof(T)) & ~(kHuge - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#endif
  v.resize(n);
}

/// Where merge_part_meshes puts each part (k + 1 entries each): its first interior vertex
/// (after the subregion nodes) and its first quad.
void merged_layout(const Subregions& sub, const std::vector<QuadMesh>& parts,
                   std::vector<std::int64_t>& vertex_at, std::vector<std::int64_t>& quad_at) {
  const auto k = parts.size();
  vertex_at.assign(k + 1, static_cast<std::int64_t>(sub.node.size()));
  quad_at.assign(k + 1, 0);
  for (std::size_t p = 0; p < k; ++p) {
    const auto nb = static_cast<std::int64_t>(sub.part_node[p].size());
    vertex_at[p + 1] = vertex_at[p] + std::max<std::int64_t>(0, parts[p].n_vertices() - nb);
    quad_at[p + 1] = quad_at[p] + parts[p].n_quads();
  }
}

}  // namespace

QuadMesh merge_part_meshes(const Subregions& sub, const std::vector<QuadMesh>& parts) {
  const auto k = static_cast<std::int64_t>(parts.size());
  std::vector<std::int64_t> vertex_at, quad_at;
  merged_layout(sub, parts, vertex_at, quad_at);
  QuadMesh out;
  resize_huge(out.coords, vertex_at[k]);
  resize_huge(out.vertex_tag, vertex_at[k]);
  resize_huge(out.quads, quad_at[k]);
  resize_huge(out.quad_part, quad_at[k]);
  std::copy(sub.node.begin(), sub.node.end(), out.coords.begin());
  std::copy(sub.node_tag.begin(), sub.node_tag.end(), out.vertex_tag.begin());
  tbb::parallel_for(std::int64_t{0}, k, [&](std::int64_t p) {
    const QuadMesh& m = parts[p];
    const auto& nodes = sub.part_node[p];
    const auto nb = static_cast<std::int64_t>(nodes.size());
    const auto global = [&](std::int64_t v) { return v < nb ? nodes[v] : vertex_at[p] + (v - nb); };
    for (std::int64_t v = nb; v < m.n_vertices(); ++v) out.coords[global(v)] = m.coords[v];
    for (std::int64_t j = 0; j < m.n_quads(); ++j) {
      const auto& q = m.quads[j];
      out.quads[quad_at[p] + j] = {global(q[0]), global(q[1]), global(q[2]), global(q[3])};
      out.quad_part[quad_at[p] + j] = static_cast<std::int32_t>(p);
    }
  });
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

double star_min_sj(std::span<const StarQuad> star, Point p) {
  double m = INFINITY;
  for (const StarQuad& s : star) {
    auto c = s.corner;
    c[s.at] = p;
    m = std::min(m, scaled_jacobian(c[0], c[1], c[2], c[3]));
  }
  return m;
}

Point optimize_star(std::span<const StarQuad> star, double& best) {
  // The eight directions, as constants: the same bits on every machine and in every path.
  static constexpr double kDiag = 0.70710678118654752440;
  static constexpr Point kDirs[8] = {{1, 0},  {kDiag, kDiag},   {0, 1},  {-kDiag, kDiag},
                                     {-1, 0}, {-kDiag, -kDiag}, {0, -1}, {kDiag, -kDiag}};
  const Point origin = star.empty() ? Point{} : star[0].corner[star[0].at];
  best = star_min_sj(star, origin);
  double edge = 0;
  int count = 0;
  for (const StarQuad& s : star) {
    edge += distance(origin, s.corner[(s.at + 1) % 4]) + distance(origin, s.corner[(s.at + 3) % 4]);
    count += 2;
  }
  if (count == 0 || !(edge > 0)) return origin;
  edge /= count;
  Point at = origin;
  for (double step = 0.2 * edge; step > 2e-3 * edge;) {
    Point best_at = at;
    for (const Point& d : kDirs) {
      const Point trial = at + step * d;
      const double f = star_min_sj(star, trial);
      if (f > best + 1e-9) best = f, best_at = trial;
    }
    if (best_at == at) step *= 0.5;
    at = best_at;
  }
  return at;
}

namespace {

/// Per point of part p's region: 1 when both its segments are separator segments.
std::vector<std::uint8_t> separator_vertices(const Subregions& sub, std::int32_t p) {
  const Region& r = sub.part_region[p];
  const auto& on_boundary = sub.part_segment_on_boundary[p];
  std::vector<std::uint8_t> out(static_cast<std::size_t>(r.n_points()), 0);
  for (std::int64_t q = 0; q < r.n_rings(); ++q)
    for (auto i = r.ring_start[q]; i < r.ring_start[q + 1]; ++i) {
      const auto prev = i == r.ring_start[q] ? r.ring_start[q + 1] - 1 : i - 1;
      out[i] = !on_boundary[prev] && !on_boundary[i] ? 1 : 0;
    }
  return out;
}

}  // namespace

PipelineResult plan_partitioned(const Region& region, const PipelineOptions& options,
                                const Context& ctx) {
  PipelineResult out;
  auto t0 = std::chrono::steady_clock::now();
  double cpu0 = process_cpu_seconds();
  MeshStats prep;
  PreparedRegion prepared = prepare_boundary(region, options.mesh, prep);
  out.prepared = std::move(prepared.region);
  out.sizing = prepared.sizing;
  out.estimate = prep.estimate;
  out.seconds_prepare = seconds_since(t0);
  out.cpu_seconds_prepare = process_cpu_seconds() - cpu0;

  out.partition = partition_region(out.prepared, out.sizing, options.partition, ctx);
  if (options.seamless && !out.sizing.field)
    out.lattice = lattice_frame_of(out.prepared, out.sizing.h);

  t0 = std::chrono::steady_clock::now();
  cpu0 = process_cpu_seconds();
  out.subregions = build_subregions(out.prepared, out.partition.tessellation,
                                    out.partition.partition, out.sizing.h, &region,
                                    out.sizing.field.get(), out.lattice ? &*out.lattice : nullptr);
  // Separator ends moved onto the input ring are points of the prepared boundary too.
  if (out.subregions.boundary_points_added > 0) {
    out.tessellated = out.prepared;
    out.prepared = boundary_as_meshed(out.tessellated, out.subregions);
  }
  out.seconds_subregions = seconds_since(t0);
  out.cpu_seconds_subregions = process_cpu_seconds() - cpu0;
  const auto k = out.partition.partition.k;
  out.per_part.resize(k);
  for (std::int32_t p = 0; p < k; ++p) {
    out.per_part[p].part = p;
    out.per_part[p].area = out.partition.figures.areas[p];
    // Estimated work: the part's estimated quads when graded (area is the same order
    // when uniform: area / h² for one h).
    out.per_part[p].work = out.partition.figures.estimated_quads.empty()
                               ? out.per_part[p].area
                               : out.partition.figures.estimated_quads[p];
    out.per_part[p].n_boundary_vertices = out.subregions.part_region[p].n_points();
  }
  return out;
}

void mesh_parts(PipelineResult& out, const std::vector<std::int32_t>& parts,
                const PipelineOptions& options, const Context& ctx, std::vector<QuadMesh>& meshes) {
  // Largest estimated work (∫ h⁻² dA) first; each task keyed by part id.
  auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = process_cpu_seconds();
  std::vector<std::int32_t> order = parts;
  std::stable_sort(order.begin(), order.end(),
                   [&](auto a, auto b) { return out.per_part[a].work > out.per_part[b].work; });
  MeshOptions mesh_options = options.mesh;
  // Parts are meshed two or more at a time: trimming the heap between their steps costs
  // page faults on every core and saves little of the whole process's peak.
  mesh_options.trim_heap_points = std::max(mesh_options.trim_heap_points, kPartTrimHeapPoints);
  mesh_options.lattice_frame = out.lattice;
  mesh_options.lattice_phase_from_sides = false;  // a part's own lattice: the half cell
  // More threads than cores would only oversubscribe (and make TBB warn).
  const int workers = std::clamp(ctx.threads, 1, tbb::info::default_concurrency());
  tbb::task_arena arena(workers);
  // Each worker takes the next part in that order (a shared counter), so the parts started
  // last are the smallest and no worker waits long at the end (a parallel_for over the
  // order would hand the small half to the second worker from the start).
  std::atomic<std::size_t> next{0};
  const auto mesh_one = [&](std::int32_t p) {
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
      MeshOptions part_options = mesh_options;
      if (out.lattice) part_options.rowless_vertices = separator_vertices(out.subregions, p);
      meshes[p] = mesh_prepared_region(sub, out.sizing, part_options, part_ctx, rep.stats);
      rep.n_quads = meshes[p].n_quads();
    } catch (const std::exception& e) {
      rep.error = e.what();
    }
    rep.seconds = seconds_since(start);
  };
  arena.execute([&] {
    tbb::parallel_for(
        0, workers,
        [&](int) {
          for (auto i = next++; i < order.size(); i = next++) mesh_one(order[i]);
        },
        tbb::simple_partitioner());
  });
  out.seconds_mesh += seconds_since(t0);
  out.cpu_seconds_mesh += process_cpu_seconds() - cpu0;
}

std::vector<std::vector<std::int32_t>> assign_parts(const PipelineResult& plan, int ranks) {
  const auto k = static_cast<std::int32_t>(plan.per_part.size());
  std::vector<std::int32_t> order(k);
  for (std::int32_t p = 0; p < k; ++p) order[p] = p;
  std::stable_sort(order.begin(), order.end(),
                   [&](auto a, auto b) { return plan.per_part[a].work > plan.per_part[b].work; });
  std::vector<std::vector<std::int32_t>> out(std::max(1, ranks));
  std::vector<double> load(out.size(), 0.0);
  for (const auto p : order) {
    const auto r = std::min_element(load.begin(), load.end()) - load.begin();
    load[r] += plan.per_part[p].work;
    out[r].push_back(p);
  }
  for (auto& v : out) std::sort(v.begin(), v.end());
  return out;
}

PipelineResult mesh_partitioned(const Region& region, const PipelineOptions& options,
                                const Context& ctx) {
  InProcessExchange ex;
  PipelineResult out = plan_partitioned(region, options, ctx);
  DistributedMesh dm = mesh_parts_distributed(ex, out, options, ctx);
  relax_distributed(ex, out, options, ctx, dm);
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = process_cpu_seconds();
  tbb::task_arena arena(std::clamp(ctx.threads, 1, tbb::info::default_concurrency()));
  arena.execute([&] { out.mesh = gather_mesh(ex, out, dm); });
  out.seconds_merge += seconds_since(t0);
  out.cpu_seconds_merge += process_cpu_seconds() - cpu0;
  return out;
}

}  // namespace paraquad
