// paraquad — Lloyd warm-up and L-BFGS minimisation of the L_p-CVT energy.
#include <lbfgs.h>

#include <chrono>
#include <cmath>
#include <exception>

#include "core/error.hpp"
#include "cvt/build_cvt_tessellation.hpp"
#include "cvt/clipped_voronoi.hpp"
#include "cvt/cvt.hpp"

namespace paraquad {
namespace {

// The region moved to its box centre and scaled to unit cell size: F then has the same
// magnitude (≈ n) for every input, which keeps L-BFGS's tolerances meaningful.
struct Normalisation {
  Point origin;
  double scale = 1.0;
  Point to_unit(Point p) const { return {(p.x - origin.x) / scale, (p.y - origin.y) / scale}; }
};

/// The normalisation for n sites on the region: centre of its box, cell size √(A/n).
Normalisation normalisation_for(const Region& region, std::size_t n) {
  const Box box = region_bounds(region);
  Normalisation nz;
  nz.origin = {0.5 * (box.xmin + box.xmax), 0.5 * (box.ymin + box.ymax)};
  nz.scale = std::sqrt(region_area(region) / static_cast<double>(n));
  return nz;
}

Region normalised_region(const Region& region, const Normalisation& nz) {
  Region r = region;
  for (Point& p : r.points) p = nz.to_unit(p);
  return r;
}

struct Problem {
  const cvt_detail::RegionClipper* clipper = nullptr;
  const Context* ctx = nullptr;
  int p = 8;
  int max_iterations = 0;
  CvtResult* result = nullptr;
  double stop_gradient = 0.0;
  std::exception_ptr error;
  std::vector<Point> sites, gradient;
};

lbfgsfloatval_t evaluate(void* instance, const lbfgsfloatval_t* x, lbfgsfloatval_t* g, const int n,
                         const lbfgsfloatval_t) {
  auto& pb = *static_cast<Problem*>(instance);
  if (pb.error) return HUGE_VAL;
  const int m = n / 2;
  for (int i = 0; i < m; ++i) pb.sites[i] = {x[2 * i], x[2 * i + 1]};
  double f = HUGE_VAL;
  try {
    f = cvt_detail::lp_cvt_energy(*pb.clipper, pb.sites, pb.p, *pb.ctx, &pb.gradient);
  } catch (...) {
    pb.error = std::current_exception();
    for (int i = 0; i < n; ++i) g[i] = 0;
    return HUGE_VAL;
  }
  for (int i = 0; i < m; ++i) g[2 * i] = pb.gradient[i].x, g[2 * i + 1] = pb.gradient[i].y;
  ++pb.result->evaluations;
  return f;
}

int progress(void* instance, const lbfgsfloatval_t*, const lbfgsfloatval_t*,
             const lbfgsfloatval_t fx, const lbfgsfloatval_t, const lbfgsfloatval_t gnorm,
             const lbfgsfloatval_t, const int, const int k, const int) {
  auto& pb = *static_cast<Problem*>(instance);
  pb.result->iterations = k;
  pb.result->energy_history.push_back(fx);
  pb.result->gradient_norm_final = gnorm;
  pb.ctx->progress("cvt", static_cast<double>(k) / std::max(1, pb.max_iterations));
  if (pb.error) return 1;
  return gnorm <= pb.stop_gradient ? 1 : 0;
}

std::string lbfgs_reason(int code) {
  switch (code) {
    case LBFGS_SUCCESS:
      return "converged (liblbfgs)";
    case LBFGS_STOP:
      return "gradient fell by the requested factor";
    case LBFGS_ALREADY_MINIMIZED:
      return "already minimal";
    case LBFGSERR_MAXIMUMITERATION:
      return "iteration limit";
    case LBFGSERR_ROUNDING_ERROR:
      return "line search: rounding errors";
    case LBFGSERR_MINIMUMSTEP:
      return "line search: step below minimum";
    case LBFGSERR_MAXIMUMLINESEARCH:
      return "line search: too many evaluations";
    default:
      return "line search stopped (liblbfgs code " + std::to_string(code) + ")";
  }
}

}  // namespace

CvtResult optimize_cvt(const Region& region, std::vector<Point> sites, const CvtOptions& options,
                       const Context& ctx) {
  const auto start = std::chrono::steady_clock::now();
  if (sites.empty()) throw InputError("the CVT needs at least one site");
  if (options.p < 2 || options.p > 32 || options.p % 2 != 0)
    throw InputError("the CVT exponent p must be even, between 2 and 32");
  const Normalisation nz = normalisation_for(region, sites.size());
  const Region unit = normalised_region(region, nz);
  const cvt_detail::RegionClipper clipper(unit);
  for (Point& s : sites) s = nz.to_unit(s);
  const double energy_unit = std::pow(nz.scale, options.p + 2);

  CvtResult result;
  result.energy_initial =
      cvt_detail::lp_cvt_energy(clipper, sites, options.p, ctx, nullptr) * energy_unit;
  // Lloyd steps (the p = 2 optimum moves each site to its cell's centroid).
  for (int it = 0; it < options.lloyd_iterations; ++it) {
    std::vector<double> areas;
    std::vector<Point> centroids;
    cvt_detail::lp_cvt_energy(clipper, sites, 2, ctx, nullptr, &areas, &centroids);
    ++result.evaluations;
    for (std::size_t i = 0; i < sites.size(); ++i)
      if (areas[i] > 0) sites[i] = centroids[i];
  }

  Problem pb;
  pb.clipper = &clipper;
  pb.ctx = &ctx;
  pb.p = options.p;
  pb.max_iterations = options.iterations;
  pb.result = &result;
  pb.sites = sites;
  const int n = static_cast<int>(2 * sites.size());
  lbfgsfloatval_t* x = lbfgs_malloc(n);
  for (std::size_t i = 0; i < sites.size(); ++i) x[2 * i] = sites[i].x, x[2 * i + 1] = sites[i].y;
  {
    std::vector<Point> g;
    const double f0 = cvt_detail::lp_cvt_energy(clipper, sites, options.p, ctx, &g);
    ++result.evaluations;
    double g2 = 0.0;
    for (const Point& v : g) g2 += dot(v, v);
    result.gradient_norm_initial = result.gradient_norm_final = std::sqrt(g2);
    result.energy_history.push_back(f0);
  }
  pb.stop_gradient = options.gradient_drop * result.gradient_norm_initial;
  int code = LBFGS_SUCCESS;
  if (options.iterations > 0 && result.gradient_norm_initial > 0) {
    lbfgs_parameter_t param;
    lbfgs_parameter_init(&param);
    param.m = 7;
    param.max_iterations = options.iterations;
    param.epsilon = 0.0;  // our own criterion (progress) decides convergence
    param.max_linesearch = 40;
    lbfgsfloatval_t fx = 0;
    code = lbfgs(n, x, &fx, evaluate, progress, &pb, &param);
  }
  if (pb.error) {
    lbfgs_free(x);
    std::rethrow_exception(pb.error);
  }
  for (std::size_t i = 0; i < sites.size(); ++i) sites[i] = {x[2 * i], x[2 * i + 1]};
  lbfgs_free(x);
  result.stop_reason = lbfgs_reason(code);
  // x is the last accepted iterate (liblbfgs reverts a failed line search), whose energy
  // is the last of the history: no extra evaluation.
  for (double& e : result.energy_history) e *= energy_unit;
  result.energy_final = result.energy_history.back();

  result.tessellation = cvt_detail::build_cvt_tessellation(clipper, sites, nz.origin, nz.scale,
                                                           region, options.collapse_tolerance, ctx);
  result.sites = result.tessellation.sites;
  std::vector<std::uint8_t> has_cell(sites.size(), 0);
  for (const auto site : result.tessellation.cell_site) has_cell[site] = 1;
  for (const auto h : has_cell) result.empty_cells += h ? 0 : 1;
  result.squareness = cvt_squareness(result.tessellation);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

CvtResult compute_cvt(const Region& region, const CvtOptions& options, const Context& ctx) {
  return optimize_cvt(region, initial_sites(region, options.cells, options.jitter, ctx.seed),
                      options, ctx);
}

Tessellation clipped_voronoi_tessellation(const Region& region, const std::vector<Point>& sites,
                                          double collapse_tolerance, const Context& ctx) {
  const Normalisation nz = normalisation_for(region, sites.size());
  const Region unit = normalised_region(region, nz);
  const cvt_detail::RegionClipper clipper(unit);
  std::vector<Point> unit_sites;
  for (const Point& s : sites) unit_sites.push_back(nz.to_unit(s));
  return cvt_detail::build_cvt_tessellation(clipper, unit_sites, nz.origin, nz.scale, region,
                                            collapse_tolerance, ctx);
}

double cvt_squareness(const Tessellation& t) {
  std::int64_t corners = 0, square = 0;
  const double tol = 10.0 * M_PI / 180.0;
  for (std::int64_t r = 0; r + 1 < static_cast<std::int64_t>(t.ring_start.size()); ++r) {
    const std::int64_t b0 = t.ring_start[r], b1 = t.ring_start[r + 1], len = b1 - b0;
    for (std::int64_t k = 0; k < len; ++k) {
      const std::int64_t v = t.ring_vertex[b0 + k];
      if (t.vertex_on_boundary[v]) continue;
      const Point p = t.vertices[t.ring_vertex[b0 + (k + len - 1) % len]];
      const Point q = t.vertices[t.ring_vertex[b0 + (k + 1) % len]];
      const Point c = t.vertices[v];
      double a = std::atan2(cross(q - c, p - c), dot(q - c, p - c));
      if (a < 0) a += 2 * M_PI;
      ++corners;
      if (std::fabs(a - M_PI / 2) <= tol || std::fabs(a - M_PI) <= tol) ++square;
    }
  }
  return corners ? static_cast<double>(square) / static_cast<double>(corners) : 0.0;
}

}  // namespace paraquad
