// paraquad — the L_p-CVT energy of clipped cells and its exact gradient.
//
// Each loop edge (C_a, C_b) of cell i spans a triangle (x_i, C_a, C_b) of signed area T.
// With U = C − x_i, the integral of Σ_c (y_c − x_{i,c})^p over it is exactly
//   K · T · Σ_c E_c,  E_c = Σ_{α=0..p} U_{a,c}^α U_{b,c}^{p−α},  K = 2 / ((p+1)(p+2))
// (a polynomial of degree p on a triangle with one corner at the site), and signed areas
// make the fan exact for non-convex and holed cells. The gradient adds, to the direct term
// (the site moving with C fixed), every loop vertex's motion: Voronoi vertices move with
// their three sites, bisector–boundary crossings with their two; region vertices are fixed.
// For p ≠ 2 these boundary terms do not cancel (SPEC §7.1).
#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>

#include "cvt/clipped_voronoi.hpp"

namespace paraquad::cvt_detail {
namespace {

// E = Σ_{α=0..p} u^α v^{p−α}, with ∂E/∂u and ∂E/∂v.
struct PowerSum {
  double e = 0, du = 0, dv = 0;
};
// N − 1 ≥ p powers of scratch. power_sum calls it with p = 8 as a constant, which lets
// the compiler unroll the CVT's hottest loop (every edge of every cell, every iteration);
// the operations and their order are the same for every p.
template <int N>
PowerSum power_sum_upto(double u, double v, int p) {
  std::array<double, N> pu, pv;
  pu[0] = pv[0] = 1.0;
  for (int k = 1; k <= p; ++k) pu[k] = pu[k - 1] * u, pv[k] = pv[k - 1] * v;
  PowerSum s;
  for (int a = 0; a <= p; ++a) {
    s.e += pu[a] * pv[p - a];
    if (a > 0) s.du += a * pu[a - 1] * pv[p - a];
    if (a < p) s.dv += (p - a) * pu[a] * pv[p - a - 1];
  }
  return s;
}

PowerSum power_sum(double u, double v, int p) {
  return p == 8 ? power_sum_upto<9>(u, v, 8) : power_sum_upto<33>(u, v, p);
}

}  // namespace

double cell_lp_energy(const VoronoiDiagram& d, const RegionClipper& clipper, std::int64_t i,
                      const ClippedCell& cell, int p,
                      std::vector<std::pair<std::int64_t, Point>>* gradient, double* area,
                      Point* moment) {
  const double K = 2.0 / ((p + 1.0) * (p + 2.0));
  const Point xi = d.all_sites[i];
  double energy = 0.0, cell_area = 0.0;
  Point first_moment{0, 0}, direct{0, 0};
  std::vector<Point> G(cell.vertices.size(), Point{0, 0});
  for (std::int64_t l = 0; l < cell.n_loops(); ++l) {
    const std::int64_t b0 = cell.loop_start[l], b1 = cell.loop_start[l + 1];
    for (std::int64_t a = b0; a < b1; ++a) {
      const std::int64_t b = a + 1 == b1 ? b0 : a + 1;
      const Point ua = cell.vertices[a].p - xi, ub = cell.vertices[b].p - xi;
      const double T = 0.5 * cross(ua, ub);
      const PowerSum ex = power_sum(ua.x, ub.x, p), ey = power_sum(ua.y, ub.y, p);
      const double E = ex.e + ey.e;
      energy += K * T * E;
      cell_area += T;
      first_moment = first_moment + (T / 3.0) * (cell.vertices[a].p + cell.vertices[b].p + xi);
      if (gradient) {
        // ∂/∂U_a and ∂/∂U_b of K·T·E.
        const Point dua{K * (E * 0.5 * ub.y + T * ex.du), K * (E * -0.5 * ub.x + T * ey.du)};
        const Point dub{K * (E * -0.5 * ua.y + T * ex.dv), K * (E * 0.5 * ua.x + T * ey.dv)};
        G[a] = G[a] + dua;
        G[b] = G[b] + dub;
        direct = direct - (dua + dub);
      }
    }
  }
  if (area) *area = cell_area;
  if (moment) *moment = first_moment;
  if (!gradient) return energy;

  const Region& region = clipper.region();
  auto add = [&](std::int64_t s, Point g) {
    if (s < d.n_sites) gradient->emplace_back(s, g);
  };
  add(i, direct);
  for (std::size_t v = 0; v < cell.vertices.size(); ++v) {
    const VertexKey& key = cell.vertices[v].key;
    const Point C = cell.vertices[v].p, g = G[v];
    if (key.kind == VertexKey::voronoi) {
      // C is the circumcentre of (i, j, k): (x_j − x_i)·C = (|x_j|² − |x_i|²)/2, and the same
      // for k. Differentiating, A dC = ((x_j − C)·dx_j, (x_k − C)·dx_k) − ... with A's rows
      // x_j − x_i and x_k − x_i; w_j, w_k are the columns of A⁻¹.
      const auto& s = d.face_sites[key.a];
      std::int64_t j = -1, k = -1;
      for (const std::int64_t t : s)
        if (t != i) (j < 0 ? j : k) = t;
      const Point r1 = d.all_sites[j] - xi, r2 = d.all_sites[k] - xi;
      const double det = cross(r1, r2);
      if (det == 0.0) continue;
      const Point wj{r2.y / det, -r2.x / det}, wk{-r1.y / det, r1.x / det};
      const double gj = dot(wj, g), gk = dot(wk, g);
      add(j, gj * (d.all_sites[j] - C));
      add(k, gk * (d.all_sites[k] - C));
      add(i, (gj + gk) * (C - xi));
    } else if (key.kind == VertexKey::crossing) {
      // C on the bisector of (i, j) and on the segment's line n·C = n·a.
      const std::int64_t j = key.b == i ? key.c : key.b;
      const std::int64_t s = key.a;
      const Point a = region.points[s],
                  b = region.points[region.next_in_ring(clipper.ring_of(s), s)];
      const Point n{-(b.y - a.y), b.x - a.x};
      const Point r1 = d.all_sites[j] - xi;
      const double det = cross(r1, n);
      if (det == 0.0) continue;
      const Point w{n.y / det, -n.x / det};
      const double gw = dot(w, g);
      add(j, gw * (d.all_sites[j] - C));
      add(i, gw * (C - xi));
    }
  }
  return energy;
}

double lp_cvt_energy(const RegionClipper& clipper, const std::vector<Point>& sites, int p,
                     const Context& ctx, std::vector<Point>* gradient, std::vector<double>* areas,
                     std::vector<Point>* centroids) {
  // More threads than cores would only oversubscribe (and make TBB warn).
  tbb::task_arena arena(std::clamp(ctx.threads, 1, tbb::info::default_concurrency()));
  const VoronoiDiagram d =
      arena.execute([&] { return voronoi_diagram(sites, clipper.bounds()); });
  const std::int64_t n = d.n_sites;
  std::vector<double> energy(n, 0.0), area(n, 0.0);
  std::vector<Point> moment(n, Point{0, 0});
  std::vector<std::vector<std::pair<std::int64_t, Point>>> contributions(gradient ? n : 0);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, n, 64), [&](const auto& range) {
      for (std::int64_t i = range.begin(); i != range.end(); ++i) {
        const ClippedCell cell = clip_cell(clipper, d, i);
        energy[i] = cell_lp_energy(d, clipper, i, cell, p, gradient ? &contributions[i] : nullptr,
                                   &area[i], &moment[i]);
      }
    });
  });
  // Reduce in site order: the sums do not depend on how the work was split.
  double total = 0.0;
  for (std::int64_t i = 0; i < n; ++i) total += energy[i];
  if (gradient) {
    gradient->assign(n, Point{0, 0});
    for (std::int64_t i = 0; i < n; ++i)
      for (const auto& [s, g] : contributions[i]) (*gradient)[s] = (*gradient)[s] + g;
  }
  if (areas) *areas = area;
  if (centroids) {
    centroids->resize(n);
    for (std::int64_t i = 0; i < n; ++i)
      (*centroids)[i] = area[i] > 0 ? (1.0 / area[i]) * moment[i] : sites[i];
  }
  return total;
}

}  // namespace paraquad::cvt_detail
