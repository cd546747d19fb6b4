#include "render/canvas.hpp"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "render/render.hpp"

namespace paraquad::render_detail {

Format format_for(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".png") return Format::png;
  if (ext == ".svg") return Format::svg;
  if (ext == ".pdf") return Format::pdf;
  throw InputError(
      fmt::format("{}: unknown picture format '{}': use .png, .svg or .pdf", path.string(), ext));
}

Layout make_layout(const Box& bounds, const PictureOptions& options, bool with_legend,
                   const std::filesystem::path& path) {
  const int L = options.long_side_px;
  // Kept for callers other than the command line (which checks first): the buffer must stay
  // within Cairo's limits and a few gigabytes.
  if (L < kMinPictureSide || L > kMaxPictureSide)
    throw InputError(fmt::format("{}: picture size {} px: the long side must be between {} and {}",
                                 path.string(), L, kMinPictureSide, kMaxPictureSide));
  Box b = bounds;
  if (b.empty()) b = Box{0, 0, 1, 1};
  if (!std::isfinite(b.xmin) || !std::isfinite(b.xmax) || !std::isfinite(b.ymin) ||
      !std::isfinite(b.ymax))
    throw InputError(
        fmt::format("{}: cannot draw: the coordinates are not all finite", path.string()));
  double w = b.width(), h = b.height();
  if (w <= 0 && h <= 0) {  // a single point: show a unit square around it
    b = Box{b.xmin - 0.5, b.ymin - 0.5, b.xmax + 0.5, b.ymax + 0.5};
    w = h = 1;
  }
  Layout lay;
  lay.scale = L / std::max(w, h);
  lay.x0 = b.xmin;
  lay.y1 = b.ymax;
  lay.margin = std::max(4, static_cast<int>(std::lround(0.02 * L)));
  lay.font = std::max(8.0, 0.0125 * L);
  lay.draw_w = w >= h ? L : std::max(1, static_cast<int>(std::ceil(w * lay.scale - 1e-9)));
  lay.draw_h = h >= w ? L : std::max(1, static_cast<int>(std::ceil(h * lay.scale - 1e-9)));
  lay.legend_w = with_legend ? static_cast<int>(std::lround(8.5 * lay.font)) : 0;
  lay.body_h =
      with_legend ? std::max(lay.draw_h, static_cast<int>(std::lround(16 * lay.font))) : lay.draw_h;
  lay.caption_h = options.caption.empty() ? 0 : static_cast<int>(std::lround(2 * lay.font));
  lay.width = 2 * lay.margin + lay.draw_w + lay.legend_w;
  lay.height = 2 * lay.margin + lay.body_h + lay.caption_h;
  return lay;
}

void check_cairo(cairo_status_t status, const std::filesystem::path& path, const char* what) {
  if (status != CAIRO_STATUS_SUCCESS)
    throw InternalError(fmt::format("{}: cannot {}: cairo: {}", path.string(), what,
                                    cairo_status_to_string(status)));
}

namespace {

/// Owns a surface and its context, so that every exit path releases them.
struct Surface {
  cairo_surface_t* surface = nullptr;
  cairo_t* cr = nullptr;
  Surface() = default;
  Surface(const Surface&) = delete;
  Surface& operator=(const Surface&) = delete;
  ~Surface() {
    if (cr) cairo_destroy(cr);
    if (surface) cairo_surface_destroy(surface);
  }
};

}  // namespace

void render_to_file(const std::filesystem::path& path, const Layout& layout,
                    const std::function<void(cairo_t*, Format)>& draw) {
  const Format format = format_for(path);  // before anything touches the disk
  write_path_atomically(path, [&](const std::filesystem::path& tmp) {
    Surface s;
    switch (format) {
      case Format::png:
        s.surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, layout.width, layout.height);
        break;
      case Format::svg:
        s.surface = cairo_svg_surface_create(tmp.c_str(), layout.width, layout.height);
        break;
      case Format::pdf:
        s.surface = cairo_pdf_surface_create(tmp.c_str(), layout.width, layout.height);
        break;
    }
    // Vector surfaces open their file here: a missing directory shows up now.
    check_cairo(cairo_surface_status(s.surface), path, "create the picture");
    s.cr = cairo_create(s.surface);
    check_cairo(cairo_status(s.cr), path, "create the picture");
    set_colour(s.cr, kBackground);
    cairo_paint(s.cr);
    draw(s.cr, format);
    check_cairo(cairo_status(s.cr), path, "draw the picture");
    cairo_destroy(s.cr);
    s.cr = nullptr;
    if (format == Format::png) {
      check_cairo(cairo_surface_write_to_png(s.surface, tmp.c_str()), path, "write the PNG");
    } else {
      cairo_surface_finish(s.surface);  // flushes and closes the file
      check_cairo(cairo_surface_status(s.surface), path, "write the picture");
    }
  });
}

void draw_caption(cairo_t* cr, const Layout& layout, const std::string& caption) {
  if (caption.empty()) return;
  cairo_save(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  double size = layout.font;
  cairo_set_font_size(cr, size);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, caption.c_str(), &ext);
  const double room = layout.width - 2.0 * layout.margin;
  if (ext.x_advance > room && ext.x_advance > 0) {
    size *= room / ext.x_advance;
    cairo_set_font_size(cr, size);
  }
  set_colour(cr, Rgb{0, 0, 0});
  cairo_move_to(cr, layout.margin, layout.margin + layout.body_h + 1.4 * layout.font);
  cairo_show_text(cr, caption.c_str());
  cairo_restore(cr);
}

void PolylinePath::start(Point p) {
  if (open_) end();
  cairo_move_to(cr_, p.x, p.y);
  first_ = last_out_ = p;
  skipped_.clear();
  extent2_ = 0;
  open_ = true;
  any_segment_ = split_ = false;
}

bool PolylinePath::fits(Point p) const {
  const Point d = p - last_out_;
  const double len2 = dot(d, d);
  for (const Point q : skipped_) {
    const Point e = q - last_out_;
    const double t = len2 > 0 ? std::clamp(dot(e, d) / len2, 0.0, 1.0) : 0.0;
    const Point off = e - t * d;
    if (dot(off, off) > tol2_) return false;
  }
  return true;
}

void PolylinePath::segment(Point p) {
  cairo_line_to(cr_, p.x, p.y);
  last_out_ = p;
  any_segment_ = true;
  if (stroke_every_ > 0 && ++segments_ >= stroke_every_) {
    cairo_stroke(cr_);
    cairo_move_to(cr_, p.x, p.y);
    segments_ = 0;
    split_ = true;
  }
}

void PolylinePath::flush_pending() {
  if (skipped_.empty()) return;
  const Point q = skipped_.back();
  skipped_.clear();
  segment(q);
}

void PolylinePath::to(Point p) {
  const Point d = p - first_;
  extent2_ = std::max(extent2_, dot(d, d));
  if (skipped_.size() >= kMaxRun || !fits(p)) flush_pending();  // keep the candidate
  skipped_.push_back(p);
}

void PolylinePath::close() {
  if (!open_) return;
  open_ = false;
  flush_pending();
  if (split_) {
    // The ring's start is in an earlier, already stroked sub-path: join it explicitly.
    segment(first_);
  } else if (any_segment_) {
    cairo_close_path(cr_);
  }
  if (extent2_ < 0.25) draw_dot();
}

void PolylinePath::end() {
  if (!open_) return;
  open_ = false;
  flush_pending();
  if (extent2_ < 0.25) draw_dot();
}

void PolylinePath::draw_dot() {
  // A circle of radius 0.5: stroked 1 px wide it is a 2 px disc, so that an island or a
  // hole smaller than a pixel still shows (a zero-length capped segment is a faint 1 px
  // dot, easily lost).
  cairo_new_sub_path(cr_);
  cairo_arc(cr_, first_.x, first_.y, 0.5, 0, 2 * std::numbers::pi);
  if (stroke_every_ > 0 && (segments_ += 4) >= stroke_every_) {
    cairo_stroke(cr_);
    segments_ = 0;
  }
}

void PolylinePath::finish() {
  if (open_) end();
  if (stroke_every_ > 0) {
    cairo_stroke(cr_);
    segments_ = 0;
  }
}

}  // namespace paraquad::render_detail

namespace paraquad {

void check_picture_path(const std::filesystem::path& path) { render_detail::format_for(path); }

}  // namespace paraquad
