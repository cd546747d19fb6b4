// paraquad — the built-in CAD-like test shapes (SPEC §3: builtin:key, builtin:pipe).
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
Region make_builtin(std::string_view input);

}  // namespace paraquad
