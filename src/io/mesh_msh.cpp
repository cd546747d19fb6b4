// paraquad — Gmsh MSH writer (4.1 ASCII/binary, 2.2 ASCII) and reader (4.1, 2.x; ASCII and
// binary). Layout follows the Gmsh 4.8 reference manual, "MSH file format"; the reader was
// checked against files written by Gmsh 4.8.4 itself.
#include <fcntl.h>
#include <fmt/compile.h>
#include <fmt/format.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <numeric>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/mesh_io.hpp"
#include "io/mesh_sections.hpp"
#include "io/mesh_sections_detail.hpp"
#include "io/read_text_file.hpp"

namespace paraquad {

namespace {

// ---------------------------------------------------------------------------------------
// Writing (as sections: see io/mesh_sections.hpp)
// ---------------------------------------------------------------------------------------

/// Edges used by exactly one quad, in that quad's orientation and in quad order. Linear
/// time: half-edges are bucketed by their smaller vertex (a counting sort), so that each
/// edge is looked up among the few edges of one vertex instead of in a hash table.
std::vector<std::array<std::int64_t, 2>> derive_boundary_edges(const QuadMesh& mesh) {
  const auto n = static_cast<std::size_t>(mesh.n_vertices());
  std::vector<std::int64_t> start(n + 1, 0);
  for (const auto& q : mesh.quads)
    for (int k = 0; k < 4; ++k)
      ++start[static_cast<std::size_t>(std::min(q[k], q[(k + 1) % 4])) + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<std::int64_t> other(static_cast<std::size_t>(start[n]));
  {
    std::vector<std::int64_t> fill(start.begin(), start.end() - 1);
    for (const auto& q : mesh.quads)
      for (int k = 0; k < 4; ++k) {
        const auto a = q[k], b = q[(k + 1) % 4];
        other[static_cast<std::size_t>(fill[static_cast<std::size_t>(std::min(a, b))]++)] =
            std::max(a, b);
      }
  }
  std::vector<std::array<std::int64_t, 2>> edges;
  for (const auto& q : mesh.quads)
    for (int k = 0; k < 4; ++k) {
      const auto a = q[k], b = q[(k + 1) % 4];
      const auto lo = static_cast<std::size_t>(std::min(a, b));
      const auto hi = std::max(a, b);
      const auto uses = std::count(other.begin() + start[lo], other.begin() + start[lo + 1], hi);
      if (uses == 1) edges.push_back({a, b});
    }
  return edges;
}

/// Splits the boundary into curves: one per (ring, maximal run of equal tag) in edge order.
/// When a ring is contiguous and closed and its last run has the tag of its first run, the
/// two are one run across the ring's start: they become one curve (last run's edges first,
/// so the curve's edges still follow each other). `o.order` receives the edge ids curve by
/// curve.
void make_curves(const QuadMesh& mesh, MeshOutline& o) {
  struct Run {
    std::int32_t ring, tag;
    std::size_t first, count;
  };
  std::vector<Run> runs;
  for (std::size_t e = 0; e < o.edges.size(); ++e) {
    if (!runs.empty() && runs.back().ring == o.ring[e] && runs.back().tag == o.tag[e])
      ++runs.back().count;
    else
      runs.push_back({o.ring[e], o.tag[e], e, 1});
  }
  // Which rings appear in one contiguous stretch of runs: only those may wrap around.
  std::map<std::int32_t, int> stretches;
  for (std::size_t r = 0; r < runs.size(); ++r)
    if (r == 0 || runs[r - 1].ring != runs[r].ring) ++stretches[runs[r].ring];

  auto& order = o.order;
  order.clear();
  order.reserve(o.edges.size());
  std::vector<bool> absorbed(runs.size(), false);
  for (std::size_t r = 0; r < runs.size(); ++r) {
    if (absorbed[r]) continue;
    MeshCurve c;
    c.tag = runs[r].tag;
    c.first = order.size();
    const bool ring_start = r == 0 || runs[r - 1].ring != runs[r].ring;
    if (ring_start && stretches[runs[r].ring] == 1) {
      std::size_t last = r;
      while (last + 1 < runs.size() && runs[last + 1].ring == runs[r].ring) ++last;
      const auto first_edge = o.edges[runs[r].first];
      const auto last_edge = o.edges[runs[last].first + runs[last].count - 1];
      if (last != r && runs[last].tag == runs[r].tag && last_edge[1] == first_edge[0]) {
        for (std::size_t k = 0; k < runs[last].count; ++k) order.push_back(runs[last].first + k);
        absorbed[last] = true;
      }
    }
    for (std::size_t k = 0; k < runs[r].count; ++k) order.push_back(runs[r].first + k);
    c.count = order.size() - c.first;
    for (std::size_t k = c.first; k < c.first + c.count; ++k)
      for (auto v : o.edges[order[k]]) c.box.add(mesh.coords[static_cast<std::size_t>(v)]);
    o.curves.push_back(c);
  }
}

std::vector<std::int32_t> distinct_tags(const MeshOutline& o) {
  std::vector<std::int32_t> tags = o.tag;
  std::sort(tags.begin(), tags.end());
  tags.erase(std::unique(tags.begin(), tags.end()), tags.end());
  return tags;
}

void check_finite(std::int64_t v, Point p) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y))
    throw InternalError(fmt::format("mesh writer: vertex {} has a non-finite coordinate", v));
}

void check_quad(std::int64_t q, const std::array<std::int64_t, 4>& quad, std::int64_t n) {
  for (auto v : quad)
    if (v < 0 || v >= n)
      throw InternalError(fmt::format(
          "mesh writer: quad {} references vertex {}, but the mesh has {} vertices", q, v, n));
}

void write_physical_names(ChunkedOut& o, const std::vector<std::int32_t>& tags) {
  o.text("$PhysicalNames\n{}\n", tags.size() + 1);
  for (auto t : tags) o.text("1 {} \"boundary_{}\"\n", t, t);
  o.raw("2 1 \"domain\"\n$EndPhysicalNames\n");
}

/// The number formatting of the MSH 4.1 headers, ASCII or binary.
struct Msh41Fields {
  ChunkedOut& o;
  bool binary;
  void sz(std::size_t v) {
    if (binary)
      o.bin<std::uint64_t>(v);
    else
      o.text("{} ", v);
  }
  void in(std::int32_t v) {
    if (binary)
      o.bin<std::int32_t>(v);
    else
      o.text("{} ", v);
  }
  void dbl(double v) {
    if (binary)
      o.bin<double>(v);
    else
      o.text("{} ", v);
  }
  void eol() {
    if (!binary) o.raw("\n");
  }
  // Binary payloads are followed by a newline before the $End line, as Gmsh writes them.
  void end_section(std::string_view name) { o.text("{}$End{}\n", binary ? "\n" : "", name); }
};

/// The header of the node depths' $NodeData (the same in 4.1 and 2.2, ASCII even in a
/// binary file): one string tag (the view's name), one real tag (time 0), three integer tags
/// (time step 0, 1 component, one value per node).
void node_data_header(const MeshOutline& ol, ChunkedOut& o) {
  o.text("$NodeData\n1\n\"depth\"\n1\n0\n3\n0\n1\n{}\n", ol.n_vertices);
}

/// The node depths' records of vertices first ..: "tag value" (ASCII), or an int tag and a
/// double (binary, as Gmsh writes node data).
void node_data_records(bool binary, std::int64_t first, std::span<const double> depth,
                       ChunkedOut& o) {
  for (std::size_t i = 0; i < depth.size(); ++i) {
    const auto tag = first + static_cast<std::int64_t>(i) + 1;
    if (!std::isfinite(depth[i]))
      throw InternalError(fmt::format("msh writer: node {} has a non-finite depth", tag));
    if (binary) {
      if (tag > std::numeric_limits<std::int32_t>::max())
        throw InternalError(fmt::format(
            "msh writer: node {} cannot carry data in a binary MSH file (int node tags)", tag));
      o.bin<std::int32_t>(static_cast<std::int32_t>(tag)), o.bin<double>(depth[i]);
    } else {
      o.line(FMT_COMPILE("{} {}\n"), tag, depth[i]);
    }
  }
}

void msh41_header(int id, const MeshOutline& ol, bool binary, ChunkedOut& o) {
  Msh41Fields f{o, binary};
  const auto nv = static_cast<std::size_t>(ol.n_vertices);
  const auto nq = static_cast<std::size_t>(ol.n_quads);
  const auto ne = ol.edges.size();
  const auto& curves = ol.curves;
  if (id == 0) {
    o.raw("$MeshFormat\n");
    if (binary) {
      o.raw("4.1 1 8\n");
      o.bin<std::int32_t>(1);
      o.raw("\n");
    } else {
      o.raw("4.1 0 8\n");
    }
    o.raw("$EndMeshFormat\n");
    write_physical_names(o, distinct_tags(ol));

    o.raw("$Entities\n");
    f.sz(0), f.sz(curves.size()), f.sz(1), f.sz(0), f.eol();
    for (std::size_t c = 0; c < curves.size(); ++c) {
      const auto& k = curves[c];
      f.in(static_cast<std::int32_t>(c + 1));
      f.dbl(k.box.xmin), f.dbl(k.box.ymin), f.dbl(0), f.dbl(k.box.xmax), f.dbl(k.box.ymax),
          f.dbl(0);
      f.sz(1), f.in(k.tag), f.sz(0), f.eol();
    }
    const Box& box = ol.box;
    f.in(1);
    f.dbl(box.xmin), f.dbl(box.ymin), f.dbl(0), f.dbl(box.xmax), f.dbl(box.ymax), f.dbl(0);
    f.sz(1), f.in(1), f.sz(curves.size());
    for (std::size_t c = 0; c < curves.size(); ++c) f.in(static_cast<std::int32_t>(c + 1));
    f.eol();
    f.end_section("Entities");

    // Every node on the surface entity: simpler than splitting them among curves, and both
    // Gmsh and meshio look nodes up by tag regardless of their entity.
    o.raw("$Nodes\n");
    f.sz(nv > 0 ? 1 : 0), f.sz(nv), f.sz(nv > 0 ? 1 : 0), f.sz(nv), f.eol();
    if (nv > 0) f.in(2), f.in(1), f.in(0), f.sz(nv), f.eol();
  } else if (id == 1) {
    f.end_section("Nodes");
    o.raw("$Elements\n");
    const std::size_t n_blocks = curves.size() + (nq > 0 ? 1 : 0);
    f.sz(n_blocks), f.sz(ne + nq), f.sz(ne + nq > 0 ? 1 : 0), f.sz(ne + nq), f.eol();
    std::uint64_t tag = 1;
    for (std::size_t c = 0; c < curves.size(); ++c) {
      f.in(1), f.in(static_cast<std::int32_t>(c + 1)), f.in(1), f.sz(curves[c].count), f.eol();
      for (std::size_t k = curves[c].first; k < curves[c].first + curves[c].count; ++k) {
        const auto& e = ol.edges[ol.order[k]];
        const auto a = static_cast<std::uint64_t>(e[0]) + 1,
                   z = static_cast<std::uint64_t>(e[1]) + 1;
        if (binary) {
          o.bin(tag++), o.bin(a), o.bin(z);
        } else {
          o.line(FMT_COMPILE("{} {} {}\n"), tag++, a, z);
        }
      }
    }
    if (nq > 0) f.in(2), f.in(1), f.in(3), f.sz(nq), f.eol();
  } else if (id == 2) {
    f.end_section("Elements");
  } else if (id == 3) {
    node_data_header(ol, o);
  } else {
    f.end_section("NodeData");
  }
}

void msh41_vertices(int id, bool binary, std::int64_t first, std::span<const Point> coords,
                    std::span<const double> depth, ChunkedOut& o) {
  if (id == 2) return node_data_records(binary, first, depth, o);
  if (id == 0) {
    for (std::size_t i = 0; i < coords.size(); ++i) {
      const auto v = static_cast<std::uint64_t>(first) + i;
      if (binary)
        o.bin<std::uint64_t>(v + 1);
      else
        o.line(FMT_COMPILE("{}\n"), v + 1);
    }
    return;
  }
  for (std::size_t i = 0; i < coords.size(); ++i) {
    const auto& p = coords[i];
    check_finite(first + static_cast<std::int64_t>(i), p);
    if (binary) {
      o.bin(p.x), o.bin(p.y), o.bin(0.0);
    } else {
      o.line(FMT_COMPILE("{} {} 0\n"), p.x, p.y);  // shortest round-trip form: bitwise on reading
    }
  }
}

void msh41_quads(const MeshOutline& ol, bool binary, std::int64_t first,
                 std::span<const std::array<std::int64_t, 4>> quads, ChunkedOut& o) {
  std::uint64_t tag = ol.edges.size() + static_cast<std::uint64_t>(first) + 1;
  for (std::size_t i = 0; i < quads.size(); ++i) {
    const auto& q = quads[i];
    check_quad(first + static_cast<std::int64_t>(i), q, ol.n_vertices);
    const auto a = static_cast<std::uint64_t>(q[0]) + 1, b = static_cast<std::uint64_t>(q[1]) + 1,
               c = static_cast<std::uint64_t>(q[2]) + 1, d = static_cast<std::uint64_t>(q[3]) + 1;
    if (binary) {
      o.bin(tag++), o.bin(a), o.bin(b), o.bin(c), o.bin(d);
    } else {
      o.line(FMT_COMPILE("{} {} {} {} {}\n"), tag++, a, b, c, d);
    }
  }
}

void msh22_header(int id, const MeshOutline& ol, ChunkedOut& o) {
  if (id == 0) {
    o.raw("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n");
    write_physical_names(o, distinct_tags(ol));
    o.text("$Nodes\n{}\n", ol.n_vertices);
  } else if (id == 1) {
    o.raw("$EndNodes\n");
    // Tags: physical, then elementary (the curve entity, as in the 4.1 files).
    o.text("$Elements\n{}\n", ol.edges.size() + static_cast<std::size_t>(ol.n_quads));
    std::uint64_t tag = 1;
    for (std::size_t c = 0; c < ol.curves.size(); ++c)
      for (std::size_t k = ol.curves[c].first; k < ol.curves[c].first + ol.curves[c].count; ++k) {
        const auto& e = ol.edges[ol.order[k]];
        o.line(FMT_COMPILE("{} 1 2 {} {} {} {}\n"), tag++, ol.curves[c].tag, c + 1, e[0] + 1,
               e[1] + 1);
      }
  } else if (id == 2) {
    o.raw("$EndElements\n");
  } else if (id == 3) {
    node_data_header(ol, o);
  } else {
    o.raw("$EndNodeData\n");
  }
}

void msh22_vertices(std::int64_t first, std::span<const Point> coords, ChunkedOut& o) {
  for (std::size_t i = 0; i < coords.size(); ++i) {
    const auto v = first + static_cast<std::int64_t>(i);
    check_finite(v, coords[i]);
    o.line(FMT_COMPILE("{} {} {} 0\n"), v + 1, coords[i].x, coords[i].y);
  }
}

void msh22_quads(const MeshOutline& ol, std::int64_t first,
                 std::span<const std::array<std::int64_t, 4>> quads, ChunkedOut& o) {
  std::uint64_t tag = ol.edges.size() + static_cast<std::uint64_t>(first) + 1;
  for (std::size_t i = 0; i < quads.size(); ++i) {
    const auto& q = quads[i];
    check_quad(first + static_cast<std::int64_t>(i), q, ol.n_vertices);
    o.line(FMT_COMPILE("{} 3 2 1 1 {} {} {} {}\n"), tag++, q[0] + 1, q[1] + 1, q[2] + 1, q[3] + 1);
  }
}

// ---------------------------------------------------------------------------------------
// Reading
// ---------------------------------------------------------------------------------------

/// Dimension and node count of the Gmsh element types (from Gmsh 4.8's
/// gmsh::model::mesh::getElementProperties); a type missing here cannot be skipped in a
/// binary file, so it is an error.
struct ElementType {
  int type, dim, nodes;
};
constexpr ElementType kElementTypes[] = {
    {1, 1, 2},    {2, 2, 3},     {3, 2, 4},     {4, 3, 4},     {5, 3, 8},     {6, 3, 6},
    {7, 3, 5},    {8, 1, 3},     {9, 2, 6},     {10, 2, 9},    {11, 3, 10},   {12, 3, 27},
    {13, 3, 18},  {14, 3, 14},   {15, 0, 1},    {16, 2, 8},    {17, 3, 20},   {18, 3, 15},
    {19, 3, 13},  {20, 2, 9},    {21, 2, 10},   {22, 2, 12},   {23, 2, 15},   {24, 2, 15},
    {25, 2, 21},  {26, 1, 4},    {27, 1, 5},    {28, 1, 6},    {29, 3, 20},   {30, 3, 35},
    {31, 3, 56},  {32, 3, 22},   {33, 3, 28},   {36, 2, 16},   {37, 2, 25},   {38, 2, 36},
    {39, 2, 12},  {40, 2, 16},   {41, 2, 20},   {42, 2, 28},   {43, 2, 36},   {44, 2, 45},
    {45, 2, 55},  {46, 2, 66},   {47, 2, 49},   {48, 2, 64},   {49, 2, 81},   {50, 2, 100},
    {51, 2, 121}, {52, 2, 18},   {53, 2, 21},   {54, 2, 24},   {55, 2, 27},   {56, 2, 30},
    {57, 2, 24},  {58, 2, 28},   {59, 2, 32},   {60, 2, 36},   {61, 2, 40},   {62, 1, 7},
    {63, 1, 8},   {64, 1, 9},    {65, 1, 10},   {66, 1, 11},   {71, 3, 84},   {72, 3, 120},
    {73, 3, 165}, {74, 3, 220},  {75, 3, 286},  {79, 3, 34},   {80, 3, 40},   {81, 3, 46},
    {82, 3, 52},  {83, 3, 58},   {84, 1, 1},    {85, 2, 1},    {86, 2, 1},    {87, 3, 1},
    {88, 3, 1},   {89, 3, 1},    {92, 3, 64},   {93, 3, 125},  {94, 3, 216},  {95, 3, 343},
    {96, 3, 512}, {97, 3, 729},  {98, 3, 1000}, {99, 3, 32},   {100, 3, 44},  {101, 3, 56},
    {102, 3, 68}, {103, 3, 80},  {104, 3, 92},  {105, 3, 104}, {118, 3, 30},  {119, 3, 55},
    {120, 3, 91}, {121, 3, 140}, {122, 3, 204}, {123, 3, 285}, {124, 3, 385}, {125, 3, 21},
    {126, 3, 29}, {127, 3, 37},  {128, 3, 45},  {129, 3, 53},  {130, 3, 61},  {131, 3, 69},
    {132, 3, 1},  {137, 3, 16},
};

const ElementType* element_type(std::int64_t type) {
  for (const auto& t : kElementTypes)
    if (t.type == type) return &t;
  return nullptr;
}

constexpr int kLine = 1, kQuad = 3;

/// Node tag -> 0-based vertex id, ids in increasing tag order (not file order: Gmsh keeps
/// node tags when it re-saves a mesh but may regroup the nodes by entity, so numbering by
/// tag gives back the vertex numbering of the file that Gmsh read). A table when the tags
/// are dense (the usual case), a binary search in the sorted tags when they are sparse.
class NodeIndex {
 public:
  /// Numbers the nodes and reorders `coords` (given in file order) to match. A tag given
  /// twice with the very same coordinates is one node (Gmsh 4.8 writes a few curve nodes
  /// twice in a block: the Gulf of Mexico's mesh had 4 in 5 million). Returns the tag of a
  /// duplicate with other coordinates, or 0 when there is none.
  std::uint64_t build(const std::vector<std::uint64_t>& tags, std::vector<Point>& coords) {
    std::uint64_t max_tag = 0;
    for (auto t : tags) max_tag = std::max(max_tag, t);
    dense_ = max_tag <= 2 * tags.size() + 1024;
    auto same = [&](std::size_t a, std::size_t b) {
      return coords[a].x == coords[b].x && coords[a].y == coords[b].y;
    };
    std::vector<Point> sorted;
    if (dense_) {
      table_.assign(max_tag + 1, -1);
      for (std::size_t i = 0; i < tags.size(); ++i) {
        if (const auto first = table_[tags[i]]; first >= 0) {
          if (!same(static_cast<std::size_t>(first), i)) return tags[i];
          continue;
        }
        table_[tags[i]] = static_cast<std::int64_t>(i);
      }
      std::int64_t next = 0;
      bool identity = true;  // the usual case: tags in file order; no copy needed
      for (auto& slot : table_)
        if (slot >= 0) {
          identity = identity && slot == next;
          slot = next++;
        }
      if (identity && static_cast<std::size_t>(next) == coords.size()) return 0;
      sorted.resize(static_cast<std::size_t>(next));
      for (std::size_t i = 0; i < tags.size(); ++i)
        sorted[static_cast<std::size_t>(table_[tags[i]])] = coords[i];
    } else {
      std::vector<std::size_t> order(tags.size());
      std::iota(order.begin(), order.end(), std::size_t{0});
      std::stable_sort(order.begin(), order.end(),
                       [&](auto a, auto b) { return tags[a] < tags[b]; });
      sorted_tags_.clear();
      sorted_tags_.reserve(tags.size());
      sorted.reserve(coords.size());
      for (std::size_t k = 0; k < order.size(); ++k) {
        if (k > 0 && tags[order[k]] == tags[order[k - 1]]) {
          if (!same(order[k], order[k - 1])) return tags[order[k]];
          continue;
        }
        sorted_tags_.push_back(tags[order[k]]);
        sorted.push_back(coords[order[k]]);
      }
    }
    coords = std::move(sorted);
    return 0;
  }
  /// -1 when the tag is no node's.
  std::int64_t operator()(std::uint64_t tag) const {
    if (dense_) return tag < table_.size() ? table_[tag] : -1;
    const auto it = std::lower_bound(sorted_tags_.begin(), sorted_tags_.end(), tag);
    return it == sorted_tags_.end() || *it != tag ? -1 : it - sorted_tags_.begin();
  }

 private:
  bool dense_ = true;
  std::vector<std::int64_t> table_;
  std::vector<std::uint64_t> sorted_tags_;
};

/// The file mapped read-only into memory: reading a 10^7-quad file through a buffer would
/// first zero-fill then copy a gigabyte.
class MappedFile {
 public:
  explicit MappedFile(const std::filesystem::path& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0)
      throw InputError(
          fmt::format("{}: cannot open the file: {}", path.string(), std::strerror(errno)));
    struct stat st {};
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
      ::close(fd);
      throw InputError(fmt::format("{}: not a regular file", path.string()));
    }
    size_ = static_cast<std::size_t>(st.st_size);
    if (size_ > 0) {
      void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
      if (p == MAP_FAILED) {
        const int err = errno;
        ::close(fd);
        throw InputError(
            fmt::format("{}: cannot read the file: {}", path.string(), std::strerror(err)));
      }
      data_ = static_cast<const char*>(p);
    }
    ::close(fd);  // the mapping outlives the descriptor
  }
  ~MappedFile() {
    if (data_ != nullptr) ::munmap(const_cast<char*>(data_), size_);
  }
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  std::string_view data() const { return {data_ == nullptr ? "" : data_, size_}; }

 private:
  const char* data_ = nullptr;
  std::size_t size_ = 0;
};

/// Recursive-descent reader over the whole file held in memory. Positions are byte offsets;
/// the line number is only computed when reporting an error.
class MshReader {
 public:
  MshReader(std::filesystem::path path, std::string_view data)
      : path_(std::move(path)), data_(data) {}

  QuadMesh read() {
    while (true) {
      skip_space();
      if (pos_ >= data_.size()) break;
      const std::size_t at = pos_;
      const auto word = token();
      if (word[0] != '$') {
        // Gmsh ignores text outside sections; so do we (after the header).
        if (!have_format_) fail_at(at, "not a Gmsh MSH file (expected $MeshFormat)");
        skip_line();
        continue;
      }
      const std::string name(word.substr(1));
      skip_line();  // binary payloads start right after the header line
      if (!have_format_ && name != "MeshFormat" && name != "Comments")
        fail_at(at, fmt::format("${} before $MeshFormat", name));
      if (name == "MeshFormat") {
        mesh_format();
      } else if (name == "PhysicalNames") {
        physical_names();
      } else if (name == "Entities" && v4_) {
        entities();
      } else if (name == "Nodes") {
        if (have_nodes_) fail_at(at, "more than one $Nodes section");
        v4_ ? nodes4() : nodes2();
        finish_nodes(at);
      } else if (name == "Elements") {
        if (!have_nodes_) fail_at(at, "$Elements before $Nodes");
        if (have_elements_) fail_at(at, "more than one $Elements section");
        v4_ ? elements4() : elements2();
        have_elements_ = true;
      } else {
        skip_section(at, name);
        continue;
      }
      if (name != "MeshFormat") in_binary_ = false;
      expect_end(name);
    }
    if (!have_format_) fail_at(0, "not a Gmsh MSH file (no $MeshFormat section)");
    if (!have_nodes_) fail_at(data_.size(), "no $Nodes section");
    if (!have_elements_) fail_at(data_.size(), "no $Elements section");
    finish_mesh();
    return std::move(mesh_);
  }

 private:
  // --- errors ---
  [[noreturn]] void fail_at(std::size_t at, std::string_view what) const {
    if (in_binary_) throw InputError(fmt::format("{}: byte {}: {}", path_.string(), at, what));
    const auto line =
        1 + std::count(data_.begin(),
                       data_.begin() + static_cast<std::ptrdiff_t>(std::min(at, data_.size())),
                       '\n');
    throw InputError(fmt::format("{}: line {}: {}", path_.string(), line, what));
  }
  [[noreturn]] void fail(std::string_view what) const { fail_at(pos_, what); }

  // --- ASCII tokens ---
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }
  void skip_space() {
    while (pos_ < data_.size() && is_space(data_[pos_])) ++pos_;
  }
  /// Moves past the end of the current line, and no further: binary data may follow.
  void skip_line() {
    const auto nl = data_.find('\n', pos_);
    pos_ = nl == std::string_view::npos ? data_.size() : nl + 1;
  }
  /// Where the next value starts, for error messages (in ASCII, past the whitespace so that
  /// the line is the value's own).
  std::size_t mark() {
    if (!in_binary_) skip_space();
    return pos_;
  }
  std::string_view token() {
    skip_space();
    if (pos_ >= data_.size()) fail("unexpected end of file");
    const std::size_t begin = pos_;
    while (pos_ < data_.size() && !is_space(data_[pos_])) ++pos_;
    return std::string_view(data_).substr(begin, pos_ - begin);
  }
  template <typename T>
  T ascii_int(std::string_view what) {
    const auto t = token();
    const std::size_t at = pos_ - t.size();
    T v{};
    const char* first = t.data() + (t.size() > 1 && t[0] == '+' ? 1 : 0);
    const auto [end, ec] = std::from_chars(first, t.data() + t.size(), v);
    if (ec != std::errc() || end != t.data() + t.size())
      fail_at(at, fmt::format("expected an integer ({}), got '{}'", what, shorten(t)));
    return v;
  }
  double ascii_double(std::string_view what) {
    const auto t = token();
    const std::size_t at = pos_ - t.size();
    double v = 0;
    const char* first = t.data() + (t.size() > 1 && t[0] == '+' ? 1 : 0);
    const auto [end, ec] = std::from_chars(first, t.data() + t.size(), v);
    if (ec != std::errc() || end != t.data() + t.size())
      fail_at(at, fmt::format("expected a number ({}), got '{}'", what, shorten(t)));
    return v;
  }
  static std::string shorten(std::string_view t) {
    return std::string(t.substr(0, 40)) + (t.size() > 40 ? "..." : "");
  }

  // --- binary values ---
  template <typename T>
  T bin(std::string_view what) {
    if (data_.size() - pos_ < sizeof(T))
      fail(fmt::format("unexpected end of file (reading {})", what));
    T v;
    std::memcpy(&v, data_.data() + pos_, sizeof(T));
    if (swap_) v = byteswap(v);
    pos_ += sizeof(T);
    return v;
  }
  template <typename T>
  static T byteswap(T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    std::reverse(b, b + sizeof(T));
    std::memcpy(&v, b, sizeof(T));
    return v;
  }

  // --- values in the file's encoding ---
  std::int32_t int32(std::string_view what) {
    return binary_ ? bin<std::int32_t>(what) : ascii_int<std::int32_t>(what);
  }
  std::uint64_t size(std::string_view what) {
    return binary_ ? bin<std::uint64_t>(what) : ascii_int<std::uint64_t>(what);
  }
  double dbl(std::string_view what) { return binary_ ? bin<double>(what) : ascii_double(what); }
  /// A count read from the file, checked against the bytes left (each item needs at least
  /// `min_bytes`) so that a corrupt count fails cleanly instead of allocating terabytes.
  std::uint64_t count(std::uint64_t n, std::size_t min_bytes, std::size_t at,
                      std::string_view what) const {
    const std::size_t left = data_.size() - std::min(pos_, data_.size());
    if (n > left / std::max<std::size_t>(min_bytes, 1))
      fail_at(at, fmt::format("{} {} is larger than the file allows", what, n));
    return n;
  }
  /// count() with the least bytes of one item in this file's encoding: `bin_bytes` in
  /// binary, `ascii_tokens` tokens of at least 2 bytes each (a digit and a separator) in
  /// ASCII, so that a count cannot size a buffer many times larger than the file either.
  std::uint64_t count_here(std::uint64_t n, std::size_t bin_bytes, std::size_t ascii_tokens,
                           std::size_t at, std::string_view what) const {
    return count(n, binary_ ? bin_bytes : 2 * ascii_tokens, at, what);
  }

  void expect_end(std::string_view name) {
    const auto t = token();
    if (t != fmt::format("$End{}", name))
      fail_at(pos_ - t.size(), fmt::format("expected $End{}, got '{}'", name, shorten(t)));
    skip_line();
  }
  void skip_section(std::size_t at, std::string_view name) {
    const auto end = fmt::format("$End{}", name);
    std::size_t p = pos_;
    while (true) {
      p = data_.find(end, p);
      if (p == std::string_view::npos)
        fail_at(at, fmt::format("${} is not closed by {}", name, end));
      // A real end marker starts a line; the same letters inside binary data do not count.
      if (p == 0 || data_[p - 1] == '\n' || data_[p - 1] == '\r') break;
      ++p;
    }
    pos_ = p + end.size();
    skip_line();
  }

  // --- sections ---
  void mesh_format() {
    const std::size_t at = mark();
    const auto version = token();
    double v = 0;
    std::from_chars(version.data(), version.data() + version.size(), v);
    if (v >= 4.1 && v < 5) {
      v4_ = true;
    } else if (v >= 2 && v < 3) {
      v4_ = false;
    } else {
      fail_at(at,
              fmt::format("MSH version '{}' is not supported (4.1 and 2.x are)", shorten(version)));
    }
    const auto file_type = ascii_int<int>("file-type");
    if (file_type != 0 && file_type != 1)
      fail(fmt::format("file-type must be 0 (ASCII) or 1 (binary), not {}", file_type));
    const auto data_size = ascii_int<int>("data-size");
    if (data_size != 8) fail(fmt::format("data-size {} is not supported (only 8)", data_size));
    binary_ = file_type == 1;
    if (binary_) {
      skip_line();
      in_binary_ = true;
      const auto one = bin<std::int32_t>("the endianness marker");
      if (one == 1) {
        swap_ = false;
      } else if (byteswap(one) == 1) {
        swap_ = true;
      } else {
        fail_at(pos_ - 4, "bad endianness marker (expected the int 1)");
      }
      in_binary_ = false;
    }
    have_format_ = true;
  }

  void physical_names() {
    // Always ASCII, even in binary files. Names are not kept: tags identify boundaries.
    const std::size_t at = mark();
    const auto n = count(ascii_int<std::uint64_t>("number of physical names"), 6, at,
                         "number of physical names");
    for (std::uint64_t i = 0; i < n; ++i) {
      ascii_int<int>("physical dimension");
      ascii_int<int>("physical tag");
      skip_space();
      if (pos_ >= data_.size() || data_[pos_] != '"') fail("expected a quoted physical name");
      const auto close = data_.find('"', pos_ + 1);
      const auto nl = data_.find('\n', pos_ + 1);
      if (close == std::string_view::npos || (nl != std::string_view::npos && close > nl))
        fail("unterminated physical name");
      pos_ = close + 1;
    }
  }

  void entities() {
    in_binary_ = binary_;
    std::array<std::uint64_t, 4> n{};
    for (int d = 0; d < 4; ++d) {
      const std::size_t at = mark();
      n[d] = count_here(size("number of entities"), 4 + 24 + 8, 5, at, "number of entities");
    }
    for (int d = 0; d < 4; ++d)
      for (std::uint64_t i = 0; i < n[d]; ++i) {
        const auto tag = int32("entity tag");
        for (int k = 0; k < (d == 0 ? 3 : 6); ++k) dbl("entity bounding box");
        std::size_t at = mark();
        const auto n_phys =
            count_here(size("number of physical tags"), 4, 1, at, "number of physical tags");
        for (std::uint64_t k = 0; k < n_phys; ++k) {
          const auto p = int32("physical tag");
          if (k == 0) physical_of_[{d, tag}] = p;
        }
        if (d > 0) {
          at = mark();
          const auto n_bound = count_here(size("number of bounding entities"), 4, 1, at,
                                          "number of bounding entities");
          for (std::uint64_t k = 0; k < n_bound; ++k) int32("bounding entity tag");
        }
      }
  }

  void add_node(std::uint64_t tag, double x, double y, std::size_t at) {
    if (!std::isfinite(x) || !std::isfinite(y)) fail_at(at, "non-finite node coordinate");
    node_tags_.push_back(tag);
    mesh_.coords.push_back({x, y});
  }
  std::uint64_t node_tag(std::uint64_t tag, std::size_t at) const {
    if (tag == 0) fail_at(at, "node tag 0 (tags start at 1)");
    return tag;
  }

  void nodes4() {
    in_binary_ = binary_;
    std::size_t at = mark();
    const auto n_blocks =
        count_here(size("number of node blocks"), 20, 4, at, "number of node blocks");
    at = mark();
    const auto n_nodes = count_here(size("number of nodes"), 32, 4, at, "number of nodes");
    size("min node tag");
    size("max node tag");
    node_tags_.reserve(n_nodes);
    mesh_.coords.reserve(n_nodes);
    std::vector<std::uint64_t> block_tags;
    for (std::uint64_t b = 0; b < n_blocks; ++b) {
      at = mark();
      const auto dim = int32("entity dimension");
      int32("entity tag");
      const auto parametric = int32("parametric flag");
      const auto n =
          count_here(size("number of nodes in block"), 32, 4, at, "number of nodes in block");
      if (dim < 0 || dim > 3) fail_at(at, fmt::format("bad entity dimension {}", dim));
      const int extra = parametric != 0 ? dim : 0;  // u, (v, (w)) after x y z
      // All the block's tags come first, then all its coordinates.
      block_tags.resize(n);
      for (auto& t : block_tags) {
        at = mark();
        t = node_tag(size("node tag"), at);
      }
      for (const auto t : block_tags) {
        at = mark();
        const double x = dbl("x"), y = dbl("y");
        dbl("z");
        for (int k = 0; k < extra; ++k) dbl("parametric coordinate");
        add_node(t, x, y, at);
      }
    }
    if (node_tags_.size() != n_nodes)
      fail(fmt::format("$Nodes declares {} nodes but its blocks hold {}", n_nodes,
                       node_tags_.size()));
  }

  void nodes2() {
    std::size_t at = mark();
    const auto n =
        count(ascii_int<std::uint64_t>("number of nodes"), binary_ ? 28 : 8, at, "number of nodes");
    if (binary_) skip_line();
    in_binary_ = binary_;
    node_tags_.reserve(n);
    mesh_.coords.reserve(n);
    for (std::uint64_t i = 0; i < n; ++i) {
      at = mark();
      std::uint64_t tag = 0;
      if (binary_) {
        const auto t = bin<std::int32_t>("node tag");
        if (t <= 0) fail_at(at, fmt::format("bad node tag {}", t));
        tag = static_cast<std::uint64_t>(t);
      } else {
        tag = node_tag(ascii_int<std::uint64_t>("node tag"), at);
      }
      const double x = dbl("x"), y = dbl("y");
      dbl("z");
      add_node(tag, x, y, at);
    }
  }

  void finish_nodes(std::size_t section_at) {
    in_binary_ = false;
    if (const auto dup = index_.build(node_tags_, mesh_.coords))
      fail_at(section_at, fmt::format("duplicate node tag {} in $Nodes", dup));
    node_tags_ = {};
    have_nodes_ = true;
  }

  std::int64_t node(std::uint64_t tag, std::size_t at) {
    const auto v = index_(tag);
    if (v < 0) fail_at(at, fmt::format("element references node {}, which $Nodes lacks", tag));
    return v;
  }

  /// One element's nodes (already read) into the mesh, by type.
  void add_element(const ElementType& t, const std::uint64_t* nodes, std::int32_t tag,
                   std::size_t at) {
    if (t.type == kQuad) {
      mesh_.quads.push_back(
          {node(nodes[0], at), node(nodes[1], at), node(nodes[2], at), node(nodes[3], at)});
    } else if (t.type == kLine) {
      mesh_.boundary_edges.push_back({node(nodes[0], at), node(nodes[1], at)});
      mesh_.boundary_edge_tag.push_back(tag);
    } else if (t.dim == 2) {
      for (int k = 0; k < t.nodes; ++k) node(nodes[k], at);
      ++mesh_.n_non_quad_elements;
    }
  }

  void elements4() {
    in_binary_ = binary_;
    std::size_t at = mark();
    const auto n_blocks =
        count_here(size("number of element blocks"), 20, 4, at, "number of element blocks");
    size("number of elements");
    size("min element tag");
    size("max element tag");
    std::uint64_t nodes[1000];
    for (std::uint64_t b = 0; b < n_blocks; ++b) {
      at = mark();
      const auto dim = int32("entity dimension");
      const auto entity = int32("entity tag");
      const auto type = int32("element type");
      const auto* t = element_type(type);
      if (t == nullptr) fail_at(at, fmt::format("unknown element type {}", type));
      const auto n = count_here(
          size("number of elements in block"), 8 * (1 + static_cast<std::size_t>(t->nodes)),
          1 + static_cast<std::size_t>(t->nodes), at, "number of elements in block");
      if (t->type == kQuad && mesh_.quads.empty()) mesh_.quads.reserve(n);
      const auto phys = physical_of_.find({dim, entity});
      const std::int32_t tag = phys != physical_of_.end() && phys->second > 0 ? phys->second
                               : entity > 0                                   ? entity
                                                                              : 1;
      for (std::uint64_t i = 0; i < n; ++i) {
        at = mark();
        size("element tag");
        for (int k = 0; k < t->nodes; ++k) nodes[k] = size("element node tag");
        add_element(*t, nodes, tag, at);
      }
    }
  }

  void elements2() {
    std::size_t at = mark();
    const auto n =
        count(ascii_int<std::uint64_t>("number of elements"), 8, at, "number of elements");
    if (binary_) skip_line();
    in_binary_ = binary_;
    std::uint64_t nodes[1000];
    std::vector<std::int64_t> tags;
    const auto element = [&](const ElementType& t, std::size_t at_el) {
      // Tags: physical, elementary, then partitions; 0 means none.
      const std::int32_t tag = !tags.empty() && tags[0] > 0     ? static_cast<std::int32_t>(tags[0])
                               : tags.size() > 1 && tags[1] > 0 ? static_cast<std::int32_t>(tags[1])
                                                                : 1;
      add_element(t, nodes, tag, at_el);
    };
    if (!binary_) {
      for (std::uint64_t i = 0; i < n; ++i) {
        at = mark();
        ascii_int<std::int64_t>("element tag");
        const auto type = ascii_int<std::int64_t>("element type");
        const auto* t = element_type(type);
        if (t == nullptr) fail_at(at, fmt::format("unknown element type {}", type));
        const auto n_tags =
            count(ascii_int<std::uint64_t>("number of tags"), 2, at, "number of tags");
        tags.clear();
        for (std::uint64_t k = 0; k < n_tags; ++k) tags.push_back(ascii_int<std::int64_t>("tag"));
        for (int k = 0; k < t->nodes; ++k) nodes[k] = ascii_int<std::uint64_t>("element node tag");
        element(*t, at);
      }
      return;
    }
    // Binary: headers (type, number of elements following, number of tags), each followed
    // by its elements as ints: tag, tags, nodes.
    std::uint64_t done = 0;
    while (done < n) {
      at = mark();
      const auto type = bin<std::int32_t>("element type");
      const auto following = bin<std::int32_t>("number of elements following");
      const auto n_tags = bin<std::int32_t>("number of tags");
      const auto* t = element_type(type);
      if (t == nullptr) fail_at(at, fmt::format("unknown element type {}", type));
      if (following <= 0 || static_cast<std::uint64_t>(following) > n - done || n_tags < 0 ||
          n_tags > 1000)
        fail_at(at, "bad element block header");
      for (std::int32_t i = 0; i < following; ++i) {
        const std::size_t at_el = mark();
        bin<std::int32_t>("element tag");
        tags.clear();
        for (std::int32_t k = 0; k < n_tags; ++k) tags.push_back(bin<std::int32_t>("tag"));
        for (int k = 0; k < t->nodes; ++k) {
          const auto v = bin<std::int32_t>("element node tag");
          nodes[k] = v > 0 ? static_cast<std::uint64_t>(v) : 0;
        }
        element(*t, at_el);
      }
      done += static_cast<std::uint64_t>(following);
    }
  }

  /// Derived fields: vertex tags, ring ids, parts.
  void finish_mesh() {
    const auto nv = static_cast<std::size_t>(mesh_.n_vertices());
    // A vertex takes the tag of the boundary edge leaving it, else of one entering it: the
    // segment from region vertex v_i to v_{i+1} owns v_i.
    mesh_.vertex_tag.assign(nv, 0);
    for (std::size_t e = 0; e < mesh_.boundary_edges.size(); ++e)
      mesh_.vertex_tag[static_cast<std::size_t>(mesh_.boundary_edges[e][1])] =
          mesh_.boundary_edge_tag[e];
    for (std::size_t e = 0; e < mesh_.boundary_edges.size(); ++e)
      mesh_.vertex_tag[static_cast<std::size_t>(mesh_.boundary_edges[e][0])] =
          mesh_.boundary_edge_tag[e];
    // Rings: connected components of the boundary edges, numbered in order of appearance.
    std::unordered_map<std::int64_t, std::int64_t> parent;
    const auto find = [&](std::int64_t v) {
      auto it = parent.try_emplace(v, v).first;
      std::int64_t root = v;
      while (parent[root] != root) root = parent[root];
      while (it->second != root) {
        const auto next = it->second;
        it->second = root;
        it = parent.find(next);
      }
      return root;
    };
    for (const auto& e : mesh_.boundary_edges) {
      const auto a = find(e[0]), b = find(e[1]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
    std::unordered_map<std::int64_t, std::int32_t> ring_of_root;
    mesh_.boundary_edge_ring.reserve(mesh_.boundary_edges.size());
    for (const auto& e : mesh_.boundary_edges) {
      const auto root = find(e[0]);
      const auto next = static_cast<std::int32_t>(ring_of_root.size());
      mesh_.boundary_edge_ring.push_back(ring_of_root.try_emplace(root, next).first->second);
    }
    mesh_.quad_part.assign(mesh_.quads.size(), 0);
  }

  std::filesystem::path path_;
  std::string_view data_;
  std::size_t pos_ = 0;
  bool have_format_ = false, have_nodes_ = false, have_elements_ = false;
  bool v4_ = true, binary_ = false, swap_ = false;
  bool in_binary_ = false;  // errors then report byte offsets: lines mean nothing there
  std::map<std::pair<int, int>, std::int32_t> physical_of_;  // (dim, entity) -> physical
  std::vector<std::uint64_t> node_tags_;
  NodeIndex index_;
  QuadMesh mesh_;
};

}  // namespace

MeshOutline mesh_outline(const QuadMesh& mesh, std::int64_t n_vertices, std::int64_t n_quads,
                         Box box) {
  MeshOutline o;
  o.n_vertices = n_vertices;
  o.n_quads = n_quads;
  o.box = box.empty() ? Box{0, 0, 0, 0} : box;
  for (std::size_t e = 0; e < mesh.boundary_edges.size(); ++e)
    for (auto v : mesh.boundary_edges[e])
      if (v < 0 || v >= n_vertices || v >= mesh.n_vertices())
        throw InternalError(fmt::format(
            "mesh writer: boundary edge {} references vertex {}, but the mesh has {} vertices", e,
            v, n_vertices));
  auto sized = [&](std::size_t got, std::size_t want, const char* what) {
    if (got != 0 && got != want)
      throw InternalError(
          fmt::format("mesh writer: {} has {} entries, expected {}", what, got, want));
  };
  sized(mesh.boundary_edge_tag.size(), mesh.boundary_edges.size(), "boundary_edge_tag");
  sized(mesh.boundary_edge_ring.size(), mesh.boundary_edges.size(), "boundary_edge_ring");
  const bool derived = mesh.boundary_edges.empty();
  o.edges = derived && !mesh.quads.empty() ? derive_boundary_edges(mesh) : mesh.boundary_edges;
  o.tag = derived || mesh.boundary_edge_tag.empty() ? std::vector<std::int32_t>(o.edges.size(), 1)
                                                    : mesh.boundary_edge_tag;
  o.ring = derived || mesh.boundary_edge_ring.empty() ? std::vector<std::int32_t>(o.edges.size(), 0)
                                                      : mesh.boundary_edge_ring;
  for (std::size_t e = 0; e < o.tag.size(); ++e)
    if (o.tag[e] <= 0)
      throw InternalError(fmt::format(
          "mesh writer: boundary edge {} has tag {}; MSH physical tags must be > 0", e, o.tag[e]));
  make_curves(mesh, o);
  o.crs = mesh.crs;
  return o;
}

namespace detail {

void msh_header_section(MeshFileFormat format, int id, const MeshOutline& outline,
                        ChunkedOut& out) {
  if (format == MeshFileFormat::msh22_ascii)
    msh22_header(id, outline, out);
  else
    msh41_header(id, outline, format == MeshFileFormat::msh41_binary, out);
}

void msh_vertex_section(MeshFileFormat format, int id, std::int64_t first,
                        std::span<const Point> coords, std::span<const double> depth,
                        ChunkedOut& out) {
  if (id == 2 && depth.size() != coords.size())
    throw InternalError(
        fmt::format("msh writer: {} node depths for {} nodes", depth.size(), coords.size()));
  if (format == MeshFileFormat::msh22_ascii && id == 2)
    node_data_records(false, first, depth, out);
  else if (format == MeshFileFormat::msh22_ascii)
    msh22_vertices(first, coords, out);
  else
    msh41_vertices(id, format == MeshFileFormat::msh41_binary, first, coords, depth, out);
}

void msh_quad_section(MeshFileFormat format, const MeshOutline& outline, std::int64_t first,
                      std::span<const std::array<std::int64_t, 4>> quads, ChunkedOut& out) {
  if (format == MeshFileFormat::msh22_ascii)
    msh22_quads(outline, first, quads, out);
  else
    msh41_quads(outline, format == MeshFileFormat::msh41_binary, first, quads, out);
}

}  // namespace detail

void write_msh(const QuadMesh& mesh, const std::filesystem::path& path, MshFormat format) {
  const MeshFileFormat f = format == MshFormat::v41_ascii    ? MeshFileFormat::msh41_ascii
                           : format == MshFormat::v41_binary ? MeshFileFormat::msh41_binary
                                                             : MeshFileFormat::msh22_ascii;
  write_file_atomically(path, [&](std::ostream& out) {
    ChunkedOut o(
        [&](const char* p, std::size_t n) { out.write(p, static_cast<std::streamsize>(n)); });
    format_mesh_file(f, mesh, o);
  });
}

QuadMesh read_msh(const std::filesystem::path& path) {
  check_input_file(path.string());  // "no such file" rather than open(2)'s wording
  const MappedFile file(path);
  return MshReader(path, file.data()).read();
}

}  // namespace paraquad
