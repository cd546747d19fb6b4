#include "pipeline/partition_region.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/error.hpp"
#include "core/resources.hpp"
#include "partition/exact_partition.hpp"
#include "partition/madd.hpp"
#include "partition/part_geometry.hpp"
#include "partition/triangle_tessellation.hpp"

namespace paraquad {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

/// No part may touch itself at a vertex (a subregion ring could not be meshed): such
/// pinches are undone by moving a few cells (repair_pinched_parts); the report's figures
/// are measured again when a cell moved.
void repair_pinches(RegionPartition& out, double imbalance, const Context& ctx) {
  const auto moved = repair_pinched_parts(out.tessellation, out.graph, out.partition);
  if (moved == 0) return;
  out.report.pinch_moves += moved;
  measure_partition(out.graph, out.partition, imbalance, out.report);
  const std::string note =
      std::to_string(moved) + " cells moved so that no part touches itself at a vertex";
  out.report.notes.push_back(note);
  ctx.log(note);
}

/// A graded sizing: the dual graph's node weights become the cells' estimated quads, so
/// that every partitioner balances work, not area (uniform: untouched, the same bytes).
void weigh_by_work(RegionPartition& out, const Sizing& sizing, const Context& ctx) {
  if (sizing.uniform()) return;
  out.graph.node_weight = cell_estimated_quads(out.tessellation, sizing, ctx);
}

/// The figures, with the estimated quads per part when graded.
void measure_figures(RegionPartition& out, const Sizing& sizing) {
  out.figures = partition_figures(out.tessellation, out.partition);
  if (sizing.uniform()) return;
  auto& q = out.figures.estimated_quads;
  q.assign(static_cast<std::size_t>(out.partition.k), 0.0);
  for (std::int64_t c = 0; c < out.graph.n_nodes(); ++c)
    q[out.partition.part[c]] += out.graph.node_weight[c];
  const auto [lo, hi] = std::minmax_element(q.begin(), q.end());
  out.figures.R_W_estimated = q.empty() || !(*lo > 0) ? INFINITY : *hi / *lo;
}

}  // namespace

const std::vector<std::string>& partition_methods() {
  static const std::vector<std::string> methods = {"cvt-gp", "cvt", "metis", "madd", "exact"};
  return methods;
}

RegionPartition partition_region(const Region& region, const Sizing& sizing,
                                 const PartitionOptions& options, const Context& ctx) {
  const auto& methods = partition_methods();
  if (std::find(methods.begin(), methods.end(), options.method) == methods.end())
    throw InputError("unknown partition method '" + options.method + "'");
  if (options.k < 1) throw InputError("-k must be at least 1");
  RegionPartition out;
  auto start = std::chrono::steady_clock::now();
  double cpu_start = process_cpu_seconds();
  if (options.method == "madd") {
    MaddResult madd = partition_madd(region, options.k, sizing, options.imbalance, ctx);
    out.tessellation = std::move(madd.tessellation);
    out.partition = std::move(madd.partition);
    out.report = std::move(madd.report);
    out.graph = build_dual_graph(out.tessellation);
    weigh_by_work(out, sizing, ctx);
    repair_pinches(out, options.imbalance, ctx);
    measure_figures(out, sizing);
    out.seconds_partition = seconds_since(start);
    out.cpu_seconds_partition = process_cpu_seconds() - cpu_start;
    return out;
  }
  if (options.method == "metis") {
    out.tessellation = triangle_tessellation(region, sizing);
    out.seconds_cvt = 0.0;
    if (options.k > out.tessellation.n_cells())
      throw InputError("-k " + std::to_string(options.k) + " exceeds the number of triangles (" +
                       std::to_string(out.tessellation.n_cells()) + ")");
    out.graph = build_dual_graph(out.tessellation);
    weigh_by_work(out, sizing, ctx);
    out.partition =
        partition_metis_kway(out.graph, options.k, options.imbalance, &out.report, ctx.seed);
    for (const auto& note : out.report.notes) ctx.log("metis: " + note);
    repair_pinches(out, options.imbalance, ctx);
    measure_figures(out, sizing);
    out.seconds_partition = seconds_since(start);
    out.cpu_seconds_partition = process_cpu_seconds() - cpu_start;
    return out;
  }
  CvtOptions cvt = options.cvt;
  if (options.method == "cvt") cvt.cells = options.k;
  if (options.method == "exact" && cvt.cells > kExactMaxNodes)
    throw InputError("--method exact solves graphs of at most " + std::to_string(kExactMaxNodes) +
                     " cells: use --cells " + std::to_string(kExactMaxNodes) + " or fewer");
  if ((options.method == "cvt-gp" || options.method == "exact") && options.k > cvt.cells)
    throw InputError("-k " + std::to_string(options.k) + " exceeds the number of CVT cells (" +
                     std::to_string(cvt.cells) + "): raise --cells");
  CvtResult result = compute_cvt(region, cvt, ctx);
  out.tessellation = std::move(result.tessellation);
  result.tessellation = Tessellation{};
  out.cvt = std::move(result);
  out.seconds_cvt = seconds_since(start);
  out.cpu_seconds_cvt = process_cpu_seconds() - cpu_start;

  start = std::chrono::steady_clock::now();
  cpu_start = process_cpu_seconds();
  out.graph = build_dual_graph(out.tessellation);
  weigh_by_work(out, sizing, ctx);
  if (options.method == "cvt") {
    out.partition.k = static_cast<std::int32_t>(out.tessellation.n_cells());
    out.partition.part.resize(out.tessellation.n_cells());
    for (std::int64_t c = 0; c < out.tessellation.n_cells(); ++c)
      out.partition.part[c] = static_cast<std::int32_t>(c);
    if (out.partition.k != options.k)
      ctx.log("cvt: the region cuts some of the " + std::to_string(options.k) +
              " Voronoi cells into pieces: " + std::to_string(out.partition.k) + " parts");
    measure_partition(out.graph, out.partition, options.imbalance, out.report);
  } else if (options.method == "exact") {
    // The angle term in the same scale-free units as cvt-gp's (λ × mean shared length);
    // the paper's model weighs it as much as the length: --angle-weight 1.
    double mean_arc = 0.0;
    for (const double w : out.graph.arc_weight) mean_arc += w;
    mean_arc /= std::max<std::int64_t>(1, out.graph.n_arcs());
    const double lambda = options.angle_weight;
    out.partition = partition_exact(out.graph, out.tessellation, options.k, options.imbalance,
                                    lambda * mean_arc, &out.report);
    for (const auto& note : out.report.notes) ctx.log(note);
  } else {
    out.partition = options.angle_weight > 0
                        ? partition_recursive_bisection_angle(
                              out.graph, out.tessellation, options.k, options.imbalance,
                              options.angle_weight, ctx, &out.report)
                        : partition_recursive_bisection(out.graph, options.k, options.imbalance,
                                                        ctx, &out.report);
  }
  repair_pinches(out, options.imbalance, ctx);
  measure_figures(out, sizing);
  out.seconds_partition = seconds_since(start);
  out.cpu_seconds_partition = process_cpu_seconds() - cpu_start;
  return out;
}

}  // namespace paraquad
