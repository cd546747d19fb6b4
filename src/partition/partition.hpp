// paraquad — partitions of a tessellation into k parts, and their figures (SPEC §1.4, §2).
#pragma once

#include <cstdint>
#include <vector>

#include "core/context.hpp"
#include "region/sizing.hpp"
#include "tessellation/dual_graph.hpp"
#include "tessellation/tessellation.hpp"

namespace paraquad {

/// A k-way partition of a tessellation's cells: part[c] ∈ [0, k) for every cell c.
struct Partition {
  std::int32_t k = 0;
  std::vector<std::int32_t> part;
};

/// The partition figures of SPEC §2, computed from the tessellation's edges.
struct PartitionFigures {
  double R_W = 0.0;              ///< max_i A_i / min_i A_i (inf when a part is empty)
  double R_C = 0.0;              ///< L_S / (k · A_M)
  double L_S = 0.0;              ///< total separator length
  double delta_theta = 0.0;      ///< mean separator angle deviation (rad)
  double delta_theta_std = 0.0;  ///< its population standard deviation
  std::int64_t N_C = 0;          ///< number of separator edge pairs at shared vertices
  bool connected = false;        ///< every part one edge-connected piece
  std::vector<double> areas;     ///< A_i per part
  /// Graded sizing only: per part its estimated quads (Σ of its cells' ∫ h⁻² dA, what the
  /// partitioner balanced) and their max / min; empty and 0 when uniform (R_W says it).
  std::vector<double> estimated_quads;
  double R_W_estimated = 0.0;
};

/// Per cell of `t`, its estimated quad count ∫ h⁻² dA at `sizing` (at least its area at
/// h_max), the dual graph's node weights of a graded run. Parallel (ctx.threads),
/// deterministic.
std::vector<double> cell_estimated_quads(const Tessellation& t, const Sizing& sizing,
                                         const Context& ctx);

}  // namespace paraquad
