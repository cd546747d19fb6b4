// The quad mesher: orchestration of its steps (numbered as in mesher.hpp and docs/MESHER.md).
#include "quadmesh/mesher.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <string>
#include <unordered_map>

#include "core/error.hpp"
#include "core/resources.hpp"
#include "quadmesh/mesher_detail.hpp"
#include "quadmesh/quality.hpp"

namespace paraquad {

using detail::length;

namespace {

/// The QuadMesh of the prepared boundary (vertices 0..n-1, its segments as boundary edges
/// with their tags) and the closed quads.
QuadMesh assemble(const Region& prepared, std::vector<Point> xy,
                  std::vector<std::array<std::int64_t, 4>> quads) {
  QuadMesh mesh;
  mesh.crs = prepared.crs;
  mesh.coords = std::move(xy);
  mesh.quads = std::move(quads);
  mesh.vertex_tag.assign(mesh.coords.size(), 0);
  mesh.quad_part.assign(mesh.quads.size(), 0);
  for (std::int64_t r = 0; r < prepared.n_rings(); ++r)
    for (auto i = prepared.ring_start[r]; i < prepared.ring_start[r + 1]; ++i) {
      mesh.boundary_edges.push_back({i, prepared.next_in_ring(r, i)});
      mesh.boundary_edge_tag.push_back(std::max(1, prepared.segment_tag[i]));
      mesh.boundary_edge_ring.push_back(static_cast<std::int32_t>(r));
      mesh.vertex_tag[i] = std::max(1, prepared.segment_tag[i]);
    }
  return mesh;
}

/// Centroids of the triangles near the spots where a check failed: where to refine. A
/// triangle is near a spot when one of its corners is within twice the local size of it;
/// each spot takes at most its kPerSpot nearest such triangles, so that repeated rounds at
/// one stubborn spot (a thin wedge full of slivers) cannot make the point count explode.
std::vector<Point> triangles_near(const detail::Triangulation& t, const std::vector<Point>& spots,
                                  const detail::SizeField& size) {
  constexpr std::size_t kPerSpot = 24;
  const double radius = 2.0 * size.h();
  // Spots in a hash of cells of size `radius`.
  std::unordered_map<std::int64_t, std::vector<std::int32_t>> cells;
  auto key = [&](std::int64_t ix, std::int64_t iy) { return ix * 73856093LL ^ iy * 19349663LL; };
  auto cell = [&](double x) { return static_cast<std::int64_t>(std::floor(x / radius)); };
  for (std::size_t s = 0; s < spots.size(); ++s)
    cells[key(cell(spots[s].x), cell(spots[s].y))].push_back(static_cast<std::int32_t>(s));
  // (spot, distance, triangle) for every triangle near a spot.
  struct Near {
    std::int32_t spot;
    double d;
    std::int64_t tri;
  };
  std::vector<Near> near;
  for (std::int64_t f = 0; f < static_cast<std::int64_t>(t.tri.size()); ++f) {
    const auto& v = t.tri[f];
    const Point c = (1.0 / 3.0) * (t.xy[v[0]] + t.xy[v[1]] + t.xy[v[2]]);
    const auto cx = cell(c.x), cy = cell(c.y);
    const auto it0 = cells.find(key(cx, cy));
    bool any = it0 != cells.end();
    for (std::int64_t dy = -1; dy <= 1 && !any; ++dy)
      for (std::int64_t dx = -1; dx <= 1 && !any; ++dx) any = cells.count(key(cx + dx, cy + dy));
    if (!any) continue;
    // Within twice the local size (graded zones refine locally, not by h).
    const double r = size.uniform() ? radius : std::min(radius, 2.0 * size(c));
    for (std::int64_t dy = -2; dy <= 2; ++dy)
      for (std::int64_t dx = -2; dx <= 2; ++dx) {
        const auto it = cells.find(key(cx + dx, cy + dy));
        if (it == cells.end()) continue;
        for (auto s : it->second) {
          double d = INFINITY;
          for (auto i : v) d = std::min(d, length(t.xy[i], spots[s]));
          if (d < r) near.push_back({s, d, f});
        }
      }
  }
  std::sort(near.begin(), near.end(), [](const Near& a, const Near& b) {
    return a.spot != b.spot ? a.spot < b.spot : a.d != b.d ? a.d < b.d : a.tri < b.tri;
  });
  std::vector<std::int64_t> chosen;
  for (std::size_t i = 0; i < near.size();) {
    std::size_t j = i;
    while (j < near.size() && near[j].spot == near[i].spot) {
      if (j - i < kPerSpot) chosen.push_back(near[j].tri);
      ++j;
    }
    i = j;
  }
  std::sort(chosen.begin(), chosen.end());
  chosen.erase(std::unique(chosen.begin(), chosen.end()), chosen.end());
  std::vector<Point> out;
  out.reserve(chosen.size());
  for (auto f : chosen) {
    const auto& v = t.tri[f];
    out.push_back((1.0 / 3.0) * (t.xy[v[0]] + t.xy[v[1]] + t.xy[v[2]]));
  }
  return out;
}

/// The core of step 3b once settled. Each interior point gets a place: the core's loop
/// points first (in loop order: vertices n_b + place of the band's triangulation, after
/// the region's n_b points), then the band's (the triangulation's other points), then the
/// core's inside points (which only the core's quads use).
struct CoreSplit {
  std::vector<std::array<std::int32_t, 4>> quads;  ///< the core's quads, by place
  std::vector<std::int64_t> place;                 ///< per interior point
  std::int64_t n_loop = 0, n_band = 0;
  detail::Triangulation band;  ///< the region's rings and the core's loops as constraints
};

/// Step 3b: the lattice's core and the triangulation of the band around it. A band
/// component with an odd number of boundary edges (a ring of odd length that the core cuts
/// off from the rest: the region's parity holds per component of the region, not per
/// ring) has an odd number of triangles and no all-quad mesh; such components are joined
/// in pairs by corridors cut through the core (nearest loop points first), and the band is
/// triangulated again, up to 4 times; otherwise no core (everything is triangulated).
constexpr std::size_t kMaxOddComponents = 64;

CoreSplit settle_core(const Region& prepared, const std::vector<Point>& interior,
                      const detail::LatticeOut& lattice, const detail::BoundaryIndex& index,
                      const detail::SizeField& size, std::int64_t trim_heap_from,
                      const Context& ctx) {
  // The lattice points' index is not held beside the band's triangulation (6 MB of the
  // Gulf of Mexico's peak at 2 km): made again for a corridor attempt, which is rare.
  std::optional<detail::LatticePoints> point_at(std::in_place, lattice);
  auto cells = detail::lattice_core_cells(interior, lattice, *point_at, index, size);
  const auto np = static_cast<std::int64_t>(interior.size());
  for (int attempt = 0; attempt < 4 && !cells.empty(); ++attempt) {
    if (!point_at) point_at.emplace(lattice);
    auto core = detail::lattice_core(cells, interior, *point_at);
    point_at.reset();
    if (core.quads.empty()) break;
    CoreSplit split;
    split.place.assign(np, -1);
    std::int64_t next_id = 0;
    std::vector<std::int64_t> loop_point;  // interior index of each loop position
    for (const auto& loop : core.loops)
      for (auto v : loop) split.place[v] = next_id++, loop_point.push_back(v);
    split.n_loop = next_id;
    const auto n_b = prepared.n_points();
    // The band's odd components foreseen from the rings' nesting: where there are some,
    // the corridors are cut without triangulating a band that would be thrown away (the
    // Gulf of Mexico at 2 km: one band triangulation, a tenth of the mesher, saved).
    auto odd = detail::odd_band_components(prepared, core.loops, interior);
    if (odd.empty()) {
      std::vector<std::uint8_t> inside(np, 0);
      for (auto v : core.inside) inside[v] = 1;
      std::vector<Point> band_points;
      for (std::int64_t v = 0; v < np; ++v)
        if (split.place[v] < 0 && !inside[v])
          split.place[v] = next_id++, band_points.push_back(interior[v]);
      split.n_band = next_id - split.n_loop;
      for (auto v : core.inside) split.place[v] = next_id++;
      Region with_loops = prepared;
      std::size_t n_with_loops = with_loops.points.size();
      for (const auto& loop : core.loops) n_with_loops += loop.size();
      with_loops.points.reserve(n_with_loops);  // not a doubling
      with_loops.segment_tag.reserve(n_with_loops);
      with_loops.vertex_source.reserve(n_with_loops);
      for (const auto& loop : core.loops) {
        with_loops.begin_ring(true,
                              RingSource{-1, 0, static_cast<std::int32_t>(with_loops.n_rings())});
        for (auto v : loop) with_loops.add_point(interior[v], 0);
        with_loops.end_ring();
      }
      // Only the core's quads are needed beside the band's triangulation.
      detail::release(inside);
      detail::release(core.inside);
      detail::release(core.loops);
      split.band = detail::triangulate(with_loops, std::move(band_points), trim_heap_from);
      // Counted on the triangulation itself, which the foresight must match.
      odd = detail::odd_components(split.band, n_b, split.n_loop);
      if (odd.empty()) {
        split.quads = std::move(core.quads);
        for (auto& q : split.quads)
          for (auto& v : q) v = static_cast<std::int32_t>(split.place[v]);
        return split;
      }
      ctx.log(
          fmt::format("mesher: {}: the band has {} odd components its rings' nesting did "
                      "not foresee",
                      prepared.source, odd.size()));
    }
    // Pair the odd components, each with the nearest other (lattice distance between
    // their loop points, 32 of each at most), and cut a corridor between those points.
    // Many odd rings (a plate with hundreds of odd bolt holes): no core.
    if (odd.size() > kMaxOddComponents) break;
    std::vector<std::uint8_t> paired(odd.size(), 0);
    bool cut = false;
    for (std::size_t a = 0; a < odd.size(); ++a) {
      if (paired[a]) continue;
      std::int64_t best = INT64_MAX;
      std::size_t best_b = a;
      detail::LatticeIndex pa{}, pb{};
      for (std::size_t b = 0; b < odd.size(); ++b) {
        if (b == a || paired[b]) continue;
        const auto step_a = std::max<std::size_t>(1, odd[a].size() / 32);
        const auto step_b = std::max<std::size_t>(1, odd[b].size() / 32);
        for (std::size_t x = 0; x < odd[a].size(); x += step_a)
          for (std::size_t y = 0; y < odd[b].size(); y += step_b) {
            const auto u = odd[a][x], w = odd[b][y];
            const auto& iu = lattice.index[loop_point[u - n_b]];
            const auto& iw = lattice.index[loop_point[w - n_b]];
            const std::int64_t d =
                std::abs(std::int64_t{iu[0]} - iw[0]) + std::abs(std::int64_t{iu[1]} - iw[1]);
            if (d < best) best = d, best_b = b, pa = iu, pb = iw;
          }
      }
      if (best_b == a) break;
      paired[a] = paired[best_b] = 1;
      detail::cut_lattice_corridor(cells, pa, pb);
      cut = true;
    }
    if (!cut) break;
  }
  ctx.log(
      "mesher: no lattice core whose band has an even number of triangles everywhere; "
      "the whole region is triangulated");
  return {};
}

QuadMesh mesh_prepared_region_steps(const Region& prepared, const Sizing& sizing,
                                    const MeshOptions& options,
                                    const detail::MesherTestSwitches& switches, const Context& ctx,
                                    MeshStats& stats) {
  const double h = sizing.h;
  stats.size = h;
  stats.n_boundary_segments = prepared.n_points();
  // The boundary's R-tree and the size field are made again for each round rather than
  // held while its mesh is cleaned up and smoothed (11 MB of the Gulf of Mexico's 2 km
  // peak; they take milliseconds to build).
  std::optional<detail::BoundaryIndex> index(std::in_place, prepared);
  Stopwatch clock;
  ctx.progress("meshing: points", 0.0);
  std::optional<detail::SizeField> size(std::in_place, prepared, sizing);
  auto ensure_index_and_size = [&] {
    if (!index) index.emplace(prepared);
    if (!size) size.emplace(prepared, sizing);
  };
  // The smallest SJ accepted: 1e-3, or less where the boundary itself has a sharper corner
  // (a quad at a 0.05° tip cannot do better than sin 0.05°).
  double sj_floor = 1e-3;
  // Boundary corners too sharp for the soft target (below): no refinement can lift a quad
  // there above it.
  constexpr double kSoftSj = 0.2;
  std::vector<std::uint8_t> sharp(prepared.points.size(), 0);
  for (std::int64_t r = 0; r < prepared.n_rings(); ++r) {
    const auto b = prepared.ring_start[r], e = prepared.ring_start[r + 1];
    for (auto i = b; i < e; ++i) {
      const Point p = prepared.points[i];
      const Point u = prepared.points[prepared.next_in_ring(r, i)] - p;
      const Point w = prepared.points[i == b ? e - 1 : i - 1] - p;
      const double c = cross(u, w) / (length(u) * length(w));  // sin of the interior angle
      if (c > 0 && dot(u, w) > 0) sj_floor = std::min(sj_floor, 0.5 * c);
      sharp[i] = c < kSoftSj && dot(u, w) > 0;
    }
  }
  sj_floor = std::max(sj_floor, 1e-12);
  // Quad q of the current mesh has a corner there (boundary vertices keep their ids).
  QuadMesh mesh, best;
  auto at_sharp_corner = [&](std::size_t q) {
    for (auto i : mesh.quads[q])
      if (i < static_cast<std::int64_t>(sharp.size()) && sharp[i]) return true;
    return false;
  };
  // Step 7 from kMendFromPoints points (boundary and interior): below, a whole round costs
  // less than the patches' own rounds (60 random star polygons of 1 000 to 2 000 quads took
  // 11.3 s with patches, 3.2 s with whole rounds).
  constexpr std::int64_t kMendFromPoints = std::int64_t{1} << 13;
  bool mend_spots = false;  // set once the interior points are known
  // Step 2, the interior points: a function of the prepared boundary, h and the size field only,
  // so a later round can make them again instead of holding them beside the mesh.
  // A shared lattice at another spacing than h would not be the mesher's lattice.
  const LatticeFrame* shared_frame =
      options.lattice_frame && options.lattice_frame->h == h ? &*options.lattice_frame : nullptr;
  auto make_interior = [&](detail::LatticeOut* lattice_out) {
    if (switches.force_fallback) return std::vector<Point>{};
    auto pts = detail::place_interior_points(
        prepared, h, options.boundary_rows, *index, *size, lattice_out, options.graded_rows,
        shared_frame, &options.rowless_vertices, options.lattice_phase_from_sides);
    const auto graded = detail::refine_points(prepared, pts, *size, *index);
    pts.insert(pts.end(), graded.begin(), graded.end());
    return pts;
  };
  detail::LatticeOut lattice;
  auto interior = make_interior(&lattice);
  stats.interior_points = static_cast<std::int64_t>(interior.size());
  mend_spots =
      options.mend_patches && prepared.n_points() + stats.interior_points >= kMendFromPoints;
  interior.shrink_to_fit();
  lattice.index.resize(interior.size(), detail::kNotLattice);
  lattice.index.shrink_to_fit();
  const bool use_core = !switches.force_fallback && !switches.full_triangulation;
  if (!use_core) lattice = {};
  detail::trim_heap(prepared.n_points() + stats.interior_points,
                    options.trim_heap_points);  // the placement's hash and
  // R-tree queries, before the CDT
  stats.t_points = clock.seconds();
  // The rounds of steps 3 to 7. Triangulate, pair, close; where the closure or the final check
  // fails, refine the triangulation there (centroids of the cells at fault) and go again. A valid
  // mesh with quads below the soft target (SJ 0.2, away from sharp boundary corners) is kept, and
  // up to kSoftRounds rounds refine around those quads (kSoftRoundsNearMiss when the best is within
  // 10 % of the target: a Gulf of Mexico part at k = 64 went 0.193, 0.189, 0.190, 0.209, where a
  // worst quad far below it seldom moves); the best valid mesh (by its minimum SJ) is the result,
  // so the soft rounds can never make a region fail.
  std::vector<Point> points = std::move(interior);
  std::vector<Point> added;  // every round's refinement points, in order
  bool points_released = false;
  auto restore_points = [&] {  // and the R-tree and size field (every round starts here)
    ensure_index_and_size();
    if (!points_released) return;
    // The same points in the same order as the first time, and the same lattice indices.
    lattice = {};
    points = make_interior(&lattice);
    lattice.index.resize(points.size(), detail::kNotLattice);
    points.insert(points.end(), added.begin(), added.end());
    points_released = false;
  };
  std::vector<std::array<std::int64_t, 4>> quads;
  detail::MixedMesh mixed;
  double best_min = -INFINITY;
  bool have_best = false;
  // A large best mesh is held only when no round follows it. Before a soft round it is
  // dropped and, should no later round beat it, made again from its points (the first
  // best_n_points of them: a round is a function of its points), in a replay round: held
  // beside the next round's triangulation it was the Gulf of Mexico's peak (36 MB of 144).
  // A small one (below kHoldBestVertices) is held, which costs less than a round.
  constexpr std::int64_t kHoldBestVertices = std::int64_t{1} << 18;
  bool best_held = false, replaying = false;
  std::size_t best_n_points = 0;
  std::int64_t best_fallback_fronts = 0;
  constexpr int kMaxRefinements = 8, kSoftRounds = 2, kSoftRoundsNearMiss = 4;
  // Step 3b on the current points (the same core and band for the same points).
  auto settle = [&] {
    lattice.index.resize(points.size(), detail::kNotLattice);
    return settle_core(prepared, points, lattice, *index, *size, options.trim_heap_points, ctx);
  };
  auto start_replay = [&] {
    replaying = true;
    restore_points();
    points.resize(best_n_points);
    added.resize(best_n_points - static_cast<std::size_t>(stats.interior_points));
    ++stats.refinements;  // the replay is a round of its own
  };
  int soft_rounds = 0;
  // Whether a round has mended its quads below the soft target (step 7), whether this one
  // did, and whether the best round did (its replay must do the same).
  bool soft_mend_tried = false, round_soft_mended = false, best_soft_mended = false;
  for (int attempt = 0;; ++attempt) {
    round_soft_mended = false;
    clock = Stopwatch();
    ctx.progress("meshing: triangulation", 0.2);
    // The lattice's core (step 3b), in every round: its cells are quads without the
    // triangulation, which gets only the band around it (see settle_core); the points of
    // earlier rounds' refinement are not lattice points, so no core cell holds one.
    restore_points();
    CoreSplit core;
    if (use_core) {
      core = settle();
      // The core's search arrays, before the pairing's.
      detail::trim_heap(static_cast<std::int64_t>(points.size()), options.trim_heap_points);
    }
    const std::int64_t n_loop = core.n_loop, n_band = core.n_band;
    const auto n_points = points.size();
    const bool with_core = !core.quads.empty();
    // Step 3 (the band's triangulation was made with the core). Without the core the points are
    // moved in (not held twice beside the CDT) and read back after the closure, which leaves them
    // in place at the front of mixed.xy.
    auto triangulation =
        with_core ? std::move(core.band)
                  : detail::triangulate(prepared, std::move(points), options.trim_heap_points);
    stats.triangles = static_cast<std::int64_t>(triangulation.tri.size());
    stats.t_triangulate += clock.seconds();
    clock = Stopwatch();
    ctx.progress("meshing: fronts", 0.5);
    // Step 4. With force_fallback nothing is paired: every triangle goes through the closure.
    mixed = detail::merge_triangles(std::move(triangulation), switches.force_fallback ? 2.0 : 0.3);
    stats.leftover_triangles = mixed.n_triangles();
    detail::trim_heap(static_cast<std::int64_t>(n_points),
                      options.trim_heap_points);  // the triangulation and
    // the candidates, before the closure
    stats.t_pair += clock.seconds();
    clock = Stopwatch();
    std::vector<Point> trouble;  // step 5
    std::int64_t closed = 0;
    const bool closed_all = detail::close_triangles(mixed, quads, closed, trouble, mend_spots);
    stats.t_close += clock.seconds();
    // The cells and their links are not needed once the closure is done (the quads are
    // made, or it failed): freed before the core's quads and the mesh are added beside
    // them (they were the Gulf of Mexico's peak at 2 km); the points stay.
    detail::release(mixed.cells);
    detail::release(mixed.link);
    detail::trim_heap(static_cast<std::int64_t>(n_points), options.trim_heap_points);
    if (!with_core) {
      const auto first_point = mixed.xy.begin() + prepared.n_points();
      points.assign(first_point, first_point + static_cast<std::ptrdiff_t>(n_points));
    }
    std::vector<Point> spots = trouble;  // where it failed (for the log)
    std::string why = "closure failed";
    if (closed_all && with_core) {
      // The core's quads: loop points are at the band's boundary (after the region's),
      // inside points go after everything the closure added.
      const auto n_b = prepared.n_points();
      const auto base = static_cast<std::int64_t>(mixed.xy.size());
      mixed.xy.resize(base + static_cast<std::int64_t>(points.size()) - n_loop - n_band);
      for (std::size_t v = 0; v < points.size(); ++v)
        if (core.place[v] >= n_loop + n_band)
          mixed.xy[base + core.place[v] - n_loop - n_band] = points[v];
      quads.reserve(quads.size() + core.quads.size());  // one allocation, not a doubling
      for (const auto& c : core.quads) {
        std::array<std::int64_t, 4> q{};
        for (int k = 0; k < 4; ++k)
          q[k] = c[k] < n_loop ? n_b + c[k] : base + (c[k] - n_loop - n_band);
        quads.push_back(q);
      }
    }
    // A later round (refinement, soft rounds; rare since step 7) makes the points and
    // their lattice indices again rather than hold them while the mesh is cleaned up and
    // smoothed (12 MB of the Gulf of Mexico's peak at 2 km; where the size field is graded
    // that costs a refinement, half a second there).
    core = {};
    if (with_core) {
      std::vector<Point>().swap(points);
      detail::release(lattice.index);
      points_released = true;
    }
    if (closed_all) {
      // The R-tree and the size field go first: the assembly is the Gulf of Mexico's peak.
      index.reset();
      size.reset();
      mesh = assemble(prepared, std::move(mixed.xy), std::move(quads));
      mixed = {};
      detail::trim_heap(mesh.n_vertices(), options.trim_heap_points);
      ctx.progress("meshing: smoothing", 0.8);
      clock = Stopwatch();
      // The guarantee: no quad with SJ <= 0 leaves the mesher. Checked before the global
      // smoothing (which never lowers the minimum below min(it, 0.5)), so that a round that
      // must refine again does not pay for it.
      // Step 6a, then a first pass of 6b's optimisation.
      stats.edge_rotations = rotate_edges(mesh, 6);
      stats.edge_rotations += clean_topology(mesh, 4);
      detail::trim_heap(mesh.n_vertices(),
                        options.trim_heap_points);  // the clean-up's lists and journal
      stats.smoothing_moves = optimize_quads(mesh, 0.5, 4);
      auto sj = scaled_jacobians(mesh);
      // Step 7: the quads below `below` (and not at a corner too sharp for it) meshed again
      // in patches, two vertex rings around them, then four; what is left goes to a round.
      auto mend = [&](auto&& is_bad, double below) {
        if (!mend_spots) return;
        for (const int rings : {2, 4}) {
          std::vector<std::int64_t> seeds;
          for (std::size_t q = 0; q < sj.size(); ++q)
            if (is_bad(q)) seeds.push_back(static_cast<std::int64_t>(q));
          if (seeds.empty()) return;
          const auto figures =
              detail::mend_quads(mesh, seeds, rings, prepared.source, sizing, options);
          ctx.log(fmt::format(
              "mesher: {}: {} quads below SJ {}: {} of {} patches ({} rings) "
              "meshed again",
              prepared.source, seeds.size(), below, figures.replaced, figures.patches, rings));
          stats.mended_patches += figures.replaced;
          if (figures.replaced == 0) continue;
          detail::release(sj);
          detail::trim_heap(mesh.n_vertices(), options.trim_heap_points);  // the patches' arrays
          sj = scaled_jacobians(mesh);
        }
      };
      mend([&](std::size_t q) { return !(sj[q] > sj_floor); }, sj_floor);
      for (std::size_t q = 0; q < sj.size(); ++q)
        if (!(sj[q] > sj_floor))
          for (auto v : mesh.quads[q]) trouble.push_back(mesh.coords[v]);
      double sj_min = INFINITY;
      if (trouble.empty()) {
        // Steps 6b and 6c.
        stats.smoothing_moves += smooth_mesh(mesh, options.smoothing_iterations);
        stats.smoothing_moves += optimize_quads(mesh, 0.5, 4);
        stats.smoothing_moves += optimize_quads_jointly(mesh, 0.5);
        detail::trim_heap(mesh.n_vertices(),
                          options.trim_heap_points);  // the smoothing's arrays, before the repair's
        // Step 6d: what moving vertices cannot lift (all-boundary quads, flat boundary vertices
        // one quad covers), local re-pairing and refinement can, before a soft round.
        stats.edge_rotations += detail::repair_quads(mesh, kSoftSj, 4);
        sj = scaled_jacobians(mesh);
        // Once per region (and again in the replay of the round that did it): a patch that
        // its own rounds could not lift will not lift in a later round's mesh either, and
        // each try costs the patch's rounds (the random star polygons ran past ctest's 600 s).
        const bool soft_mend = replaying ? best_soft_mended : !soft_mend_tried;
        if (soft_mend) {
          mend([&](std::size_t q) { return sj[q] < kSoftSj && !at_sharp_corner(q); }, kSoftSj);
          soft_mend_tried = round_soft_mended = true;
        }
        for (const double x : sj) sj_min = std::min(sj_min, x);
      }
      stats.t_smooth += clock.seconds();
      why = "a quad below the SJ floor";
      if (trouble.empty()) {
        const bool near_miss = std::max(best_min, sj_min) >= 0.9 * kSoftSj;
        if (soft_rounds < (near_miss ? kSoftRoundsNearMiss : kSoftRounds) &&
            !switches.force_fallback && !replaying)
          for (std::size_t q = 0; q < sj.size(); ++q) {
            if (!(sj[q] < kSoftSj) || at_sharp_corner(q)) continue;
            // One point inside the quad: a boundary vertex that the quad alone covers (a
            // flat corner, a strip one quad wide) gets a second quad.
            Point c{};
            for (auto i : mesh.quads[q]) c = c + 0.25 * mesh.coords[i];
            trouble.push_back(c);
          }
        if (replaying && sj_min != best_min)  // a round is a function of its points: a bug
          ctx.log(fmt::format("mesher: {}: the best round made again has SJ min {} (was {})",
                              prepared.source, sj_min, best_min));
        if (replaying || !have_best || sj_min > best_min) {
          best_min = sj_min;
          have_best = true;
          best_held = (trouble.empty() || mesh.n_vertices() < kHoldBestVertices) &&
                      (replaying || !switches.replay_best_round);
          // (points may be released by now: counted from what makes them again)
          best_n_points = static_cast<std::size_t>(stats.interior_points) + added.size();
          best_fallback_fronts = closed;
          best_soft_mended = round_soft_mended;
          best = best_held ? std::move(mesh) : QuadMesh{};
          mesh = QuadMesh{};
        }
        if (trouble.empty()) {
          if (best_held) break;
          start_replay();
          continue;
        }
        ++soft_rounds;
        why = fmt::format("quads below the soft target (a valid mesh, SJ min {:.4f}{})", sj_min,
                          sj_min >= best_min ? ", the best so far" : "");
        spots = trouble;
      } else {
        spots = trouble;
        // The triangulation went into the pairing (it is not kept through the closure and
        // the smoothing, where it would add to the peak): made again, from the same points
        // (the same triangles), only in this rare round. The failed mesh goes first. With
        // the core, only its band (the same core and band as this round's): a triangulation
        // of every point was the peak of the Gulf of Mexico at 2 km, three rounds of five.
        mesh = QuadMesh{};
        mixed = {};  // the failed closure's points and quads, not held beside it
        detail::release(quads);
        const Stopwatch again;
        restore_points();
        std::vector<Point> near;
        if (with_core) near = triangles_near(settle().band, trouble, *size);
        // No band triangle near the spots (a quad of the core itself): every point's.
        if (near.empty())
          near = triangles_near(detail::triangulate(prepared, points, options.trim_heap_points),
                                trouble, *size);
        stats.t_triangulate += again.seconds();
        trouble = std::move(near);
      }
    }
    if (replaying)
      throw InternalError(fmt::format("mesher: {}: the best round, made again, came out different",
                                      prepared.source));
    if (attempt == kMaxRefinements + soft_rounds) {
      if (have_best) {
        if (best_held) break;
        start_replay();
        continue;
      }
      throw InternalError(fmt::format("mesher: {} could not be closed after {} refinements",
                                      prepared.source, kMaxRefinements));
    }
    ++stats.refinements;
    // A spot may be reported twice in one round.
    const auto point_before = [](Point a, Point b) { return a.x != b.x ? a.x < b.x : a.y < b.y; };
    std::sort(trouble.begin(), trouble.end(), point_before);
    trouble.erase(std::unique(trouble.begin(), trouble.end()), trouble.end());
    ctx.log(fmt::format(
        "mesher: {}: {} at {} spots{} with {} interior points; refinement {} adds {}",
        prepared.source, why, spots.size(),
        spots.empty() ? std::string()
                      : fmt::format(" (first ({:.2f}, {:.2f}))", spots[0].x, spots[0].y),
        points.size(), attempt + 1, trouble.size()));
    restore_points();
    // A point already there would make the triangulation fail: after step 7 a quad's
    // centroid (a soft round's point) can be a point of the round (a lattice point that a
    // patch's quads surround).
    // Each point looked up among the (sorted) new ones, which are few.
    std::vector<std::uint8_t> there(trouble.size(), 0);
    const auto mark = [&](Point p) {
      const auto it = std::lower_bound(trouble.begin(), trouble.end(), p, point_before);
      if (it != trouble.end() && *it == p) there[it - trouble.begin()] = 1;
    };
    for (const Point p : points) mark(p);
    for (const Point p : prepared.points) mark(p);
    std::size_t kept = 0;
    for (std::size_t i = 0; i < trouble.size(); ++i)
      if (!there[i]) trouble[kept++] = trouble[i];
    trouble.resize(kept);
    points.insert(points.end(), trouble.begin(), trouble.end());
    added.insert(added.end(), trouble.begin(), trouble.end());
  }
  mesh = std::move(best);
  best = QuadMesh{};
  stats.fallback_fronts = best_fallback_fronts;
  stats.t_check = clock.seconds();
  return mesh;
}

}  // namespace

QuadMesh detail::mesh_prepared_region_with(const Region& prepared, const Sizing& sizing,
                                           const MeshOptions& options,
                                           const MesherTestSwitches& switches, const Context& ctx,
                                           MeshStats& stats) {
  QuadMesh mesh;
  const MeshStats before = stats;
  try {
    mesh = mesh_prepared_region_steps(prepared, sizing, options, switches, ctx, stats);
  } catch (const InternalError& e) {
    // Rows at a graded field's local size are the better start, but where they leave a
    // front the closure cannot close (the Gulf of Mexico graded 200 m - 10 km, -k 64, one
    // part), the region is meshed again with rows only where the size is h, as before
    // rows followed the field.
    if (sizing.uniform() || !options.graded_rows) throw;
    ctx.log(fmt::format("{}; meshed again without rows in the graded zone", e.what()));
    stats = before;
    MeshOptions plain = options;
    plain.graded_rows = false;
    mesh = mesh_prepared_region_steps(prepared, sizing, plain, switches, ctx, stats);
  }
  // The steps' freed pages (their points, R-tree and size field included, freed on their
  // return), before the caller's checks.
  detail::trim_heap(mesh.n_vertices(), options.trim_heap_points);
  ctx.progress("meshing", 1.0);
  return mesh;
}
QuadMesh mesh_prepared_region(const Region& prepared, const Sizing& sizing,
                              const MeshOptions& options, const Context& ctx, MeshStats& stats) {
  return detail::mesh_prepared_region_with(prepared, sizing, options, {}, ctx, stats);
}

QuadMesh mesh_prepared_region(const PreparedRegion& prepared, const MeshOptions& options,
                              const Context& ctx, MeshStats& stats) {
  return mesh_prepared_region(prepared.region, prepared.sizing, options, ctx, stats);
}

QuadMesh mesh_region(const Region& region, const MeshOptions& options, const Context& ctx,
                     MeshStats& stats) {
  return mesh_prepared_region(prepare_boundary(region, options, stats), options, ctx, stats);
}

}  // namespace paraquad
