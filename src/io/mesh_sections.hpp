// paraquad — mesh files as a sequence of sections, so that a mesh spread over processes can be
// written piece by piece: header sections depend only on an outline of the whole mesh; vertex
// and quad sections hold one record per vertex (per quad), so any run of consecutive
// vertices (quads) can be formatted on its own and the pieces, put end to end, give exactly
// the bytes of the one-process writers (write_msh and write_vtu are built from these).
#pragma once

#include <fmt/compile.h>
#include <fmt/format.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <string>
#include <cstdint>
#include <functional>
#include <span>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/geometry.hpp"
#include "quadmesh/quad_mesh.hpp"

namespace paraquad {

/// The mesh file formats: Gmsh MSH, VTK XML, and the coastal models' grids (SCHISM
/// hgrid.gr3, ADCIRC fort.14, SMS .2dm).
/// ugrid (UGRID-1.0 netCDF) is not written as sections: write_ugrid (mesh_io.hpp) writes it
/// through libnetcdf, from the whole mesh.
enum class MeshFileFormat {
  msh41_ascii,
  msh41_binary,
  msh22_ascii,
  vtu,
  gr3,
  adcirc14,
  sms2dm,
  ugrid
};

/// Output staged in a memory buffer and handed to `sink` in large chunks: formatting 10^7
/// elements through iostream operators would dominate the run time.
class ChunkedOut {
 public:
  using Sink = std::function<void(const char*, std::size_t)>;
  explicit ChunkedOut(Sink sink) : sink_(std::move(sink)) {}
  ChunkedOut(const ChunkedOut&) = delete;
  ChunkedOut& operator=(const ChunkedOut&) = delete;
  ~ChunkedOut() = default;

  template <typename... Args>
  void text(fmt::format_string<Args...> f, Args&&... args) {
    fmt::format_to(fmt::appender(buf_), f, std::forward<Args>(args)...);
    maybe_flush();
  }
  /// For the per-node and per-element lines: a FMT_COMPILE format is parsed at compile
  /// time, which matters at 10^7 lines.
  template <typename S, typename... Args>
  void line(const S& compiled, const Args&... args) {
    fmt::format_to(fmt::appender(buf_), compiled, args...);
    maybe_flush();
  }
  void raw(std::string_view s) {
    buf_.append(s.data(), s.data() + s.size());
    maybe_flush();
  }
  /// Native byte order (the MSH binary header's int 1 lets readers detect it).
  template <typename T>
  void bin(T v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const char* p = reinterpret_cast<const char*>(&v);
    buf_.append(p, p + sizeof(T));
    maybe_flush();
  }
  /// Hands everything buffered to the sink.
  void flush() {
    if (buf_.size()) sink_(buf_.data(), buf_.size());
    buf_.clear();
  }

 private:
  void maybe_flush() {
    if (buf_.size() >= kChunk) flush();
  }
  static constexpr std::size_t kChunk = std::size_t{1} << 20;
  Sink sink_;
  fmt::memory_buffer buf_;
};

/// Node depths (metres, positive down) at a batch of points, written into the span of the
/// same size; returns how many took a value searched around them (io/size_raster.hpp's
/// node_depth_sampler). May throw InputError (a node without a depth).
using NodeDepthFunction = std::function<std::int64_t(std::span<const Point>, std::span<double>)>;

/// What a mesh file takes beyond the mesh: node depths (empty: none; the model grids write
/// 0, .msh and .vtu no depth data) and the boundary tag of the model grids' open boundary
/// edges (0: none, every edge land).
struct ModelGridOptions {
  NodeDepthFunction depth;
  std::int32_t open_tag = 0;
  /// The CRS of the coordinates written when it is not the mesh's (--output-crs: the
  /// caller transformed them), for the files that name it (.gr3 title, .nc grid mapping).
  std::string crs;
};

/// One boundary curve entity of an MSH file: the edges order[first .. first + count).
struct MeshCurve {
  std::int32_t tag = 0;
  std::size_t first = 0, count = 0;
  Box box;
};

/// What the header sections need of the whole mesh.
struct MeshOutline {
  std::int64_t n_vertices = 0, n_quads = 0;
  Box box;                                         ///< of every vertex ({0,0,0,0} for no vertex)
  std::vector<std::array<std::int64_t, 2>> edges;  ///< boundary edges, as the writers emit them
  std::vector<std::int32_t> tag, ring;             ///< per boundary edge
  std::vector<MeshCurve> curves;                   ///< MSH curve entities
  std::vector<std::size_t> order;                  ///< edge ids, curve by curve
  /// The boundary as closed loops of vertex ids (each vertex once, in the edges' direction,
  /// from the first edge of the loop in edge order), for the model grids' boundary blocks.
  std::vector<std::vector<std::int64_t>> loops;
  std::vector<std::uint8_t> loop_island;  ///< per loop: 1 clockwise (a hole), 0 outer
  std::vector<std::vector<std::int32_t>> loop_tag;  ///< per loop: the tag of each edge
  /// The boundary tag that marks open (ocean) boundary edges in the model grids; 0: none.
  std::int32_t open_tag = 0;
  /// Whether the file carries node depths: .msh as node data "depth", .vtu as point data
  /// "depth" (the model grids always have their depth column).
  bool node_depth = false;
  std::string crs;                        ///< the mesh's, for the model grids' title line
};

/// The outline of a mesh of `n_vertices` vertices and `n_quads` quads whose vertices lie in
/// `box`: `boundary` holds the coordinates of (at least) the boundary vertices by vertex id
/// and the boundary edges with tags and rings (derived from its quads when it has none, as
/// write_msh documents). Throws InternalError for edges out of range or a tag <= 0.
MeshOutline mesh_outline(const QuadMesh& boundary, std::int64_t n_vertices, std::int64_t n_quads,
                         Box box);

enum class SectionKind { header, vertices, quads };
struct FileSection {
  SectionKind kind;
  int id;  ///< which section of its kind, for the format_* functions
};

/// The sections of a file of `format`, in file order; `node_depth`: with the node depths'
/// sections (.msh, .vtu; MeshOutline::node_depth).
std::vector<FileSection> mesh_file_sections(MeshFileFormat format, bool node_depth = false);

/// Formats header section `id`.
void format_header_section(MeshFileFormat format, int id, const MeshOutline& outline,
                           ChunkedOut& out);

/// Formats vertex section `id` for the vertices first .. first + coords.size() - 1 (`tags`:
/// their boundary tags, used by .vtu; `depth`: their depths, used by the model grids (empty
/// for 0) and by the depth sections of .msh and .vtu). Throws InternalError on a non-finite coordinate.
void format_vertex_section(MeshFileFormat format, int id, const MeshOutline& outline,
                           std::int64_t first, std::span<const Point> coords,
                           std::span<const std::int32_t> tags, std::span<const double> depth,
                           ChunkedOut& out);

/// Formats quad section `id` for the quads first .. first + quads.size() - 1 (global vertex
/// ids); `part` (empty: all 0) and `sj` (their scaled Jacobians) are used by .vtu,
/// `split_13` (shorter_diagonal_13) by fort.14. Throws InternalError on a vertex id out of
/// range.
void format_quad_section(MeshFileFormat format, int id, const MeshOutline& outline,
                         std::int64_t first, std::span<const std::array<std::int64_t, 4>> quads,
                         std::span<const std::int32_t> part, std::span<const double> sj,
                         std::span<const std::uint8_t> split_13, ChunkedOut& out);

/// Per quad: 1 when its diagonal 1–3 is shorter than 0–2 (fort.14 splits each quad into two
/// triangles along the shorter one; a tie splits along 0–2). `at` gives a vertex's point.
std::vector<std::uint8_t> shorter_diagonal_13(std::span<const std::array<std::int64_t, 4>> quads,
                                              const std::function<Point(std::int64_t)>& at);

/// Whether `format` is a coastal model grid (its outline needs add_model_grid_boundary).
inline bool is_model_grid(MeshFileFormat format) {
  return format == MeshFileFormat::gr3 || format == MeshFileFormat::adcirc14 ||
         format == MeshFileFormat::sms2dm;
}

/// What a model grid's outline needs beyond mesh_outline's: its loops, loop_island and
/// loop_tag from its edges (`boundary`: the boundary vertices' coordinates by id) and the
/// open tag. Throws InternalError when the edges do not close into loops.
void add_model_grid_boundary(const QuadMesh& boundary, std::int32_t open_tag,
                             MeshOutline& outline);

/// What a mesh file holds, for the report's `output` block.
struct MeshFileSummary {
  /// "msh", "vtu", "schism-gr3", "adcirc-fort14", "sms-2dm" or "ugrid-netcdf"
  std::string format;
  std::int64_t nodes = 0, elements = 0;  ///< as written (fort.14: triangles)
  std::int64_t edges = 0;                ///< UGRID: the edges written (0 for the others)
  std::int64_t quads_split = 0;          ///< fort.14: quads written as two triangles each
  /// The model grids' and UGRID's boundary segments and their edges, by type; 0 for .msh
  /// and .vtu.
  std::int64_t mainland_segments = 0, island_segments = 0, open_segments = 0;
  std::int64_t mainland_edges = 0, island_edges = 0, open_edges = 0;
  /// Node depths (any format, with a depth function): their range, and how many nodes took
  /// a value found by the search around them (node_depths, before anything is written).
  bool depth = false;
  double depth_min = 0.0, depth_max = 0.0;
  std::int64_t depth_searched = 0;
};

/// The depths over some points, for the report.
struct DepthFigures {
  double min = INFINITY, max = -INFINITY;
  std::int64_t searched = 0;  ///< points whose depth was searched around them
};

/// `depth` at every point of `points` (in batches), its figures added to `figures`. Throws
/// what `depth` throws (InputError: a node without a depth): run before writing, so that
/// such a node stops the run with exit 2 and no file.
std::vector<double> node_depths(const NodeDepthFunction& depth, std::span<const Point> points,
                                DepthFigures& figures);

/// A whole mesh held by one process, ready to write: every node's depth (sampled first, so
/// that a node without one stops the run before any byte is written; empty without
/// model.depth), and its outline (box of every vertex; with the model grids' loops and open
/// tag when `boundary_segments`).
struct PreparedMeshFile {
  DepthFigures depths;
  std::vector<double> depth;
  MeshOutline outline;
};
PreparedMeshFile prepare_mesh_file(const QuadMesh& mesh, const ModelGridOptions& model,
                                   bool boundary_segments);

/// `depths` into the summary (its depth flag set).
void add_depth_figures(const DepthFigures& depths, MeshFileSummary& summary);

/// The summary of a file of `format` written from `outline` (with its loops for a model grid).
MeshFileSummary mesh_file_summary(MeshFileFormat format, const MeshOutline& outline);

/// The format a mesh file's extension asks for (.msh as `msh`, .vtu, .gr3, .14, .2dm, any
/// case). Throws InputError naming the file for another extension.
MeshFileFormat mesh_file_format(const std::filesystem::path& path, MeshFileFormat msh);

/// Writes a whole mesh held by one process through the sections above (`out` gets every
/// byte; it is flushed at the end). Returns what the file holds.
MeshFileSummary format_mesh_file(MeshFileFormat format, const QuadMesh& mesh, ChunkedOut& out,
                                 const ModelGridOptions& model = {});

/// Per-vertex boundary tag as .vtu writes it: vertex_tag, else one derived from the boundary
/// edges (edge tag on both end vertices), else 0 everywhere.
std::vector<std::int32_t> vtu_vertex_tags(const QuadMesh& mesh);

}  // namespace paraquad
