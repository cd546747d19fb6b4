// paraquad — pictures of regions and meshes (Cairo): PNG, SVG or PDF by extension.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "partition/part_geometry.hpp"
#include "partition/partition.hpp"
#include "quadmesh/quad_mesh.hpp"
#include "quadmesh/quality.hpp"
#include "region/region.hpp"
#include "region/sizing.hpp"
#include "tessellation/tessellation.hpp"

namespace paraquad {

/// The picture's long side in pixels: 16384 keeps the whole picture (legend and margins
/// included) inside Cairo's 32767-pixel limit for image surfaces. The command line refuses
/// other values when it parses them, before any work.
inline constexpr int kMinPictureSide = 16, kMaxPictureSide = 16384;

/// Layout (margins, legend and caption bands, exact sizes): render/canvas.hpp.
struct PictureOptions {
  int long_side_px = 1600;  ///< size of the drawing's long side (points for SVG/PDF), 16..16384
  std::string caption;      ///< a line under the drawing; empty for none
  /// draw_mesh: the boundary drawn by the model grids' types (a coastal model grid is
  /// written): open edges (tag open_tag) red, mainland (a loop turning counter-clockwise)
  /// black, islands brown; the caption says so.
  bool boundary_types = false;
  std::int32_t open_tag = 0;
  /// draw_mesh: draw only this window (model coordinates) at the picture's full size;
  /// quads, edges and markers outside it are left out. Empty: the whole mesh.
  std::optional<Box> zoom = std::nullopt;
};

/// Throws InputError naming the file unless its extension is a picture format (.png, .svg,
/// .pdf, any case): the commands call it before any work, so that a bad --picture leaves
/// no other output behind either.
void check_picture_path(const std::filesystem::path& path);

/// Draws the region: outer rings filled (light blue, even-odd over all rings, so holes are
/// cut out), every ring in black ~1 px, and the caption (e.g. "builtin:key — 2 rings, 4000
/// vertices"). Atomic write; throws InputError for an unknown extension or a bad size,
/// InternalError when Cairo fails (e.g. a missing directory).
void draw_region(const Region& region, const std::filesystem::path& path,
                 const PictureOptions& options = {});

/// Draws the mesh: quads coloured by quality.quad_sj (viridis over [0, 1], SJ ≤ 0 magenta;
/// render/colormap.hpp) with a colour bar, singular vertices marked (fewer quads than
/// regular blue, more red; boundary ones hollow; their size follows the quads' median size
/// on the picture, so that they do not cover a coast of small quads), boundary edges in
/// black (mesh.boundary_edges, or the edges used by one quad when it is empty; by type with
/// options.boundary_types), the boundaries between parts (quad_part) white on a dark halo.
/// Quad edges are drawn on quads of at least 5 px; when some are smaller, the caption says
/// which share of the quads shows its edges (zoom in with options.zoom for the others). Quads smaller than a pixel are
/// rasterised directly, each pixel showing the worst SJ among them, so 10^7 quads render in
/// about a second. Throws as draw_region, and InternalError when quality.quad_sj does not
/// have one value per quad.
void draw_mesh(const QuadMesh& mesh, const MeshQuality& quality, const std::filesystem::path& path,
               const PictureOptions& options = {});

/// Draws a partition: every part filled with a colour of render/part_colours.hpp (parts
/// sharing a separator get different colours), the cell edges thin grey (fading out when
/// cells are only a few pixels wide), the region boundary black ~1 px, the separators black
/// ~2.5 px, the sites (when tessellation.sites is not empty and cells are large enough to
/// show them) as small dark dots, and the caption. `polygons` must be
/// part_polygons(tessellation, partition). Throws as draw_region, and InternalError for an
/// invalid partition or polygons of another partition.
void draw_partition(const Tessellation& tessellation, const Partition& partition,
                    const PartPolygons& polygons, const std::filesystem::path& path,
                    const PictureOptions& options = {});

/// Draws a size field: every pixel whose centre lies inside the region (even-odd over all
/// rings, as draw_region fills) coloured by field.at() there (render/colormap.hpp's
/// size_colour: viridis over log h from field.h_min() to field.h_max()), outside white;
/// the region's rings in black ~1 px over it; a colour bar labelled in metres; the
/// caption. The field is sampled on several threads (it must be thread-safe, as
/// SizeFunction promises); the picture does not depend on how many. Throws as draw_region.
void draw_size_field(const Region& region, const SizeFunction& field,
                     const std::filesystem::path& path, const PictureOptions& options = {});

}  // namespace paraquad
