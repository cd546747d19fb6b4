// paraquad — pictures of regions and meshes (Cairo): PNG, SVG or PDF by extension.
#pragma once

#include <filesystem>
#include <string>

#include "quadmesh/quad_mesh.hpp"
#include "quadmesh/quality.hpp"
#include "region/region.hpp"

namespace paraquad {

/// Layout (margins, legend and caption bands, exact sizes): render/canvas.hpp.
struct PictureOptions {
  int long_side_px = 1600;  ///< size of the drawing's long side (points for SVG/PDF), 16..16384
  std::string caption;      ///< a line under the drawing; empty for none
};

/// Draws the region: outer rings filled (light blue, even-odd over all rings, so holes are
/// cut out), every ring in black ~1 px, and the caption (e.g. "builtin:key — 2 rings, 4000
/// vertices"). Atomic write; throws InputError for an unknown extension or a bad size,
/// InternalError when Cairo fails (e.g. a missing directory).
void draw_region(const Region& region, const std::filesystem::path& path,
                 const PictureOptions& options = {});

/// Draws the mesh: quads coloured by quality.quad_sj (viridis over [0, 1], SJ ≤ 0 magenta;
/// render/colormap.hpp) with a colour bar, singular vertices marked (fewer quads than
/// regular blue, more red; boundary ones hollow), boundary edges in black (mesh.boundary_edges,
/// or the edges used by one quad when it is empty). Quads smaller than a pixel are
/// rasterised directly, each pixel showing the worst SJ among them, so 10^7 quads render in
/// about a second. Throws as draw_region, and InternalError when quality.quad_sj does not
/// have one value per quad.
void draw_mesh(const QuadMesh& mesh, const MeshQuality& quality, const std::filesystem::path& path,
               const PictureOptions& options = {});

}  // namespace paraquad
