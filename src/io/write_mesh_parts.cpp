// paraquad — one mesh file per part (--split), plus an index for VTK (.pvtu).
#include <fmt/format.h>

#include <map>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/mesh_io.hpp"

namespace paraquad {

QuadMesh extract_part(const QuadMesh& mesh, std::int32_t part) {
  QuadMesh out;
  out.crs = mesh.crs;
  std::vector<std::int64_t> local(mesh.n_vertices(), -1);
  std::vector<std::int64_t> quads;
  for (std::int64_t q = 0; q < mesh.n_quads(); ++q)
    if (mesh.quad_part[q] == part) quads.push_back(q);
  // Vertices in increasing global order, so that every part file is a subsequence.
  std::vector<std::uint8_t> used(mesh.n_vertices(), 0);
  for (const auto q : quads)
    for (const auto v : mesh.quads[q]) used[v] = 1;
  for (std::int64_t v = 0; v < mesh.n_vertices(); ++v)
    if (used[v]) {
      local[v] = out.n_vertices();
      out.coords.push_back(mesh.coords[v]);
      out.vertex_tag.push_back(mesh.vertex_tag.empty() ? 0 : mesh.vertex_tag[v]);
    }
  std::map<std::pair<std::int64_t, std::int64_t>, std::int64_t> directed;
  for (const auto q : quads) {
    const auto& g = mesh.quads[q];
    out.quads.push_back({local[g[0]], local[g[1]], local[g[2]], local[g[3]]});
    out.quad_part.push_back(part);
    for (int i = 0; i < 4; ++i) directed[{g[i], g[(i + 1) % 4]}] = 1;
  }
  for (std::size_t e = 0; e < mesh.boundary_edges.size(); ++e) {
    const auto [a, b] = mesh.boundary_edges[e];
    if (!directed.count({a, b})) continue;
    out.boundary_edges.push_back({local[a], local[b]});
    out.boundary_edge_tag.push_back(mesh.boundary_edge_tag[e]);
    out.boundary_edge_ring.push_back(mesh.boundary_edge_ring[e]);
  }
  return out;
}

std::filesystem::path part_file_name(const std::filesystem::path& path, std::int32_t part) {
  const auto stem = path.parent_path() / path.stem();
  return stem.string() + "_" + std::to_string(part + 1) + path.extension().string();
}

std::filesystem::path write_pvtu_index(const std::filesystem::path& path, std::int32_t k,
                                       bool node_depth) {
  std::string x =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"PUnstructuredGrid\" version=\"1.0\" "
      "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n  <PUnstructuredGrid "
      "GhostLevel=\"0\">\n"
      "    <PPoints><PDataArray type=\"Float64\" NumberOfComponents=\"3\"/></PPoints>\n"
      "    <PCellData><PDataArray type=\"Float64\" Name=\"scaled_jacobian\"/>"
      "<PDataArray type=\"Int32\" Name=\"part\"/></PCellData>\n"
      "    <PPointData><PDataArray type=\"Int32\" Name=\"boundary_tag\"/>";
  if (node_depth) x += "<PDataArray type=\"Float64\" Name=\"depth\"/>";
  x += "</PPointData>\n";
  for (std::int32_t p = 0; p < k; ++p)
    x += fmt::format("    <Piece Source=\"{}\"/>\n", part_file_name(path, p).filename().string());
  x += "  </PUnstructuredGrid>\n</VTKFile>\n";
  const std::filesystem::path index = (path.parent_path() / path.stem()).string() + ".pvtu";
  write_file_atomically(
      index, [&](std::ostream& os) { os << x; }, false);
  return index;
}

std::vector<std::filesystem::path> write_mesh_parts(const QuadMesh& mesh,
                                                    const std::filesystem::path& path,
                                                    MshFormat format,
                                                    const ModelGridOptions& model) {
  std::int32_t k = 0;
  for (const auto p : mesh.quad_part) k = std::max(k, p + 1);
  std::vector<std::filesystem::path> files;
  for (std::int32_t p = 0; p < k; ++p) {
    const auto file = part_file_name(path, p);
    write_mesh(extract_part(mesh, p), file, format, model);
    files.push_back(file);
  }
  if (path.extension().string() == ".vtu") files.push_back(write_pvtu_index(path, k, bool(model.depth)));
  return files;
}

}  // namespace paraquad
