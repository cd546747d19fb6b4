// paraquad — size fields (issue 20): the graded target edge length h(x) built from rules
// (distance from the boundary, feature size, a raster, a depth rule), their minimum
// clipped to [h_min, h_max] and limited to a gradation |∇h| <= grade. The result is a
// SizeFunction (region/sizing.hpp) every stage reads through Sizing.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/context.hpp"
#include "region/region.hpp"
#include "region/sizing.hpp"

namespace paraquad {

/// A rule sampled at points: writes h(p_i) into out[i] for every i (metres, > 0), or
/// +infinity where the rule sets no bound there (nodata, outside a raster). Called with
/// batches of the background grid's nodes; must be safe to call from several threads.
using SizeSampler = std::function<void(std::span<const Point> points, std::span<double> out)>;

/// A named sampled rule ("size-field raster.tif", "depth dem.tif / 20 per M2 wavelength").
struct SampledRule {
  std::string name;
  SizeSampler sample;
};

/// What the user asked for. Graded when h_min > 0 and h_max > h_min.
struct SizeRules {
  double h_min = 0.0;  ///< --size-min: the smallest size, at the boundary with `distance`
  double h_max = 0.0;  ///< --size-max: the largest size
  double grade = 0.2;  ///< --grade: the bound on |∇h| after limiting
  /// Distance grading: h = h_min + grade · d(p, boundary).
  bool distance = true;
  /// Feature size: at least this many quads across every channel, inlet and gap between
  /// islands (h <= local width / N, the width from the medial axis); 0: off.
  int cells_across = 3;
  std::vector<SampledRule> sampled;  ///< rasters, depth rules (io/size_raster.hpp)
};

/// Figures of the built field, for the report's `sizing` block.
struct SizeFieldStats {
  double h_min = 0.0, h_max = 0.0;        ///< the field's own smallest and largest values
  double estimated_quads = 0.0;           ///< ∫ h⁻² dA over the region
  double seconds = 0.0;                   ///< time to build it
  std::int64_t grid_nx = 0, grid_ny = 0;  ///< background grid
  double grid_cell = 0.0;
  /// Per rule (distance, feature size, each sampled rule): its name and where it is the
  /// smallest (fraction of the grid's nodes inside the region).
  std::vector<std::pair<std::string, double>> rule_share;
};

/// A size field on a background grid over the region's bounding box: the rules sampled at
/// the grid's nodes, their minimum clipped to [h_min, h_max], then gradation-limited
/// (h(x) <= h(y) + grade·|x - y| for neighbouring nodes, by a Dijkstra-type sweep), and
/// interpolated bilinearly between nodes. The distance rule is evaluated exactly at every
/// query (an R-tree of the boundary's segments), so the field is h_min on the boundary
/// itself, not only at grid nodes. (The distance rule, already graded, is kept out of the
/// grid: limiting commutes with taking the minimum with it, so at() is the same function
/// without its interpolation error.)
///
/// The limit is exact on the grid's 16-neighbour graph (whose paths are within 2.7 % of
/// straight lines), and the distance rule is exactly grade-Lipschitz; the bilinear
/// interpolation adds the rest: |Δh| / (grade |Δx|) measured up to 1.05 at pairs a cell or
/// more apart and up to sqrt(2) within a cell (tests/sizing).
///
/// unclipped() is capped at cap() = min(4 h_max, h_max + grade · the grid's diagonal): finite
/// where no rule sets a bound, still Lipschitz, and exact below the cap (the mesher reads it
/// up to 2 h_max).
class GridSizeField final : public SizeFunction {
 public:
  double at(Point p) const override;
  double unclipped(Point p) const override;
  double h_min() const override { return h_min_; }
  double h_max() const override { return h_max_; }
  double grade() const override { return grade_; }
  double cap() const { return cap_; }

  /// The background grid (for pictures and tests): node (i, j) at origin + (i, j) · cell.
  Point origin() const { return origin_; }
  double cell() const { return cell_; }
  std::int64_t nx() const { return nx_; }
  std::int64_t ny() const { return ny_; }
  /// The field at node (i, j), unclipped at h_max: the limited grid value (the rules other
  /// than distance) and the distance rule at the node, the smaller.
  double node(std::int64_t i, std::int64_t j) const;
  /// The limited grid value alone at node (i, j) (without the distance rule).
  double grid_value(std::int64_t i, std::int64_t j) const { return grid_[j * nx_ + i]; }

  struct Impl;  ///< the distance rule's index (size_field.cpp)

  GridSizeField();
  ~GridSizeField() override;

 private:
  friend std::shared_ptr<const GridSizeField> build_size_field(const Region&, const SizeRules&,
                                                               const Context&, SizeFieldStats*);
  /// max(h_min, min(grid, distance rule)) at p, the exact distance skipped when a lower
  /// bound of it from the nodes is at least min(grid, `above`).
  double value(Point p, double above) const;
  double h_min_ = 0, h_max_ = 0, grade_ = 0.2, cap_ = 0;
  Point origin_{};
  double cell_ = 1;
  std::int64_t nx_ = 0, ny_ = 0;
  std::vector<float> grid_;  ///< gradation-limited, unclipped at h_max, without distance
  std::unique_ptr<Impl> impl_;
};

/// Builds the field of `rules` over the validated `region` (the user's input region, not a
/// prepared one). The grid's cell: max(h_min / 2, sqrt(box area / 2^22)), enlarged until
/// the grid (the box and a margin of one cell) has at most 2^22 nodes (4.2 million). The
/// feature-size rule's medial axis: the segment Voronoi diagram's edges inside the region
/// where the two nearest boundary points are seen at more than 100° (so that the bisectors
/// of convex corners are not taken for channels, but those of corners sharper than 80°,
/// which narrow to nothing, are).
/// Throws InputError for rules that make no sense (h_min <= 0, h_max <= h_min, grade <= 0,
/// cells_across < 0), naming the option. `stats` (optional) gets the report's figures
/// (rule_share: where each rule is the smallest and below h_max). Deterministic (the same
/// bytes for any ctx.threads); uses ctx.threads.
std::shared_ptr<const GridSizeField> build_size_field(const Region& region, const SizeRules& rules,
                                                      const Context& ctx,
                                                      SizeFieldStats* stats = nullptr);

/// ∫ h⁻² dA over `region` for `sizing` (uniform: area / h², exactly): the estimated quad
/// count. Graded: a midpoint rule on rows of cells of side max(h_min / 2, sqrt(box area /
/// 2^22)), each row cut exactly at the region's boundary crossings; on `threads` threads,
/// the same sum for any number of them.
double estimated_quads(const Region& region, const Sizing& sizing, int threads = 1);

}  // namespace paraquad
