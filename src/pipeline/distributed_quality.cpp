// paraquad — the mesh figures of a distributed mesh (assess_quality_distributed,
// distributed.hpp): per-part figures reduced in part order, node valences summed over the
// parts, so that every figure is bitwise what assess_quality gives on the merged mesh.
#include <fmt/format.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <unordered_map>

#include "pipeline/distributed.hpp"

namespace paraquad {
namespace {

/// A left-to-right fold over the parts in part order across the processes: rank 0 starts
/// with `acc`, each part's process applies `step(p, acc)` in turn (receiving acc from the
/// previous part's process), and every process ends with the result. Floating-point sums
/// then come out bitwise as one process adds them.
template <class F>
void ordered_scan(Exchange& ex, const DistributedMesh& dm, std::vector<double>& acc,
                  const F& step) {
  const auto k = static_cast<std::int32_t>(dm.part_rank.size());
  int holder = 0;  // the process holding acc
  for (std::int32_t p = 0; p < k; ++p) {
    const int r = dm.part_rank[p];
    if (r != holder) {
      if (ex.rank() == holder || ex.rank() == r) ex.pass(acc, holder, r);
      holder = r;
    }
    if (ex.rank() == r) step(p, acc);
  }
  if (ex.size() == 1) return;
  std::vector<char> bytes(acc.size() * sizeof(double));
  std::memcpy(bytes.data(), acc.data(), bytes.size());
  ex.broadcast(bytes, holder);
  std::memcpy(acc.data(), bytes.data(), bytes.size());
}

/// The figures of the nodes (separator and boundary vertices: valences summed over the
/// parts, boundary loops along `edges`) and the validity of the whole, into `out`.
void node_figures(const PipelineResult& plan, const std::vector<Point>& coords,
                  const std::vector<std::array<std::int64_t, 2>>& edges, Point origin,
                  const std::vector<std::int64_t>& node_valence,
                  const std::vector<std::string>& all_problems,
                  const std::vector<std::int64_t>& valid, MeshQuality& out) {
  const auto k = static_cast<std::int32_t>(plan.per_part.size());
  const auto N = static_cast<std::int64_t>(plan.subregions.node.size());

  // Nodes: interior ones (separators) and the boundary loops, as assess_quality counts them.
  std::vector<std::uint8_t> on_boundary(N, 0);
  for (const auto& e : edges) on_boundary[e[0]] = on_boundary[e[1]] = 1;
  for (std::int64_t v = 0; v < N; ++v)
    if (!on_boundary[v] && node_valence[v] != 0 && node_valence[v] != 4) ++out.singularities;
  walk_boundary_loops(edges, N, [&](std::span<const std::int64_t> loop) {
    ++out.n_boundary_loops;
    const auto n = loop.size();
    const auto at = [&](std::size_t i) { return coords[loop[i % n]] - origin; };
    for (std::size_t i = 0; i < n; ++i)
      if (node_valence[loop[i]] != ideal_boundary_valence(at(i + n - 1), at(i), at(i + 1)))
        ++out.singularities_boundary;
  });
  out.n_boundary_edges = static_cast<std::int64_t>(edges.size());
  out.has_region = true;
  Region shifted = plan.prepared;
  for (auto& p : shifted.points) p = p - origin;
  out.region_area = region_area(shifted);
  out.area_rel_diff = std::abs(out.mesh_area - out.region_area) / std::abs(out.region_area);
  for (const auto& text : all_problems)
    for (std::size_t at = 0; at < text.size();) {
      const auto end = text.find('\n', at + 1);
      out.problems.push_back(text.substr(at + 1, end == std::string::npos ? end : end - at - 1));
      at = end == std::string::npos ? text.size() : end;
    }
  if (out.inverted)
    out.problems.push_back(
        fmt::format("{} quads have SJ <= 0 (inverted or non-convex)", out.inverted));
  if (!(out.area_rel_diff <= 1e-9))
    out.problems.push_back(fmt::format(
        "the mesh area differs from the region area by {:.3g} (relative)", out.area_rel_diff));
  if (out.n_boundary_loops != plan.prepared.n_rings())
    out.problems.push_back(fmt::format("{} boundary loops for {} region rings",
                                       out.n_boundary_loops, plan.prepared.n_rings()));
  std::int64_t n_valid = 0;
  for (auto v : valid) n_valid += v;
  if (n_valid != k && out.problems.empty())
    out.problems.push_back(fmt::format("{} parts are not valid meshes", k - n_valid));
  out.valid = out.problems.empty();
}

/// One part's figures on the coordinates shifted by `origin`: per quad SJ and area, the
/// minimum SJ, inverted quads, interior singularities, the valence of each of its nodes
/// (node_valence[i] for boundary point i), and its validity against its subregion with
/// the separator nodes where relaxation left them.
struct PartFigures {
  std::vector<double> sj, area;
  double sj_min = INFINITY;
  std::int64_t inverted = 0, singular = 0, valid = 0;
  std::vector<std::int32_t> node_valence;
  std::string problems;
};

PartFigures part_figures(const Subregions& sub, std::int32_t p, const QuadMesh& m, Point origin) {
  PartFigures f;
  std::vector<Point> xy(m.coords.size());
  for (std::size_t i = 0; i < xy.size(); ++i) xy[i] = m.coords[i] - origin;
  f.sj.reserve(m.quads.size());
  f.area.reserve(m.quads.size());
  for (const auto& v : m.quads) {
    double twice = 0;
    for (int i = 0; i < 4; ++i) twice += cross(xy[v[i]], xy[v[(i + 1) % 4]]);
    f.area.push_back(0.5 * twice);
    const double sj = scaled_jacobian(xy[v[0]], xy[v[1]], xy[v[2]], xy[v[3]]);
    f.sj.push_back(sj);
    f.sj_min = std::fmin(f.sj_min, sj);
    f.inverted += sj <= 0;
  }
  const auto nb = static_cast<std::int64_t>(sub.part_node[p].size());
  std::vector<std::int32_t> valence(m.n_vertices(), 0);
  for (const auto& q : m.quads)
    for (auto v : q) ++valence[v];
  for (std::int64_t v = nb; v < m.n_vertices(); ++v)
    if (valence[v] != 0 && valence[v] != 4) ++f.singular;
  valence.resize(std::min<std::int64_t>(nb, m.n_vertices()));
  f.node_valence = std::move(valence);
  Region relaxed = sub.part_region[p];
  for (std::int64_t i = 0; i < nb && i < m.n_vertices(); ++i) relaxed.points[i] = m.coords[i];
  const MeshQuality q = assess_quality(m, &relaxed);
  f.valid = q.valid;
  for (const auto& why : q.problems) f.problems += fmt::format("\n  part {}: {}", p, why);
  return f;
}

}  // namespace

MeshQuality assess_quality_distributed(Exchange& ex, const PipelineResult& plan,
                                       const DistributedMesh& dm, const Context& ctx) {
  const auto& sub = plan.subregions;
  const auto k = static_cast<std::int32_t>(plan.per_part.size());
  const auto N = dm.n_nodes;
  const auto& mine = dm.assignment[ex.rank()];
  MeshQuality out;
  out.n_vertices = dm.n_vertices;
  out.n_quads = dm.n_quads;

  // assess_quality works relative to the centroid of the vertices (a sum in vertex order).
  std::vector<double> acc{0.0, 0.0};
  if (ex.rank() == 0)
    for (const auto& c : dm.node_coords) acc[0] += c.x, acc[1] += c.y;
  ordered_scan(ex, dm, acc, [&](std::int32_t p, std::vector<double>& a) {
    const auto& c = dm.meshes[p].coords;
    for (auto i = sub.part_node[p].size(); i < c.size(); ++i) {
      const Point s = Point{a[0], a[1]} + c[i];
      a[0] = s.x, a[1] = s.y;
    }
  });
  const Point origin = (1.0 / static_cast<double>(std::max<std::int64_t>(1, out.n_vertices))) *
                       Point{acc[0], acc[1]};

  // Per part: SJ and area of every quad on the shifted coordinates, valences, validity.
  std::vector<PartFigures> figures(k);
  tbb::task_arena arena(std::clamp(ctx.threads, 1, tbb::info::default_concurrency()));
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, mine.size(), [&](std::size_t at) {
      const auto p = mine[at];
      figures[p] = part_figures(sub, p, dm.meshes[p], origin);
    });
  });
  std::vector<double> sj_min(k, INFINITY);
  std::vector<std::int64_t> counts(3 * k, 0);  // inverted, singular, valid per part
  std::vector<std::int64_t> node_valence(N, 0);
  std::string problems;
  for (const auto p : mine) {
    const PartFigures& f = figures[p];
    sj_min[p] = f.sj_min;
    counts[3 * p] = f.inverted;
    counts[3 * p + 1] = f.singular;
    counts[3 * p + 2] = f.valid;
    for (std::size_t i = 0; i < f.node_valence.size(); ++i)
      node_valence[sub.part_node[p][i]] += f.node_valence[i];
    problems += f.problems;
  }
  // Sums in quad order, as one process adds them: part by part along the processes.
  acc = {0.0, 0.0};
  ordered_scan(ex, dm, acc, [&](std::int32_t p, std::vector<double>& a) {
    const PartFigures& f = figures[p];
    for (std::size_t j = 0; j < f.sj.size(); ++j) a[0] += f.sj[j], a[1] += f.area[j];
  });
  out.sj_mean = acc[0] / static_cast<double>(out.n_quads);
  out.mesh_area = acc[1];
  acc = {0.0};
  ordered_scan(ex, dm, acc, [&](std::int32_t p, std::vector<double>& a) {
    for (const double sj : figures[p].sj) a[0] += (sj - out.sj_mean) * (sj - out.sj_mean);
  });
  out.sj_std = std::sqrt(acc[0] / static_cast<double>(out.n_quads));
  ex.min(sj_min);
  ex.sum(counts);
  ex.sum(node_valence);
  out.sj_min = INFINITY;
  std::vector<std::int64_t> valid(k, 0);
  for (std::int32_t p = 0; p < k; ++p) {
    out.sj_min = std::fmin(out.sj_min, sj_min[p]);
    out.inverted += counts[3 * p];
    out.singularities += counts[3 * p + 1];
    valid[p] = counts[3 * p + 2];
  }
  std::vector<std::string> all_problems;
  for (const auto& bytes : ex.allgather(std::vector<char>(problems.begin(), problems.end())))
    all_problems.emplace_back(bytes.begin(), bytes.end());
  node_figures(plan, dm.node_coords, dm.boundary.boundary_edges, origin, node_valence, all_problems,
               valid, out);
  return out;
}

}  // namespace paraquad
