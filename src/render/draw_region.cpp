// draw_region: every ring in one Cairo path filled even-odd (which cuts the holes out by
// itself), then the rings stroked in black (in pieces of a few hundred segments for PNG).
#include <cairo.h>

#include "render/canvas.hpp"
#include "render/render.hpp"

namespace paraquad {

using namespace render_detail;

void draw_region(const Region& region, const std::filesystem::path& path,
                 const PictureOptions& options) {
  format_for(path);  // a bad extension fails before any work
  const Layout lay = make_layout(region_bounds(region), options, /*with_legend=*/false, path);
  render_to_file(path, lay, [&](cairo_t* cr, Format format) {
    // A fifth of a device pixel: well below what a 1 px line can show.
    constexpr double kTolerance = 0.2;
    auto trace = [&](PolylinePath& line) {
      for (std::int64_t r = 0; r < region.n_rings(); ++r) {
        const auto b = region.ring_start[r], e = region.ring_start[r + 1];
        if (b == e) continue;
        line.start(lay.to_device(region.points[b]));
        for (auto i = b + 1; i < e; ++i) line.to(lay.to_device(region.points[i]));
        line.close();
      }
      line.finish();
    };
    // The fill needs every ring in one path, so that even-odd cuts the holes out — even
    // when a ring's orientation is wrong (a picture is often drawn to see what is wrong
    // with an input).
    cairo_new_path(cr);
    PolylinePath outline(cr, kTolerance);
    trace(outline);
    cairo_set_fill_rule(cr, CAIRO_FILL_RULE_EVEN_ODD);
    set_colour(cr, kRegionFill);
    cairo_set_line_width(cr, 1.0);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    if (format == Format::png) {
      // Rasterised, the outline is much faster stroked in pieces (see PolylinePath): 4x
      // on 2 841 rings.
      cairo_fill(cr);
      set_colour(cr, Rgb{0, 0, 0});
      PolylinePath stroked(cr, kTolerance, 256);
      trace(stroked);
    } else {
      // In SVG/PDF the cost is writing (and deflating) the path: fill then stroke of the
      // same path is written once (PDF's fill-and-stroke operator).
      cairo_fill_preserve(cr);
      set_colour(cr, Rgb{0, 0, 0});
      cairo_stroke(cr);
    }
    draw_caption(cr, lay, options.caption);
  });
}

}  // namespace paraquad
