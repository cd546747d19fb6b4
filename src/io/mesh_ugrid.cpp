// paraquad — the UGRID-1.0 netCDF writer's half in paraquad_io: the mesh's edges, face
// centroids, node depths and boundary segments as plain arrays (ogr_module::UgridMesh),
// handed to the module (ugrid_module.cpp, which links libnetcdf) to write into a temporary
// file renamed onto the output.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <system_error>

#include "core/error.hpp"
#include "io/mesh_io.hpp"
#include "io/mesh_sections.hpp"
#include "io/mesh_sections_detail.hpp"
#include "io/ogr_loader.hpp"
#include "io/ogr_module.hpp"

namespace paraquad {

namespace {

/// Every edge of the quads once, as (lower id, higher id), in increasing order of the lower
/// id, then of the higher: a bucket per lower vertex (no sort of 4 · quads pairs).
std::vector<std::int32_t> unique_edges(const QuadMesh& mesh) {
  const auto nv = static_cast<std::size_t>(mesh.n_vertices());
  std::vector<std::int64_t> start(nv + 1, 0);
  for (const auto& q : mesh.quads)
    for (int i = 0; i < 4; ++i) ++start[std::min(q[i], q[(i + 1) % 4]) + 1];
  for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<std::int32_t> higher(static_cast<std::size_t>(start[nv]));
  std::vector<std::int64_t> fill(start.begin(), start.end() - 1);
  for (const auto& q : mesh.quads)
    for (int i = 0; i < 4; ++i) {
      const auto a = q[i], b = q[(i + 1) % 4];
      higher[fill[std::min(a, b)]++] = static_cast<std::int32_t>(std::max(a, b));
    }
  std::vector<std::int32_t> edges;
  edges.reserve(higher.size());  // about twice what is needed: every inner edge twice
  for (std::size_t v = 0; v < nv; ++v) {
    const auto first = higher.begin() + start[v], last = higher.begin() + start[v + 1];
    std::sort(first, last);
    for (auto it = first; it != last; ++it)
      if (it == first || *it != *(it - 1))
        edges.push_back(static_cast<std::int32_t>(v)), edges.push_back(*it);
  }
  return edges;
}

/// The quad's area centroid (the vertex mean for a degenerate one).
Point quad_centroid(const QuadMesh& mesh, const std::array<std::int64_t, 4>& q) {
  double a2 = 0, cx = 0, cy = 0;
  const Point o = mesh.coords[q[0]];
  for (int i = 0; i < 4; ++i) {
    const Point p = mesh.coords[q[i]], r = mesh.coords[q[(i + 1) % 4]];
    const double px = p.x - o.x, py = p.y - o.y, rx = r.x - o.x, ry = r.y - o.y;
    const double c = px * ry - rx * py;
    a2 += c;
    cx += (px + rx) * c;
    cy += (py + ry) * c;
  }
  if (a2 == 0) {
    Point m{0, 0};
    for (const auto v : q) m.x += 0.25 * mesh.coords[v].x, m.y += 0.25 * mesh.coords[v].y;
    return m;
  }
  return {o.x + cx / (3 * a2), o.y + cy / (3 * a2)};
}

}  // namespace

MeshFileSummary write_ugrid(const QuadMesh& mesh, const std::filesystem::path& path,
                            const ModelGridOptions& model) {
  constexpr auto kMaxId = std::numeric_limits<std::int32_t>::max();
  if (mesh.n_vertices() >= kMaxId || 2 * mesh.n_quads() >= kMaxId)
    throw InputError(fmt::format("{}: {} nodes and {} quads do not fit the 32-bit ids of a "
                                 "netCDF classic file; write .msh or .vtu",
                                 path.string(), mesh.n_vertices(), mesh.n_quads()));
  for (std::size_t q = 0; q < mesh.quads.size(); ++q)
    for (const auto v : mesh.quads[q])
      if (v < 0 || v >= mesh.n_vertices())
        throw InternalError(fmt::format("ugrid writer: quad {} references vertex {}, but the "
                                        "mesh has {} vertices",
                                        q, v, mesh.n_vertices()));
  const PreparedMeshFile prepared = prepare_mesh_file(mesh, model, true);
  const DepthFigures& depths = prepared.depths;
  const std::vector<double>& depth = prepared.depth;
  const MeshOutline& outline = prepared.outline;

  ogr_module::UgridMesh u;
  u.crs = model.crs.empty() ? mesh.crs : model.crs;
  u.source = std::string("paraquad ") + PARAQUAD_VERSION;
  u.node_x.reserve(mesh.coords.size());
  u.node_y.reserve(mesh.coords.size());
  for (const auto& p : mesh.coords) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      throw InternalError(fmt::format("ugrid writer: vertex {} has a non-finite coordinate",
                                      u.node_x.size()));
    u.node_x.push_back(p.x), u.node_y.push_back(p.y);
  }
  u.node_z.assign(mesh.coords.size(), 0.0);
  for (std::size_t i = 0; i < depth.size(); ++i) u.node_z[i] = -depth[i];
  u.face_nodes.reserve(4 * mesh.quads.size());
  for (const auto& q : mesh.quads) {
    for (const auto v : q) u.face_nodes.push_back(static_cast<std::int32_t>(v));
    const Point c = quad_centroid(mesh, q);
    u.face_x.push_back(c.x), u.face_y.push_back(c.y);
  }
  u.edge_nodes = unique_edges(mesh);
  const auto segments = detail::model_segments(outline);
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const auto& seg = segments[s];
    const auto n = seg.nodes.size();
    const auto edges = seg.closed ? n : n - 1;
    for (std::size_t i = 0; i < edges; ++i) {
      u.boundary_nodes.push_back(static_cast<std::int32_t>(seg.nodes[i]));
      u.boundary_nodes.push_back(static_cast<std::int32_t>(seg.nodes[(i + 1) % n]));
      u.boundary_type.push_back(static_cast<std::int8_t>(seg.open ? 2 : seg.flag));
      u.boundary_segment.push_back(static_cast<std::int32_t>(s + 1));
    }
  }

  const auto write = reinterpret_cast<ogr_module::UgridWriteFunction>(
      ogr_module_symbol(path.string(), ogr_module::kUgridWriteSymbol));
  auto tmp = path;
  tmp.replace_filename(fmt::format(".{}.{}.tmp.nc", path.stem().string(), ::getpid()));
  std::string error;
  write(tmp.c_str(), &u, &error);
  std::error_code ec;
  if (error.empty()) {
    std::filesystem::rename(tmp, path, ec);
    if (ec) error = ec.message();
  }
  if (!error.empty()) {
    std::filesystem::remove(tmp, ec);
    throw InternalError(fmt::format("{}: cannot write the UGRID file: {}", path.string(), error));
  }

  MeshFileSummary summary = mesh_file_summary(MeshFileFormat::ugrid, outline);
  if (model.depth) add_depth_figures(depths, summary);
  summary.edges = static_cast<std::int64_t>(u.edge_nodes.size() / 2);
  return summary;
}

}  // namespace paraquad
