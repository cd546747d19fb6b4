// A development tool (not built by default): size_field_probe FILE.poly H_MIN H_MAX GRADE
// CELLS_ACROSS [THREADS]: builds the size field of a .poly region and prints its figures;
// with PROBE_CHECK set, also the propagated node distances against the R-tree's exact ones;
// PROBE_PGM=FILE: a picture of the field; PROBE_NO_DISTANCE: the distance rule off.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "quadmesh/poly_reader.hpp"
#include "region/validate.hpp"
#include "sizing/size_field.hpp"
#include "sizing/size_field_detail.hpp"

int main(int argc, char** argv) {
  using namespace paraquad;
  if (argc < 6) {
    std::fprintf(stderr, "usage: %s FILE.poly H_MIN H_MAX GRADE CELLS_ACROSS [THREADS]\n", argv[0]);
    return 2;
  }
  Region region = testing::read_poly_file(argv[1]);
  region.ring_roles_from_nesting = true;
  Context ctx;
  ctx.threads = argc > 6 ? std::atoi(argv[6]) : 1;
  validate_region(region, ctx);
  SizeRules rules;
  rules.h_min = std::atof(argv[2]);
  rules.h_max = std::atof(argv[3]);
  rules.grade = std::atof(argv[4]);
  rules.cells_across = std::atoi(argv[5]);
  rules.distance = std::getenv("PROBE_NO_DISTANCE") == nullptr;
  SizeFieldStats s;
  const auto field = build_size_field(region, rules, ctx, &s);
  std::printf("%lld points, grid %lld x %lld, cell %.4g\n",
              static_cast<long long>(region.n_points()), static_cast<long long>(s.grid_nx),
              static_cast<long long>(s.grid_ny), s.grid_cell);
  std::printf("field h in [%.6g, %.6g], estimated quads %.6g, %.3f s\n", s.h_min, s.h_max,
              s.estimated_quads, s.seconds);
  for (const auto& [name, share] : s.rule_share) std::printf("  %s: %.4f\n", name.c_str(), share);
  const auto t0 = std::chrono::steady_clock::now();
  const double q = estimated_quads(region, Sizing{rules.h_max, field}, ctx.threads);
  std::printf("estimated_quads again: %.6g in %.3f s\n", q,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  if (const char* out = std::getenv("PROBE_PGM")) {
    // The field at() on a 1000-pixel-wide picture (log scale, h_min black, h_max white).
    const Box b = region_bounds(region);
    const int w = 1000, h = static_cast<int>(std::ceil(w * b.height() / b.width()));
    std::FILE* f = std::fopen(out, "wb");
    std::fprintf(f, "P5\n%d %d\n255\n", w, h);
    for (int y = h - 1; y >= 0; --y)
      for (int x = 0; x < w; ++x) {
        const Point p{b.xmin + (x + 0.5) * b.width() / w, b.ymin + (y + 0.5) * b.height() / h};
        const double v = std::log(field->at(p) / rules.h_min) / std::log(rules.h_max / rules.h_min);
        std::fputc(static_cast<int>(std::lround(255 * std::clamp(v, 0.0, 1.0))), f);
      }
    std::fclose(f);
  }
  if (std::getenv("PROBE_CHECK")) {
    // The propagated distances against the R-tree's exact ones at every node.
    using namespace sizing_detail;
    const GridGeometry g{field->origin(), field->cell(), field->nx(), field->ny()};
    std::vector<std::pair<Point, Point>> segments;
    for (std::int64_t r = 0; r < region.n_rings(); ++r)
      for (auto i = region.ring_start[r]; i < region.ring_start[r + 1]; ++i)
        segments.emplace_back(region.points[i], region.points[region.next_in_ring(r, i)]);
    auto t1 = std::chrono::steady_clock::now();
    const auto d = nearest_site_distance(segments, g);
    std::printf("propagation %.3f s\n",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count());
    const SegmentIndex index(region);
    t1 = std::chrono::steady_clock::now();
    double worst = 0;
    std::int64_t wrong = 0;
    for (std::int64_t j = 0; j < g.ny; ++j)
      for (std::int64_t i = 0; i < g.nx; ++i) {
        const double e = index.distance({g.origin.x + i * g.cell, g.origin.y + j * g.cell});
        const double err = d[j * g.nx + i] - e;
        if (err > 1e-9 * (1 + e)) ++wrong;
        worst = std::max(worst, err);
      }
    std::printf("exact %.3f s; %lld of %lld nodes above the exact distance, worst by %.4g cells\n",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count(),
                static_cast<long long>(wrong), static_cast<long long>(g.nx * g.ny), worst / g.cell);
  }
}
