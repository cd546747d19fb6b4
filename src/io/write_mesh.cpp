// paraquad — write_mesh: picks the mesh writer from the file extension.
#include "core/atomic_file.hpp"
#include "io/mesh_io.hpp"
#include "io/mesh_sections.hpp"

namespace paraquad {

MeshFileSummary write_mesh(const QuadMesh& mesh, const std::filesystem::path& path,
                           MshFormat format, const ModelGridOptions& model) {
  const MeshFileFormat msh = format == MshFormat::v41_ascii    ? MeshFileFormat::msh41_ascii
                             : format == MshFormat::v41_binary ? MeshFileFormat::msh41_binary
                                                               : MeshFileFormat::msh22_ascii;
  const MeshFileFormat f = mesh_file_format(path, msh);
  if (f == MeshFileFormat::ugrid) return write_ugrid(mesh, path, model);
  MeshFileSummary summary;
  // The same bytes as write_msh and write_vtu, which are this with their format.
  write_file_atomically(path, [&](std::ostream& out) {
    ChunkedOut o(
        [&](const char* p, std::size_t n) { out.write(p, static_cast<std::streamsize>(n)); });
    summary = format_mesh_file(f, mesh, o, model);
  });
  return summary;
}

void check_mesh_path(const std::filesystem::path& path) {
  (void)mesh_file_format(path, MeshFileFormat::msh41_ascii);
}

}  // namespace paraquad
