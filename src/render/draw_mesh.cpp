// draw_mesh: quads coloured by scaled Jacobian, fast enough for 10^7 quads.
//
// Cairo costs about a microsecond per quad filled through a path, so 10^7 sub-pixel quads
// through Cairo would take tens of seconds and draw nothing one could see. Quads are
// therefore split by their size on screen (the longer side of their device bounding box):
//   * small quads are rasterised by hand into a per-pixel buffer of colour keys
//     (render/colormap.hpp): a quad marks every pixel whose centre it contains, or, when it
//     contains none (it is much smaller than a pixel), the pixel holding its centroid. A
//     pixel shows the MINIMUM SJ of the quads that marked it — not the mean: one inverted
//     quad among a hundred good ones in a pixel stays visible, which is what a quality
//     picture is for. The buffer becomes one image drawn with cairo_set_source_surface,
//     embedded as a single raster in SVG/PDF so that these stay small.
//     "Small" is below 1.5 px for SVG/PDF (larger quads stay vectors, for zooming in) and
//     up to kFullEdges (8 px) for PNG: pixel-centre sampling is exactly what Cairo's
//     non-antialiased fill does, so the picture is the same, only much faster.
//   * the other quads go through Cairo paths, one path per colour level (257 fills, not
//     one per quad). Up to 8 px they are filled without antialiasing: antialiased
//     neighbours would each leave a partial pixel on their shared edge and the white
//     background would show through as seams. Larger quads are filled antialiased; their
//     dark-grey edges cover those seams.
//   * quad edges are drawn from kEdgesFrom (5 px), fading in up to 8 px so that a graded
//     mesh shows no speckled frontier where its quads cross the threshold.
// Then the boundary, the singular vertices, the colour bar and the caption.
#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <unordered_map>
#include <vector>

#include "core/error.hpp"
#include "render/canvas.hpp"
#include "render/colormap.hpp"
#include "render/render.hpp"

namespace paraquad {

using namespace render_detail;

namespace {

constexpr double kVectorRasterBelow = 1.5;   ///< device px: SVG/PDF rasterise smaller quads
constexpr double kEdgesFrom = 5.0;           ///< device px: larger quads get (faint) edges
constexpr double kFullEdges = 8.0;           ///< device px: larger quads get full edges, AA fills
constexpr int kEdgeLevels = 4;               ///< opacity steps of the edges between the two
constexpr std::int64_t kStrokeEvery = 1024;  ///< segments per cairo_stroke (PolylinePath)
constexpr std::uint16_t kNoQuad = std::numeric_limits<std::uint16_t>::max();

/// A quad in drawing-area device coordinates (origin at the drawing's top-left corner).
struct DeviceQuad {
  std::array<Point, 4> p;
  double xmin, xmax, ymin, ymax;
  double size() const { return std::max(xmax - xmin, ymax - ymin); }
};

/// Pixel keys of the drawing area, each the minimum key of the quads that marked it.
struct KeyRaster {
  int w = 0, h = 0;
  std::vector<std::uint16_t> keys;
  bool used = false;

  KeyRaster(int w_, int h_) : w(w_), h(h_), keys(static_cast<std::size_t>(w_) * h_, kNoQuad) {}

  void mark(int ix, int iy, std::uint16_t key) {
    auto& k = keys[static_cast<std::size_t>(iy) * w + ix];
    if (key < k) k = key;
  }

  /// Marks the pixels whose centres lie inside q (crossing-number test: its half-open
  /// rule gives a centre on a shared edge to exactly one of the two quads), or q's
  /// centroid pixel when there are none.
  void add(const DeviceQuad& q, std::uint16_t key) {
    used = true;
    const int ix0 = std::max(0, static_cast<int>(std::ceil(q.xmin - 0.5)));
    const int ix1 = std::min(w - 1, static_cast<int>(std::floor(q.xmax - 0.5)));
    const int iy0 = std::max(0, static_cast<int>(std::ceil(q.ymin - 0.5)));
    const int iy1 = std::min(h - 1, static_cast<int>(std::floor(q.ymax - 0.5)));
    bool hit = false;
    for (int iy = iy0; iy <= iy1; ++iy) {
      const double cy = iy + 0.5;
      for (int ix = ix0; ix <= ix1; ++ix) {
        const double cx = ix + 0.5;
        bool in = false;
        for (int i = 0, j = 3; i < 4; j = i++) {
          const Point a = q.p[i], b = q.p[j];
          if ((a.y > cy) != (b.y > cy) && cx < (b.x - a.x) * (cy - a.y) / (b.y - a.y) + a.x)
            in = !in;
        }
        if (in) {
          mark(ix, iy, key);
          hit = true;
        }
      }
    }
    if (!hit) {
      const double cx = 0.25 * (q.p[0].x + q.p[1].x + q.p[2].x + q.p[3].x);
      const double cy = 0.25 * (q.p[0].y + q.p[1].y + q.p[2].y + q.p[3].y);
      mark(std::clamp(static_cast<int>(std::floor(cx)), 0, w - 1),
           std::clamp(static_cast<int>(std::floor(cy)), 0, h - 1), key);
    }
  }
};

/// The edges used by exactly one quad (the boundary, when the mesh does not list it), as
/// oriented in their quad, found by bucketing each edge under its smaller vertex: O(quads)
/// time and one id per quad side of memory (32-bit when the vertex count allows), instead
/// of a hash set of edges that would be several times slower and larger at 10^7 quads.
/// The bucket entry is (larger vertex << 1 | the edge leaves the smaller vertex).
template <class Id>
std::vector<std::array<std::int64_t, 2>> single_use_edges_as(const QuadMesh& mesh) {
  const std::size_t nv = mesh.coords.size();
  std::vector<std::int64_t> start(nv + 1, 0);
  for (const auto& q : mesh.quads)
    for (int k = 0; k < 4; ++k) ++start[std::min(q[k], q[(k + 1) % 4]) + 1];
  for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<Id> other(static_cast<std::size_t>(start[nv]));
  {
    std::vector<std::int64_t> fill(start.begin(), start.end() - 1);
    for (const auto& q : mesh.quads)
      for (int k = 0; k < 4; ++k) {
        const auto a = q[k], b = q[(k + 1) % 4];
        other[fill[std::min(a, b)]++] =
            static_cast<Id>((static_cast<Id>(std::max(a, b)) << 1) | (a < b ? 1 : 0));
      }
  }
  std::vector<std::array<std::int64_t, 2>> edges;
  for (std::size_t v = 0; v < nv; ++v) {
    const auto b = other.begin() + start[v], e = other.begin() + start[v + 1];
    std::sort(b, e);
    for (auto it = b; it != e;) {
      auto next = it + 1;
      while (next != e && (*next >> 1) == (*it >> 1)) ++next;
      if (next - it == 1) {
        const auto lo = static_cast<std::int64_t>(v), hi = static_cast<std::int64_t>(*it >> 1);
        edges.push_back((*it & 1) ? std::array{lo, hi} : std::array{hi, lo});
      }
      it = next;
    }
  }
  return edges;
}

enum class BoundaryType { mainland, island, open };

Rgb boundary_colour(BoundaryType t) {
  switch (t) {
    case BoundaryType::open:
      return Rgb{215, 25, 28};
    case BoundaryType::island:
      return Rgb{140, 81, 10};
    default:
      return Rgb{0, 0, 0};
  }
}

/// Per boundary edge its model-grid type: open when tagged `open_tag`, else mainland on a
/// ring (boundary_edge_ring; all one ring without them) of positive signed area (counter-
/// clockwise, the domain inside) and island on one of negative area, as the model grids'
/// loops are typed.
std::vector<BoundaryType> boundary_types(const QuadMesh& mesh,
                                         const std::vector<std::array<std::int64_t, 2>>& edges,
                                         std::int32_t open_tag) {
  const bool listed = &edges == &mesh.boundary_edges;
  const auto ring = [&](std::size_t k) -> std::int64_t {
    return listed && k < mesh.boundary_edge_ring.size() ? mesh.boundary_edge_ring[k] : 0;
  };
  std::unordered_map<std::int64_t, double> area;  // ring -> twice its signed area
  const auto nv = mesh.n_vertices();
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const auto& e = edges[k];
    if (e[0] < 0 || e[0] >= nv || e[1] < 0 || e[1] >= nv) continue;
    const Point a = mesh.coords[e[0]], b = mesh.coords[e[1]];
    area[ring(k)] += a.x * b.y - b.x * a.y;
  }
  std::vector<BoundaryType> type(edges.size(), BoundaryType::mainland);
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const bool open = open_tag > 0 && listed && k < mesh.boundary_edge_tag.size() &&
                      mesh.boundary_edge_tag[k] == open_tag;
    type[k] = open ? BoundaryType::open
                   : (area[ring(k)] < 0 ? BoundaryType::island : BoundaryType::mainland);
  }
  return type;
}

/// The edges between quads of different parts (quad_part), each once. Only edges between
/// two vertices used by several parts can be such an edge: they alone go into a map.
std::vector<std::array<std::int64_t, 2>> part_boundary_edges(const QuadMesh& mesh) {
  std::vector<std::array<std::int64_t, 2>> out;
  if (mesh.quad_part.size() != mesh.quads.size()) return out;
  const auto nv = static_cast<std::size_t>(mesh.n_vertices());
  std::vector<std::int32_t> first(nv, -1);
  std::vector<std::uint8_t> shared(nv, 0);
  for (std::size_t q = 0; q < mesh.quads.size(); ++q)
    for (const auto v : mesh.quads[q]) {
      auto& f = first[static_cast<std::size_t>(v)];
      if (f < 0) f = mesh.quad_part[q];
      else if (f != mesh.quad_part[q]) shared[static_cast<std::size_t>(v)] = 1;
    }
  std::unordered_map<std::uint64_t, std::int32_t> part_of_edge;  // (a, b), a < b -> part
  std::vector<std::uint64_t> keys;
  for (std::size_t q = 0; q < mesh.quads.size(); ++q)
    for (int i = 0; i < 4; ++i) {
      auto a = mesh.quads[q][i], b = mesh.quads[q][(i + 1) % 4];
      if (!shared[static_cast<std::size_t>(a)] || !shared[static_cast<std::size_t>(b)]) continue;
      if (a > b) std::swap(a, b);
      const auto key = static_cast<std::uint64_t>(a) * nv + static_cast<std::uint64_t>(b);
      const auto [it, fresh] = part_of_edge.emplace(key, mesh.quad_part[q]);
      if (!fresh && it->second != mesh.quad_part[q] && it->second >= 0) {
        keys.push_back(key);
        it->second = -1;  // reported once
      }
    }
  std::sort(keys.begin(), keys.end());  // the map's order is not the input's
  for (const auto key : keys)
    out.push_back({static_cast<std::int64_t>(key / nv), static_cast<std::int64_t>(key % nv)});
  return out;
}

/// The boundary of a mesh that does not list it, ordered into chains (loops, as far as
/// orientation allows) so that it is drawn as polylines rather than as separate edges.
std::vector<std::array<std::int64_t, 2>> chained_boundary(const QuadMesh& mesh) {
  auto edges = mesh.coords.size() < (std::size_t{1} << 31)
                   ? single_use_edges_as<std::uint32_t>(mesh)
                   : single_use_edges_as<std::uint64_t>(mesh);
  std::unordered_map<std::int64_t, std::size_t> leaving;  // vertex → an edge leaving it
  leaving.reserve(edges.size());
  for (std::size_t i = 0; i < edges.size(); ++i) leaving.emplace(edges[i][0], i);
  std::vector<std::uint8_t> done(edges.size(), 0);
  std::vector<std::array<std::int64_t, 2>> chained;
  chained.reserve(edges.size());
  for (std::size_t i = 0; i < edges.size(); ++i)
    for (std::size_t j = i; !done[j];) {
      done[j] = 1;
      chained.push_back(edges[j]);
      const auto it = leaving.find(edges[j][1]);
      if (it == leaving.end()) break;
      j = it->second;
    }
  return chained;
}

enum class DotKind { fewer, more, other };

struct Dot {
  Point at;
  DotKind kind;
  bool boundary;
  double scale = 1;  ///< of the markers' radius: 1/4, 1/2, 3/4 or 1, by the quads around it
  std::int64_t vertex = -1;
};

/// Classifies the singular vertices. Interior: valence < 4 is "fewer", > 4 "more". On the
/// boundary the regular valence depends on the boundary angle (1 at a 90° corner, 2 on a
/// straight side, 3 at a 270° corner), so it is max(1, round(angle / 90°)) with the angle
/// summed over the vertex's quad corners; only the listed vertices are measured.
std::vector<Dot> classify_singular(const QuadMesh& mesh, const MeshQuality& quality,
                                   const Layout& lay) {
  std::vector<Dot> dots;
  std::unordered_map<std::int64_t, double> angle;  // boundary singular vertex → angle
  for (const auto& s : quality.singular_vertices)
    if (s.on_boundary && s.vertex >= 0 && s.vertex < mesh.n_vertices()) angle[s.vertex] = 0.0;
  if (!angle.empty()) {
    std::vector<std::uint8_t> wanted(mesh.coords.size(), 0);
    for (const auto& [v, a] : angle) wanted[v] = 1;
    for (const auto& q : mesh.quads)
      for (int k = 0; k < 4; ++k) {
        if (!wanted[q[k]]) continue;
        const Point v = mesh.coords[q[k]];
        const Point e1 = mesh.coords[q[(k + 1) % 4]] - v, e2 = mesh.coords[q[(k + 3) % 4]] - v;
        // Unsigned, so that a clockwise mesh measures the same.
        angle[q[k]] += std::atan2(std::fabs(cross(e1, e2)), dot(e1, e2));
      }
  }
  for (const auto& s : quality.singular_vertices) {
    if (s.vertex < 0 || s.vertex >= mesh.n_vertices()) continue;
    int regular = 4;
    if (s.on_boundary)
      regular =
          std::max(1, static_cast<int>(std::lround(angle[s.vertex] / (std::numbers::pi / 2))));
    const DotKind kind = s.valence < regular   ? DotKind::fewer
                         : s.valence > regular ? DotKind::more
                                               : DotKind::other;
    dots.push_back({lay.to_device(mesh.coords[s.vertex]), kind, s.on_boundary, 1.0, s.vertex});
  }
  return dots;
}

Rgb dot_colour(DotKind kind) {
  switch (kind) {
    case DotKind::fewer:
      return kFewerQuadsColour;
    case DotKind::more:
      return kMoreQuadsColour;
    case DotKind::other:
      break;
  }
  return Rgb{90, 90, 90};
}

/// Filled dots for interior singularities, rings for boundary ones, each on a thin white
/// halo so that a blue dot stays visible on a blue-green quad. Batched per colour and
/// style, because 10^5 singular vertices are not rare in a large unstructured mesh.
void draw_dots(cairo_t* cr, const std::vector<Dot>& dots, double full_radius) {
  std::vector<Point> at;
  for (const double scale : {0.25, 0.5, 0.75, 1.0})
  for (DotKind kind : {DotKind::fewer, DotKind::more, DotKind::other})
    for (bool boundary : {false, true}) {
      const double radius = scale * full_radius;
      const double ring_r = 0.8 * radius, ring_w = 0.45 * radius, halo = 0.25 * radius;
      at.clear();
      for (const auto& d : dots)
        if (d.kind == kind && d.boundary == boundary && d.scale == scale) at.push_back(d.at);
      for (std::size_t b = 0; b < at.size(); b += kStrokeEvery / 8) {
        const std::size_t e = std::min(at.size(), b + kStrokeEvery / 8);
        for (int pass = 0; pass < 2; ++pass) {  // halo, then the dot
          cairo_new_path(cr);
          for (std::size_t i = b; i < e; ++i) {
            cairo_new_sub_path(cr);
            cairo_arc(cr, at[i].x, at[i].y, boundary ? ring_r : radius + (pass ? 0 : halo), 0,
                      2 * std::numbers::pi);
          }
          if (pass == 0)
            set_colour(cr, Rgb{255, 255, 255});
          else
            set_colour(cr, dot_colour(kind));
          if (boundary) {
            cairo_set_line_width(cr, ring_w + (pass ? 0 : 2 * halo));
            cairo_stroke(cr);
          } else {
            cairo_fill(cr);
          }
        }
      }
    }
}

/// The colour bar (ticks 0, 0.25, 0.5, 0.75, 1, titled "scaled Jacobian") and a key for
/// the inverted colour and the dots, in the legend band.
void draw_legend(cairo_t* cr, const Layout& lay, double dot_radius) {
  const double f = lay.font;
  const double bar_x = lay.legend_x() + f, bar_w = 1.2 * f;
  const double bar_top = lay.margin + 0.6 * f;
  const double bar_bot = lay.margin + lay.body_h - 7.0 * f;
  const double bar_h = bar_bot - bar_top;
  cairo_save(cr);
  // A gradient through the 256 levels rather than 256 rectangles: no seams, and a vector
  // gradient in SVG/PDF.
  cairo_pattern_t* grad = cairo_pattern_create_linear(0, bar_bot, 0, bar_top);
  for (int i = 0; i < 256; ++i) {
    const Rgb c = kViridis[i];
    cairo_pattern_add_color_stop_rgb(grad, i / 255.0, c.r / 255.0, c.g / 255.0, c.b / 255.0);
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
  const struct {
    double value;
    const char* label;
  } ticks[] = {{0.0, "0"}, {0.25, "0.25"}, {0.5, "0.5"}, {0.75, "0.75"}, {1.0, "1"}};
  for (const auto& [v, label] : ticks) {
    const double y = bar_bot - v * bar_h;
    cairo_move_to(cr, bar_x + bar_w, y);
    cairo_line_to(cr, bar_x + bar_w + 0.4 * f, y);
    cairo_stroke(cr);
    cairo_text_extents_t ext;
    cairo_text_extents(cr, label, &ext);
    label_w = std::max(label_w, ext.x_advance);
    cairo_move_to(cr, bar_x + bar_w + 0.6 * f, y + 0.3 * f);
    cairo_show_text(cr, label);
  }
  {
    const char* title = "scaled Jacobian";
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

  // The key: inverted swatch, then the dots.
  cairo_set_font_size(cr, 0.7 * f);
  const double key_x = bar_x, text_x = bar_x + 1.4 * f;
  double y = bar_bot + 1.5 * f;
  cairo_rectangle(cr, key_x, y - 0.75 * f, 0.9 * f, 0.9 * f);
  set_colour(cr, kInvertedColour);
  cairo_fill(cr);
  set_colour(cr, Rgb{0, 0, 0});
  cairo_move_to(cr, text_x, y);
  cairo_show_text(cr, "\u2264 0 inverted");
  const struct {
    DotKind kind;
    bool boundary;
    const char* text;
  } items[] = {{DotKind::fewer, false, "valence < 4"},
               {DotKind::more, false, "valence > 4"},
               {DotKind::other, true, "on boundary"}};
  for (const auto& item : items) {
    y += 1.4 * f;
    const std::vector<Dot> one{{Point{key_x + 0.45 * f, y - 0.3 * f}, item.kind, item.boundary}};
    draw_dots(cr, one, dot_radius);
    set_colour(cr, Rgb{0, 0, 0});
    cairo_move_to(cr, text_x, y);
    cairo_show_text(cr, item.text);
  }
  cairo_restore(cr);
}

}  // namespace

void draw_mesh(const QuadMesh& mesh, const MeshQuality& quality, const std::filesystem::path& path,
               const PictureOptions& options) {
  format_for(path);  // a bad extension fails before any work
  if (quality.quad_sj.size() != mesh.quads.size())
    throw InternalError(
        fmt::format("{}: the quality figures ({} quads) do not match the mesh ({} quads)",
                    path.string(), quality.quad_sj.size(), mesh.quads.size()));
  const std::int64_t nv = mesh.n_vertices();
  for (std::size_t q = 0; q < mesh.quads.size(); ++q)
    for (auto v : mesh.quads[q])
      if (v < 0 || v >= nv)
        throw InputError(
            fmt::format("cannot draw {}: quad {} uses vertex {}, the mesh has {} vertices",
                        path.string(), q, v, nv));
  Box bounds;
  if (options.zoom) {
    bounds = *options.zoom;
    if (!(bounds.xmin < bounds.xmax && bounds.ymin < bounds.ymax))
      throw InputError(fmt::format("{}: the zoom window [{}, {}] x [{}, {}] is empty",
                                   path.string(), bounds.xmin, bounds.xmax, bounds.ymin,
                                   bounds.ymax));
  } else {
    for (const auto& p : mesh.coords) bounds.add(p);
  }
  const Layout lay = make_layout(bounds, options, /*with_legend=*/true, path);
  // What lies outside the drawing (by a margin, for line widths and markers) is left out:
  // with a zoom window far coordinates would also overflow Cairo's fixed-point range.
  const auto outside = [&](double xmin, double xmax, double ymin, double ymax) {
    const double pad = 2 * lay.font;
    return xmax < -pad || ymax < -pad || xmin > lay.draw_w + pad || ymin > lay.draw_h + pad;
  };

  render_to_file(path, lay, [&](cairo_t* cr, Format format) {
    const double m = lay.margin;
    // Everything of the mesh stays inside the drawing area (a zoom window cuts through it).
    cairo_save(cr);
    cairo_rectangle(cr, m, m, lay.draw_w, lay.draw_h);
    cairo_clip(cr);
    auto device = [&](std::int64_t v) {
      const Point p = mesh.coords[v];
      return Point{(p.x - lay.x0) * lay.scale, (lay.y1 - p.y) * lay.scale};
    };
    auto device_quad = [&](const std::array<std::int64_t, 4>& q) {
      DeviceQuad d;
      for (int k = 0; k < 4; ++k) d.p[k] = device(q[k]);
      d.xmin = std::min(std::min(d.p[0].x, d.p[1].x), std::min(d.p[2].x, d.p[3].x));
      d.xmax = std::max(std::max(d.p[0].x, d.p[1].x), std::max(d.p[2].x, d.p[3].x));
      d.ymin = std::min(std::min(d.p[0].y, d.p[1].y), std::min(d.p[2].y, d.p[3].y));
      d.ymax = std::max(std::max(d.p[0].y, d.p[1].y), std::max(d.p[2].y, d.p[3].y));
      return d;
    };

    // 1. Split the quads by size; rasterise the small ones.
    const double raster_below = format == Format::png ? kFullEdges : kVectorRasterBelow;
    KeyRaster raster(lay.draw_w, lay.draw_h);
    std::array<std::vector<std::int64_t>, kSjKeys> crisp, smooth;  // per colour key
    std::array<std::vector<std::int64_t>, kEdgeLevels> edged;      // per edge opacity
    std::int64_t n_drawn = 0, n_edged = 0;
    // Per vertex the smallest drawn quad around it (device px), for its marker's size.
    std::vector<float> vertex_px(static_cast<std::size_t>(nv), std::numeric_limits<float>::max());
    for (std::size_t q = 0; q < mesh.quads.size(); ++q) {
      const DeviceQuad d = device_quad(mesh.quads[q]);
      if (outside(d.xmin, d.xmax, d.ymin, d.ymax)) continue;
      const auto key = static_cast<std::uint16_t>(sj_key(quality.quad_sj[q]));
      const double size = d.size();
      ++n_drawn;
      n_edged += size > kEdgesFrom;
      for (const auto v : mesh.quads[q]) {
        auto& px = vertex_px[static_cast<std::size_t>(v)];
        px = std::min(px, static_cast<float>(size));
      }
      const auto id = static_cast<std::int64_t>(q);
      if (size <= raster_below)
        raster.add(d, key);
      else if (size <= kFullEdges)
        crisp[key].push_back(id);
      else
        smooth[key].push_back(id);
      if (size > kEdgesFrom) {
        const int level =
            static_cast<int>((size - kEdgesFrom) / (kFullEdges - kEdgesFrom) * kEdgeLevels);
        edged[std::min(level, kEdgeLevels - 1)].push_back(id);
      }
    }

    // 2. The raster, as one image.
    if (raster.used) {
      cairo_surface_t* img =
          cairo_image_surface_create(CAIRO_FORMAT_ARGB32, lay.draw_w, lay.draw_h);
      if (cairo_surface_status(img) != CAIRO_STATUS_SUCCESS) {
        const auto st = cairo_surface_status(img);
        cairo_surface_destroy(img);
        check_cairo(st, path, "allocate the raster of small quads");
      }
      std::array<std::uint32_t, kSjKeys> argb;  // Cairo ARGB32: native-endian, premultiplied
      for (int k = 0; k < kSjKeys; ++k) {
        const Rgb c = key_colour(k);
        argb[k] = 0xFF000000u | (std::uint32_t{c.r} << 16) | (std::uint32_t{c.g} << 8) | c.b;
      }
      cairo_surface_flush(img);
      unsigned char* data = cairo_image_surface_get_data(img);
      const int stride = cairo_image_surface_get_stride(img);
      for (int iy = 0; iy < lay.draw_h; ++iy) {
        auto* row =
            reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(iy) * stride);
        const std::uint16_t* keys = raster.keys.data() + static_cast<std::size_t>(iy) * lay.draw_w;
        for (int ix = 0; ix < lay.draw_w; ++ix) row[ix] = keys[ix] == kNoQuad ? 0u : argb[keys[ix]];
      }
      cairo_surface_mark_dirty(img);
      cairo_save(cr);
      cairo_set_source_surface(cr, img, m, m);
      // Nearest: a pixel stands for the worst quad in it; blurring would hide it again.
      cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
      cairo_paint(cr);
      cairo_restore(cr);
      cairo_surface_destroy(img);  // the vector surfaces keep their own reference
    }
    raster.keys = {};

    // 3. The larger quads, one path per colour.
    auto quad_path = [&](std::int64_t q) {
      const DeviceQuad d = device_quad(mesh.quads[q]);
      cairo_move_to(cr, m + d.p[0].x, m + d.p[0].y);
      for (int k = 1; k < 4; ++k) cairo_line_to(cr, m + d.p[k].x, m + d.p[k].y);
      cairo_close_path(cr);
    };
    auto fill_bins = [&](const std::array<std::vector<std::int64_t>, kSjKeys>& bins) {
      for (int key = 0; key < kSjKeys; ++key) {
        if (bins[key].empty()) continue;
        set_colour(cr, key_colour(key));
        cairo_new_path(cr);
        for (const auto q : bins[key]) {
          quad_path(q);
          // Inverted quads may overlap each other with opposite orientations, which
          // would cancel out in a shared path: fill them one by one.
          if (key == kInvertedKey) cairo_fill(cr);
        }
        cairo_fill(cr);
      }
    };
    cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);
    cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
    fill_bins(crisp);
    cairo_set_antialias(cr, CAIRO_ANTIALIAS_DEFAULT);
    fill_bins(smooth);

    // 4. Edges of the quads big enough for them to be seen, stroked in batches.
    cairo_set_line_width(cr, 0.75);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_BEVEL);
    for (int level = 0; level < kEdgeLevels; ++level) {
      if (edged[level].empty()) continue;
      set_colour(cr, Rgb{64, 64, 64}, (level + 1.0) / kEdgeLevels);
      cairo_new_path(cr);
      std::int64_t in_path = 0;
      for (const auto q : edged[level]) {
        quad_path(q);
        if (++in_path * 4 >= kStrokeEvery) {
          cairo_stroke(cr);
          in_path = 0;
        }
      }
      cairo_stroke(cr);
    }

    // 5. The boundary, chained into polylines where consecutive edges share a vertex (as
    // the meshers list them, loop by loop) so that sub-pixel edges can be decimated.
    {
      const auto computed = mesh.boundary_edges.empty()
                                ? chained_boundary(mesh)
                                : std::vector<std::array<std::int64_t, 2>>{};
      const auto& edges = mesh.boundary_edges.empty() ? computed : mesh.boundary_edges;
      const std::vector<BoundaryType> type =
          options.boundary_types ? boundary_types(mesh, edges, options.open_tag)
                                 : std::vector<BoundaryType>(edges.size(), BoundaryType::mainland);
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
      cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
      // Land first, the open boundary (thicker) over it.
      for (const auto kind : {BoundaryType::mainland, BoundaryType::island, BoundaryType::open}) {
        set_colour(cr, boundary_colour(kind));
        cairo_set_line_width(cr, kind == BoundaryType::open ? 2.5 : 1.25);
        cairo_new_path(cr);
        PolylinePath line(cr, 0.2, kStrokeEvery);
        std::int64_t last = -1;
        for (std::size_t k = 0; k < edges.size(); ++k) {
          const auto& e = edges[k];
          if (type[k] != kind || e[0] < 0 || e[0] >= nv || e[1] < 0 || e[1] >= nv) continue;
          const Point a = device(e[0]), b = device(e[1]);
          if (outside(std::min(a.x, b.x), std::max(a.x, b.x), std::min(a.y, b.y),
                      std::max(a.y, b.y))) {
            last = -1;
            continue;
          }
          if (!line.open() || e[0] != last) line.start(lay.to_device(mesh.coords[e[0]]));
          line.to(lay.to_device(mesh.coords[e[1]]));
          last = e[1];
        }
        line.finish();
      }
    }

    // 5b. The boundaries between parts: white over a dark halo, visible on any colour.
    {
      const auto edges = part_boundary_edges(mesh);
      for (const auto pass : {0, 1}) {
        set_colour(cr, pass ? Rgb{255, 255, 255} : Rgb{40, 40, 40});
        cairo_set_line_width(cr, pass ? 1.0 : 2.5);
        cairo_new_path(cr);
        std::int64_t in_path = 0;
        for (const auto& e : edges) {
          const Point a = device(e[0]), b = device(e[1]);
          if (outside(std::min(a.x, b.x), std::max(a.x, b.x), std::min(a.y, b.y),
                      std::max(a.y, b.y)))
            continue;
          cairo_move_to(cr, m + a.x, m + a.y);
          cairo_line_to(cr, m + b.x, m + b.y);
          if (++in_path >= kStrokeEvery) cairo_stroke(cr), in_path = 0;
        }
        cairo_stroke(cr);
      }
    }

    // 6. Singular vertices, each marker at most about a third of the smallest quad at its
    // vertex (in quarter steps, down to a quarter of the full size), so that a coast of
    // small quads is not buried under them; then the legend and caption, unclipped.
    const double dot_radius = 0.25 * lay.font;
    std::vector<Dot> dots = classify_singular(mesh, quality, lay);
    for (std::size_t i = 0; i < dots.size(); ++i) {
      const double px = vertex_px[static_cast<std::size_t>(dots[i].vertex)];
      dots[i].scale = std::clamp(std::ceil(4 * px / (3 * dot_radius)) / 4, 0.25, 1.0);
    }
    std::erase_if(dots, [&](const Dot& d) {
      const double x = d.at.x - m, y = d.at.y - m;
      return outside(x, x, y, y);
    });
    draw_dots(cr, dots, dot_radius);
    cairo_restore(cr);  // the drawing area's clip
    draw_legend(cr, lay, dot_radius);
    std::string caption = options.caption;
    if (n_drawn > 0 && n_edged < n_drawn)
      caption += fmt::format("{}quad edges shown on {:.3g} % of the quads (those of 5 px or more)",
                             caption.empty() ? "" : "; ", 100.0 * n_edged / n_drawn);
    draw_caption(cr, lay, caption);
  });
}

}  // namespace paraquad
