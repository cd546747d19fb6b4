// paraquad — quad mesh files: Gmsh MSH (4.1 ASCII/binary, 2.2) and VTK XML .vtu.
#pragma once

#include <filesystem>

#include "quadmesh/quad_mesh.hpp"

namespace paraquad {

enum class MshFormat { v41_ascii, v41_binary, v22_ascii };

/// Writes `mesh` as Gmsh MSH. One plane surface entity (tag 1) in physical surface 1
/// "domain"; every boundary edge as a line element on a curve entity per (ring, run of
/// equal tag), and one physical curve per boundary tag ("boundary_<tag>"). When the mesh
/// has no boundary_edges they are derived from the quads (edges used once, tag 1).
/// Written to a temporary file and renamed: a failure leaves no file. Throws InternalError.
void write_msh(const QuadMesh& mesh, const std::filesystem::path& path,
               MshFormat format = MshFormat::v41_ascii);

/// Writes `mesh` as VTK XML UnstructuredGrid, appended raw binary (UInt64 headers), with
/// cell data "scaled_jacobian" (Float64) and "part" (Int32). Atomic like write_msh.
void write_vtu(const QuadMesh& mesh, const std::filesystem::path& path);

/// Writes by extension: .msh (as `format`) or .vtu. Throws InputError for another extension.
void write_mesh(const QuadMesh& mesh, const std::filesystem::path& path,
                MshFormat format = MshFormat::v41_ascii);

/// Reads a Gmsh MSH file (4.1 or 2.2, ASCII or binary): its 4-node quads become quads,
/// other 2D elements are counted in n_non_quad_elements, line elements become
/// boundary_edges (tag: their physical tag, else their entity tag). Throws InputError
/// naming the file and the line (or byte offset) on a malformed file.
QuadMesh read_msh(const std::filesystem::path& path);

}  // namespace paraquad
