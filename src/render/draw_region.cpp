// draw_region: one Cairo path holding every ring, filled once and stroked once. One path
// rather than one per ring because the even-odd fill then cuts the holes out by itself,
// and because Cairo's per-call overhead (thousands of rings) is what would cost time.
#include <cairo.h>

#include "render/canvas.hpp"
#include "render/render.hpp"

namespace paraquad {

using namespace render_detail;

void draw_region(const Region& region, const std::filesystem::path& path,
                 const PictureOptions& options) {
  format_for(path);  // a bad extension fails before any work
  const Layout lay = make_layout(region_bounds(region), options, /*with_legend=*/false);
  render_to_file(path, lay, [&](cairo_t* cr, Format) {
    // A quarter of a device pixel: well below what a 1 px line can show.
    PolylinePath line(cr, 0.25);
    cairo_new_path(cr);
    for (std::int64_t r = 0; r < region.n_rings(); ++r) {
      const auto b = region.ring_start[r], e = region.ring_start[r + 1];
      if (b == e) continue;
      line.start(lay.to_device(region.points[b]));
      for (auto i = b + 1; i < e; ++i) line.to(lay.to_device(region.points[i]));
      line.close();
    }
    // Even-odd rather than winding: it cuts the holes out even when a ring's orientation
    // is wrong (a picture is often drawn to see what is wrong with an input).
    cairo_set_fill_rule(cr, CAIRO_FILL_RULE_EVEN_ODD);
    set_colour(cr, kRegionFill);
    cairo_fill_preserve(cr);
    set_colour(cr, Rgb{0, 0, 0});
    cairo_set_line_width(cr, 1.0);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_stroke(cr);
    draw_caption(cr, lay, options.caption);
  });
}

}  // namespace paraquad
