// draw_size_field: a size field sampled at every pixel centre inside the region, as one
// image (embedded as a single raster in SVG/PDF), the rings stroked over it, and a
// logarithmic colour bar in metres.
//
// Inside is decided per row by the crossings of the pixel centres' horizontal line with
// the region's segments (even-odd, the half-open rule of draw_mesh's rasteriser), so the
// cost is one field evaluation per inside pixel plus the crossings, not a point-in-polygon
// test per pixel. Rows are shared out among threads; each pixel depends on nothing else,
// so the picture does not depend on their number.
#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <numbers>
#include <thread>
#include <vector>

#include "render/canvas.hpp"
#include "render/colormap.hpp"
#include "render/render.hpp"

namespace paraquad {

using namespace render_detail;

namespace {

constexpr unsigned kMaxThreads = 8;

/// Per row of the drawing area, the device x of every segment crossing the line through
/// the row's pixel centres, sorted.
std::vector<std::vector<double>> row_crossings(const Region& region, const Layout& lay) {
  std::vector<std::vector<double>> rows(static_cast<std::size_t>(lay.draw_h));
  auto device = [&](Point p) {
    return Point{(p.x - lay.x0) * lay.scale, (lay.y1 - p.y) * lay.scale};
  };
  for (std::int64_t r = 0; r < region.n_rings(); ++r)
    for (auto i = region.ring_start[r]; i < region.ring_start[r + 1]; ++i) {
      const Point a = device(region.points[i]);
      const Point b = device(region.points[region.next_in_ring(r, i)]);
      const double lo = std::min(a.y, b.y), hi = std::max(a.y, b.y);
      const int iy0 = std::max(0, static_cast<int>(std::ceil(lo - 0.5)) - 1);
      const int iy1 = std::min(lay.draw_h - 1, static_cast<int>(std::ceil(hi - 0.5)));
      for (int iy = iy0; iy <= iy1; ++iy) {
        const double cy = iy + 0.5;
        if ((a.y > cy) == (b.y > cy)) continue;
        rows[iy].push_back(a.x + (cy - a.y) * (b.x - a.x) / (b.y - a.y));
      }
    }
  for (auto& row : rows) std::sort(row.begin(), row.end());
  return rows;
}

/// The field's colours at the pixel centres inside the region (Cairo ARGB32, opaque), 0
/// (transparent: the white background shows) outside.
std::vector<std::uint32_t> sample_field(const Region& region, const SizeFunction& field,
                                        const Layout& lay) {
  const auto crossings = row_crossings(region, lay);
  const int w = lay.draw_w, h = lay.draw_h;
  std::vector<std::uint32_t> argb(static_cast<std::size_t>(w) * h, 0u);
  const double h_min = field.h_min(), h_max = field.h_max();
  auto do_row = [&](int iy) {
    const auto& xs = crossings[iy];
    std::uint32_t* row = argb.data() + static_cast<std::size_t>(iy) * w;
    const double y = lay.y1 - (iy + 0.5) / lay.scale;
    std::size_t k = 0;
    for (int ix = 0; ix < w; ++ix) {
      const double cx = ix + 0.5;
      while (k < xs.size() && xs[k] < cx) ++k;
      if (k % 2 == 0) continue;  // an even number of crossings to the left: outside
      const Rgb c = size_colour(field.at({lay.x0 + cx / lay.scale, y}), h_min, h_max);
      row[ix] = 0xFF000000u | (std::uint32_t{c.r} << 16) | (std::uint32_t{c.g} << 8) | c.b;
    }
  };
  const unsigned n_threads = std::clamp(std::thread::hardware_concurrency(), 1u,
                                        std::min(kMaxThreads, static_cast<unsigned>(h)));
  std::vector<std::exception_ptr> errors(n_threads);
  auto work = [&](unsigned t) {
    try {
      for (int iy = static_cast<int>(t); iy < h; iy += static_cast<int>(n_threads)) do_row(iy);
    } catch (...) {
      errors[t] = std::current_exception();
    }
  };
  {
    std::vector<std::jthread> pool;
    for (unsigned t = 1; t < n_threads; ++t) pool.emplace_back(work, t);
    work(0);
  }
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  return argb;
}

/// A size label in metres with three significant digits, no exponent, no trailing zeros
/// ("0.25", "12.5", "3000", "12300").
std::string size_label(double v) {
  const int digits = std::max(0, 2 - static_cast<int>(std::floor(std::log10(v))));
  std::string s = fmt::format("{:.{}f}", v, digits);
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  return s;
}

/// The ticks of the bar: h_min and h_max, and between them the values 1, 2, 5 · 10^k (only
/// 10^k when the field spans more than three decades) not too close to another label.
std::vector<double> size_ticks(double h_min, double h_max, double bar_h, double min_gap) {
  if (!(h_min > 0.0) || !std::isfinite(h_min)) return {};  // not a field one can label
  std::vector<double> ticks{h_min};
  if (!(h_max > h_min) || !std::isfinite(h_max)) return ticks;
  const double span = std::log(h_max / h_min);
  auto pos = [&](double v) { return std::log(v / h_min) / span * bar_h; };
  const bool decades_only = std::log10(h_max / h_min) > 3.0;
  std::vector<double> inner;
  for (int e = static_cast<int>(std::floor(std::log10(h_min)));
       e <= static_cast<int>(std::ceil(std::log10(h_max))); ++e)
    for (double m : {1.0, 2.0, 5.0}) {
      if (decades_only && m != 1.0) continue;
      const double v = m * std::pow(10.0, e);
      if (v > h_min && v < h_max && pos(v) >= min_gap && pos(h_max) - pos(v) >= min_gap)
        inner.push_back(v);
    }
  for (double v : inner)
    if (pos(v) - pos(ticks.back()) >= min_gap) ticks.push_back(v);
  ticks.push_back(h_max);
  return ticks;
}

/// The colour bar (log scale from h_min at the bottom to h_max at the top) with its ticks
/// and the title "size h (m)", in the legend band.
void draw_legend(cairo_t* cr, const Layout& lay, double h_min, double h_max) {
  const double f = lay.font;
  const double bar_x = lay.legend_x() + f, bar_w = 1.2 * f;
  const double bar_top = lay.margin + 0.6 * f;
  const double bar_bot = lay.margin + lay.body_h - 0.6 * f;
  const double bar_h = bar_bot - bar_top;
  cairo_save(cr);
  cairo_pattern_t* grad = cairo_pattern_create_linear(0, bar_bot, 0, bar_top);
  if (h_max > h_min) {
    for (int i = 0; i < 256; ++i) {
      const Rgb c = kViridis[i];
      cairo_pattern_add_color_stop_rgb(grad, i / 255.0, c.r / 255.0, c.g / 255.0, c.b / 255.0);
    }
  } else {  // uniform: the one colour size_colour gives it
    const Rgb c = size_colour(h_min, h_min, h_max);
    cairo_pattern_add_color_stop_rgb(grad, 0, c.r / 255.0, c.g / 255.0, c.b / 255.0);
  }
  cairo_rectangle(cr, bar_x, bar_top, bar_w, bar_h);
  cairo_set_source(cr, grad);
  cairo_fill_preserve(cr);
  cairo_pattern_destroy(grad);
  set_colour(cr, Rgb{0, 0, 0});
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);

  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 0.8 * f);
  double label_w = 0;
  const bool graded = h_max > h_min;
  for (double v : size_ticks(h_min, h_max, bar_h, 1.2 * f)) {
    const double t = graded ? size_level(v, h_min, h_max) : 0.5;
    const double y = bar_bot - t * bar_h;
    cairo_move_to(cr, bar_x + bar_w, y);
    cairo_line_to(cr, bar_x + bar_w + 0.4 * f, y);
    cairo_stroke(cr);
    const std::string label = size_label(v);
    cairo_text_extents_t ext;
    cairo_text_extents(cr, label.c_str(), &ext);
    label_w = std::max(label_w, ext.x_advance);
    cairo_move_to(cr, bar_x + bar_w + 0.6 * f, y + 0.3 * f);
    cairo_show_text(cr, label.c_str());
  }
  {
    const char* title = "size h (m)";
    cairo_set_font_size(cr, 0.9 * f);
    cairo_text_extents_t ext;
    cairo_text_extents(cr, title, &ext);
    cairo_save(cr);
    cairo_move_to(cr, bar_x + bar_w + 0.6 * f + label_w + 0.5 * f + 0.75 * 0.9 * f,
                  bar_top + 0.5 * (bar_h + ext.x_advance));
    cairo_rotate(cr, -std::numbers::pi / 2);
    cairo_show_text(cr, title);
    cairo_restore(cr);
  }
  cairo_restore(cr);
}

}  // namespace

void draw_size_field(const Region& region, const SizeFunction& field,
                     const std::filesystem::path& path, const PictureOptions& options) {
  format_for(path);  // a bad extension fails before any work
  const Layout lay = make_layout(region_bounds(region), options, /*with_legend=*/true, path);
  const auto pixels = sample_field(region, field, lay);

  render_to_file(path, lay, [&](cairo_t* cr, Format) {
    cairo_surface_t* img = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, lay.draw_w, lay.draw_h);
    if (cairo_surface_status(img) != CAIRO_STATUS_SUCCESS) {
      const auto st = cairo_surface_status(img);
      cairo_surface_destroy(img);
      check_cairo(st, path, "allocate the raster of the size field");
    }
    cairo_surface_flush(img);
    unsigned char* data = cairo_image_surface_get_data(img);
    const int stride = cairo_image_surface_get_stride(img);
    for (int iy = 0; iy < lay.draw_h; ++iy)
      std::copy_n(
          pixels.data() + static_cast<std::size_t>(iy) * lay.draw_w, lay.draw_w,
          reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(iy) * stride));
    cairo_surface_mark_dirty(img);
    cairo_save(cr);
    cairo_set_source_surface(cr, img, lay.margin, lay.margin);
    cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
    cairo_paint(cr);
    cairo_restore(cr);
    cairo_surface_destroy(img);

    // The rings over it, as draw_region strokes them.
    set_colour(cr, Rgb{0, 0, 0});
    cairo_set_line_width(cr, 1.0);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_new_path(cr);
    PolylinePath line(cr, 0.2, 256);
    for (std::int64_t r = 0; r < region.n_rings(); ++r) {
      const auto b = region.ring_start[r], e = region.ring_start[r + 1];
      if (b == e) continue;
      line.start(lay.to_device(region.points[b]));
      for (auto i = b + 1; i < e; ++i) line.to(lay.to_device(region.points[i]));
      line.close();
    }
    line.finish();

    draw_legend(cr, lay, field.h_min(), field.h_max());
    draw_caption(cr, lay, options.caption);
  });
}

}  // namespace paraquad
