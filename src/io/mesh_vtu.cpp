// paraquad — VTK XML UnstructuredGrid (.vtu) writer: appended raw binary with UInt64
// block headers, which ParaView, VTK and meshio read without base64 or compression costs.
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
#include "quadmesh/quality.hpp"

namespace paraquad {

namespace {

constexpr std::uint8_t kVtkQuad = 9;
constexpr std::size_t kChunk = std::size_t{1} << 20;

/// Writes `n` values produced by `value(i)` as raw bytes, through a bounded buffer so that
/// converting a 10^7-element array never needs a second full-size copy.
template <typename T, typename F>
void write_array(std::ostream& out, std::size_t n, F value) {
  const std::uint64_t bytes = n * sizeof(T);
  out.write(reinterpret_cast<const char*>(&bytes), sizeof bytes);
  std::vector<T> buf;
  buf.reserve(std::min(n, kChunk / sizeof(T) + 1));
  for (std::size_t i = 0; i < n; ++i) {
    buf.push_back(value(i));
    if (buf.size() * sizeof(T) >= kChunk || i + 1 == n) {
      out.write(reinterpret_cast<const char*>(buf.data()),
                static_cast<std::streamsize>(buf.size() * sizeof(T)));
      buf.clear();
    }
  }
}

/// Per-vertex boundary tag: the mesh's vertex_tag, else one derived from its boundary
/// edges (edge tag on both end vertices), else 0 everywhere.
std::vector<std::int32_t> vertex_tags(const QuadMesh& mesh) {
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

void write_vtu_stream(std::ostream& out, const QuadMesh& mesh) {
  const std::size_t nv = mesh.coords.size(), nq = mesh.quads.size();
  for (std::size_t q = 0; q < nq; ++q)
    for (auto v : mesh.quads[q])
      if (v < 0 || static_cast<std::size_t>(v) >= nv)
        throw InternalError(fmt::format(
            "vtu writer: quad {} references vertex {}, but the mesh has {} vertices", q, v, nv));
  if (!mesh.quad_part.empty() && mesh.quad_part.size() != nq)
    throw InternalError(fmt::format("vtu writer: quad_part has {} entries, expected {}",
                                    mesh.quad_part.size(), nq));
  for (std::size_t v = 0; v < nv; ++v)
    if (!std::isfinite(mesh.coords[v].x) || !std::isfinite(mesh.coords[v].y))
      throw InternalError(fmt::format("vtu writer: vertex {} has a non-finite coordinate", v));
  const auto tags = vertex_tags(mesh);
  const auto sj = scaled_jacobians(mesh);

  // Appended blocks in this order; each offset counts from the byte after '_'.
  const std::uint64_t header = sizeof(std::uint64_t);
  const std::uint64_t sizes[] = {nv * 4, nq * 8, nq * 4, nv * 24, nq * 32, nq * 8, nq * 1};
  std::uint64_t off[7];
  off[0] = 0;
  for (int i = 1; i < 7; ++i) off[i] = off[i - 1] + header + sizes[i - 1];

  const char* order = std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian";
  fmt::memory_buffer xml;
  auto o = fmt::appender(xml);
  fmt::format_to(o,
                 "<?xml version=\"1.0\"?>\n"
                 "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"{}\" "
                 "header_type=\"UInt64\">\n"
                 "  <UnstructuredGrid>\n"
                 "    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n",
                 order, nv, nq);
  fmt::format_to(o,
                 "      <PointData Scalars=\"boundary_tag\">\n"
                 "        <DataArray type=\"Int32\" Name=\"boundary_tag\" format=\"appended\" "
                 "offset=\"{}\"/>\n"
                 "      </PointData>\n"
                 "      <CellData Scalars=\"scaled_jacobian\">\n"
                 "        <DataArray type=\"Float64\" Name=\"scaled_jacobian\" "
                 "format=\"appended\" offset=\"{}\"/>\n"
                 "        <DataArray type=\"Int32\" Name=\"part\" format=\"appended\" "
                 "offset=\"{}\"/>\n"
                 "      </CellData>\n",
                 off[0], off[1], off[2]);
  fmt::format_to(o,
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
  out.write(xml.data(), static_cast<std::streamsize>(xml.size()));

  write_array<std::int32_t>(out, nv, [&](std::size_t i) { return tags[i]; });
  write_array<double>(out, nq, [&](std::size_t i) { return sj[i]; });
  write_array<std::int32_t>(out, nq, [&](std::size_t i) {
    return mesh.quad_part.empty() ? std::int32_t{0} : mesh.quad_part[i];
  });
  write_array<double>(out, 3 * nv, [&](std::size_t i) {
    const auto& p = mesh.coords[i / 3];
    return i % 3 == 0 ? p.x : i % 3 == 1 ? p.y : 0.0;
  });
  static_assert(sizeof(mesh.quads[0]) == 4 * sizeof(std::int64_t));
  {
    // The quads are already the connectivity array: write them in one go.
    const std::uint64_t bytes = nq * 32;
    out.write(reinterpret_cast<const char*>(&bytes), sizeof bytes);
    out.write(reinterpret_cast<const char*>(mesh.quads.data()),
              static_cast<std::streamsize>(bytes));
  }
  write_array<std::int64_t>(out, nq,
                            [](std::size_t i) { return static_cast<std::int64_t>(4 * (i + 1)); });
  write_array<std::uint8_t>(out, nq, [](std::size_t) { return kVtkQuad; });
  // The newline before </AppendedData> matters: meshio 5.0 strips the data at the last
  // newline before that tag.
  out << "\n  </AppendedData>\n</VTKFile>\n";
}

}  // namespace

void write_vtu(const QuadMesh& mesh, const std::filesystem::path& path) {
  write_file_atomically(path, [&](std::ostream& out) { write_vtu_stream(out, mesh); });
}

}  // namespace paraquad
