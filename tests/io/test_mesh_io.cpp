// paraquad — tests of the mesh writers (MSH 4.1 ASCII/binary, 2.2, VTU) and the MSH reader:
// our own round trip, Gmsh 4.8 re-saving our files, meshio 5.0 reading them, and reading
// meshes that Gmsh produced itself.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/mesh_io.hpp"
#include "io/output_crs.hpp"
#include "quadmesh/quality.hpp"

namespace paraquad {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// --- helpers --------------------------------------------------------------------------

/// A fresh directory per test, removed afterwards (tests may run in parallel under ctest).
class TempDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name =
        fmt::format("paraquad_io_{}_{}_{}", info->test_suite_name(), info->name(), ::getpid());
    std::replace(name.begin(), name.end(), '/', '_');
    dir_ = fs::temp_directory_path() / name;
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  fs::path dir_;
};

template <typename P>
class TempDirTestP : public TempDirTest, public ::testing::WithParamInterface<P> {};

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const fs::path& p, const std::string& s) {
  std::ofstream out(p, std::ios::binary);
  out << s;
}

/// Runs a shell command, its output into `log`; returns its exit status.
int run(const std::string& command, const fs::path& log) {
  const int status = std::system(fmt::format("{} > '{}' 2>&1", command, log.string()).c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::uint64_t bits(double d) { return std::bit_cast<std::uint64_t>(d); }

const char* extension_name(MshFormat f) {
  switch (f) {
    case MshFormat::v41_ascii:
      return "v41_ascii";
    case MshFormat::v41_binary:
      return "v41_binary";
    case MshFormat::v22_ascii:
      return "v22_ascii";
  }
  return "?";
}

/// (nx+1) x (ny+1) vertices, ids i + (nx+1) j, at awkward coordinates (not representable
/// in few decimal digits) so that any loss of precision shows.
Point grid_point(int i, int j) {
  return {1000.1 + 0.7 * i + 1e-3 * j, -5.3 + 0.9 * j + 0.01 * i * i};
}

/// 4 x 4 cells without cell (1, 1): 25 vertices (5 interior), 15 quads, an outer ring
/// (ring 0: bottom side tag 3, the rest tag 1) and a square hole (ring 1, tag 2). The outer
/// ring's edges start at the bottom-left corner or, with `wrap`, in the middle of the right
/// side, so that its tag-1 run wraps around the start of the ring.
QuadMesh holed_grid(bool wrap = false) {
  constexpr int n = 4;
  QuadMesh m;
  const auto id = [](int i, int j) { return static_cast<std::int64_t>(i + (n + 1) * j); };
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.coords.push_back(grid_point(i, j));
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      if (!(i == 1 && j == 1))
        m.quads.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  // Outer ring, counter-clockwise from (0, 0).
  std::vector<std::pair<std::int64_t, std::int32_t>> outer;  // (start vertex, tag)
  for (int i = 0; i < n; ++i) outer.push_back({id(i, 0), 3});
  for (int j = 0; j < n; ++j) outer.push_back({id(n, j), 1});
  for (int i = n; i > 0; --i) outer.push_back({id(i, n), 1});
  for (int j = n; j > 0; --j) outer.push_back({id(0, j), 1});
  if (wrap) std::rotate(outer.begin(), outer.begin() + 6, outer.end());  // start at (4, 2)
  for (std::size_t k = 0; k < outer.size(); ++k) {
    m.boundary_edges.push_back({outer[k].first, outer[(k + 1) % outer.size()].first});
    m.boundary_edge_tag.push_back(outer[k].second);
    m.boundary_edge_ring.push_back(0);
  }
  // Hole, clockwise (the domain on the left).
  const std::int64_t hole[] = {id(1, 1), id(1, 2), id(2, 2), id(2, 1)};
  for (int k = 0; k < 4; ++k) {
    m.boundary_edges.push_back({hole[k], hole[(k + 1) % 4]});
    m.boundary_edge_tag.push_back(2);
    m.boundary_edge_ring.push_back(1);
  }
  // The reader's convention: a vertex takes the tag of the boundary edge leaving it.
  m.vertex_tag.assign(m.coords.size(), 0);
  for (std::size_t e = 0; e < m.boundary_edges.size(); ++e)
    m.vertex_tag[static_cast<std::size_t>(m.boundary_edges[e][0])] = m.boundary_edge_tag[e];
  for (std::size_t q = 0; q < m.quads.size(); ++q)
    m.quad_part.push_back(static_cast<std::int32_t>(q % 3));
  return m;
}

/// nx x ny unit quads, no boundary information at all.
QuadMesh plain_grid(int nx, int ny) {
  QuadMesh m;
  const auto id = [nx](int i, int j) { return static_cast<std::int64_t>(i + (nx + 1) * j); };
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) m.coords.push_back({0.5 * i, 0.25 * j});
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      m.quads.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  return m;
}

void expect_coords_bitwise(const QuadMesh& a, const QuadMesh& b) {
  ASSERT_EQ(a.coords.size(), b.coords.size());
  for (std::size_t v = 0; v < a.coords.size(); ++v) {
    EXPECT_EQ(bits(a.coords[v].x), bits(b.coords[v].x)) << "vertex " << v;
    EXPECT_EQ(bits(a.coords[v].y), bits(b.coords[v].y)) << "vertex " << v;
  }
}

/// For each vertex of `a`, the vertex of `b` at the same place (to `tol`); matched through
/// a lexicographic sort, so the two meshes may number their vertices differently.
std::vector<std::int64_t> match_vertices(const QuadMesh& a, const QuadMesh& b, double tol) {
  std::vector<std::int64_t> map(a.coords.size(), -1);
  if (a.coords.size() != b.coords.size()) return map;
  const auto sorted = [tol](const QuadMesh& m) {
    std::vector<std::int64_t> ids(m.coords.size());
    for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = static_cast<std::int64_t>(i);
    std::sort(ids.begin(), ids.end(), [&](auto p, auto q) {
      const auto &P = m.coords[p], &Q = m.coords[q];
      if (std::abs(P.x - Q.x) > tol) return P.x < Q.x;
      return P.y < Q.y;
    });
    return ids;
  };
  const auto sa = sorted(a), sb = sorted(b);
  for (std::size_t k = 0; k < sa.size(); ++k) {
    const auto &p = a.coords[sa[k]], &q = b.coords[sb[k]];
    if (std::abs(p.x - q.x) <= tol && std::abs(p.y - q.y) <= tol) map[sa[k]] = sb[k];
  }
  return map;
}

/// Checks that `b` is `a` up to a renumbering of the vertices: same points (to `tol`), same
/// quads (same vertex cycle), same boundary edges and tags (as multisets).
void expect_same_mesh(const QuadMesh& a, const QuadMesh& b, double tol) {
  ASSERT_EQ(a.n_vertices(), b.n_vertices());
  ASSERT_EQ(a.n_quads(), b.n_quads());
  ASSERT_EQ(a.boundary_edges.size(), b.boundary_edges.size());
  const auto map = match_vertices(a, b, tol);
  for (std::size_t v = 0; v < map.size(); ++v)
    ASSERT_GE(map[v], 0) << "vertex " << v << " not matched";
  const auto canonical = [](std::array<std::int64_t, 4> q) {
    std::rotate(q.begin(), std::min_element(q.begin(), q.end()), q.end());
    return q;
  };
  std::multiset<std::array<std::int64_t, 4>> qa, qb;
  for (const auto& q : a.quads) qa.insert(canonical({map[q[0]], map[q[1]], map[q[2]], map[q[3]]}));
  for (const auto& q : b.quads) qb.insert(canonical(q));
  EXPECT_EQ(qa, qb);
  std::multiset<std::tuple<std::int64_t, std::int64_t, std::int32_t>> ea, eb;
  for (std::size_t e = 0; e < a.boundary_edges.size(); ++e)
    ea.insert({map[a.boundary_edges[e][0]], map[a.boundary_edges[e][1]],
               a.boundary_edge_tag.empty() ? 1 : a.boundary_edge_tag[e]});
  for (std::size_t e = 0; e < b.boundary_edges.size(); ++e)
    eb.insert({b.boundary_edges[e][0], b.boundary_edges[e][1], b.boundary_edge_tag[e]});
  EXPECT_EQ(ea, eb);
}

/// The lines of a text file.
std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream s(text);
  for (std::string line; std::getline(s, line);) lines.push_back(line);
  return lines;
}

/// Index of the line equal to `what` (after trimming trailing spaces), or -1.
int find_line(const std::vector<std::string>& lines, const std::string& what) {
  for (std::size_t i = 0; i < lines.size(); ++i) {
    auto l = lines[i];
    while (!l.empty() && (l.back() == ' ' || l.back() == '\r')) l.pop_back();
    if (l == what) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace

// gtest prints parameters through this (found by argument-dependent lookup).
void PrintTo(MshFormat f, std::ostream* os) { *os << extension_name(f); }

namespace {

const MshFormat kAllFormats[] = {MshFormat::v41_ascii, MshFormat::v41_binary, MshFormat::v22_ascii};

// --- our own round trip ---------------------------------------------------------------

using MshRoundTrip = TempDirTestP<MshFormat>;

TEST_P(MshRoundTrip, ReadBackIsExact) {
  const auto mesh = holed_grid();
  const auto path = dir_ / "m.msh";
  write_msh(mesh, path, GetParam());
  const auto back = read_msh(path);
  expect_coords_bitwise(mesh, back);
  EXPECT_EQ(back.quads, mesh.quads);
  // No run wraps around in this mesh, so the edges come back in their order.
  EXPECT_EQ(back.boundary_edges, mesh.boundary_edges);
  EXPECT_EQ(back.boundary_edge_tag, mesh.boundary_edge_tag);
  EXPECT_EQ(back.boundary_edge_ring, mesh.boundary_edge_ring);
  EXPECT_EQ(back.vertex_tag, mesh.vertex_tag);
  EXPECT_EQ(back.quad_part, std::vector<std::int32_t>(mesh.quads.size(), 0));
  EXPECT_EQ(back.n_non_quad_elements, 0);
  // The interior vertices really are 0 (the test would be weak if every vertex were tagged).
  EXPECT_EQ(std::count(back.vertex_tag.begin(), back.vertex_tag.end(), 0), 5);
}

TEST_P(MshRoundTrip, DerivesBoundaryWhenMeshHasNone) {
  const auto mesh = plain_grid(3, 2);
  const auto path = dir_ / "m.msh";
  write_msh(mesh, path, GetParam());
  const auto back = read_msh(path);
  EXPECT_EQ(back.quads, mesh.quads);
  // The edges used once, in the quads' (counter-clockwise) orientation.
  std::set<std::array<std::int64_t, 2>> expected;
  const auto id = [](int i, int j) { return static_cast<std::int64_t>(i + 4 * j); };
  for (int i = 0; i < 3; ++i) expected.insert({id(i, 0), id(i + 1, 0)});
  for (int i = 3; i > 0; --i) expected.insert({id(i, 2), id(i - 1, 2)});
  for (int j = 0; j < 2; ++j) expected.insert({id(3, j), id(3, j + 1)});
  for (int j = 2; j > 0; --j) expected.insert({id(0, j), id(0, j - 1)});
  ASSERT_EQ(back.boundary_edges.size(), 10u);
  const std::set<std::array<std::int64_t, 2>> got(back.boundary_edges.begin(),
                                                  back.boundary_edges.end());
  EXPECT_EQ(got, expected);
  EXPECT_EQ(back.boundary_edge_tag, std::vector<std::int32_t>(10, 1));
  EXPECT_EQ(back.boundary_edge_ring, std::vector<std::int32_t>(10, 0));
  EXPECT_EQ(back.vertex_tag[id(1, 1)], 0);
  EXPECT_EQ(back.vertex_tag[id(2, 1)], 0);
  EXPECT_EQ(std::count(back.vertex_tag.begin(), back.vertex_tag.end(), 1), 10);
}

TEST_P(MshRoundTrip, LargerGridSurvives) {
  const auto mesh = plain_grid(120, 90);
  const auto path = dir_ / "big.msh";
  write_msh(mesh, path, GetParam());
  const auto back = read_msh(path);
  expect_coords_bitwise(mesh, back);
  EXPECT_EQ(back.quads, mesh.quads);
  EXPECT_EQ(back.boundary_edges.size(), 2u * (120 + 90));
}

INSTANTIATE_TEST_SUITE_P(AllFormats, MshRoundTrip, ::testing::ValuesIn(kAllFormats),
                         [](const auto& info) { return std::string(extension_name(info.param)); });

using MshLayout = TempDirTest;

TEST_F(MshLayout, OneCurvePerRingAndTagRunWithBoundingBoxes) {
  // The outer ring starts inside its tag-1 run: that run wraps around and must be one curve.
  const auto mesh = holed_grid(/*wrap=*/true);
  const auto path = dir_ / "m.msh";
  write_msh(mesh, path, MshFormat::v41_ascii);
  const auto lines = lines_of(read_text(path));
  const int ent = find_line(lines, "$Entities");
  ASSERT_GE(ent, 0);
  // No points, 3 curves (outer tag 1, outer tag 3, hole tag 2), one surface.
  EXPECT_EQ(lines[ent + 1].substr(0, 7), "0 3 1 0");
  std::map<int, std::array<double, 4>> box_by_phys;
  for (int c = 0; c < 3; ++c) {
    std::stringstream s(lines[ent + 2 + c]);
    int tag = 0, n_phys = 0, phys = 0, n_bound = -1;
    double x0, y0, z0, x1, y1, z1;
    s >> tag >> x0 >> y0 >> z0 >> x1 >> y1 >> z1 >> n_phys >> phys >> n_bound;
    EXPECT_EQ(tag, c + 1);
    EXPECT_EQ(n_phys, 1);
    EXPECT_EQ(n_bound, 0);
    box_by_phys[phys] = {x0, y0, x1, y1};
  }
  ASSERT_EQ(box_by_phys.size(), 3u);
  // Bottom side (tag 3): vertices (0..4, 0).
  Box bottom, hole, all;
  for (int i = 0; i <= 4; ++i) bottom.add(grid_point(i, 0));
  for (int i = 1; i <= 2; ++i)
    for (int j = 1; j <= 2; ++j) hole.add(grid_point(i, j));
  for (const auto& p : mesh.coords) all.add(p);
  EXPECT_EQ(box_by_phys[3],
            (std::array<double, 4>{bottom.xmin, bottom.ymin, bottom.xmax, bottom.ymax}));
  EXPECT_EQ(box_by_phys[2], (std::array<double, 4>{hole.xmin, hole.ymin, hole.xmax, hole.ymax}));
  EXPECT_EQ(box_by_phys[1], (std::array<double, 4>{all.xmin, all.ymin, all.xmax, all.ymax}));
  // The surface: physical 1, bounded by the three curves.
  std::stringstream s(lines[ent + 5]);
  std::vector<double> v;
  for (double x; s >> x;) v.push_back(x);
  EXPECT_EQ(
      v, (std::vector<double>{1, all.xmin, all.ymin, 0, all.xmax, all.ymax, 0, 1, 1, 3, 1, 2, 3}));
  // Physical names: domain and one per boundary tag.
  const int names = find_line(lines, "$PhysicalNames");
  ASSERT_GE(names, 0);
  EXPECT_EQ(lines[names + 1], "4");
  EXPECT_NE(find_line(lines, "2 1 \"domain\""), -1);
  for (int t : {1, 2, 3})
    EXPECT_NE(find_line(lines, fmt::format("1 {} \"boundary_{}\"", t, t)), -1);

  // Read back, the merged curve's edges still follow each other.
  const auto back = read_msh(path);
  ASSERT_EQ(back.boundary_edges.size(), mesh.boundary_edges.size());
  std::vector<std::array<std::int64_t, 2>> tag1;
  for (std::size_t e = 0; e < back.boundary_edges.size(); ++e)
    if (back.boundary_edge_tag[e] == 1) tag1.push_back(back.boundary_edges[e]);
  ASSERT_EQ(tag1.size(), 12u);
  for (std::size_t k = 0; k + 1 < tag1.size(); ++k) EXPECT_EQ(tag1[k][1], tag1[k + 1][0]) << k;
  EXPECT_EQ(back.vertex_tag, mesh.vertex_tag);
}

TEST_F(MshLayout, BinaryHeaderIsGmshs) {
  const auto path = dir_ / "m.msh";
  write_msh(holed_grid(), path, MshFormat::v41_binary);
  const auto text = read_text(path);
  const std::string head = "$MeshFormat\n4.1 1 8\n";
  ASSERT_EQ(text.substr(0, head.size()), head);
  std::int32_t one = 0;
  std::memcpy(&one, text.data() + head.size(), 4);
  EXPECT_EQ(one, 1);
  EXPECT_EQ(text.substr(head.size() + 4, 16), "\n$EndMeshFormat\n");
  // $Nodes: 4 size_t (1 block, 25 nodes, tags 1..25), then the block header as 3 ints and a
  // size_t, then the 25 tags as size_t.
  const auto at = text.find("$Nodes\n");
  ASSERT_NE(at, std::string::npos);
  const char* p = text.data() + at + 7;
  std::uint64_t header[4];
  std::memcpy(header, p, sizeof header);
  EXPECT_EQ(header[0], 1u);
  EXPECT_EQ(header[1], 25u);
  EXPECT_EQ(header[2], 1u);
  EXPECT_EQ(header[3], 25u);
  std::int32_t block[3];
  std::memcpy(block, p + 32, sizeof block);
  EXPECT_EQ(block[0], 2);
  EXPECT_EQ(block[1], 1);
  EXPECT_EQ(block[2], 0);
  std::uint64_t n = 0, first_tag = 0;
  std::memcpy(&n, p + 44, 8);
  std::memcpy(&first_tag, p + 52, 8);
  EXPECT_EQ(n, 25u);
  EXPECT_EQ(first_tag, 1u);
}

// --- the reader on hand-written files -------------------------------------------------

using MshReader = TempDirTest;

TEST_F(MshReader, SparseTagsBlocksPhysicalsAndOtherElements41) {
  // Two node blocks (one parametric), sparse unordered tags; a line on a curve with a
  // physical group (tag 7) and one on a curve without (entity tag 5); a triangle; a point.
  const std::string msh = R"($MeshFormat
4.1 0 8
$EndMeshFormat
$Comments
anything $Nodes here is ignored
$EndComments
$Entities
1 2 1 0
9 0 0 0 0
4 0 0 0 2 0 0 1 7 0
5 0 0 0 2 0 0 0 0
1 0 0 0 2 2 0 1 1 0
$EndEntities
$Nodes
2 6 3 900
1 4 1 2
900
30
2 0 0 0.5
0.5 0 0 0.25
2 1 0 4
3
40
50
60
2 2 0
0 2 0
1.5 1 0
1 1 0
$EndNodes
$Elements
5 5 1 5
0 9 15 1
1 40
1 4 1 1
2 40 900
1 5 1 1
3 900 3
2 1 3 1
4 40 900 3 60
2 1 2 1
5 60 3 50
$EndElements
)";
  write_text(dir_ / "h.msh", msh);
  const auto m = read_msh(dir_ / "h.msh");
  ASSERT_EQ(m.n_vertices(), 6);
  // Vertices in tag order: 3, 30, 40, 50, 60, 900.
  EXPECT_EQ(m.coords, (std::vector<Point>{{2, 2}, {0.5, 0}, {0, 2}, {1.5, 1}, {1, 1}, {2, 0}}));
  ASSERT_EQ(m.n_quads(), 1);
  EXPECT_EQ(m.quads[0], (std::array<std::int64_t, 4>{2, 5, 0, 4}));
  EXPECT_EQ(m.n_non_quad_elements, 1);
  ASSERT_EQ(m.boundary_edges.size(), 2u);
  EXPECT_EQ(m.boundary_edges[0], (std::array<std::int64_t, 2>{2, 5}));
  EXPECT_EQ(m.boundary_edges[1], (std::array<std::int64_t, 2>{5, 0}));
  EXPECT_EQ(m.boundary_edge_tag, (std::vector<std::int32_t>{7, 5}));
  EXPECT_EQ(m.boundary_edge_ring, (std::vector<std::int32_t>{0, 0}));
  EXPECT_EQ(m.vertex_tag, (std::vector<std::int32_t>{5, 0, 7, 0, 0, 5}));
}

TEST_F(MshReader, VerySparseTags) {
  // Tags too sparse for a table: the binary-search path, same numbering rule.
  const std::string msh = R"($MeshFormat
2.2 0 8
$EndMeshFormat
$Nodes
4
4000000000 0 1 0
1 0 0 0
3000000 1 1 0
70000 1 0 0
$EndNodes
$Elements
1
1 3 2 1 1 1 70000 3000000 4000000000
$EndElements
)";
  write_text(dir_ / "h.msh", msh);
  const auto m = read_msh(dir_ / "h.msh");
  EXPECT_EQ(m.coords, (std::vector<Point>{{0, 0}, {1, 0}, {1, 1}, {0, 1}}));
  ASSERT_EQ(m.n_quads(), 1);
  EXPECT_EQ(m.quads[0], (std::array<std::int64_t, 4>{0, 1, 2, 3}));
  // The same file with a duplicate tag is rejected, naming the section's line.
  auto dup = msh;
  dup.replace(dup.find("70000 1 0 0"), 5, "00001");
  write_text(dir_ / "d.msh", dup);
  EXPECT_THAT([&] { read_msh(dir_ / "d.msh"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("line 4: duplicate node tag 1")));
}

TEST_F(MshReader, GmshWritesANodeTwice) {
  // Gmsh 4.8's mesh of the Gulf of Mexico gave 4 of its 5 million nodes twice, the same tag
  // and coordinates in one curve's block; "duplicate node tag 106767" refused the file. A
  // node given twice the same is one node, with dense tags and with sparse ones; a tag
  // given twice with other coordinates is still refused.
  for (const std::uint64_t scale : {1ull, 1000000000ull}) {
    auto tag = [&](int t) { return std::to_string(t * scale); };
    const std::string msh =
        "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n2 6 1 " + tag(4) + "\n1 1 0 3\n" + tag(1) +
        "\n" + tag(2) + "\n" + tag(2) + "\n0 0 0\n1 0 0\n1 0 0\n2 1 0 3\n" + tag(3) + "\n" +
        tag(4) + "\n" + tag(1) +
        "\n1 1 0\n0 1 0\n0 0 0\n$EndNodes\n$Elements\n1 1 1 1\n"
        "2 1 3 1\n1 " +
        tag(1) + " " + tag(2) + " " + tag(3) + " " + tag(4) + "\n$EndElements\n";
    write_text(dir_ / "twice.msh", msh);
    const auto m = read_msh(dir_ / "twice.msh");
    EXPECT_EQ(m.coords, (std::vector<Point>{{0, 0}, {1, 0}, {1, 1}, {0, 1}})) << scale;
    ASSERT_EQ(m.n_quads(), 1);
    EXPECT_EQ(m.quads[0], (std::array<std::int64_t, 4>{0, 1, 2, 3}));
    auto other = msh;
    other.replace(other.rfind("0 0 0\n$EndNodes"), 5, "0 0.5 0");
    write_text(dir_ / "other.msh", other);
    EXPECT_THAT([&] { read_msh(dir_ / "other.msh"); },
                ::testing::ThrowsMessage<InputError>(HasSubstr("duplicate node tag " + tag(1))))
        << scale;
  }
}

TEST_F(MshReader, Msh22TagsFallBackToElementary) {
  const std::string msh = R"($MeshFormat
2.2 0 8
$EndMeshFormat
$Nodes
4
10 0 0 0
20 1 0 0
30 1 1 0
40 0 1 0
$EndNodes
$Elements
4
1 15 2 0 1 10
2 1 2 6 1 10 20
3 1 2 0 4 20 30
4 3 2 1 1 10 20 30 40
$EndElements
)";
  write_text(dir_ / "h.msh", msh);
  const auto m = read_msh(dir_ / "h.msh");
  EXPECT_EQ(m.n_vertices(), 4);
  ASSERT_EQ(m.n_quads(), 1);
  EXPECT_EQ(m.quads[0], (std::array<std::int64_t, 4>{0, 1, 2, 3}));
  EXPECT_EQ(m.boundary_edge_tag, (std::vector<std::int32_t>{6, 4}));
  EXPECT_EQ(m.vertex_tag, (std::vector<std::int32_t>{6, 4, 4, 0}));
}

/// A tiny MSH 2.2 binary file (one quad, one line) in native or swapped byte order.
std::string msh22_binary(bool swapped) {
  std::string s = "$MeshFormat\n2.2 1 8\n";
  const auto put = [&](auto v) {
    char b[sizeof v];
    std::memcpy(b, &v, sizeof v);
    if (swapped) std::reverse(b, b + sizeof v);
    s.append(b, sizeof v);
  };
  put(std::int32_t{1});
  s += "\n$EndMeshFormat\n$Nodes\n4\n";
  const double xy[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0.1, 0.9}};
  for (int i = 0; i < 4; ++i) {
    put(std::int32_t{10 + i});  // 10 = '\n' as the first data byte: must not be skipped
    put(xy[i][0]), put(xy[i][1]), put(0.0);
  }
  s += "\n$EndNodes\n$Elements\n2\n";
  put(std::int32_t{1}), put(std::int32_t{1}), put(std::int32_t{2});  // type, count, tags
  put(std::int32_t{1}), put(std::int32_t{8}), put(std::int32_t{3}), put(std::int32_t{10}),
      put(std::int32_t{11});
  put(std::int32_t{3}), put(std::int32_t{1}), put(std::int32_t{2});
  put(std::int32_t{2}), put(std::int32_t{1}), put(std::int32_t{1});
  for (int i = 0; i < 4; ++i) put(std::int32_t{10 + i});
  s += "\n$EndElements\n";
  return s;
}

TEST_F(MshReader, Binary22EitherByteOrder) {
  for (bool swapped : {false, true}) {
    SCOPED_TRACE(swapped ? "swapped" : "native");
    write_text(dir_ / "b.msh", msh22_binary(swapped));
    const auto m = read_msh(dir_ / "b.msh");
    EXPECT_EQ(m.coords, (std::vector<Point>{{0, 0}, {1, 0}, {1, 1}, {0.1, 0.9}}));
    ASSERT_EQ(m.n_quads(), 1);
    EXPECT_EQ(m.quads[0], (std::array<std::int64_t, 4>{0, 1, 2, 3}));
    ASSERT_EQ(m.boundary_edges.size(), 1u);
    EXPECT_EQ(m.boundary_edges[0], (std::array<std::int64_t, 2>{0, 1}));
    EXPECT_EQ(m.boundary_edge_tag, std::vector<std::int32_t>{8});
  }
}

TEST_F(MshReader, MalformedFilesNameTheLine) {
  write_msh(holed_grid(), dir_ / "good.msh", MshFormat::v41_ascii);
  const auto good = lines_of(read_text(dir_ / "good.msh"));
  const auto join = [](const std::vector<std::string>& lines) {
    std::string s;
    for (const auto& l : lines) s += l + "\n";
    return s;
  };
  struct Case {
    std::string name, needle;
    std::vector<std::string> lines;
  };
  std::vector<Case> cases;
  {  // A coordinate that is not a number.
    auto l = good;
    const int nodes = find_line(l, "$Nodes");
    const int line = nodes + 3 + 25 + 4;  // header, block header, 25 tags, then the 5th point
    l[line] = "1000.1 abc 0";
    cases.push_back(
        {"bad coordinate", fmt::format("line {}: expected a number (y), got 'abc'", line + 1), l});
  }
  {  // An element on a node that does not exist.
    auto l = good;
    const int elements = find_line(l, "$Elements");
    const int line = static_cast<int>(find_line(l, "$EndElements")) - 1;
    ASSERT_GT(line, elements);
    l[line] = fmt::format("{} 1 2 3 77", 24 + 15);
    cases.push_back(
        {"unknown node", fmt::format("line {}: element references node 77", line + 1), l});
  }
  {  // An unknown element type.
    auto l = good;
    const int elements = find_line(l, "$Elements");
    l[elements + 2] = "1 1 999 12";
    cases.push_back(
        {"unknown type", fmt::format("line {}: unknown element type 999", elements + 3), l});
  }
  {  // A missing end marker.
    auto l = good;
    const int end = find_line(l, "$EndNodes");
    l[end] = "$EndNodez";
    cases.push_back(
        {"bad end", fmt::format("line {}: expected $EndNodes, got '$EndNodez'", end + 1), l});
  }
  {  // Truncated in the middle of $Elements: in the last block, whose count still fits in
     // the bytes left (an earlier cut is refused at a count: see test_reader_limits.cpp).
    auto l = good;
    l.resize(static_cast<std::size_t>(find_line(l, "$EndElements") - 2));
    cases.push_back({"truncated", "unexpected end of file", l});
  }
  {  // Node count that does not match the blocks.
    auto l = good;
    const int nodes = find_line(l, "$Nodes");
    l[nodes + 1] = "1 26 1 25";
    cases.push_back({"node count", "$Nodes declares 26 nodes but its blocks hold 25", l});
  }
  cases.push_back({"not msh", "line 1: not a Gmsh MSH file", {"hello world", "1 2 3"}});
  cases.push_back({"version",
                   "line 2: MSH version '3.0' is not supported",
                   {"$MeshFormat", "3.0 0 8", "$EndMeshFormat"}});
  cases.push_back({"no elements",
                   "no $Elements section",
                   {"$MeshFormat", "2.2 0 8", "$EndMeshFormat", "$Nodes", "0", "$EndNodes"}});
  for (const auto& c : cases) {
    const auto path = dir_ / "bad.msh";
    write_text(path, join(c.lines));
    try {
      read_msh(path);
      ADD_FAILURE() << c.name << ": no exception";
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(path.string() + ": ")) << c.name;
      EXPECT_THAT(e.what(), HasSubstr(c.needle)) << c.name;
    }
  }
  EXPECT_THROW(read_msh(dir_ / "missing.msh"), InputError);
}

TEST_F(MshReader, TruncatedOrCorruptBinaryIsAnInputError) {
  const auto path = dir_ / "b.msh";
  write_msh(holed_grid(), path, MshFormat::v41_binary);
  const auto data = read_text(path);
  write_text(path, data.substr(0, data.find("$EndElements") - 20));
  try {
    read_msh(path);
    ADD_FAILURE() << "no exception";
  } catch (const InputError& e) {
    // The block's element count no longer fits in what is left of the file.
    EXPECT_THAT(e.what(), HasSubstr(": byte "));
    EXPECT_THAT(e.what(), HasSubstr("is larger than the file allows"));
  }
  // A node count of 2^60 must fail cleanly, not try to allocate.
  auto corrupt = data;
  const auto at = corrupt.find("$Nodes\n") + 7 + 8;
  const std::uint64_t huge = std::uint64_t{1} << 60;
  std::memcpy(corrupt.data() + at, &huge, 8);
  write_text(path, corrupt);
  EXPECT_THAT([&] { read_msh(path); }, ::testing::ThrowsMessage<InputError>(HasSubstr(fmt::format(
                                           "byte {}: number of nodes {} is larger", at, huge))));
}

// --- failed writes ----------------------------------------------------------------------

using MeshWrite = TempDirTest;

TEST_F(MeshWrite, MissingDirectoryThrowsAndCreatesNothing) {
  const auto mesh = holed_grid();
  for (auto f : kAllFormats) {
    const auto path = dir_ / "no_such_dir" / "m.msh";
    EXPECT_THROW(write_msh(mesh, path, f), InternalError);
    EXPECT_FALSE(fs::exists(path));
  }
  EXPECT_THROW(write_vtu(mesh, dir_ / "no_such_dir" / "m.vtu"), InternalError);
  EXPECT_FALSE(fs::exists(dir_ / "no_such_dir"));
}

TEST_F(MeshWrite, FailureMidWriteKeepsExistingFileAndLeavesNoTemporary) {
  auto bad = holed_grid();
  bad.coords[20].y = std::nan("");  // found only once the headers have been written
  auto bad_quad = holed_grid();
  bad_quad.quads[3][2] = 999;
  for (const std::string name : {"m.msh", "m.vtu"}) {
    const auto path = dir_ / name;
    write_mesh(holed_grid(), path);
    const auto before = read_text(path);
    ASSERT_FALSE(before.empty());
    for (auto f : kAllFormats) {
      EXPECT_THROW(write_mesh(bad, path, f), InternalError) << name;
      EXPECT_THROW(write_mesh(bad_quad, path, f), InternalError) << name;
    }
    EXPECT_EQ(read_text(path), before) << name;
  }
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir_)) left.push_back(e.path().filename().string());
  std::sort(left.begin(), left.end());
  EXPECT_EQ(left, (std::vector<std::string>{"m.msh", "m.vtu"}));
}

TEST_F(MeshWrite, ByExtension) {
  const auto mesh = holed_grid();
  write_mesh(mesh, dir_ / "a.msh");
  EXPECT_EQ(read_text(dir_ / "a.msh").substr(0, 20), "$MeshFormat\n4.1 0 8\n");
  write_mesh(mesh, dir_ / "b.MSH", MshFormat::v41_binary);
  EXPECT_EQ(read_text(dir_ / "b.MSH").substr(0, 20), "$MeshFormat\n4.1 1 8\n");
  write_mesh(mesh, dir_ / "c.msh", MshFormat::v22_ascii);
  EXPECT_EQ(read_text(dir_ / "c.msh").substr(0, 20), "$MeshFormat\n2.2 0 8\n");
  write_mesh(mesh, dir_ / "d.vtu");
  EXPECT_EQ(read_text(dir_ / "d.vtu").substr(0, 21), "<?xml version=\"1.0\"?>");
  EXPECT_THROW(write_mesh(mesh, dir_ / "e.obj"), InputError);
  EXPECT_FALSE(fs::exists(dir_ / "e.obj"));
}

// --- VTU layout -----------------------------------------------------------------------

using Vtu = TempDirTest;

TEST_F(Vtu, AppendedBlocksMatchTheHeader) {
  const auto mesh = holed_grid();
  write_vtu(mesh, dir_ / "m.vtu");
  const auto text = read_text(dir_ / "m.vtu");
  EXPECT_THAT(text, HasSubstr("header_type=\"UInt64\""));
  EXPECT_THAT(text, HasSubstr("byte_order=\"LittleEndian\""));
  EXPECT_THAT(text, HasSubstr("NumberOfPoints=\"25\" NumberOfCells=\"15\""));
  const auto start = text.find("<AppendedData encoding=\"raw\">");
  ASSERT_NE(start, std::string::npos);
  const auto us = text.find('_', start);
  std::size_t p = us + 1;
  // Each block: its byte count, then the bytes. Check every offset attribute too.
  const std::vector<std::pair<std::string, std::uint64_t>> blocks = {
      {"boundary_tag", 25 * 4},  {"scaled_jacobian", 15 * 8}, {"part", 15 * 4}, {"Points", 25 * 24},
      {"connectivity", 15 * 32}, {"offsets", 15 * 8},         {"types", 15}};
  std::map<std::string, std::string> payload;
  for (const auto& [name, size] : blocks) {
    EXPECT_THAT(text, HasSubstr(fmt::format("Name=\"{}\"", name)));
    const auto attr = text.find(fmt::format("Name=\"{}\"", name));
    const auto off = text.find("offset=\"", attr) + 8;
    EXPECT_EQ(std::stoull(text.substr(off)), p - us - 1) << name;
    std::uint64_t n = 0;
    std::memcpy(&n, text.data() + p, 8);
    EXPECT_EQ(n, size) << name;
    payload[name] = text.substr(p + 8, n);
    p += 8 + n;
  }
  EXPECT_EQ(text.substr(p), "\n  </AppendedData>\n</VTKFile>\n");
  std::vector<std::int64_t> conn(60), offsets(15);
  std::memcpy(conn.data(), payload["connectivity"].data(), 480);
  std::memcpy(offsets.data(), payload["offsets"].data(), 120);
  for (std::size_t q = 0; q < 15; ++q) {
    for (int k = 0; k < 4; ++k) EXPECT_EQ(conn[4 * q + k], mesh.quads[q][k]);
    EXPECT_EQ(offsets[q], static_cast<std::int64_t>(4 * (q + 1)));
  }
  EXPECT_EQ(payload["types"], std::string(15, '\x09'));
}

// --- Gmsh re-saving our files ----------------------------------------------------------

using GmshResave = TempDirTestP<MshFormat>;

TEST_P(GmshResave, GmshKeepsNodesQuadsAndBoundary) {
  const auto mesh = holed_grid();
  const auto ours = dir_ / "ours.msh";
  write_msh(mesh, ours, GetParam());
  // Loading a .msh and `-save` re-writes the mesh without remeshing.
  const std::pair<const char*, const char*> outputs[] = {
      {"msh41", ""}, {"msh41", "-bin"}, {"msh22", ""}, {"msh22", "-bin"}};
  for (const auto& [format, bin] : outputs) {
    SCOPED_TRACE(fmt::format("{} {}", format, bin));
    const auto out = dir_ / fmt::format("gmsh_{}{}.msh", format, bin[0] ? "_bin" : "");
    const auto cmd = fmt::format("'{}' '{}' -save -format {} {} -o '{}'", GMSH_EXECUTABLE,
                                 ours.string(), format, bin, out.string());
    ASSERT_EQ(run(cmd, dir_ / "gmsh.log"), 0) << cmd << "\n" << read_text(dir_ / "gmsh.log");
    const auto back = read_msh(out);
    EXPECT_EQ(back.n_non_quad_elements, 0);
    expect_same_mesh(mesh, back, 1e-12);
    ASSERT_EQ(back.n_vertices(), mesh.n_vertices());
    const auto map = match_vertices(mesh, back, 1e-12);
    for (std::size_t v = 0; v < map.size(); ++v) {
      ASSERT_GE(map[v], 0);
      EXPECT_EQ(back.vertex_tag[map[v]], mesh.vertex_tag[v]) << v;
    }
    // Gmsh keeps node tags, and the reader numbers vertices by tag: our numbering comes
    // back. Except that Gmsh 4.8's MSH 2.2 writer renumbers the nodes entity by entity,
    // and after reading a 2.2 file (which has no node entities) it has moved the boundary
    // nodes onto the curves.
    const bool tags_kept = GetParam() != MshFormat::v22_ascii || std::string(format) == "msh41";
    if (tags_kept) {
      for (std::size_t v = 0; v < map.size(); ++v) EXPECT_EQ(map[v], static_cast<std::int64_t>(v));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllFormats, GmshResave, ::testing::ValuesIn(kAllFormats),
                         [](const auto& info) { return std::string(extension_name(info.param)); });

// --- meshio reading our files ----------------------------------------------------------

nlohmann::json meshio_summary(const fs::path& mesh, const fs::path& dir) {
  const auto out = dir / (mesh.filename().string() + ".json");
  const auto cmd = fmt::format("'{}' '{}/meshio_summary.py' '{}' '{}'", PARAQUAD_PYTHON,
                               PARAQUAD_TEST_DIR, mesh.string(), out.string());
  const int status = run(cmd, dir / "meshio.log");
  if (status != 0) {
    ADD_FAILURE() << cmd << "\n" << read_text(dir / "meshio.log");
    return {};
  }
  return nlohmann::json::parse(read_text(out));
}

void expect_meshio_sees(const nlohmann::json& j, const QuadMesh& mesh) {
  ASSERT_TRUE(j.is_object());
  const auto& pts = j.at("points");
  ASSERT_EQ(pts.size(), mesh.coords.size());
  for (std::size_t v = 0; v < mesh.coords.size(); ++v) {
    EXPECT_EQ(bits(pts[v][0].get<double>()), bits(mesh.coords[v].x)) << v;
    EXPECT_EQ(bits(pts[v][1].get<double>()), bits(mesh.coords[v].y)) << v;
    EXPECT_EQ(pts[v][2].get<double>(), 0.0);
  }
  std::vector<std::array<std::int64_t, 4>> quads;
  std::size_t lines = 0;
  for (const auto& block : j.at("cells")) {
    if (block.at("type") == "quad")
      for (const auto& q : block.at("data")) quads.push_back(q.get<std::array<std::int64_t, 4>>());
    else if (block.at("type") == "line")
      lines += block.at("data").size();
    else
      ADD_FAILURE() << "unexpected cell type " << block.at("type");
  }
  EXPECT_EQ(quads, mesh.quads);
  EXPECT_EQ(lines, mesh.boundary_edges.size());
}

using Meshio = TempDirTestP<MshFormat>;

TEST_P(Meshio, ReadsOurMsh) {
  const auto mesh = holed_grid();
  const auto path = dir_ / "m.msh";
  write_msh(mesh, path, GetParam());
  const auto j = meshio_summary(path, dir_);
  expect_meshio_sees(j, mesh);
  if (HasFailure()) return;
  // Physical tags: quads in "domain" (1), lines by boundary tag, block by block in order.
  std::vector<std::int64_t> line_phys, quad_phys;
  const auto& cells = j.at("cells");
  const auto& phys = j.at("cell_data").at("gmsh:physical");
  ASSERT_EQ(phys.size(), cells.size());
  for (std::size_t b = 0; b < cells.size(); ++b)
    for (const auto& t : phys[b])
      (cells[b].at("type") == "quad" ? quad_phys : line_phys).push_back(t);
  EXPECT_EQ(quad_phys, std::vector<std::int64_t>(mesh.quads.size(), 1));
  EXPECT_EQ(line_phys, std::vector<std::int64_t>(mesh.boundary_edge_tag.begin(),
                                                 mesh.boundary_edge_tag.end()));
}

INSTANTIATE_TEST_SUITE_P(AllFormats, Meshio, ::testing::ValuesIn(kAllFormats),
                         [](const auto& info) { return std::string(extension_name(info.param)); });

using MeshioVtu = TempDirTest;

TEST_F(MeshioVtu, ReadsOurVtuWithItsData) {
  auto mesh = holed_grid();
  mesh.coords[7].x = std::nextafter(mesh.coords[7].x, 2e3);  // odd last bits survive too
  const auto path = dir_ / "m.vtu";
  write_vtu(mesh, path);
  const auto j = meshio_summary(path, dir_);
  ASSERT_TRUE(j.is_object());
  const auto& pts = j.at("points");
  ASSERT_EQ(pts.size(), mesh.coords.size());
  for (std::size_t v = 0; v < mesh.coords.size(); ++v) {
    EXPECT_EQ(bits(pts[v][0].get<double>()), bits(mesh.coords[v].x)) << v;
    EXPECT_EQ(bits(pts[v][1].get<double>()), bits(mesh.coords[v].y)) << v;
  }
  ASSERT_EQ(j.at("cells").size(), 1u);
  EXPECT_EQ(j.at("cells")[0].at("type"), "quad");
  const auto quads = j.at("cells")[0].at("data").get<std::vector<std::array<std::int64_t, 4>>>();
  EXPECT_EQ(quads, mesh.quads);
  EXPECT_EQ(j.at("point_data").at("boundary_tag").get<std::vector<std::int32_t>>(),
            mesh.vertex_tag);
  EXPECT_EQ(j.at("cell_data").at("part")[0].get<std::vector<std::int32_t>>(), mesh.quad_part);
  const auto sj = j.at("cell_data").at("scaled_jacobian")[0].get<std::vector<double>>();
  const auto expected = scaled_jacobians(mesh);
  ASSERT_EQ(sj.size(), expected.size());
  for (std::size_t q = 0; q < sj.size(); ++q) EXPECT_EQ(bits(sj[q]), bits(expected[q])) << q;
  // The grid is sheared: the figures are not all 1, so this checks real values.
  EXPECT_LT(*std::min_element(sj.begin(), sj.end()), 0.9999);
}

// --- meshes written by Gmsh itself ------------------------------------------------------

using GmshOwn = TempDirTest;

TEST_F(GmshOwn, SameMeshInEveryFormat) {
  const std::string geo = std::string(PARAQUAD_TEST_DIR) + "/square_hole.geo";
  const std::pair<const char*, const char*> outputs[] = {
      {"msh41", ""}, {"msh41", "-bin"}, {"msh22", ""}, {"msh22", "-bin"}};
  std::vector<QuadMesh> meshes;
  for (const auto& [format, bin] : outputs) {
    const auto out = dir_ / fmt::format("g_{}{}.msh", format, bin[0] ? "_bin" : "");
    const auto cmd = fmt::format("'{}' '{}' -2 -format {} {} -o '{}'", GMSH_EXECUTABLE, geo, format,
                                 bin, out.string());
    ASSERT_EQ(run(cmd, dir_ / "gmsh.log"), 0) << cmd << "\n" << read_text(dir_ / "gmsh.log");
    meshes.push_back(read_msh(out));
  }
  const auto& m = meshes[0];
  ASSERT_GT(m.n_quads(), 20);
  EXPECT_EQ(m.n_non_quad_elements, 0);  // RecombineAll with Blossom full-quad
  // The quads tile the square minus the hole.
  double area = 0;
  for (const auto& q : m.quads)
    for (int k = 0; k < 4; ++k) area += 0.5 * cross(m.coords[q[k]], m.coords[q[(k + 1) % 4]]);
  EXPECT_NEAR(std::abs(area), 1.0 - 0.3 * 0.3, 1e-12);
  // Boundary: physical 1 is the outer square (length 4), 2 the hole (length 1.2).
  std::map<std::int32_t, double> length;
  std::set<std::int64_t> on_boundary;
  for (std::size_t e = 0; e < m.boundary_edges.size(); ++e) {
    const auto [a, b] = m.boundary_edges[e];
    length[m.boundary_edge_tag[e]] += distance(m.coords[a], m.coords[b]);
    on_boundary.insert(a);
    on_boundary.insert(b);
  }
  ASSERT_EQ(length.size(), 2u);
  EXPECT_NEAR(length[1], 4.0, 1e-12);
  EXPECT_NEAR(length[2], 1.2, 1e-12);
  EXPECT_EQ(static_cast<std::size_t>(m.n_vertices() -
                                     std::count(m.vertex_tag.begin(), m.vertex_tag.end(), 0)),
            on_boundary.size());
  EXPECT_EQ(std::set<std::int32_t>(m.boundary_edge_ring.begin(), m.boundary_edge_ring.end()),
            (std::set<std::int32_t>{0, 1}));
  for (std::size_t k = 1; k < meshes.size(); ++k) {
    SCOPED_TRACE(fmt::format("{} {}", outputs[k].first, outputs[k].second));
    const auto& o = meshes[k];
    ASSERT_EQ(o.n_vertices(), m.n_vertices());
    EXPECT_EQ(o.quads, m.quads);
    EXPECT_EQ(o.boundary_edges, m.boundary_edges);
    EXPECT_EQ(o.boundary_edge_tag, m.boundary_edge_tag);
    EXPECT_EQ(o.vertex_tag, m.vertex_tag);
    EXPECT_EQ(o.n_non_quad_elements, m.n_non_quad_elements);
    for (std::size_t v = 0; v < m.coords.size(); ++v) {
      EXPECT_NEAR(o.coords[v].x, m.coords[v].x, 1e-12);
      EXPECT_NEAR(o.coords[v].y, m.coords[v].y, 1e-12);
    }
  }
}

}  // namespace
}  // namespace paraquad

// --- coastal model grids (SCHISM .gr3, ADCIRC .14, SMS .2dm) ---------------------------

namespace paraquad {
namespace {

using ModelGrid = TempDirTest;

/// The file's whitespace-separated tokens, line by line.
std::vector<std::vector<std::string>> token_lines(const fs::path& p) {
  std::istringstream in(read_text(p));
  std::vector<std::vector<std::string>> lines;
  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line);
    std::vector<std::string> tokens;
    for (std::string w; words >> w;) tokens.push_back(w);
    lines.push_back(tokens);
  }
  return lines;
}

std::int64_t integer(const std::string& s) { return std::stoll(s); }

/// The boundary loops as SCHISM / ADCIRC list them: (flag, node ids), after the elements.
struct LandSegment {
  int flag;
  std::vector<std::int64_t> nodes;  // 1-based, as written
};

std::vector<LandSegment> land_segments(const std::vector<std::vector<std::string>>& lines,
                                       std::size_t at, std::int64_t& total) {
  EXPECT_EQ(integer(lines.at(at)[0]), 0) << "open boundaries";
  EXPECT_EQ(integer(lines.at(at + 1)[0]), 0) << "open boundary nodes";
  const auto nbou = integer(lines.at(at + 2)[0]);
  total = integer(lines.at(at + 3)[0]);
  std::vector<LandSegment> segments;
  std::size_t line = at + 4;
  for (std::int64_t k = 0; k < nbou; ++k) {
    LandSegment s;
    const auto n = integer(lines.at(line)[0]);
    s.flag = static_cast<int>(integer(lines.at(line)[1]));
    ++line;
    for (std::int64_t j = 0; j < n; ++j) s.nodes.push_back(integer(lines.at(line++)[0]));
    segments.push_back(s);
  }
  EXPECT_EQ(line, lines.size()) << "lines after the land boundaries";
  return segments;
}

/// Every boundary edge of `mesh` once, in its direction, along the segments' consecutive
/// nodes (with `closed`, the last node back to the first too).
void expect_segments_cover_the_boundary(const QuadMesh& mesh,
                                        const std::vector<std::vector<std::int64_t>>& loops,
                                        bool closed) {
  std::multiset<std::pair<std::int64_t, std::int64_t>> want, got;
  for (const auto& e : mesh.boundary_edges) want.insert({e[0] + 1, e[1] + 1});
  for (const auto& loop : loops) {
    ASSERT_GE(loop.size(), 3u);
    for (std::size_t i = 0; i + 1 < loop.size(); ++i) got.insert({loop[i], loop[i + 1]});
    if (closed) got.insert({loop.back(), loop.front()});
  }
  EXPECT_TRUE(got == want);
}

TEST_F(ModelGrid, Gr3HasTheNodesQuadsAndLandBoundaries) {
  const QuadMesh mesh = holed_grid();
  write_mesh(mesh, dir_ / "hgrid.gr3");
  const auto lines = token_lines(dir_ / "hgrid.gr3");
  ASSERT_GE(lines.size(), 2u + 25 + 15 + 4);
  EXPECT_EQ(lines[1], (std::vector<std::string>{"15", "25"}));
  for (std::size_t v = 0; v < 25; ++v) {
    const auto& l = lines[2 + v];
    ASSERT_EQ(l.size(), 4u);
    EXPECT_EQ(integer(l[0]), static_cast<std::int64_t>(v) + 1);
    EXPECT_EQ(bits(std::stod(l[1])), bits(mesh.coords[v].x)) << "node " << v + 1;
    EXPECT_EQ(bits(std::stod(l[2])), bits(mesh.coords[v].y)) << "node " << v + 1;
    EXPECT_EQ(std::stod(l[3]), 0.0);  // depth
  }
  for (std::size_t q = 0; q < 15; ++q) {
    const auto& l = lines[27 + q];
    ASSERT_EQ(l.size(), 6u);
    EXPECT_EQ(integer(l[0]), static_cast<std::int64_t>(q) + 1);
    EXPECT_EQ(l[1], "4");
    for (int c = 0; c < 4; ++c) EXPECT_EQ(integer(l[2 + c]), mesh.quads[q][c] + 1);
  }
  std::int64_t total = 0;
  const auto segments = land_segments(lines, 42, total);
  ASSERT_EQ(segments.size(), 2u);
  EXPECT_EQ(total, 16 + 4);
  EXPECT_EQ(segments[0].flag, 0);  // the outer ring: mainland
  EXPECT_EQ(segments[0].nodes.size(), 16u);
  EXPECT_EQ(segments[0].nodes.front(), 1);  // from the first boundary edge, (0, 0)
  EXPECT_EQ(segments[1].flag, 1);  // the hole: an island
  EXPECT_EQ(segments[1].nodes, (std::vector<std::int64_t>{7, 12, 13, 8}));
  expect_segments_cover_the_boundary(mesh, {segments[0].nodes, segments[1].nodes}, true);
}

TEST_F(ModelGrid, Fort14SplitsEveryQuadAlongItsShorterDiagonalAndClosesItsLoops) {
  QuadMesh mesh = holed_grid();
  // The grid's cells are sheared so that 1–3 is their shorter diagonal; the top-right cell
  // is made a kite whose 0–2 diagonal is the shorter.
  mesh.coords[24] = mesh.coords[24] - Point{0.3, 0.3};
  write_mesh(mesh, dir_ / "fort.14");
  const auto lines = token_lines(dir_ / "fort.14");
  EXPECT_EQ(lines[1], (std::vector<std::string>{"30", "25"}));
  const auto at = [&](std::int64_t id) { return mesh.coords[static_cast<std::size_t>(id - 1)]; };
  int split_13 = 0;
  for (std::size_t q = 0; q < 15; ++q) {
    const auto& quad = mesh.quads[q];
    double area = 0;
    std::set<std::int64_t> corners;
    for (int t = 0; t < 2; ++t) {
      const auto& l = lines[27 + 2 * q + t];
      ASSERT_EQ(l.size(), 5u);
      EXPECT_EQ(integer(l[0]), static_cast<std::int64_t>(2 * q + t) + 1);
      EXPECT_EQ(l[1], "3");
      const Point a = at(integer(l[2])), b = at(integer(l[3])), c = at(integer(l[4]));
      const double twice = cross(b - a, c - a);
      EXPECT_GT(twice, 0) << "triangle " << 2 * q + t + 1 << " is not counter-clockwise";
      area += 0.5 * twice;
      for (int k = 2; k < 5; ++k) corners.insert(integer(l[k]) - 1);
    }
    EXPECT_EQ(corners, std::set<std::int64_t>(quad.begin(), quad.end()));
    const Point p0 = mesh.coords[quad[0]], p1 = mesh.coords[quad[1]], p2 = mesh.coords[quad[2]],
                p3 = mesh.coords[quad[3]];
    EXPECT_NEAR(area, 0.5 * (cross(p1 - p0, p2 - p0) + cross(p2 - p0, p3 - p0)), 1e-9);
    // The diagonal the two triangles share is the quad's shorter one.
    const std::set<std::int64_t> first{integer(lines[27 + 2 * q][2]) - 1,
                                       integer(lines[27 + 2 * q][3]) - 1,
                                       integer(lines[27 + 2 * q][4]) - 1};
    const bool shares_13 = !first.count(quad[2]) || !first.count(quad[0]);
    const bool shorter_13 = distance(p1, p3) < distance(p0, p2);
    EXPECT_EQ(shares_13, shorter_13) << "quad " << q;
    split_13 += shares_13;
  }
  EXPECT_EQ(split_13, 14);  // all but the kite
  std::int64_t total = 0;
  const auto segments = land_segments(lines, 57, total);
  ASSERT_EQ(segments.size(), 2u);
  EXPECT_EQ(total, 17 + 5);
  EXPECT_EQ(segments[0].flag, 0);
  EXPECT_EQ(segments[1].flag, 1);
  for (const auto& s : segments) EXPECT_EQ(s.nodes.front(), s.nodes.back()) << "not closed";
  expect_segments_cover_the_boundary(mesh, {segments[0].nodes, segments[1].nodes}, false);
}

TEST_F(ModelGrid, Sms2dmHasNodesQuadsAndClosedNodeStrings) {
  const QuadMesh mesh = holed_grid();
  write_mesh(mesh, dir_ / "mesh.2dm");
  const auto lines = token_lines(dir_ / "mesh.2dm");
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines[0], std::vector<std::string>{"MESH2D"});
  int nd = 0, e4q = 0;
  std::vector<std::vector<std::int64_t>> strings(1);
  for (const auto& l : lines) {
    if (l.empty()) continue;
    if (l[0] == "ND") {
      ASSERT_EQ(l.size(), 5u);
      const auto v = static_cast<std::size_t>(integer(l[1]) - 1);
      EXPECT_EQ(bits(std::stod(l[2])), bits(mesh.coords.at(v).x));
      ++nd;
    } else if (l[0] == "E4Q") {
      ASSERT_EQ(l.size(), 7u);
      const auto q = static_cast<std::size_t>(integer(l[1]) - 1);
      for (int c = 0; c < 4; ++c) EXPECT_EQ(integer(l[2 + c]), mesh.quads.at(q)[c] + 1);
      ++e4q;
    } else if (l[0] == "NS") {
      EXPECT_LE(l.size(), 11u);
      for (std::size_t k = 1; k < l.size(); ++k) {
        const auto id = integer(l[k]);
        strings.back().push_back(std::abs(id));
        if (id < 0) strings.emplace_back();
      }
    }
  }
  EXPECT_EQ(nd, 25);
  EXPECT_EQ(e4q, 15);
  ASSERT_EQ(strings.size(), 3u);  // two strings, each ended by a negative id
  EXPECT_TRUE(strings.back().empty());
  strings.pop_back();
  EXPECT_EQ(strings[0].size(), 17u);
  EXPECT_EQ(strings[1].size(), 5u);
  expect_segments_cover_the_boundary(mesh, strings, false);
}

// holed_grid's bottom side is tagged 3: with open_tag 3 it is the open boundary (5 nodes,
// from (0, 0) to (4, 0)), the rest of the outer ring one mainland segment from (4, 0) back
// to (0, 0) (13 nodes, not closed: its ends are the open segment's), the hole an island.
TEST_F(ModelGrid, OpenTagCutsTheOuterLoopIntoOpenAndLandSegments) {
  const QuadMesh mesh = holed_grid(true);  // its edges start mid-side: the cut must not care
  ModelGridOptions model;
  model.open_tag = 3;
  const auto summary = write_mesh(mesh, dir_ / "open.gr3", MshFormat::v41_ascii, model);
  EXPECT_EQ(summary.open_segments, 1);
  EXPECT_EQ(summary.open_edges, 4);
  EXPECT_EQ(summary.mainland_segments, 1);
  EXPECT_EQ(summary.mainland_edges, 12);
  EXPECT_EQ(summary.island_segments, 1);
  EXPECT_EQ(summary.island_edges, 4);
  const auto lines = token_lines(dir_ / "open.gr3");
  std::size_t at = 2 + 25 + 15;
  EXPECT_EQ(lines[at][0], "1");      // open boundaries
  EXPECT_EQ(lines[at + 1][0], "5");  // open boundary nodes
  EXPECT_EQ(lines[at + 2][0], "5");
  std::vector<std::int64_t> open;
  for (int k = 0; k < 5; ++k) open.push_back(integer(lines[at + 3 + k][0]));
  EXPECT_EQ(open, (std::vector<std::int64_t>{1, 2, 3, 4, 5}));
  std::int64_t total = 0;
  at += 8;
  EXPECT_EQ(integer(lines[at][0]), 2);  // land boundaries
  total = integer(lines[at + 1][0]);
  EXPECT_EQ(total, 13 + 4);
  EXPECT_EQ(lines[at + 2][0], "13");
  EXPECT_EQ(lines[at + 2][1], "0");
  EXPECT_EQ(integer(lines[at + 3][0]), 5);        // from the open segment's end, (4, 0)
  EXPECT_EQ(integer(lines[at + 3 + 12][0]), 1);   // back to its start, (0, 0)
  EXPECT_EQ(lines[at + 16][0], "4");
  EXPECT_EQ(lines[at + 16][1], "1");
  // fort.14: the open segment "5 0" (IBTYPEE 0), the mainland run not closed (13 nodes), the
  // island closed (5).
  write_mesh(mesh, dir_ / "open.14", MshFormat::v41_ascii, model);
  const auto l14 = token_lines(dir_ / "open.14");
  at = 2 + 25 + 30;
  EXPECT_EQ(l14[at + 2], (std::vector<std::string>{"5", "0", "=", "Number", "of", "nodes", "for",
                                                    "open", "boundary", "1"}));
  EXPECT_EQ(integer(l14[at + 9][0]), 13 + 5);
  EXPECT_EQ(l14[at + 10][0], "13");
  EXPECT_EQ(l14[at + 24][0], "5");
  // No edge of the tag: every loop land, as without it.
  model.open_tag = 7;
  EXPECT_EQ(write_mesh(mesh, dir_ / "none.gr3", MshFormat::v41_ascii, model).open_segments, 0);
  EXPECT_EQ(read_text(dir_ / "none.gr3"),
            (write_mesh(mesh, dir_ / "plain.gr3"), read_text(dir_ / "plain.gr3")));
}

// --depth in the files that are not model grids: .msh's $NodeData "depth" after
// $Elements (ASCII, binary with int tags, 2.2), .vtu's point data "depth" appended last; the
// mesh itself read back as before, and without depths not a byte different.
TEST_F(ModelGrid, DepthsGoIntoMshNodeDataAndVtuPointData) {
  const QuadMesh mesh = holed_grid();
  ModelGridOptions model;
  model.depth = [](std::span<const Point> p, std::span<double> d) {
    for (std::size_t i = 0; i < p.size(); ++i) d[i] = 10 * p[i].x + p[i].y + 0.25;
    return std::int64_t{0};
  };
  const auto want = [&](std::size_t v) { return 10 * mesh.coords[v].x + mesh.coords[v].y + 0.25; };
  for (const auto format : {MshFormat::v41_ascii, MshFormat::v41_binary, MshFormat::v22_ascii}) {
    SCOPED_TRACE(static_cast<int>(format));
    const auto summary = write_mesh(mesh, dir_ / "d.msh", format, model);
    EXPECT_TRUE(summary.depth);
    EXPECT_EQ(summary.depth_max, want(24));
    const std::string text = read_text(dir_ / "d.msh");
    const auto at = text.find("$NodeData\n1\n\"depth\"\n1\n0\n3\n0\n1\n25\n");
    ASSERT_NE(at, std::string::npos);
    EXPECT_GT(at, text.find("$EndElements"));
    const auto data = at + std::string("$NodeData\n1\n\"depth\"\n1\n0\n3\n0\n1\n25\n").size();
    if (format == MshFormat::v41_binary) {
      for (std::size_t v = 0; v < 25; ++v) {
        std::int32_t tag = 0;
        double d = 0;
        std::memcpy(&tag, text.data() + data + 12 * v, 4);
        std::memcpy(&d, text.data() + data + 12 * v + 4, 8);
        EXPECT_EQ(tag, static_cast<std::int32_t>(v) + 1);
        EXPECT_EQ(d, want(v));
      }
      EXPECT_EQ(text.substr(data + 12 * 25), "\n$EndNodeData\n");
    } else {
      std::istringstream in(text.substr(data));
      for (std::size_t v = 0; v < 25; ++v) {
        std::int64_t tag = 0;
        double d = 0;
        in >> tag >> d;
        EXPECT_EQ(tag, static_cast<std::int64_t>(v) + 1);
        EXPECT_EQ(d, want(v));
      }
      std::string end;
      in >> end;
      EXPECT_EQ(end, "$EndNodeData");
    }
    // The reader skips the node data: the same mesh as from the file without it.
    write_mesh(mesh, dir_ / "plain.msh", format);
    const QuadMesh a = read_msh(dir_ / "d.msh"), b = read_msh(dir_ / "plain.msh");
    EXPECT_EQ(a.quads, b.quads);
    EXPECT_EQ(a.boundary_edges, b.boundary_edges);
    EXPECT_EQ(text.substr(0, at), read_text(dir_ / "plain.msh"));
  }
  write_mesh(mesh, dir_ / "d.vtu", MshFormat::v41_ascii, model);
  write_mesh(mesh, dir_ / "plain.vtu");
  const std::string vtu = read_text(dir_ / "d.vtu"), plain = read_text(dir_ / "plain.vtu");
  const auto tag = vtu.find("<DataArray type=\"Float64\" Name=\"depth\" format=\"appended\" offset=\"");
  ASSERT_NE(tag, std::string::npos);
  const auto offset = std::stoull(vtu.substr(vtu.find("offset=\"", tag) + 8));
  const auto base = vtu.find("_", vtu.find("<AppendedData")) + 1;
  std::uint64_t size = 0;
  std::memcpy(&size, vtu.data() + base + offset, 8);
  EXPECT_EQ(size, 25u * 8);
  for (std::size_t v = 0; v < 25; ++v) {
    double d = 0;
    std::memcpy(&d, vtu.data() + base + offset + 8 + 8 * v, 8);
    EXPECT_EQ(d, want(v));
  }
  EXPECT_EQ(vtu.substr(base + offset + 8 + 200), "\n  </AppendedData>\n</VTKFile>\n");
  EXPECT_EQ(plain.find("Name=\"depth\""), std::string::npos);
}

// --output-crs: EPSG:6372 (Mexico ITRF2008 / LCC: lat_0 12, lon_0 -102, x_0 2 500 000,
// y_0 0) takes its origin to (-102, 12) exactly; a round trip loses nanometres; an unknown
// CRS, model units and a point off the projection's domain are InputErrors naming them.
TEST(OutputCrs, ProjectedToLonLatWithItsRoundTripError) {
  std::vector<Point> p{{2500000.0, 0.0}, {3500000.0, 2000000.0}};
  const double error = transform_for_output("EPSG:6372", "EPSG:4326", p);
  EXPECT_NEAR(p[0].x, -102.0, 1e-9);
  EXPECT_NEAR(p[0].y, 12.0, 1e-9);
  EXPECT_GT(p[1].x, -93.0);  // about (-91.7, 29.7): north-east of the origin
  EXPECT_LT(p[1].x, -90.0);
  EXPECT_GT(p[1].y, 28.0);
  EXPECT_LT(p[1].y, 31.0);
  EXPECT_LT(error, 1e-6);
  std::vector<Point> q{{2500000.0, 0.0}};
  EXPECT_THAT([&] { transform_for_output("EPSG:6372", "EPSG:999999", q); },
              ThrowsMessage<InputError>(HasSubstr("--output-crs EPSG:999999")));
  EXPECT_THAT([&] { transform_for_output("", "EPSG:4326", q); },
              ThrowsMessage<InputError>(HasSubstr("no CRS (model units)")));
  // 10^5 points (several batches, on the worker threads): each point's image is the one it
  // gets alone, bitwise, and a failing point among them names itself.
  std::vector<Point> many;
  for (int i = 0; i < 100000; ++i) many.push_back({3.4e6 + 7.0 * i, 1.9e6 + 3.0 * (i % 1000)});
  const std::vector<Point> given = many;
  transform_for_output("EPSG:6372", "EPSG:4326", many);
  for (int i = 0; i < 100000; i += 9973) {
    std::vector<Point> one{given[i]};
    transform_for_output("EPSG:6372", "EPSG:4326", one);
    EXPECT_EQ(bits(one[0].x), bits(many[i].x)) << i;
    EXPECT_EQ(bits(one[0].y), bits(many[i].y)) << i;
  }
  std::vector<Point> lonlat(70000, Point{10.0, 45.0});
  lonlat[65432] = {0.0, 100.0};
  EXPECT_THAT([&] { transform_for_output("EPSG:4326", "EPSG:3857", lonlat); },
              ThrowsMessage<InputError>(HasSubstr("the node at (0, 100)")));
  std::vector<Point> beyond_the_pole{{0.0, 100.0}};  // latitude 100: no Mercator image
  EXPECT_THAT([&] { transform_for_output("EPSG:4326", "EPSG:3857", beyond_the_pole); },
              ThrowsMessage<InputError>(HasSubstr("the node at (0, 100) cannot be transformed")));
}

TEST_F(ModelGrid, UnknownExtensionIsRefusedNamingTheFormats) {
  try {
    check_mesh_path(dir_ / "out.grd");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("out.grd"));
    EXPECT_THAT(e.what(), HasSubstr(".gr3"));
  }
  EXPECT_NO_THROW(check_mesh_path(dir_ / "hgrid.GR3"));
  EXPECT_NO_THROW(check_mesh_path(dir_ / "fort.14"));
  EXPECT_NO_THROW(check_mesh_path(dir_ / "mesh.2dm"));
  EXPECT_NO_THROW(check_mesh_path(dir_ / "mesh2d_net.nc"));
}

}  // namespace
}  // namespace paraquad
