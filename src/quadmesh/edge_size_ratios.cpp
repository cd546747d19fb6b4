// How well a mesh follows its sizing: every edge's length over the size at its midpoint.
#include <algorithm>
#include <cmath>

#include "quadmesh/quality.hpp"

namespace paraquad {

EdgeSizeRatios edge_size_ratios(const QuadMesh& mesh, const Sizing& sizing) {
  EdgeSizeRatios out;
  // Each edge once: (smaller id, larger id), sorted and made unique.
  std::vector<std::array<std::int64_t, 2>> edges;
  edges.reserve(2 * mesh.quads.size() + 16);
  for (const auto& q : mesh.quads)
    for (int k = 0; k < 4; ++k) {
      const auto a = q[k], b = q[(k + 1) % 4];
      edges.push_back({std::min(a, b), std::max(a, b)});
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  if (edges.empty()) return out;
  std::vector<double> ratio(edges.size());
  std::int64_t within = 0;
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const Point a = mesh.coords[edges[e][0]], b = mesh.coords[edges[e][1]];
    ratio[e] = distance(a, b) / sizing.at(0.5 * (a + b));
    within += ratio[e] >= 0.7 && ratio[e] <= 1.4;
  }
  out.n_edges = static_cast<std::int64_t>(ratio.size());
  out.share_within = static_cast<double>(within) / static_cast<double>(ratio.size());
  auto percentile = [&](double f) {
    const auto k = static_cast<std::size_t>(std::llround(f * static_cast<double>(ratio.size() - 1)));
    std::nth_element(ratio.begin(), ratio.begin() + static_cast<std::ptrdiff_t>(k), ratio.end());
    return ratio[k];
  };
  out.p5 = percentile(0.05);
  out.p50 = percentile(0.50);
  out.p95 = percentile(0.95);
  return out;
}

}  // namespace paraquad
