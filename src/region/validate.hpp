// paraquad — validation and normalisation of a region (exact predicates, O(n log n)).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/context.hpp"
#include "region/region.hpp"

namespace paraquad {

/// What validation changed, for the report and the user's notes.
struct ValidationSummary {
  std::int64_t repeated_points_removed = 0;
  std::int64_t rings_reversed = 0;
};

/// Repairs what can be repaired (consecutive repeated points are removed, with a note
/// through ctx.log), then checks, in this order: NaN/Inf coordinates; rings with fewer
/// than 3 distinct points; self-intersecting or self-touching rings and rings that cross
/// or touch each other (CGAL box intersection + exact segment predicates); zero-area
/// rings; nesting (a hole outside every outer ring or outside its own outer ring, an outer
/// ring nested in another outer ring). Then fills ring_parent and orients outer rings
/// counter-clockwise and holes clockwise. For a region whose roles come from nesting
/// (.poly) the roles are set by even-odd depth.
/// Throws InputError with one message naming the file, the ring and the vertex.
ValidationSummary validate_region(Region& region, const Context& ctx);

/// For every ring of `region`, the innermost other ring that contains it, or -1 (exact ray
/// tests over an R-tree of all segments). The rings must neither cross nor touch, as in a
/// validated region; their roles and orientations do not matter.
std::vector<std::int64_t> ring_parents(const Region& region);

/// "ring 3 (feature 12, polygon 0, hole 2)": how messages name ring r.
std::string ring_label(const Region& region, std::int64_t r);

/// "vertex 17 (x, y)": how messages name the point with region index i.
std::string vertex_label(const Region& region, std::int64_t i);

}  // namespace paraquad
