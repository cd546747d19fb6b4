// Graph-partition kernels (issue 5's "4000 cells into 1024 parts in under a second"): the
// cvt-gp recursive bisection of the 4000-cell L_p-CVT dual graph of builtin:key and of the
// Gulf of Mexico, plain and with the default angle term (λ = 0.2), for k = 16 … 1024, of the
// 40 000-cell graph of builtin:key at k = 128, and METIS k-way on the same graph for
// comparison. The CVT is computed once per input and cell count (the 40 000-cell one takes
// about 15 s before its benchmark starts).
#include <benchmark/benchmark.h>

#include <map>
#include <string>
#include <utility>

#include "bench_inputs.hpp"
#include "cvt/cvt.hpp"
#include "tessellation/dual_graph.hpp"
#include "io/region_io.hpp"
#include "partition/graph_partition.hpp"
#include "region/builtin.hpp"
#include "region/validate.hpp"

namespace {

using namespace paraquad;

struct Input {
  Tessellation tessellation;
  DualGraph graph;
};

const Input& input_named(const std::string& name, int cells = 4000) {
  static std::map<std::pair<std::string, int>, Input> cache;
  auto it = cache.find({name, cells});
  if (it == cache.end()) {
    const Region r = bench::load_input(name);
    CvtOptions o;  // the defaults (4000 cells, p = 8, 100 iterations) but the cell count
    o.cells = cells;
    Context ctx;
    ctx.threads = 2;
    Input in;
    in.tessellation = compute_cvt(r, o, ctx).tessellation;
    in.graph = build_dual_graph(in.tessellation);
    it = cache.emplace(std::pair{name, cells}, std::move(in)).first;
  }
  return it->second;
}

void BM_RecursiveBisection(benchmark::State& state, const char* name, double angle_weight,
                           int cells = 4000) {
  const Input& in = input_named(name, cells);
  const int k = static_cast<int>(state.range(0));
  for (auto _ : state) {
    PartitionReport rep;
    const Partition p =
        angle_weight > 0 ? partition_recursive_bisection_angle(in.graph, in.tessellation, k, 0.045,
                                                               angle_weight, Context{}, &rep)
                         : partition_recursive_bisection(in.graph, k, 0.045, Context{}, &rep);
    benchmark::DoNotOptimize(p.part.data());
    state.counters["R_W"] = rep.R_W;
  }
  state.counters["nodes"] = static_cast<double>(in.graph.n_nodes());
}

void BM_MetisKway(benchmark::State& state, const char* name) {
  const Input& in = input_named(name);
  const int k = static_cast<int>(state.range(0));
  for (auto _ : state) {
    PartitionReport rep;
    const Partition p = partition_metis_kway(in.graph, k, 0.045, &rep);
    benchmark::DoNotOptimize(p.part.data());
    state.counters["R_W"] = rep.R_W;
  }
}

}  // namespace

BENCHMARK_CAPTURE(BM_RecursiveBisection, key, "key", 0.0)
    ->Arg(16)
    ->Arg(128)
    ->Arg(1024)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RecursiveBisection, key_angle, "key", 0.2)
    ->Arg(16)
    ->Arg(128)
    ->Arg(1024)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RecursiveBisection, key_40000_cells, "key", 0.0, 40000)
    ->Arg(128)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RecursiveBisection, gulf, "gulf", 0.0)
    ->Arg(16)
    ->Arg(1024)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RecursiveBisection, gulf_angle, "gulf", 0.2)
    ->Arg(16)
    ->Arg(1024)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_MetisKway, key, "key")->Arg(16)->Arg(1024)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
