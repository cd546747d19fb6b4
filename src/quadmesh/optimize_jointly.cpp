// Mesher step 6c: the quads that moving one vertex at a time cannot lift (optimize_quads
// stops where every single move would lower some neighbour: a ridge of the max–min
// objective), lifted by moving their free corners and those corners' free neighbours
// together. A random search: all of them perturbed at once, the trial kept only when the
// smallest SJ of their quads rises, so that neither it nor the mesh minimum ever falls.
// Seeded by the quad's index, so the result depends on nothing but the mesh.
//
// Found on builtin:pipe:4000 at k = 256 (part 50): a quad of SJ 0.419 at a bay of the
// region boundary, its free corners of valence 3 and 4 each at a single-vertex optimum; the
// four free vertices moved together reach 0.66.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "quadmesh/mesher.hpp"
#include "quadmesh/mesher_detail.hpp"
#include "quadmesh/quality.hpp"

namespace paraquad {

using detail::length;
namespace {

constexpr int kTrials = 2400;        // perturbations per quad at most ...
constexpr int kTrialsPerStep = 200;  // ... the step shrinking by kShrink after these
constexpr double kShrink = 0.7;
constexpr int kGiveUp = 800;              // trials without a gain before the search stops
constexpr std::size_t kMaxVertices = 16;  // free vertices moved together at most

/// SplitMix64: a small generator whose sequence is fixed by its seed on every platform.
struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  /// Uniform in [-1, 1).
  double symmetric() { return static_cast<double>(next() >> 11) * 0x1.0p-52 - 1.0; }
};

}  // namespace

std::int64_t optimize_quads_jointly(QuadMesh& mesh, double below) {
  const auto nv = mesh.n_vertices();
  const auto nq = mesh.n_quads();
  const detail::VertexQuads around = detail::vertex_quads(mesh);
  std::vector<std::uint8_t> fixed(nv, 0);
  for (const auto& e : mesh.boundary_edges) fixed[e[0]] = fixed[e[1]] = 1;
  if (mesh.vertex_tag.size() == static_cast<std::size_t>(nv))
    for (std::int64_t v = 0; v < nv; ++v) fixed[v] |= mesh.vertex_tag[v] != 0;

  std::int64_t lifted = 0;
  std::vector<std::int64_t> verts, quads;
  std::vector<Point> start, trial_at;
  for (std::int64_t q = 0; q < nq; ++q) {
    if (!(detail::quad_sj(mesh, q) < below)) continue;
    // The free corners, then their free edge neighbours.
    verts.clear();
    for (auto v : mesh.quads[q])
      if (!fixed[v]) verts.push_back(v);
    if (verts.empty()) continue;
    const auto corners = verts.size();
    for (std::size_t i = 0; i < corners; ++i)
      for (auto k = around.start[verts[i]]; k < around.start[verts[i] + 1]; ++k) {
        const auto& c = mesh.quads[around.quad[k]];
        const int at = static_cast<int>(std::find(c.begin(), c.end(), verts[i]) - c.begin());
        for (const auto w : {c[(at + 1) % 4], c[(at + 3) % 4]})
          if (!fixed[w]) verts.push_back(w);
      }
    std::sort(verts.begin(), verts.end());
    verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
    if (verts.size() > kMaxVertices) continue;
    quads.clear();
    for (auto v : verts)
      for (auto k = around.start[v]; k < around.start[v + 1]; ++k) quads.push_back(around.quad[k]);
    std::sort(quads.begin(), quads.end());
    quads.erase(std::unique(quads.begin(), quads.end()), quads.end());
    auto smallest = [&] {
      double m = INFINITY;
      for (auto o : quads) m = std::min(m, detail::quad_sj(mesh, o));
      return m;
    };
    const double before = smallest();
    double best = before;
    double edge = 0;
    int edges = 0;
    for (auto o : quads)
      for (int i = 0; i < 4; ++i)
        edge += length(mesh.coords[mesh.quads[o][i]], mesh.coords[mesh.quads[o][(i + 1) % 4]]),
            ++edges;
    double step = 0.2 * edge / edges;
    start.resize(verts.size());
    for (std::size_t i = 0; i < verts.size(); ++i) start[i] = mesh.coords[verts[i]];
    trial_at = start;
    SplitMix64 rng{static_cast<std::uint64_t>(q)};
    int since_gain = 0;
    for (int t = 0; t < kTrials && since_gain < kGiveUp; ++t) {
      if (t > 0 && t % kTrialsPerStep == 0) step *= kShrink;
      for (std::size_t i = 0; i < verts.size(); ++i) {
        const double dx = rng.symmetric(), dy = rng.symmetric();
        mesh.coords[verts[i]] = trial_at[i] + step * Point{dx, dy};
      }
      const double f = smallest();
      if (f > best + 1e-9) {
        best = f;
        for (std::size_t i = 0; i < verts.size(); ++i) trial_at[i] = mesh.coords[verts[i]];
        since_gain = 0;
      } else {
        ++since_gain;
      }
    }
    for (std::size_t i = 0; i < verts.size(); ++i) mesh.coords[verts[i]] = trial_at[i];
    if (best > before + 1e-9) ++lifted;
  }
  return lifted;
}

}  // namespace paraquad
