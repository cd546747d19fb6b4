// paraquad — the built-in CAD-like test shapes (SPEC §3: builtin:key, builtin:pipe).
//
// Each shape is defined once as closed curves of straight segments and circular arcs
// (model units, no CRS):
//   key  — round bow (R 1000 at the origin) with a hole (R 320 at (-350, 0)), a collar, a
//          4050-long blade to x = 5300 with V / rectangular / half-disc notches below,
//          rectangular wards on top and a 45°-chamfered tip; 2 rings.
//   pipe — 4000 x 4000 plate with R 400 rounded corners, two tabs (top, bottom; y to
//          ±2250) and two keyways (left, right); holes: bore R 700, 4 bolt holes R 180 at
//          (±1300, ±1300), 4 slots (500 straight, 240 wide) at (0, ±1350) and (±1350, 0);
//          10 rings.
#pragma once

#include <cstdint>
#include <string_view>

#include "region/region.hpp"

namespace paraquad {

/// True when `input` names a built-in shape ("builtin:..." prefix).
bool is_builtin(std::string_view input);

/// Builds a built-in shape from "builtin:key", "builtin:pipe", optionally with the number
/// of boundary segments: "builtin:key:20000" (default 4000). The boundary is sampled
/// uniformly (every segment within a few per cent of perimeter / segments), corners kept
/// as vertices; outer ring counter-clockwise, holes clockwise; crs "" (model units).
/// Throws InputError for an unknown name or a segment count below 100 or above 10^8.
///
/// Sampling: the N segments are apportioned to the rings by perimeter and each ring's
/// count to its primitives by length, both with Webster's divisor method (at least 8 per
/// ring, 1 per segment primitive, 1 per quarter turn of an arc). So every primitive gets
/// round(length / d) equal pieces for one spacing d per ring, and a ring's longest and
/// shortest segments differ by at most a factor (2m + 1) / (2m - 1), m being the fewest
/// pieces any of its primitives gets (at N = 4000: m >= 12, ratio <= 1.09).
Region make_builtin(std::string_view input);

/// Exact area of the continuous built-in shape named by `input` (same syntax as
/// make_builtin; N is validated but irrelevant): polygon part of every ring plus the
/// circular segments of its arcs, outer ring minus holes. The area of make_builtin(input)
/// converges to it as O(1/N^2). Throws InputError like make_builtin.
double builtin_exact_area(std::string_view input);

}  // namespace paraquad
