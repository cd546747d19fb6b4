// Tests of draw_partition: render a partitioned grid, read the PNG back and check pixels
// where the geometry says what they must be; and the part colouring.
//
// Layout (render/canvas.hpp) for long side L = 400 on the 4 × 4 grid: scale 100 px per
// unit, margin 8, font 8 (caption band 16); model → device X = 8 + 100 x, Y = 8 + 100 (4 − y).
#include <cairo.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <random>
#include <vector>

#include "core/error.hpp"
#include "partition/part_geometry.hpp"
#include "render/part_colours.hpp"
#include "render/render.hpp"
#include "support/run.hpp"
#include "support/tessellations.hpp"

namespace paraquad {
namespace {

namespace fs = std::filesystem;
using render_detail::kPartPalette;
using render_detail::part_colour_indices;
using render_detail::Rgb;

struct Image {
  int w = 0, h = 0;
  std::vector<std::uint32_t> px;  // ARGB32, native-endian
  Rgb at(int x, int y) const {
    const std::uint32_t v = px.at(static_cast<std::size_t>(y) * w + x);
    return Rgb{static_cast<std::uint8_t>(v >> 16), static_cast<std::uint8_t>(v >> 8),
               static_cast<std::uint8_t>(v)};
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
    std::copy(row, row + img.w, img.px.begin() + static_cast<std::ptrdiff_t>(y) * img.w);
  }
  cairo_surface_destroy(s);
  return img;
}

int brightest_channel(Rgb c) { return std::max({c.r, c.g, c.b}); }

/// The darkest pixel (by brightest channel) of the window [x0, x1] × [y0, y1].
int darkest(const Image& img, int x0, int x1, int y0, int y1) {
  int best = 255;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) best = std::min(best, brightest_channel(img.at(x, y)));
  return best;
}

int X(double x) { return static_cast<int>(8 + 100 * x); }
int Y(double y) { return static_cast<int>(8 + 100 * (4 - y)); }

/// The 4 × 4 grid in quadrants, sites at the cell centres.
struct Quadrants {
  Tessellation t;
  Partition partition{4, {}};
  Quadrants(bool with_sites) {
    std::vector<Point> sites;
    if (with_sites)
      for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) sites.push_back({i + 0.5, j + 0.5});
    t = test::make_tessellation(test::grid_cells(4, 4), sites);
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i) partition.part.push_back((i >= 2) + 2 * (j >= 2));
  }
};

TEST(DrawPartition, PngFillsSeparatorsEdgesAndSites) {
  const Quadrants q(true);
  test::TempDir dir;
  const auto out = dir / "parts.png";
  PictureOptions options;
  options.long_side_px = 400;
  options.caption = "4 parts";
  draw_partition(q.t, q.partition, part_polygons(q.t, q.partition), out, options);
  const Image img = read_png(out);
  ASSERT_EQ(img.w, 416);
  ASSERT_EQ(img.h, 416 + 16);

  const auto colour = part_colour_indices(q.t, q.partition);
  // Quadrants sharing a separator differ in colour (0–1, 0–2, 1–3, 2–3).
  EXPECT_NE(colour[0], colour[1]);
  EXPECT_NE(colour[0], colour[2]);
  EXPECT_NE(colour[1], colour[3]);
  EXPECT_NE(colour[2], colour[3]);
  // Fills, away from edges and sites.
  const Point probe[4] = {{0.25, 0.25}, {2.25, 0.25}, {0.25, 2.25}, {2.25, 2.25}};
  for (int p = 0; p < 4; ++p)
    EXPECT_EQ(img.at(X(probe[p].x), Y(probe[p].y)), kPartPalette[colour[p]]) << "part " << p;
  // Separators (x = 2, y = 2) and the region boundary (x = 0) black.
  EXPECT_LT(darkest(img, X(2) - 1, X(2) + 1, Y(0.5), Y(0.5)), 20);
  EXPECT_LT(darkest(img, X(3.5), X(3.5), Y(2) - 1, Y(2) + 1), 20);
  EXPECT_LT(darkest(img, X(0) - 1, X(0) + 1, Y(1.3), Y(1.3)), 100);  // ~1 px, antialiased
  // A cell edge inside part 0 (x = 1): visible, but grey, not black.
  const int fill0 = brightest_channel(kPartPalette[colour[0]]);
  const int edge = darkest(img, X(1) - 2, X(1) + 2, Y(0.3), Y(0.3));
  EXPECT_LT(edge, fill0 - 10);
  EXPECT_GT(edge, 60);
  // A site dot at (0.5, 0.5).
  EXPECT_LT(darkest(img, X(0.5) - 1, X(0.5) + 1, Y(0.5) - 1, Y(0.5) + 1), fill0 - 60);
  // Outside the drawing: white.
  EXPECT_EQ(img.at(2, 2), (Rgb{255, 255, 255}));
  EXPECT_EQ(img.at(412, 200), (Rgb{255, 255, 255}));
}

TEST(DrawPartition, NoSitesNoDots) {
  const Quadrants q(false);
  test::TempDir dir;
  PictureOptions options;
  options.long_side_px = 400;
  draw_partition(q.t, q.partition, part_polygons(q.t, q.partition), dir / "p.png", options);
  const Image img = read_png(dir / "p.png");
  ASSERT_EQ(img.h, 416);
  const auto colour = part_colour_indices(q.t, q.partition);
  EXPECT_EQ(img.at(X(0.5), Y(0.5)), kPartPalette[colour[0]]);
}

TEST(DrawPartition, VectorFormatsAndErrors) {
  const Quadrants q(true);
  const PartPolygons polys = part_polygons(q.t, q.partition);
  test::TempDir dir;
  draw_partition(q.t, q.partition, polys, dir / "p.svg");
  draw_partition(q.t, q.partition, polys, dir / "p.pdf");
  EXPECT_EQ(test::slurp(dir / "p.pdf").substr(0, 5), "%PDF-");
  EXPECT_NE(test::slurp(dir / "p.svg").find("<svg"), std::string::npos);
  EXPECT_THROW(draw_partition(q.t, q.partition, polys, dir / "p.bmp"), InputError);
  EXPECT_FALSE(fs::exists(dir / "p.bmp"));
  EXPECT_THROW(draw_partition(q.t, q.partition, polys, dir / "missing" / "p.png"), InternalError);
  EXPECT_THROW(draw_partition(q.t, Partition{5, q.partition.part}, polys, dir / "q.png"),
               InternalError);
  EXPECT_FALSE(fs::exists(dir / "q.png"));
}

TEST(PartColours, NeighboursDifferOnRandomContiguousPartitions) {
  const Tessellation t = test::grid_tessellation(12, 12);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    // Parts = cells nearest to k random seeds: contiguous regions, a planar adjacency.
    Partition partition;
    partition.k = 2 + static_cast<std::int32_t>(rng() % 40);
    std::vector<Point> seeds;
    for (std::int32_t p = 0; p < partition.k; ++p)
      seeds.push_back({(rng() % 1200) / 100.0, (rng() % 1200) / 100.0});
    for (int j = 0; j < 12; ++j)
      for (int i = 0; i < 12; ++i) {
        const Point centre{i + 0.5, j + 0.5};
        std::int32_t best = 0;
        for (std::int32_t p = 1; p < partition.k; ++p)
          if (distance(centre, seeds[p]) < distance(centre, seeds[best])) best = p;
        partition.part.push_back(best);
      }
    const auto colour = part_colour_indices(t, partition);
    ASSERT_EQ(colour.size(), static_cast<std::size_t>(partition.k));
    for (std::int64_t e = 0; e < t.n_edges(); ++e) {
      const auto [a, b] = t.edge_cells[e];
      if (a < 0 || b < 0) continue;
      const auto pa = partition.part[a], pb = partition.part[b];
      if (pa != pb) {
        ASSERT_NE(colour[pa], colour[pb]) << "trial " << trial;
      }
    }
    for (const int c : colour) {
      EXPECT_GE(c, 0);
      EXPECT_LT(c, static_cast<int>(kPartPalette.size()));
    }
  }
}

}  // namespace
}  // namespace paraquad
