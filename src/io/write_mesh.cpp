// paraquad — write_mesh: picks the mesh writer from the file extension.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <string>

#include "core/error.hpp"
#include "io/mesh_io.hpp"

namespace paraquad {

void write_mesh(const QuadMesh& mesh, const std::filesystem::path& path, MshFormat format) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".msh") {
    write_msh(mesh, path, format);
  } else if (ext == ".vtu") {
    write_vtu(mesh, path);
  } else {
    throw InputError(fmt::format("{}: unsupported mesh file extension '{}' (use .msh or .vtu)",
                                 path.string(), ext));
  }
}

}  // namespace paraquad
