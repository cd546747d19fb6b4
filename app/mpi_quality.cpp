// paraquad CLI — the mesh figures of a partitioned mesh (see mpi_driver.hpp): per-part
// figures reduced in part order, node valences summed over the parts; over the ranks of
// mpirun, or over threads in one process.
#include <fmt/format.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <numbers>
#include <unordered_map>

#include "mpi_driver.hpp"
#include "mpi_util.hpp"

namespace paraquad::cli {

namespace {

/// A left-to-right fold over the parts in part order across the ranks: rank 0 starts with
/// `acc`, each part's rank applies `step(p, acc)` in turn (receiving acc from the previous
/// part's rank), and every rank ends with the result. Floating-point sums then come out
/// bitwise as one process adds them.
template <class F>
void ordered_scan(const MpiWorld& world, const DistributedMesh& dm, std::vector<double>& acc,
                  const F& step) {
  const auto k = static_cast<std::int32_t>(dm.part_rank.size());
  const int n = static_cast<int>(acc.size());
  int holder = 0;  // the rank holding acc
  for (std::int32_t p = 0; p < k; ++p) {
    const int r = dm.part_rank[p];
    if (r != holder) {
      if (world.rank == holder) MPI_Send(acc.data(), n, MPI_DOUBLE, r, 7, MPI_COMM_WORLD);
      if (world.rank == r)
        MPI_Recv(acc.data(), n, MPI_DOUBLE, holder, 7, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      holder = r;
    }
    if (world.rank == r) step(p, acc);
  }
  MPI_Bcast(acc.data(), n, MPI_DOUBLE, holder, MPI_COMM_WORLD);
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
  std::unordered_map<std::int64_t, std::int64_t> succ;
  for (const auto& e : edges) on_boundary[e[0]] = on_boundary[e[1]] = 1, succ.emplace(e[0], e[1]);
  for (std::int64_t v = 0; v < N; ++v)
    if (!on_boundary[v] && node_valence[v] != 0 && node_valence[v] != 4) ++out.singularities;
  std::vector<std::uint8_t> seen(N, 0);
  std::vector<std::int64_t> loop;
  for (const auto& e : edges) {
    if (seen[e[0]]) continue;
    loop.clear();
    for (auto v = e[0]; !seen[v];) {
      seen[v] = 1;
      loop.push_back(v);
      const auto it = succ.find(v);
      if (it == succ.end()) break;
      v = it->second;
    }
    ++out.n_boundary_loops;
    const auto n = loop.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Point p0 = coords[loop[(i + n - 1) % n]] - origin, p1 = coords[loop[i]] - origin,
                  p2 = coords[loop[(i + 1) % n]] - origin;
      const Point d1 = p0 - p1, d2 = p2 - p1;
      const double ang = std::atan2(cross(d1, d2), dot(d1, d2));
      const double alpha = 2 * std::numbers::pi - (ang > 0 ? ang : ang + 2 * std::numbers::pi);
      const int ideal = std::max(1, static_cast<int>(std::lround(alpha / (std::numbers::pi / 2))));
      if (node_valence[loop[i]] != ideal) ++out.singularities_boundary;
    }
  }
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

MeshQuality assess_quality_distributed(const MpiWorld& world, const PipelineResult& plan,
                                       DistributedMesh& dm) {
  const auto& sub = plan.subregions;
  const auto k = static_cast<std::int32_t>(plan.per_part.size());
  const auto N = dm.n_nodes;
  const auto& mine = dm.assignment[world.rank];
  dm.sj.assign(k, {});
  MeshQuality out;
  out.n_vertices = dm.n_vertices;
  out.n_quads = dm.n_quads;

  // assess_quality works relative to the centroid of the vertices (a sum in vertex order).
  std::vector<double> acc{0.0, 0.0};
  if (world.rank == 0)
    for (const auto& c : dm.node_coords) acc[0] += c.x, acc[1] += c.y;
  ordered_scan(world, dm, acc, [&](std::int32_t p, std::vector<double>& a) {
    const auto& c = dm.meshes[p].coords;
    for (auto i = sub.part_node[p].size(); i < c.size(); ++i) {
      const Point s = Point{a[0], a[1]} + c[i];
      a[0] = s.x, a[1] = s.y;
    }
  });
  const Point origin = (1.0 / static_cast<double>(std::max<std::int64_t>(1, out.n_vertices))) *
                       Point{acc[0], acc[1]};

  // Per part: SJ and area of every quad on the shifted coordinates, valences, validity.
  std::vector<double> sj_min(k, INFINITY);
  std::vector<std::vector<double>> quad_area(k);
  std::vector<std::int64_t> inverted(k, 0), singular(k, 0), valid(k, 0);
  std::vector<std::int64_t> node_valence(N, 0);
  std::string problems;
  for (const auto p : mine) {
    const QuadMesh& m = dm.meshes[p];
    dm.sj[p] = scaled_jacobians(m);  // for the .vtu writer: on the coordinates themselves
    PartFigures f = part_figures(sub, p, m, origin);
    quad_area[p] = std::move(f.area);
    sj_min[p] = f.sj_min;
    inverted[p] = f.inverted;
    singular[p] = f.singular;
    valid[p] = f.valid;
    for (std::size_t i = 0; i < f.node_valence.size(); ++i)
      node_valence[sub.part_node[p][i]] += f.node_valence[i];
    problems += f.problems;
  }
  // Sums in quad order, as one process adds them: part by part along the ranks.
  const auto shifted_sj = [&](std::int32_t p, std::size_t j) {
    const auto& v = dm.meshes[p].quads[j];
    const auto& c = dm.meshes[p].coords;
    return scaled_jacobian(c[v[0]] - origin, c[v[1]] - origin, c[v[2]] - origin, c[v[3]] - origin);
  };
  acc = {0.0, 0.0};
  ordered_scan(world, dm, acc, [&](std::int32_t p, std::vector<double>& a) {
    for (std::size_t j = 0; j < quad_area[p].size(); ++j) {
      a[0] += shifted_sj(p, j);
      a[1] += quad_area[p][j];
    }
  });
  out.sj_mean = acc[0] / static_cast<double>(out.n_quads);
  out.mesh_area = acc[1];
  acc = {0.0};
  ordered_scan(world, dm, acc, [&](std::int32_t p, std::vector<double>& a) {
    for (std::size_t j = 0; j < quad_area[p].size(); ++j) {
      const double sj = shifted_sj(p, j);
      a[0] += (sj - out.sj_mean) * (sj - out.sj_mean);
    }
  });
  out.sj_std = std::sqrt(acc[0] / static_cast<double>(out.n_quads));
  mpi::allreduce(sj_min, MPI_DOUBLE, MPI_MIN);
  mpi::allreduce(inverted, MPI_INT64_T, MPI_SUM);
  mpi::allreduce(singular, MPI_INT64_T, MPI_SUM);
  mpi::allreduce(valid, MPI_INT64_T, MPI_SUM);
  mpi::allreduce(node_valence, MPI_INT64_T, MPI_SUM);
  out.sj_min = INFINITY;
  for (std::int32_t p = 0; p < k; ++p) {
    out.sj_min = std::fmin(out.sj_min, sj_min[p]);
    out.inverted += inverted[p];
    out.singularities += singular[p];
  }
  const auto all_problems = mpi::gather_strings(problems);
  if (world.rank == 0)
    node_figures(plan, dm.node_coords, dm.boundary.boundary_edges, origin, node_valence,
                 all_problems, valid, out);
  int ok = out.valid ? 1 : 0;
  MPI_Bcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD);
  out.valid = ok != 0;
  return out;
}

MeshQuality assess_quality_parts(const PipelineResult& plan, const QuadMesh& mesh, int threads) {
  const auto& sub = plan.subregions;
  const auto k = static_cast<std::int32_t>(plan.per_part.size());
  const auto N = static_cast<std::int64_t>(sub.node.size());
  const auto& vertex_at = plan.part_vertex_at;
  const auto& quad_at = plan.part_quad_at;
  // Each part's mesh is rebuilt from the merged one; a part holding a node twice could
  // not be, nor a mesh of another layout: those are measured whole.
  bool by_parts = static_cast<std::int32_t>(vertex_at.size()) == k + 1 &&
                  static_cast<std::int32_t>(quad_at.size()) == k + 1 && k > 0 &&
                  vertex_at[k] == mesh.n_vertices() && quad_at[k] == mesh.n_quads() &&
                  vertex_at[0] == N;
  std::vector<std::unordered_map<std::int64_t, std::int64_t>> node_local(k);
  for (std::int32_t p = 0; p < k && by_parts; ++p)
    for (std::size_t i = 0; i < sub.part_node[p].size(); ++i)
      by_parts = by_parts &&
                 node_local[p].emplace(sub.part_node[p][i], static_cast<std::int64_t>(i)).second;
  if (!by_parts) return assess_quality(mesh, &plan.prepared);

  MeshQuality out;
  out.n_vertices = mesh.n_vertices();
  out.n_quads = mesh.n_quads();
  Point origin{};
  for (const auto& c : mesh.coords) origin = origin + c;
  origin = (1.0 / static_cast<double>(std::max<std::int64_t>(1, out.n_vertices))) * origin;

  std::vector<PartFigures> figures(k);
  tbb::task_arena arena(std::clamp(threads, 1, tbb::info::default_concurrency()));
  arena.execute([&] {
    tbb::parallel_for(std::int32_t{0}, k, [&](std::int32_t p) {
      const auto& nodes = sub.part_node[p];
      const auto nb = static_cast<std::int64_t>(nodes.size());
      QuadMesh m;
      m.coords.resize(nb + vertex_at[p + 1] - vertex_at[p]);
      for (std::int64_t i = 0; i < nb; ++i) m.coords[i] = mesh.coords[nodes[i]];
      std::copy(mesh.coords.begin() + vertex_at[p], mesh.coords.begin() + vertex_at[p + 1],
                m.coords.begin() + nb);
      m.quads.assign(mesh.quads.begin() + quad_at[p], mesh.quads.begin() + quad_at[p + 1]);
      for (auto& q : m.quads)
        for (auto& v : q) v = v < N ? node_local[p].at(v) : v - vertex_at[p] + nb;
      figures[p] = part_figures(sub, p, m, origin);
    });
  });

  // Sums in quad order, as assess_quality adds them.
  double sum = 0, sum2 = 0;
  out.sj_min = INFINITY;
  std::vector<std::int64_t> valid(k, 0), node_valence(N, 0);
  std::vector<std::string> problems(1);
  out.quad_sj.reserve(mesh.quads.size());
  for (std::int32_t p = 0; p < k; ++p) {
    const auto& f = figures[p];
    for (std::size_t j = 0; j < f.sj.size(); ++j) sum += f.sj[j], out.mesh_area += f.area[j];
    out.quad_sj.insert(out.quad_sj.end(), f.sj.begin(), f.sj.end());
    out.sj_min = std::fmin(out.sj_min, f.sj_min);
    out.inverted += f.inverted;
    out.singularities += f.singular;
    valid[p] = f.valid;
    for (std::size_t i = 0; i < f.node_valence.size(); ++i)
      node_valence[sub.part_node[p][i]] += f.node_valence[i];
    problems[0] += f.problems;
  }
  out.sj_mean = sum / static_cast<double>(out.n_quads);
  for (const auto sj : out.quad_sj) sum2 += (sj - out.sj_mean) * (sj - out.sj_mean);
  out.sj_std = std::sqrt(sum2 / static_cast<double>(out.n_quads));
  const std::vector<Point> node_coords(mesh.coords.begin(), mesh.coords.begin() + N);
  node_figures(plan, node_coords, mesh.boundary_edges, origin, node_valence, problems, valid, out);
  return out;
}

}  // namespace paraquad::cli
