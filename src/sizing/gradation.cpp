// The gradation limit of a size field's grid (sizing/size_field_detail.hpp): a multi-
// source Dijkstra sweep over the 16-neighbour graph, each node its own source.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <queue>
#include <utility>

#include "sizing/size_field_detail.hpp"

namespace paraquad::sizing_detail {

void limit_gradation(std::vector<double>& h, std::int64_t nx, std::int64_t ny, double cell,
                     double grade) {
  // The stencil: 8 neighbours and 8 knight's moves (a 16-neighbour graph's shortest paths
  // are within 2.7 % of Euclidean lengths, the 8-neighbour graph's within 8.3 %).
  constexpr int kN = 16;
  constexpr int di[kN] = {1, -1, 0, 0, 1, 1, -1, -1, 2, 2, -2, -2, 1, 1, -1, -1};
  constexpr int dj[kN] = {0, 0, 1, -1, 1, -1, 1, -1, 1, -1, 1, -1, 2, -2, 2, -2};
  double step[kN];
  for (int k = 0; k < kN; ++k) step[k] = grade * cell * std::hypot(di[k], dj[k]);

  // The queue's keys: a value's float bits (ordered as the values, all >= 0) above the
  // node's index, in one integer. A node is handled when popped with the key of its value.
  auto key = [](double v, std::int64_t k) {
    const float f = static_cast<float>(v);
    std::uint32_t bits;
    std::memcpy(&bits, &f, sizeof bits);
    return (static_cast<std::uint64_t>(bits) << 32) | static_cast<std::uint64_t>(k);
  };
  std::vector<std::uint64_t> heap;
  // Only a node that can lower a neighbour starts in the queue: one that cannot never will
  // (its neighbours only go down), unless it is lowered itself and pushed then.
  for (std::int64_t j = 0; j < ny; ++j)
    for (std::int64_t i = 0; i < nx; ++i) {
      const double v = h[j * nx + i];
      if (!std::isfinite(v)) continue;
      for (int k = 0; k < kN; ++k) {
        const auto i2 = i + di[k], j2 = j + dj[k];
        if (i2 < 0 || i2 >= nx || j2 < 0 || j2 >= ny) continue;
        if (v + step[k] < h[j2 * nx + i2]) {
          heap.push_back(key(v, j * nx + i));
          break;
        }
      }
    }
  std::priority_queue<std::uint64_t, std::vector<std::uint64_t>, std::greater<>> queue(
      std::greater<>{}, std::move(heap));
  while (!queue.empty()) {
    const std::uint64_t top = queue.top();
    queue.pop();
    const auto x = static_cast<std::int64_t>(top & 0xffffffffu);
    if (key(h[x], x) != top) continue;  // lowered since it was pushed
    const double v = h[x];
    const std::int64_t i = x % nx, j = x / nx;
    const bool inner = i >= 2 && i + 2 < nx && j >= 2 && j + 2 < ny;
    for (int k = 0; k < kN; ++k) {
      const auto i2 = i + di[k], j2 = j + dj[k];
      if (!inner && (i2 < 0 || i2 >= nx || j2 < 0 || j2 >= ny)) continue;
      const auto y = j2 * nx + i2;
      const double w = v + step[k];
      if (w < h[y]) {
        h[y] = w;
        queue.push(key(w, y));
      }
    }
  }
}

}  // namespace paraquad::sizing_detail
