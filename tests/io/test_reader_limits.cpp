// paraquad — counts read from files are checked against the bytes left before anything is
// sized by them (issue 21): the Triangle .poly reader and the Gmsh MSH reader, every count
// they read. Each case is a corrupt count that used to allocate (or overflow, or be read
// past) and must now be an InputError naming the file and the line.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/context.hpp"
#include "core/error.hpp"
#include "io/mesh_io.hpp"
#include "io/region_io.hpp"
#include "support/run.hpp"

namespace paraquad {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

/// A fresh directory per test (tests/support/run.hpp's TempDir), removed afterwards.
class ReaderLimits : public ::testing::Test {
 protected:
  /// Writes `text` to dir_/name and returns the path.
  fs::path file(const std::string& name, const std::string& text) const {
    const auto p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  test::TempDir tmp_;
  fs::path dir_ = tmp_.path();
};

/// The message of the InputError that reading the .poly throws, or a failure.

std::string poly_error(const fs::path& path) {
  try {
    read_poly(path, Context{});
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << path << ": no InputError";
  return "";
}

std::string msh_error(const fs::path& path) {
  try {
    read_msh(path);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << path << ": no InputError";
  return "";
}

// A unit square as .poly, its header lines given.
std::string square_poly(const std::string& vertex_header, const std::string& segment_header,
                        const std::string& tail = "0\n") {
  return vertex_header + "\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n" + segment_header +
         "\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n" + tail;
}

// --- .poly --------------------------------------------------------------------------------

// fuzz_poly_findings: every input fuzz_poly saved (fuzz/findings/poly: length_error,
// bad_alloc and out-of-memory from the header counts, before the count checks) is now a
// clean InputError naming the line, and nothing is allocated for the count first.
TEST_F(ReaderLimits, FuzzPolyFindingsAreRefusedNamingTheLine) {
  const fs::path dir = fs::path(PARAQUAD_TESTS_ROOT) / ".." / "fuzz" / "findings" / "poly";
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ".md") continue;
    ++files;
    const auto p = file("finding.poly", test::slurp(entry.path()));
    EXPECT_THAT(poly_error(p), HasSubstr(p.string() + ": line ")) << entry.path();
  }
  EXPECT_GE(files, 5);
}

TEST_F(ReaderLimits, PolyVertexCountOfTwoBillionIsRefusedNamingTheLine) {
  // Was: std::vector<Point>(2e9), 32 GB, "out of memory" and exit 3.
  const auto p = file("v.poly", "# header\n2000000000 2 0 0\n1 0 0\n2 1 0\n");
  const auto what = poly_error(p);
  EXPECT_THAT(what, HasSubstr(p.string() + ": line 2: vertex count 2000000000 is larger than "
                                           "the file allows"));
}

TEST_F(ReaderLimits, PolySegmentCountOf999999999999IsRefusedNamingTheLine) {
  const auto p = file("s.poly", square_poly("4 2 0 0", "999999999999 0"));
  EXPECT_THAT(poly_error(p),
              HasSubstr(p.string() + ": line 6: segment count 999999999999 is larger than the "
                                     "file allows"));
}

TEST_F(ReaderLimits, PolyHoleCountLargerThanTheFileIsRefusedNamingTheLine) {
  // Was: read hole lines until the end of the file, then blame the last line.
  const auto p = file("h.poly", square_poly("4 2 0 0", "4 0", "999999999999\n1 0.5 0.5\n"));
  EXPECT_THAT(poly_error(p), HasSubstr(p.string() + ": line 11: hole count 999999999999 is "
                                                    "larger than the file allows"));
}

TEST_F(ReaderLimits, PolyRegionalAttributeCountLargerThanTheFileIsRefusedNamingTheLine) {
  // Was: everything after the holes ignored, a corrupt count included.
  const auto p = file("r.poly", square_poly("4 2 0 0", "4 0", "0\n4294967296\n1 0.5 0.5 7\n"));
  EXPECT_THAT(poly_error(p), HasSubstr(p.string() + ": line 12: regional attribute count "
                                                    "4294967296 is larger than the file allows"));
}

TEST_F(ReaderLimits, PolyRegionalAttributesThatFitAreReadAndIgnored) {
  const auto p = file("ok.poly", square_poly("4 2 0 0", "4 0", "0\n1\n1 0.5 0.5 7 0.1\n"));
  const Region r = read_poly(p, Context{});
  EXPECT_EQ(r.n_points(), 4);
  EXPECT_EQ(r.n_rings(), 1);
}

TEST_F(ReaderLimits, PolyAttributeCountOfIntMaxIsRefusedNotOverflowed) {
  // Was: 3 + 2147483647 + markers overflowed int, and the file was accepted and meshed.
  for (const std::string header : {"4 2 2147483647 0", "4 2 2147483647 1"}) {
    const auto p = file("a.poly", square_poly(header, "4 0"));
    const auto what = poly_error(p);
    EXPECT_THAT(what, HasSubstr(p.string() + ": line 1: attribute count ")) << header;
    EXPECT_THAT(what, HasSubstr("is larger than the file allows")) << header;
  }
}

TEST_F(ReaderLimits, PolyNegativeAttributeCountIsRefused) {
  // Was: 3 + (-1) tokens asked of each vertex line, and the file accepted.
  const auto p = file("a.poly", square_poly("4 2 -1 0", "4 0"));
  EXPECT_THAT(poly_error(p), HasSubstr(p.string() + ": line 1: negative attribute count -1"));
}

TEST_F(ReaderLimits, PolyAttributeCountTheVertexLinesDoNotHoldIsRefusedAtTheHeader) {
  // 1000 attributes fit in the bytes left as a count, but not on four vertex lines.
  const auto p = file("a.poly", square_poly("4 2 1000 0", "4 0") + std::string(2500, '#'));
  EXPECT_THAT(poly_error(p), HasSubstr(p.string() + ": line 1: vertex count 4 is larger than "
                                                    "the file allows"));
}

TEST_F(ReaderLimits, PolyMarkerCountOtherThanZeroOrOneIsRefused) {
  const auto p = file("m.poly", square_poly("4 2 0 2147483647", "4 0"));
  EXPECT_THAT(poly_error(p),
              HasSubstr(p.string() + ": line 1: vertex marker count 2147483647 must be 0 or 1"));
  const auto q = file("n.poly", square_poly("4 2 0 0", "4 99999999999"));
  EXPECT_THAT(poly_error(q),
              HasSubstr(q.string() + ": line 6: segment marker count 99999999999 must be 0 or 1"));
}

// --- MSH ----------------------------------------------------------------------------------

// One quad, MSH 4.1 ASCII, one line per entry.
std::vector<std::string> quad41() {
  return {"$MeshFormat",
          "4.1 0 8",
          "$EndMeshFormat",
          "$Entities",
          "0 0 1 0",
          "1 0 0 0 1 1 0 0 0",
          "$EndEntities",
          "$Nodes",
          "1 4 1 4",
          "2 1 0 4",
          "1",
          "2",
          "3",
          "4",
          "0 0 0",
          "1 0 0",
          "1 1 0",
          "0 1 0",
          "$EndNodes",
          "$Elements",
          "1 1 1 1",
          "2 1 3 1",
          "1 1 2 3 4",
          "$EndElements"};
}

// The same quad, MSH 2.2 ASCII, with a $PhysicalNames section.
std::vector<std::string> quad22() {
  return {"$MeshFormat",
          "2.2 0 8",
          "$EndMeshFormat",
          "$PhysicalNames",
          "1",
          "2 1 \"domain\"",
          "$EndPhysicalNames",
          "$Nodes",
          "4",
          "1 0 0 0",
          "2 1 0 0",
          "3 1 1 0",
          "4 0 1 0",
          "$EndNodes",
          "$Elements",
          "1",
          "1 3 2 1 1 1 2 3 4",
          "$EndElements"};
}

std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

TEST_F(ReaderLimits, MshTheQuadsRead) {  // the base files of the cases below are valid
  EXPECT_EQ(read_msh(file("a.msh", joined(quad41()))).quads.size(), 1u);
  EXPECT_EQ(read_msh(file("b.msh", joined(quad22()))).quads.size(), 1u);
}

TEST_F(ReaderLimits, MshEveryAsciiCountLargerThanTheFileIsRefusedNamingTheLine) {
  struct Case {
    bool v41;
    int line;  // 1-based
    std::string text, what;
  };
  const std::string huge = "999999999999";
  const std::vector<Case> cases = {
      {true, 5, "0 0 " + huge + " 0", "number of entities"},
      {true, 6, "1 0 0 0 1 1 0 " + huge + " 0", "number of physical tags"},
      {true, 6, "1 0 0 0 1 1 0 0 " + huge, "number of bounding entities"},
      {true, 9, huge + " 4 1 4", "number of node blocks"},
      {true, 9, "1 " + huge + " 1 4", "number of nodes"},
      {true, 10, "2 1 0 " + huge, "number of nodes in block"},
      {true, 21, huge + " 1 1 1", "number of element blocks"},
      {true, 22, "2 1 3 " + huge, "number of elements in block"},
      {false, 5, huge, "number of physical names"},
      {false, 9, huge, "number of nodes"},
      {false, 16, huge, "number of elements"},
      {false, 17, "1 3 " + huge + " 1 1 1 2 3 4", "number of tags"},
  };
  for (const auto& c : cases) {
    auto lines = c.v41 ? quad41() : quad22();
    lines[static_cast<std::size_t>(c.line - 1)] = c.text;
    const auto p = file("c.msh", joined(lines));
    EXPECT_THAT(msh_error(p), HasSubstr(fmt::format("{}: line {}: {} {} is larger than the file "
                                                    "allows",
                                                    p.string(), c.line, c.what, huge)))
        << c.text;
  }
}

// A count that the bytes left could hold at 2 bytes an item but not at the least an item
// takes in ASCII (a node: a tag line and an "x y z" line, 8 bytes; a quad: 5 numbers, 10
// bytes). Was: accepted, and a buffer of the count's size reserved (up to 16 times the file).
TEST_F(ReaderLimits, MshAsciiNodeCountIsCheckedAtEightBytesANode) {
  auto lines = quad41();
  const std::string head = joined({lines.begin(), lines.begin() + 8}) + "1 ";
  const std::string rest = std::string(" 1 4\n") + joined({lines.begin() + 9, lines.end()});
  const std::size_t n = rest.size() / 4;  // 2n <= bytes left < 8n
  const auto p = file("n.msh", head + std::to_string(n) + rest);
  EXPECT_THAT(msh_error(p),
              HasSubstr(fmt::format("{}: line 9: number of nodes {} is larger than the file allows",
                                    p.string(), n)));
}

TEST_F(ReaderLimits, MshAsciiQuadCountIsCheckedAtTenBytesAQuad) {
  auto lines = quad41();
  const std::string head = joined({lines.begin(), lines.begin() + 21}) + "2 1 3 ";
  const std::string rest = std::string("\n") + joined({lines.begin() + 22, lines.end()});
  const std::size_t n = rest.size() / 4;  // 2n <= bytes left < 10n
  const auto p = file("q.msh", head + std::to_string(n) + rest);
  EXPECT_THAT(msh_error(p), HasSubstr(fmt::format("{}: line 22: number of elements in block {} "
                                                  "is larger than the file allows",
                                                  p.string(), n)));
}

// --- missing, directory, unreadable --------------------------------------------------------

TEST_F(ReaderLimits, MissingInputSaysNoSuchFile) {
  const auto m = dir_ / "missing.msh";
  EXPECT_THAT(msh_error(m), HasSubstr(m.string() + ": no such file"));
  const auto p = dir_ / "missing.poly";
  EXPECT_THAT(poly_error(p), HasSubstr(p.string() + ": no such file"));
  const auto g = (dir_ / "missing.geojson").string();
  EXPECT_THAT([&] { read_region(g, RegionReadOptions{}, Context{}); },
              ::testing::ThrowsMessage<InputError>(HasSubstr(g + ": no such file")));
}

TEST_F(ReaderLimits, DirectoryInputSaysSo) {
  fs::create_directories(dir_ / "d.msh");
  fs::create_directories(dir_ / "d.poly");
  EXPECT_THAT(msh_error(dir_ / "d.msh"), HasSubstr("d.msh: is a directory, not a file"));
  EXPECT_THAT(poly_error(dir_ / "d.poly"), HasSubstr("d.poly: is a directory, not a file"));
}

TEST_F(ReaderLimits, UnreadableInputSaysSo) {
  if (::geteuid() == 0) GTEST_SKIP() << "root reads any file";
  const auto p = file("u.poly", square_poly("4 2 0 0", "4 0"));
  fs::permissions(p, fs::perms::none);
  EXPECT_THAT(poly_error(p), HasSubstr(p.string() + ": cannot be read: Permission denied"));
  fs::permissions(p, fs::perms::owner_all);
}

}  // namespace
}  // namespace paraquad
