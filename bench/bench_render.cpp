// bench_render: draw_mesh on structured grids of 10^6 and 10^7 quads (interior vertices
// jittered so the scaled Jacobian varies), to PNG at the default 1600 px, and draw_region
// on a region the size of a large real input (182 455 vertices, 2 841 rings).
// Counter: quads/s (or vertices/s) of the whole call, file writing included.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>

#include "quadmesh/quality.hpp"
#include "render/render.hpp"

namespace {

using namespace paraquad;

struct Fixture {
  QuadMesh mesh;
  MeshQuality quality;
};

/// An n × n grid of unit cells with interior vertices moved by up to ±0.3 cell (fixed
/// seed), boundary edges listed loop-wise as the meshers do, SJ from scaled_jacobians.
Fixture make_grid(std::int64_t n, bool list_boundary = true) {
  Fixture f;
  auto& m = f.mesh;
  auto id = [&](std::int64_t i, std::int64_t j) { return j * (n + 1) + i; };
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  m.coords.reserve(static_cast<std::size_t>((n + 1) * (n + 1)));
  for (std::int64_t j = 0; j <= n; ++j)
    for (std::int64_t i = 0; i <= n; ++i) {
      const bool interior = i > 0 && i < n && j > 0 && j < n;
      m.coords.push_back({i + (interior ? jitter(rng) : 0.0), j + (interior ? jitter(rng) : 0.0)});
    }
  m.quads.reserve(static_cast<std::size_t>(n * n));
  for (std::int64_t j = 0; j < n; ++j)
    for (std::int64_t i = 0; i < n; ++i)
      m.quads.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  if (list_boundary) {
    for (std::int64_t i = 0; i < n; ++i) m.boundary_edges.push_back({id(i, 0), id(i + 1, 0)});
    for (std::int64_t j = 0; j < n; ++j) m.boundary_edges.push_back({id(n, j), id(n, j + 1)});
    for (std::int64_t i = n; i > 0; --i) m.boundary_edges.push_back({id(i, n), id(i - 1, n)});
    for (std::int64_t j = n; j > 0; --j) m.boundary_edges.push_back({id(0, j), id(0, j - 1)});
  }
  f.quality.quad_sj = scaled_jacobians(m);
  f.quality.n_quads = m.n_quads();
  f.quality.n_vertices = m.n_vertices();
  return f;
}

std::filesystem::path out_path(const char* ext) {
  return std::filesystem::temp_directory_path() /
         ("paraquad_bench_render_" + std::to_string(::getpid()) + ext);
}

void BM_DrawMeshPng(benchmark::State& state) {
  const auto n = static_cast<std::int64_t>(std::llround(std::sqrt(double(state.range(0)))));
  const bool list_boundary = state.range(1) != 0;
  const Fixture f = make_grid(n, list_boundary);
  const auto out = out_path(".png");
  for (auto _ : state) draw_mesh(f.mesh, f.quality, out, {1600, "bench"});
  std::filesystem::remove(out);
  state.counters["quads"] = double(f.mesh.n_quads());
  state.counters["quads/s"] =
      benchmark::Counter(double(f.mesh.n_quads()), benchmark::Counter::kIsIterationInvariantRate);
}
// Args: quads, boundary listed (1) or found by the renderer (0).
BENCHMARK(BM_DrawMeshPng)
    ->Args({1'000'000, 1})
    ->Args({10'000'000, 1})
    ->Args({1'000'000, 0})
    ->Args({10'000'000, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

/// 2 841 rings, 182 455 vertices: a wavy outer ring of 40 455 points and 2 840 holes of
/// 50 points each on a grid inside it.
Region make_big_region() {
  Region r;
  const double pi = std::numbers::pi;
  const int outer = 182'455 - 2'840 * 50;
  r.begin_ring(false);
  for (int i = 0; i < outer; ++i) {
    const double t = 2 * pi * i / outer, rad = 1000 * (1 + 0.02 * std::sin(200 * t));
    r.add_point({rad * std::cos(t), rad * std::sin(t)});
  }
  r.end_ring();
  int holes = 0;
  for (int gy = -30; gy <= 30 && holes < 2840; ++gy)
    for (int gx = -30; gx <= 30 && holes < 2840; ++gx) {
      const double cx = gx * 22.0, cy = gy * 22.0;
      if (std::hypot(cx, cy) > 900) continue;
      r.begin_ring(true);
      for (int i = 0; i < 50; ++i) {
        const double t = -2 * pi * i / 50;  // clockwise
        r.add_point({cx + 6 * std::cos(t), cy + 6 * std::sin(t)});
      }
      r.end_ring();
      ++holes;
    }
  return r;
}

void BM_DrawRegion(benchmark::State& state) {
  const Region r = make_big_region();
  const char* ext = state.range(0) == 0 ? ".png" : state.range(0) == 1 ? ".svg" : ".pdf";
  const auto out = out_path(ext);
  for (auto _ : state) draw_region(r, out, {1600, "bench region"});
  std::filesystem::remove(out);
  state.counters["rings"] = double(r.n_rings());
  state.counters["vertices/s"] =
      benchmark::Counter(double(r.n_points()), benchmark::Counter::kIsIterationInvariantRate);
}
// Arg: 0 PNG, 1 SVG, 2 PDF.
BENCHMARK(BM_DrawRegion)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
