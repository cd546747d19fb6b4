// paraquad — VTK XML UnstructuredGrid (.vtu) writer: appended raw binary with UInt64
// block headers, which ParaView, VTK and meshio read without base64 or compression costs.
// Written as sections (io/mesh_sections.hpp): each appended array is one section.
#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/mesh_io.hpp"
#include "io/mesh_sections.hpp"
#include "io/mesh_sections_detail.hpp"

namespace paraquad {

namespace {

constexpr std::uint8_t kVtkQuad = 9;

/// Byte sizes of the appended arrays, in file order (the last, the node depths, only in a
/// file with them).
std::array<std::uint64_t, 8> array_sizes(const MeshOutline& ol) {
  const auto nv = static_cast<std::uint64_t>(ol.n_vertices);
  const auto nq = static_cast<std::uint64_t>(ol.n_quads);
  return {nv * 4, nq * 8, nq * 4, nv * 24, nq * 32, nq * 8, nq * 1, nv * 8};
}

}  // namespace

std::vector<std::int32_t> vtu_vertex_tags(const QuadMesh& mesh) {
  const auto nv = mesh.coords.size();
  if (mesh.vertex_tag.size() == nv) return mesh.vertex_tag;
  if (!mesh.vertex_tag.empty())
    throw InternalError(fmt::format("vtu writer: vertex_tag has {} entries, expected {}",
                                    mesh.vertex_tag.size(), nv));
  std::vector<std::int32_t> tag(nv, 0);
  for (std::size_t e = 0; e < mesh.boundary_edges.size(); ++e)
    for (auto v : mesh.boundary_edges[e]) {
      if (v < 0 || static_cast<std::size_t>(v) >= nv)
        throw InternalError(fmt::format("vtu writer: boundary edge {} references vertex {}", e, v));
      tag[static_cast<std::size_t>(v)] =
          e < mesh.boundary_edge_tag.size() ? mesh.boundary_edge_tag[e] : 1;
    }
  return tag;
}

namespace detail {

void vtu_header_section(int id, const MeshOutline& ol, ChunkedOut& out) {
  const auto sizes = array_sizes(ol);
  if (id >= 1 && id <= 6) {
    out.bin<std::uint64_t>(sizes[static_cast<std::size_t>(id)]);
    return;
  }
  if (id == 8) {  // the node depths' block size
    out.bin<std::uint64_t>(sizes[7]);
    return;
  }
  if (id == 7) {
    // The newline before </AppendedData> matters: meshio 5.0 strips the data at the last
    // newline before that tag.
    out.raw("\n  </AppendedData>\n</VTKFile>\n");
    return;
  }
  // Appended blocks in this order; each offset counts from the byte after '_'.
  const std::uint64_t header = sizeof(std::uint64_t);
  std::uint64_t off[8];
  off[0] = 0;
  for (int i = 1; i < 8; ++i) off[i] = off[i - 1] + header + sizes[i - 1];
  const char* order = std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian";
  out.text(
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"{}\" "
      "header_type=\"UInt64\">\n"
      "  <UnstructuredGrid>\n"
      "    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n",
      order, ol.n_vertices, ol.n_quads);
  out.text(
      "      <PointData Scalars=\"boundary_tag\">\n"
      "        <DataArray type=\"Int32\" Name=\"boundary_tag\" format=\"appended\" "
      "offset=\"{}\"/>\n",
      off[0]);
  if (ol.node_depth)
    out.text(
        "        <DataArray type=\"Float64\" Name=\"depth\" format=\"appended\" "
        "offset=\"{}\"/>\n",
        off[7]);
  out.text(
      "      </PointData>\n"
      "      <CellData Scalars=\"scaled_jacobian\">\n"
      "        <DataArray type=\"Float64\" Name=\"scaled_jacobian\" "
      "format=\"appended\" offset=\"{}\"/>\n"
      "        <DataArray type=\"Int32\" Name=\"part\" format=\"appended\" "
      "offset=\"{}\"/>\n"
      "      </CellData>\n",
      off[1], off[2]);
  out.text(
      "      <Points>\n"
      "        <DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" "
      "format=\"appended\" offset=\"{}\"/>\n"
      "      </Points>\n"
      "      <Cells>\n"
      "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"appended\" "
      "offset=\"{}\"/>\n"
      "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"appended\" "
      "offset=\"{}\"/>\n"
      "        <DataArray type=\"UInt8\" Name=\"types\" format=\"appended\" "
      "offset=\"{}\"/>\n"
      "      </Cells>\n"
      "    </Piece>\n"
      "  </UnstructuredGrid>\n"
      "  <AppendedData encoding=\"raw\">\n   _",
      off[3], off[4], off[5], off[6]);
  out.bin<std::uint64_t>(sizes[0]);
}

void vtu_vertex_section(int id, std::int64_t first, std::span<const Point> coords,
                        std::span<const std::int32_t> tags, std::span<const double> depth,
                        ChunkedOut& out) {
  if (id == 2) {
    if (depth.size() != coords.size())
      throw InternalError(
          fmt::format("vtu writer: {} node depths for {} vertices", depth.size(), coords.size()));
    for (auto d : depth) out.bin<double>(d);
    return;
  }
  if (id == 0) {
    if (tags.size() != coords.size())
      throw InternalError(
          fmt::format("vtu writer: {} vertex tags for {} vertices", tags.size(), coords.size()));
    for (auto t : tags) out.bin<std::int32_t>(t);
    return;
  }
  for (std::size_t i = 0; i < coords.size(); ++i) {
    const auto& p = coords[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      throw InternalError(fmt::format("vtu writer: vertex {} has a non-finite coordinate",
                                      first + static_cast<std::int64_t>(i)));
    out.bin(p.x), out.bin(p.y), out.bin(0.0);
  }
}

void vtu_quad_section(int id, const MeshOutline& ol, std::int64_t first,
                      std::span<const std::array<std::int64_t, 4>> quads,
                      std::span<const std::int32_t> part, std::span<const double> sj,
                      ChunkedOut& out) {
  switch (id) {
    case 0:
      if (sj.size() != quads.size())
        throw InternalError(
            fmt::format("vtu writer: {} scaled Jacobians for {} quads", sj.size(), quads.size()));
      for (auto s : sj) out.bin<double>(s);
      break;
    case 1:
      for (std::size_t i = 0; i < quads.size(); ++i)
        out.bin<std::int32_t>(part.empty() ? std::int32_t{0} : part[i]);
      break;
    case 2:
      for (std::size_t i = 0; i < quads.size(); ++i) {
        for (auto v : quads[i])
          if (v < 0 || v >= ol.n_vertices)
            throw InternalError(fmt::format(
                "vtu writer: quad {} references vertex {}, but the mesh has {} vertices",
                first + static_cast<std::int64_t>(i), v, ol.n_vertices));
        for (auto v : quads[i]) out.bin<std::int64_t>(v);
      }
      break;
    case 3:
      for (std::size_t i = 0; i < quads.size(); ++i)
        out.bin<std::int64_t>(4 * (first + static_cast<std::int64_t>(i) + 1));
      break;
    default:
      for (std::size_t i = 0; i < quads.size(); ++i) out.bin<std::uint8_t>(kVtkQuad);
      break;
  }
}

}  // namespace detail

void write_vtu(const QuadMesh& mesh, const std::filesystem::path& path) {
  write_file_atomically(path, [&](std::ostream& out) {
    ChunkedOut o(
        [&](const char* p, std::size_t n) { out.write(p, static_cast<std::streamsize>(n)); });
    format_mesh_file(MeshFileFormat::vtu, mesh, o);
  });
}

}  // namespace paraquad
