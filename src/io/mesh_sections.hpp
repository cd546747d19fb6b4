// paraquad — mesh files as a sequence of sections, so that a mesh spread over processes can be
// written piece by piece: header sections depend only on an outline of the whole mesh; vertex
// and quad sections hold one record per vertex (per quad), so any run of consecutive
// vertices (quads) can be formatted on its own and the pieces, put end to end, give exactly
// the bytes of the one-process writers (write_msh and write_vtu are built from these).
#pragma once

#include <fmt/compile.h>
#include <fmt/format.h>

#include <array>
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

enum class MeshFileFormat { msh41_ascii, msh41_binary, msh22_ascii, vtu };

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

/// The sections of a file of `format`, in file order.
std::vector<FileSection> mesh_file_sections(MeshFileFormat format);

/// Formats header section `id`.
void format_header_section(MeshFileFormat format, int id, const MeshOutline& outline,
                           ChunkedOut& out);

/// Formats vertex section `id` for the vertices first .. first + coords.size() - 1 (`tags`:
/// their boundary tags, used by .vtu). Throws InternalError on a non-finite coordinate.
void format_vertex_section(MeshFileFormat format, int id, const MeshOutline& outline,
                           std::int64_t first, std::span<const Point> coords,
                           std::span<const std::int32_t> tags, ChunkedOut& out);

/// Formats quad section `id` for the quads first .. first + quads.size() - 1 (global vertex
/// ids); `part` (empty: all 0) and `sj` (their scaled Jacobians) are used by .vtu. Throws
/// InternalError on a vertex id out of range.
void format_quad_section(MeshFileFormat format, int id, const MeshOutline& outline,
                         std::int64_t first, std::span<const std::array<std::int64_t, 4>> quads,
                         std::span<const std::int32_t> part, std::span<const double> sj,
                         ChunkedOut& out);

/// Writes a whole mesh held by one process through the sections above (`out` gets every
/// byte; it is flushed at the end).
void format_mesh_file(MeshFileFormat format, const QuadMesh& mesh, ChunkedOut& out);

/// Per-vertex boundary tag as .vtu writes it: vertex_tag, else one derived from the boundary
/// edges (edge tag on both end vertices), else 0 everywhere.
std::vector<std::int32_t> vtu_vertex_tags(const QuadMesh& mesh);

}  // namespace paraquad
