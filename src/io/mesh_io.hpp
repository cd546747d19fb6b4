// paraquad — quad mesh files: Gmsh MSH (4.1 ASCII/binary, 2.2), VTK XML .vtu, and the
// coastal models' grids (SCHISM .gr3, ADCIRC .14, SMS .2dm).
#pragma once

#include <filesystem>
#include <vector>

#include "io/mesh_sections.hpp"
#include "quadmesh/quad_mesh.hpp"

namespace paraquad {

enum class MshFormat { v41_ascii, v41_binary, v22_ascii };

/// Writes `mesh` as Gmsh MSH. One plane surface entity (tag 1) in physical surface 1
/// "domain", holding every node and the quads (type 3); every boundary edge as a line
/// element (type 1) on a curve entity per (ring, maximal run of equal tag) in boundary_edges
/// order (a run that wraps around the start of a closed ring is one curve), and one
/// physical curve per boundary tag ("boundary_<tag>"). Node and element tags are 1..n, in
/// vertex and (lines, then quads) order. Coordinates are written in their shortest
/// round-trip form (ASCII) or as raw doubles (binary): reading gives them back bitwise.
/// When the mesh has no boundary_edges they are derived from the quads: the edges used by
/// exactly one quad, in that quad's orientation, all tag 1, ring 0.
/// Written to a temporary file and renamed: a failure leaves no file. Throws InternalError
/// (also for a mesh that cannot be written: vertex ids out of range, a non-finite
/// coordinate, a boundary tag <= 0).
void write_msh(const QuadMesh& mesh, const std::filesystem::path& path,
               MshFormat format = MshFormat::v41_ascii);

/// Writes `mesh` as VTK XML UnstructuredGrid, appended raw binary (UInt64 headers), with
/// cell data "scaled_jacobian" (Float64) and "part" (Int32, 0 when quad_part is empty) and
/// point data "boundary_tag" (Int32: vertex_tag, or when it is empty the tags of the
/// boundary edges at their vertices, else 0). Atomic like write_msh.
void write_vtu(const QuadMesh& mesh, const std::filesystem::path& path);

/// Writes by extension: .msh (as `format`), .vtu, or a coastal model grid: .gr3 (SCHISM
/// hgrid.gr3: `id 4 n1..n4` quads), .14 (ADCIRC fort.14: each quad as two triangles split
/// along its shorter diagonal) or .2dm (SMS: ND, E4Q, NS). In the model grids node ids are
/// 1-based, the depth column from `model.depth` (or 0); the boundary loops are land
/// boundaries (SCHISM/ADCIRC flag 0 for an outer loop, 1 for an island; the mainland loops
/// first; fort.14 repeats a loop's first node at its end, as ADCIRC asks of closed
/// boundaries; .2dm: one closed node string per loop) except their runs of edges tagged
/// `model.open_tag`, which are open boundary segments. With `model.depth`, .msh gets the
/// node data "depth" ($NodeData after $Elements) and .vtu the point data "depth" (Float64).
/// Every node's depth is sampled before anything is written (a node without one: its
/// InputError, and no file). Atomic like write_msh. Returns what the file holds (the
/// report's `output`). Throws InputError for another extension.
MeshFileSummary write_mesh(const QuadMesh& mesh, const std::filesystem::path& path,
                           MshFormat format = MshFormat::v41_ascii,
                           const ModelGridOptions& model = {});

/// Writes `mesh` as UGRID-1.0 netCDF (.nc, netCDF 64-bit offset format; Delft3D-FM's names):
/// the topology variable `mesh2d` (cf_role mesh_topology), mesh2d_node_x/y, mesh2d_face_nodes
/// (faces × 4, counter-clockwise), mesh2d_edge_nodes (every edge once, by lower then higher
/// node id), mesh2d_face_x/y (centroids), ids with start_index 1; mesh2d_node_z, the bed
/// level (minus `model.depth`'s node depths, 0 without); the boundary as
/// mesh2d_boundary_nodes (boundary_node_connectivity: the edges of the model grids'
/// segments, in their order) with mesh2d_boundary_type (0 mainland, 1 island, 2 open) and
/// mesh2d_boundary_segment; the CRS as a grid-mapping variable (crs_wkt, EPSG code); the
/// global Conventions "CF-1.8 UGRID-1.0". Written through libnetcdf in the GDAL module into
/// a temporary file renamed onto `path`. Throws InputError for more than 2^31 - 1 nodes or
/// for a node without a depth (before anything is written), InternalError on a failure.
MeshFileSummary write_ugrid(const QuadMesh& mesh, const std::filesystem::path& path,
                            const ModelGridOptions& model = {});

/// Throws InputError (naming the file and the extensions written) unless write_mesh can
/// write `path`: checked before meshing, so that a run does not end in that error.
void check_mesh_path(const std::filesystem::path& path);

/// The quads of one part (quad_part == part) as a mesh of their own: vertices renumbered
/// in increasing global order, region-boundary edges of the part kept.
QuadMesh extract_part(const QuadMesh& mesh, std::int32_t part);

/// --split: one file per part, STEM_N.EXT for part N-1 (Gmsh's convention for partitioned
/// meshes), written as write_mesh writes (with `model`'s depths and open tag); for .vtu also
/// STEM.pvtu listing the pieces. Returns the files written.
std::vector<std::filesystem::path> write_mesh_parts(const QuadMesh& mesh,
                                                    const std::filesystem::path& path,
                                                    MshFormat format = MshFormat::v41_ascii,
                                                    const ModelGridOptions& model = {});

/// The file of part `part` for --split: STEM_N.EXT with N = part + 1.
std::filesystem::path part_file_name(const std::filesystem::path& path, std::int32_t part);

/// Writes STEM.pvtu listing the pieces STEM_1.vtu .. STEM_k.vtu (atomically), with the
/// point data "depth" when `node_depth`; returns it.
std::filesystem::path write_pvtu_index(const std::filesystem::path& path, std::int32_t k,
                                       bool node_depth = false);

/// Reads a Gmsh MSH file (4.1 or 2.x, ASCII or binary, either byte order): its 4-node
/// quads become quads, other 2D elements are counted in n_non_quad_elements, 2-node line
/// elements become boundary_edges (tag: the first physical tag of their entity in 4.1, the
/// physical tag in 2.x; else the entity tag), points and other elements are ignored.
/// Vertices are numbered 0.. in increasing node tag order (Gmsh keeps tags when it
/// re-saves a file, not always the order); z is dropped. vertex_tag: 0 off the boundary,
/// else the tag of the boundary edge leaving the vertex (of one entering it if none
/// leaves). boundary_edge_ring: the connected component of the boundary edges, numbered in
/// order of appearance. quad_part: all 0. Throws InputError "FILE: line N: what" (in binary
/// data "FILE: byte N: what") on a malformed or unsupported file.
QuadMesh read_msh(const std::filesystem::path& path);

}  // namespace paraquad
