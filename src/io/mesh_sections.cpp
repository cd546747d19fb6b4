// paraquad — mesh files as sections: the order of the sections per format, and the
// one-process writer built from them.
#include "io/mesh_sections.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "core/error.hpp"
#include "io/mesh_sections_detail.hpp"
#include "quadmesh/quality.hpp"

namespace paraquad {

std::vector<FileSection> mesh_file_sections(MeshFileFormat format, bool node_depth) {
  using K = SectionKind;
  std::vector<FileSection> s;
  switch (format) {
    case MeshFileFormat::msh41_ascii:
    case MeshFileFormat::msh41_binary:
    case MeshFileFormat::msh22_ascii:
      if (format == MeshFileFormat::msh22_ascii)
        s = {{K::header, 0}, {K::vertices, 1}, {K::header, 1}, {K::quads, 0}, {K::header, 2}};
      else
        s = {{K::header, 0}, {K::vertices, 0}, {K::vertices, 1},
             {K::header, 1}, {K::quads, 0},    {K::header, 2}};
      // $NodeData "depth" after $Elements: header, one record per node, $EndNodeData.
      if (node_depth) s.insert(s.end(), {{K::header, 3}, {K::vertices, 2}, {K::header, 4}});
      return s;
    case MeshFileFormat::vtu:
      s = {{K::header, 0}, {K::vertices, 0}, {K::header, 1},   {K::quads, 0},  {K::header, 2},
           {K::quads, 1},  {K::header, 3},   {K::vertices, 1}, {K::header, 4}, {K::quads, 2},
           {K::header, 5}, {K::quads, 3},    {K::header, 6},   {K::quads, 4}};
      // The depth array appended last, so that the other arrays keep their offsets.
      if (node_depth) s.insert(s.end(), {{K::header, 8}, {K::vertices, 2}});
      s.push_back({K::header, 7});
      return s;
    case MeshFileFormat::gr3:
    case MeshFileFormat::adcirc14:
    case MeshFileFormat::sms2dm:
      return {{K::header, 0}, {K::vertices, 0}, {K::quads, 0}, {K::header, 1}};
    case MeshFileFormat::ugrid:
      throw InternalError("UGRID netCDF files are not written as sections (write_ugrid)");
  }
  return {};
}

void format_header_section(MeshFileFormat format, int id, const MeshOutline& outline,
                           ChunkedOut& out) {
  if (format == MeshFileFormat::vtu)
    detail::vtu_header_section(id, outline, out);
  else if (is_model_grid(format))
    detail::model_header_section(format, id, outline, out);
  else
    detail::msh_header_section(format, id, outline, out);
}

void format_vertex_section(MeshFileFormat format, int id, const MeshOutline&, std::int64_t first,
                           std::span<const Point> coords, std::span<const std::int32_t> tags,
                           std::span<const double> depth, ChunkedOut& out) {
  if (format == MeshFileFormat::vtu)
    detail::vtu_vertex_section(id, first, coords, tags, depth, out);
  else if (is_model_grid(format))
    detail::model_vertex_section(format, first, coords, depth, out);
  else
    detail::msh_vertex_section(format, id, first, coords, depth, out);
}

void format_quad_section(MeshFileFormat format, int id, const MeshOutline& outline,
                         std::int64_t first, std::span<const std::array<std::int64_t, 4>> quads,
                         std::span<const std::int32_t> part, std::span<const double> sj,
                         std::span<const std::uint8_t> split_13, ChunkedOut& out) {
  if (format == MeshFileFormat::vtu)
    detail::vtu_quad_section(id, outline, first, quads, part, sj, out);
  else if (is_model_grid(format))
    detail::model_quad_section(format, outline, first, quads, split_13, out);
  else
    detail::msh_quad_section(format, outline, first, quads, out);
}

MeshFileSummary format_mesh_file(MeshFileFormat format, const QuadMesh& mesh, ChunkedOut& out,
                                 const ModelGridOptions& model) {
  const bool vtu = format == MeshFileFormat::vtu;
  const bool fort14 = format == MeshFileFormat::adcirc14;
  if (vtu && !mesh.quad_part.empty() && mesh.quad_part.size() != mesh.quads.size())
    throw InternalError(fmt::format("vtu writer: quad_part has {} entries, expected {}",
                                    mesh.quad_part.size(), mesh.quads.size()));
  PreparedMeshFile prepared = prepare_mesh_file(mesh, model, is_model_grid(format));
  const DepthFigures& depths = prepared.depths;
  const std::vector<double>& depth = prepared.depth;
  MeshOutline& outline = prepared.outline;
  outline.node_depth = !is_model_grid(format) && model.depth;
  if (!model.crs.empty()) outline.crs = model.crs;
  std::vector<std::int32_t> tags;
  std::vector<double> sj;
  std::vector<std::uint8_t> split_13;
  // Checked before any use of the coordinates by scaled_jacobians or the diagonals.
  if (vtu || fort14)
    for (std::size_t q = 0; q < mesh.quads.size(); ++q)
      for (auto v : mesh.quads[q])
        if (v < 0 || v >= mesh.n_vertices())
          throw InternalError(
              fmt::format("{} writer: quad {} references vertex {}, but the mesh has {} vertices",
                          vtu ? "vtu" : "fort.14", q, v, mesh.n_vertices()));
  if (vtu) {
    tags = vtu_vertex_tags(mesh);
    sj = scaled_jacobians(mesh);
  }
  if (fort14)
    split_13 = shorter_diagonal_13(mesh.quads, [&](std::int64_t v) { return mesh.coords[v]; });
  for (const auto& s : mesh_file_sections(format, outline.node_depth)) {
    if (s.kind == SectionKind::header)
      format_header_section(format, s.id, outline, out);
    else if (s.kind == SectionKind::vertices)
      format_vertex_section(format, s.id, outline, 0, mesh.coords, tags, depth, out);
    else
      format_quad_section(format, s.id, outline, 0, mesh.quads, mesh.quad_part, sj, split_13, out);
  }
  out.flush();
  MeshFileSummary summary = mesh_file_summary(format, outline);
  if (model.depth) add_depth_figures(depths, summary);
  return summary;
}

PreparedMeshFile prepare_mesh_file(const QuadMesh& mesh, const ModelGridOptions& model,
                                   bool boundary_segments) {
  PreparedMeshFile f;
  if (model.depth) f.depth = node_depths(model.depth, mesh.coords, f.depths);
  Box box;
  for (const auto& p : mesh.coords) box.add(p);
  f.outline = mesh_outline(mesh, mesh.n_vertices(), mesh.n_quads(), box);
  if (boundary_segments) add_model_grid_boundary(mesh, model.open_tag, f.outline);
  return f;
}

void add_depth_figures(const DepthFigures& depths, MeshFileSummary& summary) {
  summary.depth = true;
  summary.depth_min = depths.min;
  summary.depth_max = depths.max;
  summary.depth_searched = depths.searched;
}

std::vector<double> node_depths(const NodeDepthFunction& depth, std::span<const Point> points,
                                DepthFigures& figures) {
  std::vector<double> d(points.size(), 0.0);
  constexpr std::size_t kBatch = 1 << 14;
  for (std::size_t i = 0; i < points.size(); i += kBatch) {
    const auto n = std::min(kBatch, points.size() - i);
    figures.searched += depth(points.subspan(i, n), std::span(d).subspan(i, n));
  }
  for (const double x : d)
    figures.min = std::min(figures.min, x), figures.max = std::max(figures.max, x);
  return d;
}

void add_model_grid_boundary(const QuadMesh& boundary, std::int32_t open_tag,
                             MeshOutline& outline) {
  detail::boundary_loops(boundary, outline);
  outline.open_tag = open_tag;
}

MeshFileSummary mesh_file_summary(MeshFileFormat format, const MeshOutline& outline) {
  MeshFileSummary s;
  switch (format) {
    case MeshFileFormat::msh41_ascii:
    case MeshFileFormat::msh41_binary:
    case MeshFileFormat::msh22_ascii:
      s.format = "msh";
      break;
    case MeshFileFormat::vtu:
      s.format = "vtu";
      break;
    case MeshFileFormat::gr3:
      s.format = "schism-gr3";
      break;
    case MeshFileFormat::adcirc14:
      s.format = "adcirc-fort14";
      break;
    case MeshFileFormat::sms2dm:
      s.format = "sms-2dm";
      break;
    case MeshFileFormat::ugrid:
      s.format = "ugrid-netcdf";
      break;
  }
  s.nodes = outline.n_vertices;
  s.elements = format == MeshFileFormat::adcirc14 ? 2 * outline.n_quads : outline.n_quads;
  if (format == MeshFileFormat::adcirc14) s.quads_split = outline.n_quads;
  if (is_model_grid(format) || format == MeshFileFormat::ugrid)
    for (const auto& seg : detail::model_segments(outline)) {
      const auto n = static_cast<std::int64_t>(seg.nodes.size());
      const auto edges = seg.closed ? n : n - 1;
      if (seg.open)
        ++s.open_segments, s.open_edges += edges;
      else if (seg.flag)
        ++s.island_segments, s.island_edges += edges;
      else
        ++s.mainland_segments, s.mainland_edges += edges;
    }
  return s;
}

MeshFileFormat mesh_file_format(const std::filesystem::path& path, MeshFileFormat msh) {
  std::string ext = path.extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".msh") return msh;
  if (ext == ".vtu") return MeshFileFormat::vtu;
  if (ext == ".gr3" || ext == ".ll") return MeshFileFormat::gr3;  // .ll: hgrid.ll, lon/lat
  if (ext == ".14") return MeshFileFormat::adcirc14;
  if (ext == ".2dm") return MeshFileFormat::sms2dm;
  if (ext == ".nc") return MeshFileFormat::ugrid;
  throw InputError(fmt::format(
      "{}: unsupported mesh file extension '{}' (use .msh, .vtu, .gr3 or .ll for SCHISM, .14 "
      "for ADCIRC, .2dm for SMS or .nc for UGRID netCDF)",
      path.string(), ext));
}

}  // namespace paraquad
