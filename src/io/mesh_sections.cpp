// paraquad — mesh files as sections: the order of the sections per format, and the
// one-process writer built from them.
#include "io/mesh_sections.hpp"

#include "core/error.hpp"
#include "io/mesh_sections_detail.hpp"
#include "quadmesh/quality.hpp"

namespace paraquad {

std::vector<FileSection> mesh_file_sections(MeshFileFormat format) {
  using K = SectionKind;
  switch (format) {
    case MeshFileFormat::msh41_ascii:
    case MeshFileFormat::msh41_binary:
      return {{K::header, 0}, {K::vertices, 0}, {K::vertices, 1},
              {K::header, 1}, {K::quads, 0},    {K::header, 2}};
    case MeshFileFormat::msh22_ascii:
      return {{K::header, 0}, {K::vertices, 1}, {K::header, 1}, {K::quads, 0}, {K::header, 2}};
    case MeshFileFormat::vtu:
      return {{K::header, 0}, {K::vertices, 0}, {K::header, 1},   {K::quads, 0},  {K::header, 2},
              {K::quads, 1},  {K::header, 3},   {K::vertices, 1}, {K::header, 4}, {K::quads, 2},
              {K::header, 5}, {K::quads, 3},    {K::header, 6},   {K::quads, 4},  {K::header, 7}};
  }
  return {};
}

void format_header_section(MeshFileFormat format, int id, const MeshOutline& outline,
                           ChunkedOut& out) {
  if (format == MeshFileFormat::vtu)
    detail::vtu_header_section(id, outline, out);
  else
    detail::msh_header_section(format, id, outline, out);
}

void format_vertex_section(MeshFileFormat format, int id, const MeshOutline&, std::int64_t first,
                           std::span<const Point> coords, std::span<const std::int32_t> tags,
                           ChunkedOut& out) {
  if (format == MeshFileFormat::vtu)
    detail::vtu_vertex_section(id, first, coords, tags, out);
  else
    detail::msh_vertex_section(format, id, first, coords, out);
}

void format_quad_section(MeshFileFormat format, int id, const MeshOutline& outline,
                         std::int64_t first, std::span<const std::array<std::int64_t, 4>> quads,
                         std::span<const std::int32_t> part, std::span<const double> sj,
                         ChunkedOut& out) {
  if (format == MeshFileFormat::vtu)
    detail::vtu_quad_section(id, outline, first, quads, part, sj, out);
  else
    detail::msh_quad_section(format, outline, first, quads, out);
}

void format_mesh_file(MeshFileFormat format, const QuadMesh& mesh, ChunkedOut& out) {
  const bool vtu = format == MeshFileFormat::vtu;
  if (vtu && !mesh.quad_part.empty() && mesh.quad_part.size() != mesh.quads.size())
    throw InternalError(fmt::format("vtu writer: quad_part has {} entries, expected {}",
                                    mesh.quad_part.size(), mesh.quads.size()));
  Box box;
  for (const auto& p : mesh.coords) box.add(p);
  const MeshOutline outline = mesh_outline(mesh, mesh.n_vertices(), mesh.n_quads(), box);
  std::vector<std::int32_t> tags;
  std::vector<double> sj;
  if (vtu) {
    tags = vtu_vertex_tags(mesh);
    // Checked before any use of the coordinates by scaled_jacobians.
    for (std::size_t q = 0; q < mesh.quads.size(); ++q)
      for (auto v : mesh.quads[q])
        if (v < 0 || v >= mesh.n_vertices())
          throw InternalError(
              fmt::format("vtu writer: quad {} references vertex {}, but the mesh has {} vertices",
                          q, v, mesh.n_vertices()));
    sj = scaled_jacobians(mesh);
  }
  for (const auto& s : mesh_file_sections(format)) {
    if (s.kind == SectionKind::header)
      format_header_section(format, s.id, outline, out);
    else if (s.kind == SectionKind::vertices)
      format_vertex_section(format, s.id, outline, 0, mesh.coords, tags, out);
    else
      format_quad_section(format, s.id, outline, 0, mesh.quads, mesh.quad_part, sj, out);
  }
  out.flush();
}

}  // namespace paraquad
