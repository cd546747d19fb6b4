// CVT kernels: one clipping + energy + gradient pass (what every L-BFGS evaluation costs)
// and the whole CVT (Lloyd + 100 L-BFGS iterations), on builtin:key, builtin:pipe and the
// Gulf of Mexico (182 455 boundary segments), for n = 4000 and 40 000 cells.
#include <benchmark/benchmark.h>

#include <map>

#include "bench_inputs.hpp"
#include "cvt/clipped_voronoi.hpp"
#include "cvt/cvt.hpp"
#include "io/region_io.hpp"
#include "region/builtin.hpp"
#include "region/validate.hpp"

namespace {

using namespace paraquad;

const Region& region_named(const std::string& name) {
  static std::map<std::string, Region> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    it = cache.emplace(name, bench::load_input(name)).first;
  }
  return it->second;
}

void BM_ClipAndEnergy(benchmark::State& state, const char* name) {
  const Region& region = region_named(name);
  const auto n = state.range(0);
  const int threads = static_cast<int>(state.range(1));
  const cvt_detail::RegionClipper clipper(region);
  const auto sites = initial_sites(region, n, 0.0, 0);
  Context ctx;
  ctx.threads = threads;
  std::vector<Point> g;
  for (auto _ : state)
    benchmark::DoNotOptimize(cvt_detail::lp_cvt_energy(clipper, sites, 8, ctx, &g));
  state.counters["cells/s"] =
      benchmark::Counter(double(n) * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["segments"] = double(region.n_points());
}
#define CLIP_ARGS \
  ->Args({4000, 1})->Args({40000, 1})->Args({40000, 2})->Unit(benchmark::kMillisecond)
BENCHMARK_CAPTURE(BM_ClipAndEnergy, key, "key") CLIP_ARGS;
BENCHMARK_CAPTURE(BM_ClipAndEnergy, pipe, "pipe") CLIP_ARGS;
BENCHMARK_CAPTURE(BM_ClipAndEnergy, gulf, "gulf") CLIP_ARGS;

void BM_WholeCvt(benchmark::State& state, const char* name) {
  const Region& region = region_named(name);
  CvtOptions opt;
  opt.cells = state.range(0);
  Context ctx;
  ctx.threads = static_cast<int>(state.range(1));
  double squareness = 0, iterations = 0;
  for (auto _ : state) {
    const CvtResult r = compute_cvt(region, opt, ctx);
    squareness = r.squareness;
    iterations = r.iterations;
  }
  state.counters["squareness"] = squareness;
  state.counters["iterations"] = iterations;
}
#define CVT_ARGS ->Args({4000, 2})->Args({40000, 2})->Unit(benchmark::kSecond)->Iterations(1)
BENCHMARK_CAPTURE(BM_WholeCvt, key, "key") CVT_ARGS;
BENCHMARK_CAPTURE(BM_WholeCvt, pipe, "pipe") CVT_ARGS;
BENCHMARK_CAPTURE(BM_WholeCvt, gulf, "gulf") CVT_ARGS;

}  // namespace

BENCHMARK_MAIN();
