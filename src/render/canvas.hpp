// paraquad — what draw_region and draw_mesh share: the output format chosen by extension,
// the picture's layout (model → device transform, margins, legend and caption bands), the
// Cairo surface written atomically, and sub-pixel-decimated polylines.
//
// Layout, in device units (pixels for PNG, points for SVG/PDF), with L = long_side_px:
//   margin  m = max(4, round(0.02 L))        (32 for L = 1600)
//   font    f = max(8, 0.0125 L)             (20 for L = 1600)
//   drawing: the model bounding box scaled so that its long side is L; its short side is
//            ceil(short · L / long) (at least 1). The model y axis points up.
//   legend  (draw_mesh only) a band of width round(8.5 f) right of the drawing (170);
//            the drawing's band is then at least round(16 f) tall (320) so the bar fits.
//   caption (when non-empty) a band of height round(2 f) under the drawing (40).
//   width  = m + draw_w + legend_w + m,  height = m + body_h + caption_h + m,
//   where body_h = max(draw_h, legend min height) — so a 1600 × 1600 drawing without a
//   legend or caption is a 1664 × 1664 PNG. The drawing's top-left corner is at (m, m).
#pragma once

#include <cairo.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/geometry.hpp"
#include "render/colormap.hpp"
#include "render/render.hpp"

namespace paraquad::render_detail {

enum class Format { png, svg, pdf };

/// The output format named by the path's extension (case-insensitive .png, .svg, .pdf).
/// Throws InputError naming the file and the allowed extensions otherwise — before
/// anything is created, so that a bad name leaves no file behind.
Format format_for(const std::filesystem::path& path);

/// Where everything goes; see the file comment for the numbers.
struct Layout {
  double scale = 1;       ///< device units per model unit
  double x0 = 0, y1 = 0;  ///< model coordinates of the drawing's top-left corner
  int margin = 0, draw_w = 0, draw_h = 0, legend_w = 0, body_h = 0, caption_h = 0;
  int width = 0, height = 0;
  double font = 0;

  /// Device position of a model point. Done in double by hand rather than with a Cairo
  /// matrix: projected coordinates (10^6 m) would lose precision in Cairo's fixed point.
  Point to_device(Point p) const {
    return {margin + (p.x - x0) * scale, margin + (y1 - p.y) * scale};
  }
  /// Device x of the legend band's left edge.
  int legend_x() const { return margin + draw_w; }
};

/// The layout of a picture of everything in `bounds` (an empty or degenerate box gets a
/// unit square around it). Throws InputError, naming `path`, for a long_side_px outside
/// [16, 16384] or non-finite bounds.
Layout make_layout(const Box& bounds, const PictureOptions& options, bool with_legend,
                   const std::filesystem::path& path);

/// Cairo status → InternalError naming the output file and what failed.
void check_cairo(cairo_status_t status, const std::filesystem::path& path, const char* what);

/// Creates the surface for `format` (at `tmp` for vector formats), paints it white, calls
/// draw(cr, format), then finishes it (PNG: writes `tmp`), all through
/// write_path_atomically so that `path` is either the whole picture or untouched.
/// Throws InputError for a bad extension (nothing created) and InternalError when Cairo fails.
void render_to_file(const std::filesystem::path& path, const Layout& layout,
                    const std::function<void(cairo_t*, Format)>& draw);

/// Sets a Cairo source colour from 8-bit components.
inline void set_colour(cairo_t* cr, Rgb c, double alpha = 1.0) {
  cairo_set_source_rgba(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0, alpha);
}

/// Draws the caption, left-aligned in its band (shrunk to fit the width if needed).
void draw_caption(cairo_t* cr, const Layout& layout, const std::string& caption);

/// Builds polylines in the current Cairo path, simplified to within `tolerance` device
/// units: a vertex is dropped while every dropped vertex since the last kept one stays
/// within `tolerance` of the chord from that vertex to the newest (a streaming, bounded
/// version of Douglas–Peucker: runs are capped at 64 vertices so the cost stays linear).
/// A 180 000-vertex region drawn on 1600 px would otherwise hand Cairo several segments
/// per pixel of outline — what makes filling, stroking and writing PDF slow — for no
/// visible difference. A polyline that lies within 0.5 px of its first point also gets a
/// circle of radius 0.5 there, so that stroked 1 px wide it is a visible 2 px dot.
///
/// With stroke_every > 0 the builder strokes (with the current source and line settings)
/// every stroke_every segments and at finish(): Cairo's stroker slows down several-fold on
/// one path of 10^5 segments compared with many short ones. A polyline split this way is
/// continued with a new sub-path, so use round caps for seamless joints.
class PolylinePath {
 public:
  PolylinePath(cairo_t* cr, double tolerance, std::int64_t stroke_every = 0)
      : cr_(cr), tol2_(tolerance * tolerance), stroke_every_(stroke_every) {}
  /// Starts a new polyline at p (ending any open one).
  void start(Point p);
  /// Continues the polyline to p.
  void to(Point p);
  /// Closes the polyline (joins its last vertex to its first).
  void close();
  /// Ends the polyline open at its last vertex.
  void end();
  /// Ends any open polyline and, when stroking, strokes what is left.
  void finish();
  /// True while a polyline is open.
  bool open() const { return open_; }

 private:
  static constexpr std::size_t kMaxRun = 64;
  bool fits(Point p) const;
  void flush_pending();
  void segment(Point p);
  void draw_dot();
  cairo_t* cr_;
  double tol2_;
  std::int64_t stroke_every_, segments_ = 0;
  Point first_{}, last_out_{};
  std::vector<Point> skipped_;  ///< inputs since last_out_; the last is the candidate vertex
  double extent2_ = 0;          ///< max squared distance of the polyline's inputs to first_
  bool open_ = false, any_segment_ = false, split_ = false;
};

}  // namespace paraquad::render_detail
