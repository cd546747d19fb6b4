// paraquad — the per-format halves of io/mesh_sections.hpp (MSH in mesh_msh.cpp, VTU in
// mesh_vtu.cpp), dispatched by mesh_sections.cpp.
#pragma once

#include "io/mesh_sections.hpp"

namespace paraquad::detail {

/// MSH 4.1 (ASCII/binary) and 2.2 sections: headers 0..2, vertex sections 0 (4.1: node
/// tags) and 1 (4.1: coordinates; 2.2: node lines), quad section 0.
void msh_header_section(MeshFileFormat format, int id, const MeshOutline& outline, ChunkedOut& out);
/// See msh_header_section.
void msh_vertex_section(MeshFileFormat format, int id, std::int64_t first,
                        std::span<const Point> coords, std::span<const double> depth,
                        ChunkedOut& out);
/// See msh_header_section.
void msh_quad_section(MeshFileFormat format, const MeshOutline& outline, std::int64_t first,
                      std::span<const std::array<std::int64_t, 4>> quads, ChunkedOut& out);

/// VTU sections: header 0 (the XML and the first array's size), headers 1..6 (the next
/// array's size), header 7 (the closing tags); vertex sections 0 (boundary_tag) and 1
/// (points); quad sections 0 (scaled_jacobian), 1 (part), 2 (connectivity), 3 (offsets),
/// 4 (types).
void vtu_header_section(int id, const MeshOutline& outline, ChunkedOut& out);
/// See vtu_header_section.
void vtu_vertex_section(int id, std::int64_t first, std::span<const Point> coords,
                        std::span<const std::int32_t> tags, std::span<const double> depth,
                        ChunkedOut& out);
/// See vtu_header_section.
void vtu_quad_section(int id, const MeshOutline& outline, std::int64_t first,
                      std::span<const std::array<std::int64_t, 4>> quads,
                      std::span<const std::int32_t> part, std::span<const double> sj,
                      ChunkedOut& out);

/// SCHISM hgrid.gr3, ADCIRC fort.14 and SMS .2dm (mesh_model.cpp): header 0 (title and
/// counts; .2dm: MESH2D), vertex section 0 (node lines, the depths given or 0), quad section 0 (element
/// lines; fort.14: two triangles per quad), header 1 (the boundary blocks: every loop a land
/// boundary, mainland 0 or island 1; .2dm: one node string per loop).
void model_header_section(MeshFileFormat format, int id, const MeshOutline& outline,
                          ChunkedOut& out);
/// See model_header_section.
void model_vertex_section(MeshFileFormat format, std::int64_t first,
                          std::span<const Point> coords, std::span<const double> depth,
                          ChunkedOut& out);
/// See model_header_section.
void model_quad_section(MeshFileFormat format, const MeshOutline& outline, std::int64_t first,
                        std::span<const std::array<std::int64_t, 4>> quads,
                        std::span<const std::uint8_t> split_13, ChunkedOut& out);
/// The outline's loops and loop_island from its edges (`boundary`: the boundary vertices'
/// coordinates by id). Throws InternalError when the edges do not close into loops.
void boundary_loops(const QuadMesh& boundary, MeshOutline& outline);

/// One boundary segment of a model grid: open, or land (flag 0 mainland, 1 island); a whole
/// loop (`closed`: its nodes once, the last joined to the first) or a run of its edges
/// (nodes from the run's first to its last, both included: the next segment starts there).
struct ModelSegment {
  bool open = false;
  int flag = 0;
  bool closed = false;
  std::vector<std::int64_t> nodes;
};

/// The outline's loops cut into segments, in model order: open segments, then mainland,
/// then island (each in loop order, a cut loop from the start of an open run).
std::vector<ModelSegment> model_segments(const MeshOutline& outline);

}  // namespace paraquad::detail
