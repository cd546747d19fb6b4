// paraquad — pictures of regions and meshes (Cairo): PNG, SVG or PDF by extension.
#pragma once

#include <filesystem>
#include <string>

#include "quadmesh/quad_mesh.hpp"
#include "quadmesh/quality.hpp"
#include "region/region.hpp"

namespace paraquad {

struct PictureOptions {
  int long_side_px = 1600;  ///< size of the drawing's long side (points for SVG/PDF)
  std::string caption;      ///< a line under the drawing; empty for none
};

/// Draws the region: outer rings filled, holes cut out, every ring in black, and the
/// caption (e.g. "builtin:key — 2 rings, 4000 vertices"). Atomic write; throws
/// InputError for an unknown extension, InternalError when Cairo fails.
void draw_region(const Region& region, const std::filesystem::path& path,
                 const PictureOptions& options = {});

/// Draws the mesh: quads coloured by quality.quad_sj with a colour bar, singular vertices
/// marked (valence < 4 and > 4 in two colours), boundary edges in black. Quads smaller than
/// a pixel are rasterised directly, so 10^7 quads render in seconds.
void draw_mesh(const QuadMesh& mesh, const MeshQuality& quality,
               const std::filesystem::path& path, const PictureOptions& options = {});

}  // namespace paraquad
