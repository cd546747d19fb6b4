// Fidelity to the input region (SPEC §2 "Fidelity", quadmesh/fidelity.hpp): every boundary
// vertex of a partitioned mesh on the input boundary (separator ends and parity splits
// included), and the fidelity measure on a comb whose slots a coarse mesh closes.
#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/mesh_partitioned.hpp"
#include "quadmesh/boundary_index.hpp"
#include "quadmesh/fidelity.hpp"
#include "quadmesh/mesher.hpp"
#include "quadmesh/quality.hpp"
#include "region/builtin.hpp"
#include "region/validate.hpp"
#include "sizing/size_field.hpp"
#include "../support/gulf.hpp"

namespace paraquad {
namespace {

/// The largest distance from a vertex of `mesh`'s boundary to the segments of `input`, by
/// brute force (independent of the fidelity module), and the count farther than `tol`.
std::int64_t vertices_off(const QuadMesh& mesh, const Region& input, double tol, double& worst) {
  std::vector<std::uint8_t> on(mesh.coords.size(), 0);
  for (const auto& e : mesh.boundary_edges) on[e[0]] = on[e[1]] = 1;
  std::int64_t off = 0;
  worst = 0.0;
  for (std::size_t v = 0; v < on.size(); ++v) {
    if (!on[v]) continue;
    double d = INFINITY;
    for (std::int64_t r = 0; r < input.n_rings(); ++r)
      for (auto i = input.ring_start[r]; i < input.ring_start[r + 1]; ++i)
        d = std::min(d, point_segment_distance(mesh.coords[v], input.points[i],
                                               input.points[input.next_in_ring(r, i)]));
    worst = std::max(worst, d);
    off += d > tol;
  }
  return off;
}

double diagonal(const Region& r) {
  const Box b = region_bounds(r);
  return std::hypot(b.width(), b.height());
}

// The pipe at h = 10, resampled, k = 16 and 64: separator ends used to sit on the prepared
// chords (5 and 22 vertices off the input, up to 0.07) and parity splits at chord midpoints.
TEST(Fidelity, SeparatorEndsOnInputBoundary) {
  Region pipe = make_builtin("builtin:pipe");
  validate_region(pipe, Context{});
  const double tol = 1e-9 * diagonal(pipe);
  for (const int k : {16, 64}) {
    PipelineOptions o;
    o.mesh.size = 10;
    o.mesh.resample = true;
    o.partition.k = k;
    Context ctx;
    ctx.threads = 2;
    const PipelineResult r = mesh_partitioned(pipe, o, ctx);
    const MeshQuality q = assess_quality(r.mesh, &r.prepared);
    EXPECT_TRUE(q.valid) << "k = " << k << ": " << (q.problems.empty() ? "" : q.problems[0]);
    double worst = 0;
    EXPECT_EQ(vertices_off(r.mesh, pipe, tol, worst), 0) << "k = " << k << ", worst " << worst;
    EXPECT_GT(r.subregions.boundary_points_added, 0) << "k = " << k;
    EXPECT_EQ(r.subregions.ends_off_input, 0) << "k = " << k;
    const Fidelity f = measure_fidelity(pipe, mesh_boundary_region(r.mesh), r.sizing);
    EXPECT_EQ(f.boundary_vertices_off_input, 0) << "k = " << k;
    EXPECT_LE(f.max_vertex_distance, tol) << "k = " << k;
    // The prepared region the mesh was checked against is its boundary: the same figures.
    const Fidelity g = measure_fidelity(pipe, r.prepared, r.sizing);
    EXPECT_EQ(g.boundary_vertices_off_input, 0);
    EXPECT_NEAR(g.hausdorff, f.hausdorff, 1e-9 * f.hausdorff) << "k = " << k;
    EXPECT_NEAR(g.area_mesh, f.area_mesh, 1e-9 * f.area_mesh) << "k = " << k;
    EXPECT_EQ(f.rings_dropped_count, 0);
    EXPECT_EQ(f.features_closed_count, 0) << "k = " << k;
  }
}

// Regression (graded Gulf of Mexico, 200 m to 10 km, k = 64: one separator end left 20.6 m
// off the input, failing the independent checker): an end on a prepared chord whose move onto
// the input ring went sideways, away from the chord's end 32.8 m along, was refused because
// the move exceeded half that distance. Graded 1 000 m to 20 km, k = 64, one end was left off
// the same way; now every end is moved and every boundary vertex lies on the input.
TEST(Fidelity, GradedGulfSeparatorEndsOnInput) {
  const Region gulf = test::gulf_region();
  SizeRules rules;
  rules.h_min = 1000;
  rules.h_max = 20000;
  PipelineOptions o;
  o.partition.k = 64;
  o.mesh.size_field = build_size_field(gulf, rules, Context{});
  Context ctx;
  ctx.threads = 2;
  const PipelineResult r = mesh_partitioned(gulf, o, ctx);
  EXPECT_TRUE(assess_quality(r.mesh, &r.prepared).valid);
  EXPECT_GT(r.subregions.boundary_points_added, 0);
  EXPECT_EQ(r.subregions.ends_off_input, 0);
  const Fidelity f = measure_fidelity(gulf, mesh_boundary_region(r.mesh), r.sizing);
  EXPECT_EQ(f.boundary_vertices_off_input, 0);
  EXPECT_LE(f.max_vertex_distance, 1e-9 * diagonal(gulf));
}

/// A 200 × 10 band with `slots` channels `width` wide and 20 deep on its top side, evenly
/// spaced (the comb: 200 slots 0.1 wide, 2 400 in area).
Region comb(int slots, double width) {
  Region r;
  r.source = "comb";
  r.begin_ring(false);
  r.add_point({0, 0});
  r.add_point({200, 0});
  r.add_point({200, 10});
  const double pitch = 200.0 / slots;
  for (int i = slots - 1; i >= 0; --i) {
    const double x = pitch * (i + 0.5);
    r.add_point({x + 0.5 * width, 10});
    r.add_point({x + 0.5 * width, 30});
    r.add_point({x - 0.5 * width, 30});
    r.add_point({x - 0.5 * width, 10});
  }
  r.add_point({0, 10});
  r.end_ring();
  validate_region(r, Context{});
  return r;
}

Fidelity mesh_and_measure(const Region& region, double size, QuadMesh* out = nullptr) {
  MeshOptions o;
  o.size = size;
  MeshStats stats;
  PreparedRegion p = prepare_boundary(region, o, stats);
  QuadMesh mesh = mesh_prepared_region(p, o, Context{}, stats);
  const Fidelity f = measure_fidelity(region, mesh_boundary_region(mesh), p.sizing);
  if (out) *out = std::move(mesh);
  return f;
}

// The comb at the default h (10.5): the mesh covers 2 311.4 of 2 400, every slot's
// bottom cut off by a chord: about 200 features closed, 0.1 wide.
TEST(Fidelity, CombAtDefaultSizeReportsTheClosedSlots) {
  const Region c = comb(200, 0.1);
  EXPECT_NEAR(region_area(c), 2400.0, 1e-9);
  const Fidelity f = mesh_and_measure(c, 0.0);
  EXPECT_NEAR(f.area_input, 2400.0, 1e-9);
  EXPECT_NEAR(f.area_difference, -88.6, 1.0);
  EXPECT_NEAR(f.area_relative_difference, -88.6 / 2400, 1.0 / 2400);
  EXPECT_GE(f.features_closed_count, 190);
  EXPECT_LE(f.features_closed_count, 210);
  EXPECT_NEAR(f.features_closed_area, 88.6, 1.0);
  ASSERT_FALSE(f.features_closed.empty());
  EXPECT_LE(f.features_closed.size(), 100u);
  for (const auto& x : f.features_closed) {
    EXPECT_TRUE(x.lost);
    EXPECT_NEAR(x.width, 0.1, 0.01);
    EXPECT_GT(x.location.y, 10.0);
  }
  EXPECT_GT(f.hausdorff, 4.0);
  EXPECT_GT(f.hausdorff_h, 0.4);
  EXPECT_EQ(f.boundary_vertices_off_input, 0);
  EXPECT_EQ(f.rings_dropped_count, 0);
}

// A comb with fewer, wider slots (20 slots 1 wide) at a size that resolves them (0.5):
// nothing closed, the area kept; at the default size the slots are closed again.
TEST(Fidelity, CombResolvedAtAFineSizeClosesNothing) {
  const Region c = comb(20, 1.0);
  const Fidelity fine = mesh_and_measure(c, 0.5);
  EXPECT_EQ(fine.features_closed_count, 0);
  EXPECT_NEAR(fine.area_relative_difference, 0.0, 1e-9);
  EXPECT_LE(fine.hausdorff, 1e-9 * diagonal(c) + fine.sample_spacing);
  EXPECT_EQ(fine.boundary_vertices_off_input, 0);
  const Fidelity coarse = mesh_and_measure(c, 0.0);
  EXPECT_GT(coarse.features_closed_count, 0);
  EXPECT_LT(coarse.area_difference, 0.0);
}

// The measure runs on the workers (issue 24): the same figures, bitwise, on 1, 2 and 3
// threads, on the comb whose ~200 closed slots exercise every pass.
TEST(Fidelity, SameFiguresOnOneTwoAndThreeThreads) {
  const Region c = comb(200, 0.1);
  MeshOptions o;
  MeshStats stats;
  PreparedRegion p = prepare_boundary(c, o, stats);
  const Region boundary = mesh_boundary_region(mesh_prepared_region(p, o, Context{}, stats));
  std::vector<Fidelity> f;
  for (const int threads : {1, 2, 3}) {
    FidelityOptions fo;
    fo.threads = threads;
    fo.max_listed = 1000;
    f.push_back(measure_fidelity(c, boundary, p.sizing, fo));
  }
  ASSERT_GE(f[0].features_closed_count, 190);
  for (std::size_t t = 1; t < f.size(); ++t) {
    EXPECT_EQ(f[t].hausdorff, f[0].hausdorff);
    EXPECT_EQ(f[t].hausdorff_h, f[0].hausdorff_h);
    EXPECT_EQ(f[t].mesh_to_input, f[0].mesh_to_input);
    EXPECT_EQ(f[t].input_to_mesh, f[0].input_to_mesh);
    EXPECT_EQ(f[t].max_vertex_distance, f[0].max_vertex_distance);
    EXPECT_EQ(f[t].boundary_vertices, f[0].boundary_vertices);
    EXPECT_EQ(f[t].features_closed_count, f[0].features_closed_count);
    EXPECT_EQ(f[t].features_closed_area, f[0].features_closed_area);
    ASSERT_EQ(f[t].features_closed.size(), f[0].features_closed.size());
    for (std::size_t i = 0; i < f[0].features_closed.size(); ++i) {
      EXPECT_EQ(f[t].features_closed[i].location.x, f[0].features_closed[i].location.x);
      EXPECT_EQ(f[t].features_closed[i].area, f[0].features_closed[i].area);
    }
    ASSERT_EQ(f[t].rings.size(), f[0].rings.size());
    for (std::size_t r = 0; r < f[0].rings.size(); ++r)
      EXPECT_EQ(f[t].rings[r].hausdorff, f[0].rings[r].hausdorff);
  }
}

// An island smaller than anything the mesh keeps, measured against a mesh without it.
TEST(Fidelity, ARingNoLoopFollowsIsListedAsDropped) {
  Region r;
  r.begin_ring(false);
  for (const Point p : {Point{0, 0}, Point{10, 0}, Point{10, 10}, Point{0, 10}}) r.add_point(p);
  r.end_ring();
  r.begin_ring(true);
  for (const Point p : {Point{5, 5}, Point{5, 5.1}, Point{5.1, 5.1}, Point{5.1, 5}}) r.add_point(p);
  r.end_ring();
  validate_region(r, Context{});
  Region outer;
  outer.begin_ring(false);
  for (auto i = r.ring_start[0]; i < r.ring_start[1]; ++i) outer.add_point(r.points[i]);
  outer.end_ring();
  Sizing s;
  s.h = 1.0;
  const Fidelity f = measure_fidelity(r, outer, s);
  ASSERT_EQ(f.rings_dropped_count, 1);
  EXPECT_EQ(f.rings_dropped[0].ring, 1);
  EXPECT_NEAR(f.rings_dropped[0].area, 0.01, 1e-12);
  EXPECT_NEAR(f.area_difference, 0.01, 1e-12);
  EXPECT_NEAR(f.hausdorff, 5.0, 1e-12);  // the hole's corner (5, 5) from the square's sides
  EXPECT_EQ(f.boundary_vertices_off_input, 0);
}

}  // namespace
}  // namespace paraquad
