// Region kernels: reading and validating the Gulf of Mexico (182 455 vertices, 2 841 rings),
// building and validating a large built-in shape.
#include <benchmark/benchmark.h>

#include <map>

#include "io/region_io.hpp"
#include "region/builtin.hpp"
#include "region/validate.hpp"

namespace {

using namespace paraquad;

const Region& gulf(const std::string& ext) {
  static std::map<std::string, Region> cache;
  auto it = cache.find(ext);
  if (it == cache.end())
    it = cache
             .emplace(ext, read_region(std::string(PARAQUAD_DATA_DIR) + "/gulf_of_mexico" + ext, {},
                                       Context{}))
             .first;
  return it->second;
}

void BM_ReadGulf(benchmark::State& state, const char* ext) {
  for (auto _ : state) {
    auto r = read_region(std::string(PARAQUAD_DATA_DIR) + "/gulf_of_mexico" + ext, {}, Context{});
    benchmark::DoNotOptimize(r.points.data());
  }
  state.counters["vertices/s"] =
      benchmark::Counter(182455.0 * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_ReadGulf, geojson_gz, ".geojson.gz")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReadGulf, poly_gz, ".poly.gz")->Unit(benchmark::kMillisecond);

void BM_ValidateGulf(benchmark::State& state) {
  const Region& original = gulf(".poly.gz");
  for (auto _ : state) {
    state.PauseTiming();
    Region r = original;
    state.ResumeTiming();
    validate_region(r, Context{});
    benchmark::DoNotOptimize(r.ring_parent.data());
  }
  state.counters["vertices/s"] = benchmark::Counter(
      double(original.n_points()) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ValidateGulf)->Unit(benchmark::kMillisecond);

void BM_MakeBuiltinKey(benchmark::State& state) {
  const std::string name = "builtin:key:" + std::to_string(state.range(0));
  for (auto _ : state) {
    Region r = make_builtin(name);
    benchmark::DoNotOptimize(r.points.data());
  }
  state.counters["vertices/s"] =
      benchmark::Counter(double(state.range(0)) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MakeBuiltinKey)->Arg(1000000)->Arg(10000000)->Unit(benchmark::kMillisecond);

void BM_ValidateBuiltinKey(benchmark::State& state) {
  const Region original = make_builtin("builtin:key:" + std::to_string(state.range(0)));
  for (auto _ : state) {
    state.PauseTiming();
    Region r = original;
    state.ResumeTiming();
    validate_region(r, Context{});
  }
  state.counters["vertices/s"] = benchmark::Counter(
      double(original.n_points()) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ValidateBuiltinKey)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
