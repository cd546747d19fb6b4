// Balance by work, not area (issue 20): a graded mesh puts far more quads in a square
// kilometre at the coast than offshore, so the dual graph's node weights become each
// cell's estimated quad count, ∫ h⁻² dA, and every partitioner balances those.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>

#include "partition/partition.hpp"

namespace paraquad {

std::vector<double> cell_estimated_quads(const Tessellation& t, const Sizing& sizing,
                                         const Context& ctx) {
  std::vector<double> quads(static_cast<std::size_t>(t.n_cells()), 0.0);
  auto one_cell = [&](std::int64_t c) {
    std::vector<Point> ring;
    double w = 0;
    for (auto r = t.cell_ring_start[c]; r < t.cell_ring_start[c + 1]; ++r) {
      ring.clear();
      for (auto i = t.ring_start[r]; i < t.ring_start[r + 1]; ++i)
        ring.push_back(t.vertices[t.ring_vertex[i]]);
      w += estimated_quads_in_ring(ring.data(), ring.size(), sizing);
    }
    // Never zero (a partitioner divides by weights): at least the area at the cap size.
    quads[c] = std::max(w, t.cell_area[c] / (sizing.h * sizing.h));
  };
  // Each cell is written by one task: the result does not depend on the threads.
  tbb::task_arena arena(std::clamp(ctx.threads, 1, tbb::info::default_concurrency()));
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, t.n_cells(), 16),
                      [&](const tbb::blocked_range<std::int64_t>& range) {
                        for (auto c = range.begin(); c < range.end(); ++c) one_cell(c);
                      });
  });
  return quads;
}

}  // namespace paraquad
