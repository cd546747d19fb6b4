// paraquad — the L_p centroidal Voronoi tessellation of a region (SPEC §1.2).
//
// Sites start on a regular grid inside the region; a few Lloyd steps (p = 2) warm them up;
// then L-BFGS (liblbfgs) minimises F(X) = Σ_i ∫_{Ω_i ∩ Ω} ‖y − x_i‖_p^p dy, the Voronoi cells
// Ω_i clipped exactly to the region Ω, with the exact gradient (cvt/clipped_voronoi.hpp).
// Coordinates are normalised internally (centred, cell size 1), since F scales like
// length^(p+2). The result is a Tessellation with one cell per connected piece of each
// clipped Voronoi cell.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/context.hpp"
#include "tessellation/tessellation.hpp"
#include "region/region.hpp"

namespace paraquad {

struct CvtOptions {
  std::int64_t cells = 4000;  ///< number of sites n
  int p = 8;                  ///< the energy's exponent (even, 2..32)
  int iterations = 100;       ///< L-BFGS iterations at most (--cvt-iterations)
  int lloyd_iterations = 5;   ///< Lloyd (p = 2) steps before L-BFGS
  double jitter = 0.0;        ///< random offset of the initial grid, in grid spacings (±jitter/2)
  double gradient_drop = 1e-6;  ///< stop when ‖∇F‖ ≤ gradient_drop · ‖∇F‖ at the start of L-BFGS
  /// Voronoi edges shorter than this many cell sizes are collapsed to a point in the output
  /// tessellation: near-square cells meet four at a corner, which a Voronoi diagram
  /// represents as two vertices joined by a tiny edge of arbitrary direction.
  double collapse_tolerance = 0.1;
};

struct CvtResult {
  Tessellation tessellation;
  std::vector<Point> sites;     ///< final sites (== tessellation.sites)
  double energy_initial = 0.0;  ///< F at the initial sites (region units^(p+2))
  double energy_final = 0.0;    ///< F at the final sites
  int iterations = 0;           ///< L-BFGS iterations done
  int evaluations = 0;          ///< energy evaluations (Lloyd steps included)
  std::vector<double>
      energy_history;  ///< F after the Lloyd steps, then after each L-BFGS iteration
  double gradient_norm_initial = 0.0;  ///< ‖∇F‖ at the start of L-BFGS (normalised units)
  double gradient_norm_final = 0.0;
  std::string stop_reason;       ///< why L-BFGS stopped (converged, iteration limit, ...)
  std::int64_t empty_cells = 0;  ///< sites whose cell misses the region
  double squareness = 0.0;       ///< cvt_squareness of the tessellation
  double seconds = 0.0;
};

/// n sites on a regular grid of spacing √(A/n) over the region (jittered by ±jitter/2
/// spacings from `seed`), keeping the points inside; the grid is refined until at least n
/// points are inside, and n of them are kept, evenly spread in grid order. Deterministic.
/// Throws InputError when even a fine grid finds fewer than n points inside.
std::vector<Point> initial_sites(const Region& region, std::int64_t n, double jitter,
                                 std::uint64_t seed);

/// The CVT from given initial sites (any number ≥ 1). Deterministic for any ctx.threads.
CvtResult optimize_cvt(const Region& region, std::vector<Point> sites, const CvtOptions& options,
                       const Context& ctx);

/// initial_sites + optimize_cvt.
CvtResult compute_cvt(const Region& region, const CvtOptions& options, const Context& ctx);

/// The tessellation of the region by the Voronoi cells of `sites` clipped to it, without
/// optimising (collapse_tolerance in units of √(A/n) as in CvtOptions).
Tessellation clipped_voronoi_tessellation(const Region& region, const std::vector<Point>& sites,
                                          double collapse_tolerance, const Context& ctx);

/// Share of the cells' corner angles within 10° of 90° or of 180°, over the corners at
/// Voronoi vertices (not where a cell meets the region's boundary).
double cvt_squareness(const Tessellation& tessellation);

}  // namespace paraquad
