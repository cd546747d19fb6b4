// paraquad — the fill colours of draw_partition: a fixed palette and a colouring of the
// parts in which two parts sharing a separator never get the same colour (when the palette
// suffices, which it does for any planar adjacency). A header so that tests can check
// pixels against the very colours the renderer uses.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "tessellation/tessellation.hpp"
#include "partition/partition.hpp"
#include "render/colormap.hpp"

namespace paraquad::render_detail {

/// ColorBrewer Set3 (12 classes): light, mutually distinct colours on which the black
/// separators, the grey cell edges and dark site dots stay readable.
inline constexpr std::array<Rgb, 12> kPartPalette = {{{141, 211, 199},
                                                      {255, 255, 179},
                                                      {190, 186, 218},
                                                      {251, 128, 114},
                                                      {128, 177, 211},
                                                      {253, 180, 98},
                                                      {179, 222, 105},
                                                      {252, 205, 229},
                                                      {217, 217, 217},
                                                      {188, 128, 189},
                                                      {204, 235, 197},
                                                      {255, 237, 111}}};

inline constexpr Rgb kCellEdgeColour{140, 140, 140};  ///< thin grey cell edges
inline constexpr Rgb kSiteColour{40, 40, 40};         ///< CVT sites

/// Input: a tessellation with built edges and a valid partition. Output: per part, an index
/// into kPartPalette. Parts are adjacent when a separator edge of positive length joins
/// them; they are coloured greedily (lowest free colour) in reverse smallest-last order,
/// which needs at most 6 colours on a planar adjacency graph. Should a part's neighbours
/// use all 12 (a non-planar adjacency, possible with disconnected parts), it takes the
/// colour least used among them. Deterministic (ties go to the lowest part id).
std::vector<int> part_colour_indices(const Tessellation& tessellation, const Partition& partition);

}  // namespace paraquad::render_detail
