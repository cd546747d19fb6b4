// draw_partition: the parts filled in palette colours (neighbours differ), the cell edges in
// thin grey, the region boundary in black, the separators thicker in black on top, the sites
// as dots, and the caption.
#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "core/error.hpp"
#include "partition/figures.hpp"
#include "render/canvas.hpp"
#include "render/part_colours.hpp"
#include "render/render.hpp"

namespace paraquad {

namespace render_detail {

// Input: tessellation with edges, valid partition. Output: palette index per part (see
// part_colours.hpp).
std::vector<int> part_colour_indices(const Tessellation& t, const Partition& partition) {
  require_valid_partition(t, partition);
  const auto k = static_cast<std::size_t>(partition.k);
  std::vector<std::vector<std::int32_t>> adjacent(k);
  for (std::int64_t e = 0; e < t.n_edges(); ++e) {
    const auto [a, b] = t.edge_cells[e];
    if (a < 0 || b < 0) continue;
    const auto pa = partition.part[a], pb = partition.part[b];
    if (pa == pb || !(t.edge_length(e) > 0.0)) continue;
    adjacent[pa].push_back(pb);
    adjacent[pb].push_back(pa);
  }
  for (auto& list : adjacent) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  // Smallest-last order: repeatedly remove a part of least remaining degree.
  std::vector<std::int64_t> degree(k);
  std::set<std::pair<std::int64_t, std::int32_t>> queue;
  for (std::size_t p = 0; p < k; ++p) {
    degree[p] = static_cast<std::int64_t>(adjacent[p].size());
    queue.insert({degree[p], static_cast<std::int32_t>(p)});
  }
  std::vector<std::int32_t> order;
  std::vector<std::uint8_t> removed(k, 0);
  while (!queue.empty()) {
    const auto p = queue.begin()->second;
    queue.erase(queue.begin());
    removed[p] = 1;
    order.push_back(p);
    for (const auto q : adjacent[p])
      if (!removed[q]) {
        queue.erase({degree[q], q});
        queue.insert({--degree[q], q});
      }
  }
  constexpr int n_colours = static_cast<int>(kPartPalette.size());
  std::vector<int> colour(k, -1);
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    std::array<int, n_colours> used{};
    for (const auto q : adjacent[*it])
      if (colour[q] >= 0) ++used[colour[q]];
    const auto free = std::find(used.begin(), used.end(), 0);
    colour[*it] = static_cast<int>(
        (free != used.end() ? free : std::min_element(used.begin(), used.end())) - used.begin());
  }
  return colour;
}

}  // namespace render_detail

using namespace render_detail;

namespace {

constexpr std::int64_t kStrokeEvery = 1024;  ///< segments per cairo_stroke

}  // namespace

// Input: tessellation with edges, a valid partition, its polygons (part_polygons), output
// path (.png/.svg/.pdf) and picture options. Output: the picture (see render.hpp).
void draw_partition(const Tessellation& t, const Partition& partition, const PartPolygons& polygons,
                    const std::filesystem::path& path, const PictureOptions& options) {
  format_for(path);  // a bad extension fails before any work
  if (polygons.n_parts() != partition.k)
    throw InternalError(fmt::format("{}: polygons of {} parts for a partition into {}",
                                    path.string(), polygons.n_parts(), partition.k));
  const std::vector<int> colour = part_colour_indices(t, partition);  // validates
  Box bounds;
  for (const auto& p : t.vertices) bounds.add(p);
  const Layout lay = make_layout(bounds, options, /*with_legend=*/false, path);

  // How long an edge looks on screen decides whether cell edges and sites are worth
  // drawing: below a few pixels they would only grey the whole picture.
  double mean_edge_px = 0.0;
  if (t.n_edges() > 0) {
    double sum = 0.0;
    for (std::int64_t e = 0; e < t.n_edges(); ++e) sum += t.edge_length(e);
    mean_edge_px = sum / static_cast<double>(t.n_edges()) * lay.scale;
  }
  const double unit = std::max(1.0, lay.font / 20.0);  // 1 at the default 1600 px

  render_to_file(path, lay, [&](cairo_t* cr, Format) {
    // 1. Fills: one even-odd path per colour (parts of one colour never overlap, and the
    // holes of a polygon lie inside its outer ring).
    cairo_set_fill_rule(cr, CAIRO_FILL_RULE_EVEN_ODD);
    for (int c = 0; c < static_cast<int>(kPartPalette.size()); ++c) {
      cairo_new_path(cr);
      bool any = false;
      PolylinePath line(cr, 0.2);
      for (std::int64_t q = 0; q < polygons.n_polygons(); ++q) {
        if (colour[polygons.polygon_part[q]] != c) continue;
        any = true;
        for (auto r = polygons.polygon_ring_start[q]; r < polygons.polygon_ring_start[q + 1]; ++r) {
          const auto b = polygons.ring_start[r], e = polygons.ring_start[r + 1];
          line.start(lay.to_device(t.vertices[polygons.ring_vertex[b]]));
          for (auto i = b + 1; i < e; ++i)
            line.to(lay.to_device(t.vertices[polygons.ring_vertex[i]]));
          line.close();
        }
      }
      line.finish();
      if (!any) continue;
      set_colour(cr, kPartPalette[c]);
      cairo_fill(cr);
    }

    // 2. Edges, in batches of separate segments: cell edges, then boundary, then separators.
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    enum class Kind { cell, boundary, separator };
    auto kind_of = [&](std::int64_t e) {
      const auto [a, b] = t.edge_cells[e];
      if (a < 0 || b < 0) return Kind::boundary;
      return partition.part[a] == partition.part[b] ? Kind::cell : Kind::separator;
    };
    auto stroke_edges = [&](Kind kind) {
      cairo_new_path(cr);
      std::int64_t in_path = 0;
      for (std::int64_t e = 0; e < t.n_edges(); ++e) {
        if (kind_of(e) != kind) continue;
        const Point a = lay.to_device(t.vertices[t.edge_vertices[e][0]]);
        const Point b = lay.to_device(t.vertices[t.edge_vertices[e][1]]);
        cairo_move_to(cr, a.x, a.y);
        cairo_line_to(cr, b.x, b.y);
        if (++in_path >= kStrokeEvery) {
          cairo_stroke(cr);
          in_path = 0;
        }
      }
      cairo_stroke(cr);
    };
    constexpr double kEdgesFrom = 2.0, kFullEdges = 6.0;  // device px of the mean edge
    if (mean_edge_px > kEdgesFrom) {
      const double alpha = std::min(1.0, (mean_edge_px - kEdgesFrom) / (kFullEdges - kEdgesFrom));
      set_colour(cr, kCellEdgeColour, alpha);
      cairo_set_line_width(cr, 0.6 * unit);
      stroke_edges(Kind::cell);
    }
    set_colour(cr, Rgb{0, 0, 0});
    cairo_set_line_width(cr, 1.25 * unit);
    stroke_edges(Kind::boundary);
    cairo_set_line_width(cr, 2.5 * unit);
    stroke_edges(Kind::separator);

    // 3. Sites.
    if (!t.sites.empty() && mean_edge_px > 2.0 * kEdgesFrom) {
      set_colour(cr, kSiteColour);
      const double radius = std::min(0.15 * lay.font, 0.2 * mean_edge_px);
      cairo_new_path(cr);
      std::int64_t in_path = 0;
      for (const Point s : t.sites) {
        const Point d = lay.to_device(s);
        cairo_new_sub_path(cr);
        cairo_arc(cr, d.x, d.y, radius, 0, 2 * std::numbers::pi);
        if (++in_path >= kStrokeEvery / 8) {
          cairo_fill(cr);
          in_path = 0;
        }
      }
      cairo_fill(cr);
    }
    draw_caption(cr, lay, options.caption);
  });
}

}  // namespace paraquad
