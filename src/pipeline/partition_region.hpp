// paraquad — a region cut into k parts by any of the methods of SPEC §1 (the partition
// half of the pipeline: Region → Tessellation → DualGraph → Partition).
#pragma once

#include <optional>
#include <string>

#include "core/context.hpp"
#include "cvt/cvt.hpp"
#include "partition/figures.hpp"
#include "partition/graph_partition.hpp"
#include "partition/partition.hpp"
#include "region/region.hpp"
#include "region/sizing.hpp"
#include "tessellation/dual_graph.hpp"

namespace paraquad {

struct PartitionOptions {
  std::string method = "cvt-gp";  ///< cvt-gp | cvt (see partition_methods())
  int k = 16;                     ///< parts
  CvtOptions cvt;                 ///< the tessellation (cells = n for cvt-gp, k for cvt)
  double imbalance = 0.045;       ///< ±imbalance around each part's target area (R_W ≤ 1.094)
  double angle_weight = 0.2;      ///< cvt-gp, exact: weight λ of the separator-angle term (0: off)
};

/// The methods partition_region accepts.
const std::vector<std::string>& partition_methods();

struct RegionPartition {
  Tessellation tessellation;
  DualGraph graph;
  Partition partition;
  PartitionFigures figures;
  std::optional<CvtResult> cvt;  ///< the CVT's figures (its tessellation moved out)
  PartitionReport report;        ///< what the graph partitioner did (cvt-gp, metis)
  double seconds_cvt = 0.0;
  double seconds_partition = 0.0;
  double cpu_seconds_cvt = 0.0;  ///< the process's CPU time over the same stages
  double cpu_seconds_partition = 0.0;
};

/// Partitions the validated region.
///  - cvt: the L_p-CVT with k sites; every cell (a connected piece of a clipped Voronoi
///    cell) is a part, so a region that cuts cells in pieces gets more than k parts.
///  - cvt-gp: the L_p-CVT with options.cvt.cells sites, its dual graph cut into k connected
///    parts by recursive bisection (partition/graph_partition.hpp), with the angle term
///    when options.angle_weight > 0.
///  - metis: a boundary-conforming Delaunay triangulation at sizing.h, its dual graph cut by
///    METIS k-way (contiguity requested, repaired by region growing where METIS fails).
///  - madd: medial-axis domain decomposition (partition/madd.hpp) at sizing.h.
/// Throws InputError for an unknown method or k outside [1, cells].
RegionPartition partition_region(const Region& region, const Sizing& sizing,
                                 const PartitionOptions& options, const Context& ctx);

}  // namespace paraquad
