// diagnose_worst_quads — where a partitioned mesh's worst quads sit relative to the
// separators. A development tool (it asserts nothing; the pipeline's tests do).
//
// Usage: diagnose_worst_quads [INPUT [K]] [--floor F] [--rounds N] [--below B] [--global]
//   INPUT a built-in shape (default builtin:key:4000), K the number of parts (default 64);
//   --floor, --rounds, --below set PipelineOptions' relax_floor, optimize_rounds and
//   optimize_below; --global also runs optimize_quads over the whole relaxed mesh.
//
// It meshes INPUT twice with the pipeline (cvt-gp): pass 0 without relaxation or
// optimisation, pass 1 with the defaults (or the options above), and prints for each pass
// the SJ mean and minimum, then every quad below SJ 0.45 — its part, SJ (and SJ before
// relaxation), centre, the quad ring it lies in counted from the separator nodes, and which
// of its corners are separator nodes, junctions of three or more parts, or separator ends
// on the region boundary — and a count of those quads by kind.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "pipeline/mesh_partitioned.hpp"
#include "quadmesh/mesher.hpp"
#include "quadmesh/quality.hpp"
#include "region/builtin.hpp"
#include "region/validate.hpp"

namespace {

using namespace paraquad;

int usage() {
  std::fprintf(stderr,
               "usage: diagnose_worst_quads [INPUT [K]] [--floor F] [--rounds N] [--below B] "
               "[--global]\n");
  return 2;
}

// The kind of a quad below the threshold, from its corners.
std::string kind_of(int junction, int sep_end_bdry, int sep, int bdry) {
  if (junction) return "junction(3+ parts)";
  if (sep_end_bdry) return "separator end on region boundary";
  if (sep) return "separator interior";
  if (bdry) return "region boundary only";
  return "no node (part interior)";
}

void report_pass(int pass, const PipelineOptions& o, const PipelineResult& r,
                 const std::vector<double>& sj, const std::vector<double>& sj0, bool global) {
  const auto& sub = r.subregions;
  const auto N = static_cast<std::int64_t>(sub.node.size());
  std::vector<int> parts_of(N, 0);
  for (const auto& nodes : sub.part_node) {
    std::vector<std::int64_t> u(nodes.begin(), nodes.end());
    std::sort(u.begin(), u.end());
    u.erase(std::unique(u.begin(), u.end()), u.end());
    for (auto n : u) ++parts_of[n];
  }
  // Rings of quads from the separator nodes (0: a corner is a separator node).
  std::vector<int> depth(r.mesh.n_vertices(), 99);
  for (std::int64_t v = 0; v < N; ++v)
    if (sub.node_on_separator[v]) depth[v] = 0;
  for (int d = 1; d < 12; ++d)
    for (const auto& c : r.mesh.quads) {
      bool t = false;
      for (auto w : c) t = t || depth[w] == d - 1;
      if (t)
        for (auto w : c) depth[w] = std::min(depth[w], d);
    }
  double mn = 1, mean = 0;
  for (double v : sj) mn = std::min(mn, v), mean += v;
  std::printf(
      "pass %d (relax %d it, floor %.2f, moved %lld; optimised %lld in %d rounds): "
      "SJ mean %.4f min %.4f\n",
      pass, o.relax_iterations, o.relax_floor, static_cast<long long>(r.relaxed_vertices),
      static_cast<long long>(r.optimized_vertices), r.optimize_rounds_done,
      mean / static_cast<double>(sj.size()), mn);
  std::map<std::string, int> kinds;
  for (std::int64_t q = 0; q < r.mesh.n_quads(); ++q) {
    if (!(sj[q] < 0.45)) continue;
    int nodes = 0, sep = 0, junction = 0, sep_end_bdry = 0, bdry = 0;
    for (auto v : r.mesh.quads[q]) {
      if (v >= N) continue;
      ++nodes;
      sep += sub.node_on_separator[v];
      junction += parts_of[v] >= 3;
      bdry += sub.node_tag[v] > 0;
      sep_end_bdry += sub.node_on_separator[v] && sub.node_tag[v] > 0;
    }
    const std::string kind = kind_of(junction, sep_end_bdry, sep, bdry);
    ++kinds[kind];
    int ring = 99;
    for (auto v : r.mesh.quads[q]) ring = std::min(ring, depth[v]);
    Point c{0, 0};
    for (auto v : r.mesh.quads[q]) c = c + 0.25 * r.mesh.coords[v];
    std::printf(
        "  quad %lld part %d SJ %.3f (unrelaxed %.3f) at (%.4g, %.4g), ring %d: %s; "
        "%d nodes, %d sep, %d bdry\n",
        static_cast<long long>(q), r.mesh.quad_part[q], sj[q], sj0[q], c.x, c.y, ring, kind.c_str(),
        nodes, sep, bdry);
  }
  for (const auto& [kind, n] : kinds) std::printf("  %-36s %d quads below 0.45\n", kind.c_str(), n);
  if (global) {
    QuadMesh m = r.mesh;
    const auto moves = optimize_quads(m, 0.5, 50);
    double gmin = 1;
    for (double v : scaled_jacobians(m)) gmin = std::min(gmin, v);
    std::printf("  optimize_quads on the whole mesh: %lld moves, SJ min %.4f\n",
                static_cast<long long>(moves), gmin);
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string input = "builtin:key:4000";
  PipelineOptions o;
  o.partition.k = 64;
  bool global = false;
  int positional = 0;
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    const bool has_value = i + 1 < argc;
    if (!std::strcmp(a, "--floor") && has_value) {
      o.relax_floor = std::atof(argv[++i]);
    } else if (!std::strcmp(a, "--rounds") && has_value) {
      o.optimize_rounds = std::atoi(argv[++i]);
    } else if (!std::strcmp(a, "--below") && has_value) {
      o.optimize_below = std::atof(argv[++i]);
    } else if (!std::strcmp(a, "--global")) {
      global = true;
    } else if (a[0] == '-') {
      return usage();
    } else if (positional == 0) {
      input = a, ++positional;
    } else if (positional == 1) {
      o.partition.k = std::atoi(a), ++positional;
    } else {
      return usage();
    }
  }
  if (o.partition.k < 1) return usage();
  try {
    Region region = make_builtin(input);
    validate_region(region, Context{});
    const int rounds = o.optimize_rounds;
    std::vector<double> sj0;
    for (int pass = 0; pass < 2; ++pass) {
      o.relax_iterations = pass == 0 ? 0 : 50;
      o.optimize_rounds = pass == 0 ? 0 : rounds;
      const PipelineResult r = mesh_partitioned(region, o, Context{});
      const std::vector<double> sj = scaled_jacobians(r.mesh);
      if (pass == 0) sj0 = sj;
      report_pass(pass, o, r, sj, sj0, global);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "diagnose_worst_quads: %s\n", e.what());
    return 3;
  }
  return 0;
}
