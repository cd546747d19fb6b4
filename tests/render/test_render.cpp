// Tests of draw_region / draw_mesh: render small hand-built inputs, read the PNGs back and
// check pixels where the geometry says what they must be.
//
// Layout numbers (render/canvas.hpp) for the default long side L = 1600: margin 32, legend
// band 170 (meshes), caption band 40; model → device: X = 32 + (x − xmin)·s,
// Y = 32 + (ymax − y)·s with s = 1600 / long side of the bounding box.
#include <cairo.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "render/colormap.hpp"
#include "render/render.hpp"

namespace paraquad {
namespace {

namespace fs = std::filesystem;
using render_detail::kBackground;
using render_detail::kFewerQuadsColour;
using render_detail::kInvertedColour;
using render_detail::kMoreQuadsColour;
using render_detail::kRegionFill;
using render_detail::Rgb;
using render_detail::sj_colour;

/// A PNG read back through Cairo.
struct Image {
  int w = 0, h = 0;
  std::vector<std::uint32_t> px;  // ARGB32, native-endian
  Rgb at(int x, int y) const {
    const std::uint32_t v = px.at(static_cast<std::size_t>(y) * w + x);
    return Rgb{static_cast<std::uint8_t>(v >> 16), static_cast<std::uint8_t>(v >> 8),
               static_cast<std::uint8_t>(v)};
  }
  int alpha(int x, int y) const {
    return static_cast<int>(px.at(static_cast<std::size_t>(y) * w + x) >> 24);
  }
};

Image read_png(const fs::path& path) {
  cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
  Image img;
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(s);
    ADD_FAILURE() << "cannot read " << path;
    return img;
  }
  cairo_surface_flush(s);
  img.w = cairo_image_surface_get_width(s);
  img.h = cairo_image_surface_get_height(s);
  const int stride = cairo_image_surface_get_stride(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  img.px.resize(static_cast<std::size_t>(img.w) * img.h);
  for (int y = 0; y < img.h; ++y) {
    const auto* row =
        reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < img.w; ++x) img.px[static_cast<std::size_t>(y) * img.w + x] = row[x];
  }
  cairo_surface_destroy(s);
  return img;
}

int channel_diff(Rgb a, Rgb b) {
  return std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)});
}
int brightest_channel(Rgb c) { return std::max({c.r, c.g, c.b}); }

::testing::AssertionResult colour_near(Rgb got, Rgb want, int tol = 2) {
  if (channel_diff(got, want) <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "got (" << int(got.r) << "," << int(got.g) << "," << int(got.b) << "), want ("
         << int(want.r) << "," << int(want.g) << "," << int(want.b) << ")";
}

/// The darkest pixel (by brightest channel) of the window [x0, x1] × [y0, y1].
int darkest(const Image& img, int x0, int x1, int y0, int y1) {
  int best = 255;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) best = std::min(best, brightest_channel(img.at(x, y)));
  return best;
}

std::string head(const fs::path& path, std::size_t n) {
  std::ifstream in(path, std::ios::binary);
  std::string s(n, '\0');
  in.read(s.data(), static_cast<std::streamsize>(n));
  s.resize(static_cast<std::size_t>(in.gcount()));
  return s;
}

class RenderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("paraquad_test_render_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::size_t files_in_dir() const {
    return static_cast<std::size_t>(
        std::distance(fs::directory_iterator(dir_), fs::directory_iterator{}));
  }
  fs::path dir_;
};

/// [0, 10]² with the hole [3, 7]² (outer CCW, hole CW): 160 px per unit.
Region square_with_hole() {
  Region r;
  r.begin_ring(false);
  for (Point p : {Point{0, 0}, Point{10, 0}, Point{10, 10}, Point{0, 10}}) r.add_point(p);
  r.end_ring();
  r.begin_ring(true);
  for (Point p : {Point{3, 3}, Point{3, 7}, Point{7, 7}, Point{7, 3}}) r.add_point(p);
  r.end_ring();
  r.source = "test";
  return r;
}

/// An nx × ny grid of unit squares on [0, nx] × [0, ny], quads counter-clockwise; quad
/// (i, j) is number j·nx + i. boundary_edges is left empty unless asked for.
QuadMesh grid_mesh(std::int64_t nx, std::int64_t ny, bool with_boundary = false) {
  QuadMesh m;
  auto id = [&](std::int64_t i, std::int64_t j) { return j * (nx + 1) + i; };
  for (std::int64_t j = 0; j <= ny; ++j)
    for (std::int64_t i = 0; i <= nx; ++i) m.coords.push_back({double(i), double(j)});
  for (std::int64_t j = 0; j < ny; ++j)
    for (std::int64_t i = 0; i < nx; ++i)
      m.quads.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  m.vertex_tag.assign(m.coords.size(), 0);
  m.quad_part.assign(m.quads.size(), 0);
  if (with_boundary) {
    for (std::int64_t i = 0; i < nx; ++i) m.boundary_edges.push_back({id(i, 0), id(i + 1, 0)});
    for (std::int64_t j = 0; j < ny; ++j) m.boundary_edges.push_back({id(nx, j), id(nx, j + 1)});
    for (std::int64_t i = nx; i > 0; --i) m.boundary_edges.push_back({id(i, ny), id(i - 1, ny)});
    for (std::int64_t j = ny; j > 0; --j) m.boundary_edges.push_back({id(0, j), id(0, j - 1)});
  }
  return m;
}

MeshQuality uniform_quality(const QuadMesh& m, double sj) {
  MeshQuality q;
  q.n_vertices = m.n_vertices();
  q.n_quads = m.n_quads();
  q.quad_sj.assign(m.quads.size(), sj);
  return q;
}

TEST(Colormap, EndsAndInvertedAreDistinct) {
  EXPECT_EQ(sj_colour(0.0), kInvertedColour);
  EXPECT_EQ(sj_colour(-0.5), kInvertedColour);
  EXPECT_EQ(sj_colour(std::nan("")), kInvertedColour);
  EXPECT_EQ(sj_colour(1.0), (Rgb{253, 231, 37}));  // viridis' yellow end
  EXPECT_EQ(sj_colour(1e-9), (Rgb{68, 1, 84}));    // its purple end
  EXPECT_EQ(sj_colour(2.0), sj_colour(1.0));       // clamped
  EXPECT_NE(sj_colour(0.3), sj_colour(1.0));
  for (int i = 0; i < 256; ++i) EXPECT_NE(render_detail::kViridis[i], kInvertedColour);
}

TEST_F(RenderTest, RegionPngHasHoleFillAndDarkBoundary) {
  const auto out = dir_ / "region.png";
  draw_region(square_with_hole(), out);
  const Image img = read_png(out);
  ASSERT_EQ(img.w, 1664);
  ASSERT_EQ(img.h, 1664);
  auto X = [](double x) { return static_cast<int>(32 + x * 160); };
  auto Y = [](double y) { return static_cast<int>(32 + (10 - y) * 160); };
  EXPECT_EQ(img.alpha(X(5), Y(5)), 255);
  EXPECT_TRUE(colour_near(img.at(X(5), Y(5)), kBackground, 0)) << "inside the hole";
  EXPECT_TRUE(colour_near(img.at(X(1.5), Y(1.5)), kRegionFill, 0)) << "inside the region";
  EXPECT_TRUE(colour_near(img.at(X(8.5), Y(5)), kRegionFill, 0)) << "right of the hole";
  EXPECT_TRUE(colour_near(img.at(10, 10), kBackground, 0)) << "in the margin";
  // Outer boundary x = 0 at X = 32, hole boundary x = 3 at X = 512: a 1 px black line.
  // It lies on a pixel border here, so it is two half-covered pixels (~50 % black).
  EXPECT_LT(darkest(img, 30, 33, Y(5), Y(5)), 135);
  EXPECT_LT(darkest(img, X(3) - 2, X(3) + 1, Y(5), Y(5)), 135);
  EXPECT_LT(darkest(img, X(5), X(5), Y(7) - 2, Y(7) + 1), 135);
  // ... and only a line: two pixels away it is fill / background again.
  EXPECT_TRUE(colour_near(img.at(X(3) - 3, Y(5)), kRegionFill, 0));
  EXPECT_TRUE(colour_near(img.at(X(3) + 3, Y(5)), kBackground, 0));
}

TEST_F(RenderTest, RegionSizeKeepsAspectAndAddsCaption) {
  Region r;
  r.begin_ring(false);
  for (Point p : {Point{100, 50}, Point{120, 50}, Point{120, 60}, Point{100, 60}}) r.add_point(p);
  r.end_ring();
  const auto out = dir_ / "wide.png";
  PictureOptions opt;
  opt.caption = "builtin:wide \u2014 1 ring, 4 vertices";
  draw_region(r, out, opt);
  const Image img = read_png(out);
  EXPECT_EQ(img.w, 1600 + 64);
  EXPECT_EQ(img.h, 800 + 64 + 40);
  // The caption band [32 + 800, 32 + 840) holds dark text pixels.
  EXPECT_LT(darkest(img, 32, 600, 832, 871), 80);

  opt.long_side_px = 400;
  opt.caption.clear();
  draw_region(r, out, opt);  // overwrites
  const Image small = read_png(out);
  EXPECT_EQ(small.w, 400 + 16);  // margin max(4, 0.02 L) = 8
  EXPECT_EQ(small.h, 200 + 16);
}

TEST_F(RenderTest, VectorFormatsStartWithTheirMagic) {
  const Region r = square_with_hole();
  const QuadMesh m = grid_mesh(10, 10, true);
  const MeshQuality q = uniform_quality(m, 0.9);
  draw_region(r, dir_ / "r.svg");
  draw_region(r, dir_ / "r.pdf");
  draw_mesh(m, q, dir_ / "m.SVG");
  draw_mesh(m, q, dir_ / "m.pdf");
  for (const char* name : {"r.svg", "m.SVG"}) {
    const std::string h = head(dir_ / name, 5);
    EXPECT_TRUE(h == "<?xml" || h.rfind("<svg", 0) == 0) << name << ": " << h;
  }
  EXPECT_EQ(head(dir_ / "r.pdf", 4), "%PDF");
  EXPECT_EQ(head(dir_ / "m.pdf", 4), "%PDF");
  EXPECT_EQ(files_in_dir(), 4u) << "no temporary file left behind";
}

TEST_F(RenderTest, UnknownExtensionThrowsAndLeavesNoFile) {
  const auto out = dir_ / "region.bmp";
  try {
    draw_region(square_with_hole(), out);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("region.bmp"), std::string::npos) << msg;
    EXPECT_NE(msg.find(".png"), std::string::npos) << msg;
    EXPECT_NE(msg.find(".svg"), std::string::npos) << msg;
    EXPECT_NE(msg.find(".pdf"), std::string::npos) << msg;
  }
  const QuadMesh m = grid_mesh(2, 2);
  EXPECT_THROW(draw_mesh(m, uniform_quality(m, 1), dir_ / "mesh"), InputError);
  EXPECT_EQ(files_in_dir(), 0u);
}

TEST_F(RenderTest, MissingDirectoryThrowsAndLeavesNothing) {
  const QuadMesh m = grid_mesh(3, 3);
  const MeshQuality q = uniform_quality(m, 1);
  for (const char* name : {"a.png", "a.svg", "a.pdf"}) {
    const auto out = dir_ / "missing" / name;
    EXPECT_THROW(draw_region(square_with_hole(), out), InternalError) << name;
    EXPECT_THROW(draw_mesh(m, q, out), InternalError) << name;
  }
  EXPECT_FALSE(fs::exists(dir_ / "missing"));
  EXPECT_EQ(files_in_dir(), 0u);
}

TEST_F(RenderTest, MismatchedQualityThrows) {
  const QuadMesh m = grid_mesh(3, 3);
  MeshQuality q = uniform_quality(m, 1);
  q.quad_sj.pop_back();
  EXPECT_THROW(draw_mesh(m, q, dir_ / "m.png"), InternalError);
  EXPECT_EQ(files_in_dir(), 0u);
}

TEST_F(RenderTest, MeshPngColoursQuadsBySjAndMarksSingularities) {
  // 10 × 10 unit quads, 160 px each; boundary_edges empty, so the renderer finds the
  // boundary itself.
  const QuadMesh m = grid_mesh(10, 10);
  MeshQuality q = uniform_quality(m, 1.0);
  q.quad_sj[4 * 10 + 3] = 0.3;   // quad (3, 4)
  q.quad_sj[7 * 10 + 7] = -0.2;  // quad (7, 7): inverted
  q.quad_sj[1 * 10 + 8] = 0.0;   // quad (8, 1): degenerate, shown as inverted too
  q.singular_vertices.push_back({5 * 11 + 5, 3, false});  // vertex (5, 5)
  q.singular_vertices.push_back({2 * 11 + 2, 5, false});  // vertex (2, 2)
  PictureOptions opt;
  opt.caption = "grid 10 x 10";
  const auto out = dir_ / "mesh.png";
  draw_mesh(m, q, out, opt);
  const Image img = read_png(out);
  ASSERT_EQ(img.w, 1664 + 170);
  ASSERT_EQ(img.h, 1664 + 40);
  auto X = [](double x) { return static_cast<int>(32 + x * 160); };
  auto Y = [](double y) { return static_cast<int>(32 + (10 - y) * 160); };
  auto centre = [&](int i, int j) { return img.at(X(i + 0.5), Y(j + 0.5)); };
  EXPECT_TRUE(colour_near(centre(0, 0), sj_colour(1.0), 1));
  EXPECT_TRUE(colour_near(centre(9, 9), sj_colour(1.0), 1));
  EXPECT_TRUE(colour_near(centre(3, 4), sj_colour(0.3), 1));
  EXPECT_TRUE(colour_near(centre(7, 7), kInvertedColour, 1));
  EXPECT_TRUE(colour_near(centre(8, 1), kInvertedColour, 1));
  // Interior edges (quads are 160 px, so edges are drawn): the line x = 1 is darker.
  EXPECT_LT(darkest(img, X(1) - 1, X(1), Y(0.5), Y(0.5)), 200);
  // The boundary (x = 0 at X = 32; y = 10 at Y = 32) is black-ish.
  EXPECT_LT(darkest(img, 31, 32, Y(6.5), Y(6.5)), 90);
  EXPECT_LT(darkest(img, X(6.5), X(6.5), 31, 32), 90);
  // Singular vertices: valence 3 blue, valence 5 red, centred on the vertex.
  EXPECT_TRUE(colour_near(img.at(X(5), Y(5)), kFewerQuadsColour, 3));
  EXPECT_TRUE(colour_near(img.at(X(5) - 1, Y(5) - 1), kFewerQuadsColour, 3));
  EXPECT_TRUE(colour_near(img.at(X(2), Y(2)), kMoreQuadsColour, 3));
  // ... and small: 10 px away it is the quad again.
  EXPECT_TRUE(colour_near(img.at(X(5) + 10, Y(5) + 10), sj_colour(1.0), 1));
  // The colour bar in the legend band: bar from x = 1632 + 20 to + 24, from y = 44
  // (SJ 1) to y = 1492 (SJ 0).
  EXPECT_TRUE(colour_near(img.at(1664, 1492 - 1448 / 2), sj_colour(0.5), 6));
  EXPECT_TRUE(colour_near(img.at(1664, 48), sj_colour(1.0), 6));
  EXPECT_TRUE(colour_near(img.at(1664, 1488), sj_colour(0.001), 6));
  // Caption band: y in [32 + 1600, 32 + 1640).
  EXPECT_LT(darkest(img, 32, 400, 1632, 1671), 80);
  EXPECT_EQ(darkest(img, 32, 400, 1672, 1703), 255) << "bottom margin";
}

// A model grid's picture: the open side (tag 2) red, the outer loop's other sides black,
// the hole (an island: its ring turns clockwise) brown; without boundary_types all black.
TEST_F(RenderTest, MeshBoundaryTypesInTheirColours) {
  QuadMesh m = grid_mesh(10, 10, true);
  m.boundary_edge_tag.assign(m.boundary_edges.size(), 1);
  m.boundary_edge_ring.assign(m.boundary_edges.size(), 0);
  for (std::int64_t j = 0; j < 10; ++j) m.boundary_edge_tag[10 + j] = 2;  // the east side x = 10
  std::vector<std::array<std::int64_t, 4>> kept;
  for (std::int64_t j = 0; j < 10; ++j)
    for (std::int64_t i = 0; i < 10; ++i)
      if (!(i >= 4 && i < 6 && j >= 4 && j < 6)) kept.push_back(m.quads[j * 10 + i]);
  m.quads = kept;
  const auto id = [](std::int64_t i, std::int64_t j) { return j * 11 + i; };
  // The hole's edges, clockwise (the domain on their left), ring 1.
  for (const auto& e : std::vector<std::array<std::int64_t, 2>>{
           {id(4, 4), id(4, 5)}, {id(4, 5), id(4, 6)}, {id(4, 6), id(5, 6)}, {id(5, 6), id(6, 6)},
           {id(6, 6), id(6, 5)}, {id(6, 5), id(6, 4)}, {id(6, 4), id(5, 4)}, {id(5, 4), id(4, 4)}}) {
    m.boundary_edges.push_back(e);
    m.boundary_edge_tag.push_back(1);
    m.boundary_edge_ring.push_back(1);
  }
  PictureOptions opt;
  opt.boundary_types = true;
  opt.open_tag = 2;
  const auto out = dir_ / "types.png";
  draw_mesh(m, uniform_quality(m, 1.0), out, opt);
  const Image img = read_png(out);
  auto X = [](double x) { return static_cast<int>(32 + x * 160); };
  auto Y = [](double y) { return static_cast<int>(32 + (10 - y) * 160); };
  const auto reddest = [&](int x0, int x1, int y) {
    int best = -255;
    for (int x = x0; x <= x1; ++x) {
      const Rgb c = img.at(x, y);
      best = std::max(best, int(c.r) - std::max(int(c.g), int(c.b)));
    }
    return best;
  };
  EXPECT_GT(reddest(X(10) - 2, X(10) + 1, Y(5.5)), 150) << "the open side is red";
  EXPECT_LT(reddest(30, 33, Y(5.5)), 40) << "the west side (mainland) is not";
  EXPECT_LT(darkest(img, 30, 33, Y(5.5), Y(5.5)), 90) << "the west side is black";
  opt.boundary_types = false;
  draw_mesh(m, uniform_quality(m, 1.0), out, opt);
  const Image plain = read_png(out);
  // The hole's side x = 4 (on a pixel border: two half-covered pixels): where the plain
  // picture's black line is darkest, the typed one is brown (140, 81, 10) blended the same
  // way: its red up by about half of 140, its blue by about half of 10.
  int at = X(4) - 2;
  for (int x = X(4) - 2; x <= X(4) + 1; ++x)
    if (brightest_channel(plain.at(x, Y(4.5))) < brightest_channel(plain.at(at, Y(4.5)))) at = x;
  const Rgb typed = img.at(at, Y(4.5)), black = plain.at(at, Y(4.5));
  EXPECT_GT(int(typed.r) - int(black.r), 40) << "the island is brown";
  EXPECT_GT(int(typed.r) - int(black.r), 2 * (int(typed.b) - int(black.b)) + 20);
  int red = -255;
  for (int x = X(10) - 2; x <= X(10) + 1; ++x) {
    const Rgb c = plain.at(x, Y(5.5));
    red = std::max(red, int(c.r) - std::max(int(c.g), int(c.b)));
  }
  EXPECT_LT(red, 40) << "no types asked: no red";
}

// Two parts (x < 5 part 0, x > 5 part 1): the line x = 5 between them is drawn white over
// a dark halo; the line x = 3 inside part 0 is a thin grey quad edge.
TEST_F(RenderTest, PartBoundariesAreWhiteOnADarkHalo) {
  QuadMesh m = grid_mesh(10, 10, true);
  for (std::size_t q = 0; q < m.quads.size(); ++q) m.quad_part[q] = (q % 10) < 5 ? 0 : 1;
  const auto out = dir_ / "parts.png";
  draw_mesh(m, uniform_quality(m, 1.0), out);
  const Image img = read_png(out);
  auto X = [](double x) { return static_cast<int>(32 + x * 160); };
  auto Y = [](double y) { return static_cast<int>(32 + (10 - y) * 160); };
  // At x = 5: a white core (the two half pixels of a 1 px line on a pixel border) between
  // dark ones; at x = 3 no white.
  int whitest = 0;
  for (int x = X(5) - 1; x <= X(5); ++x) whitest = std::max(whitest, int(img.at(x, Y(2.5)).b));
  EXPECT_GT(whitest, 120) << "white core: viridis yellow has almost no blue";
  // The halo: beside the core, darker than the same pixel of a one-part picture.
  for (auto& p : m.quad_part) p = 0;
  draw_mesh(m, uniform_quality(m, 1.0), dir_ / "one.png");
  const Image one = read_png(dir_ / "one.png");
  EXPECT_LT(brightest_channel(img.at(X(5) - 2, Y(2.5))) + 30,
            brightest_channel(one.at(X(5) - 2, Y(2.5))))
      << "dark halo";
  int blue3 = 0;
  for (int x = X(3) - 1; x <= X(3); ++x) blue3 = std::max(blue3, int(img.at(x, Y(2.5)).b));
  EXPECT_LT(blue3, 90) << "no part boundary inside part 0";
}

// --zoom: the window [2, 4] x [2, 4] of the 10 x 10 grid fills the picture (800 px per
// unit at 1600 px); quad (2, 2) at its bottom-left keeps its colour, and nothing of the
// mesh beyond the window spills into the margin before the legend.
TEST_F(RenderTest, ZoomWindowFillsThePicture) {
  const QuadMesh m = grid_mesh(10, 10, true);
  MeshQuality q = uniform_quality(m, 1.0);
  q.quad_sj[2 * 10 + 2] = 0.3;  // quad (2, 2): inside the window
  q.quad_sj[9 * 10 + 9] = 0.0;  // quad (9, 9): outside
  PictureOptions opt;
  opt.zoom = Box{2, 2, 4, 4};
  const auto out = dir_ / "zoom.png";
  draw_mesh(m, q, out, opt);
  const Image img = read_png(out);
  ASSERT_EQ(img.w, 1664 + 170);
  auto X = [](double x) { return static_cast<int>(32 + (x - 2) * 800); };
  auto Y = [](double y) { return static_cast<int>(32 + (4 - y) * 800); };
  EXPECT_TRUE(colour_near(img.at(X(2.5), Y(2.5)), sj_colour(0.3), 1));
  EXPECT_TRUE(colour_near(img.at(X(3.5), Y(3.5)), sj_colour(1.0), 1));
  // Right of the window (x = 4 at X = 1632): the margin and the legend band stay white,
  // though the mesh goes on to x = 10 there.
  EXPECT_TRUE(colour_near(img.at(1632 + 10, Y(3.5)), kBackground, 0));
  EXPECT_TRUE(colour_near(img.at(1632 + 10, 20), kBackground, 0));
  for (int x = 1633; x < 1645; ++x)  // between the drawing and the legend's swatches
    for (int y = 32; y < 1632; y += 3)
      ASSERT_TRUE(colour_near(img.at(x, y), kBackground, 0)) << "the mesh at " << x << "," << y;
}

TEST_F(RenderTest, MeshWithoutBoundaryListGetsItsHoleOutlined) {
  QuadMesh m = grid_mesh(10, 10);  // boundary_edges empty: found from single-use edges
  std::vector<std::array<std::int64_t, 4>> kept;
  for (std::int64_t j = 0; j < 10; ++j)
    for (std::int64_t i = 0; i < 10; ++i)
      if (!(i >= 4 && i < 6 && j >= 4 && j < 6)) kept.push_back(m.quads[j * 10 + i]);
  m.quads = kept;  // a 2 x 2 hole in the middle
  const auto out = dir_ / "holed.png";
  draw_mesh(m, uniform_quality(m, 1.0), out);
  const Image img = read_png(out);
  auto X = [](double x) { return static_cast<int>(32 + x * 160); };
  auto Y = [](double y) { return static_cast<int>(32 + (10 - y) * 160); };
  EXPECT_TRUE(colour_near(img.at(X(5.2), Y(5.3)), kBackground, 0)) << "inside the hole";
  // The hole's sides x = 4 and y = 6 are boundary (black, 1.25 px), unlike the interior
  // line x = 2 (dark grey, 0.75 px).
  EXPECT_LT(darkest(img, X(4) - 1, X(4), Y(5.5), Y(5.5)), 90);
  EXPECT_LT(darkest(img, X(5.5), X(5.5), Y(6) - 1, Y(6)), 90);
  EXPECT_GT(darkest(img, X(2) - 1, X(2), Y(5.5), Y(5.5)), 90);
}

TEST_F(RenderTest, BoundarySingularitiesAreHollow) {
  const QuadMesh m = grid_mesh(10, 10, true);
  MeshQuality q = uniform_quality(m, 1.0);
  q.singular_vertices.push_back({0 * 11 + 5, 3, true});  // (5, 0): 3 quads on a straight side
  const auto out = dir_ / "hollow.png";
  draw_mesh(m, q, out);
  const Image img = read_png(out);
  const int x = 32 + 5 * 160, y = 32 + 10 * 160;
  // A ring of radius 0.8 · 4 px: red (more than the 2 quads a straight side has) around
  // a centre that is not.
  EXPECT_FALSE(colour_near(img.at(x, y - 1), kMoreQuadsColour, 40));
  bool red_ring = false;
  for (int dx = -5; dx <= 5; ++dx)
    for (int dy = -5; dy <= 5; ++dy)
      red_ring |= colour_near(img.at(x + dx, y + dy), kMoreQuadsColour, 40);
  EXPECT_TRUE(red_ring);
}

TEST_F(RenderTest, MillionSubPixelQuadsAreRasterisedWithTheWorstSjPerPixel) {
  // 2000 × 500 quads of 0.8 px: all below the 1.5 px threshold, so all rasterised.
  const std::int64_t nx = 2000, ny = 500;
  const QuadMesh m = grid_mesh(nx, ny);
  MeshQuality q = uniform_quality(m, 1.0);
  for (std::int64_t j = 0; j < ny; ++j)
    for (std::int64_t i = 0; i < nx / 2; ++i) q.quad_sj[j * nx + i] = 0.5;
  q.quad_sj[250 * nx + 1500] = 0.1;  // one bad quad among good ones
  const auto out = dir_ / "million.png";
  draw_mesh(m, q, out);
  const Image img = read_png(out);
  ASSERT_EQ(img.w, 1664 + 170);
  ASSERT_EQ(img.h, 400 + 64);  // drawing band 400 ≥ the legend's 320
  std::int64_t background = 0;
  for (int y = 32 + 2; y < 32 + 400 - 2; ++y)
    for (int x = 32 + 2; x < 32 + 1600 - 2; ++x)
      if (channel_diff(img.at(x, y), kBackground) < 30) ++background;
  EXPECT_EQ(background, 0) << "pixels left white inside the mesh";
  EXPECT_TRUE(colour_near(img.at(32 + 400, 32 + 200), sj_colour(0.5), 0));
  EXPECT_TRUE(colour_near(img.at(32 + 1000, 32 + 100), sj_colour(1.0), 0));
  EXPECT_LT(darkest(img, 31, 33, 200, 200), 90) << "boundary";

  // The same as SVG stays small: the quads are one embedded image, not 10^6 paths.
  draw_mesh(m, q, dir_ / "million.svg");
  EXPECT_LT(fs::file_size(dir_ / "million.svg"), 3u << 20);
  EXPECT_NE(head(dir_ / "million.svg", 1u << 20).find("<image"), std::string::npos);

  // At 400 px the quads are 0.2 px, 25 to a pixel. The bad quad's centre (1500.5, 250.5)
  // → (8 + 300.1, 8 + 49.9): the mean of that pixel would be ~0.96; the minimum is 0.1.
  PictureOptions opt;
  opt.long_side_px = 400;
  draw_mesh(m, q, out, opt);
  const Image small = read_png(out);
  ASSERT_EQ(small.w, 400 + 16 + 68);  // legend 8.5 f, f = 8 px (the font size floor)
  EXPECT_TRUE(colour_near(small.at(308, 57), sj_colour(0.1), 0));
  EXPECT_TRUE(colour_near(small.at(310, 57), sj_colour(1.0), 0));
  EXPECT_TRUE(colour_near(small.at(308, 59), sj_colour(1.0), 0));
}

TEST_F(RenderTest, SubPixelRingStillShowsAsADot) {
  Region r = square_with_hole();
  r.begin_ring(false);  // an island in the hole, 0.002 wide: a third of a pixel
  for (int i = 0; i < 20; ++i)
    r.add_point({4 + 0.001 * std::cos(i * 0.314159), 4 + 0.001 * std::sin(i * 0.314159)});
  r.end_ring();
  const auto out = dir_ / "island.png";
  draw_region(r, out);
  const Image img = read_png(out);
  const int x = 32 + 4 * 160, y = 32 + 6 * 160;
  EXPECT_LT(darkest(img, x - 1, x + 1, y - 1, y + 1), 128);
  EXPECT_TRUE(colour_near(img.at(x + 4, y), kBackground, 0)) << "a dot, not a blob";
}

TEST_F(RenderTest, EmptyInputsDrawAnEmptyPicture) {
  draw_region(Region{}, dir_ / "empty_region.png");
  const QuadMesh m;
  draw_mesh(m, MeshQuality{}, dir_ / "empty_mesh.png");
  const Image img = read_png(dir_ / "empty_region.png");
  EXPECT_EQ(img.w, 1664);
  EXPECT_EQ(darkest(img, 0, img.w - 1, 0, img.h - 1), 255);
  EXPECT_EQ(read_png(dir_ / "empty_mesh.png").w, 1664 + 170);
}

TEST_F(RenderTest, BadSizeOrVertexIdIsAnInputError) {
  PictureOptions opt;
  opt.long_side_px = 0;
  EXPECT_THROW(draw_region(square_with_hole(), dir_ / "r.png", opt), InputError);
  QuadMesh m = grid_mesh(2, 2);
  m.quads[1][2] = 99;
  EXPECT_THROW(draw_mesh(m, uniform_quality(m, 1), dir_ / "m.png"), InputError);
  EXPECT_EQ(files_in_dir(), 0u);
}

}  // namespace
}  // namespace paraquad
