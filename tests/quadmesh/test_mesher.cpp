// Property tests of the quad mesher (quadmesh/mesher.hpp): for every mesh produced,
//   - assess_quality(mesh, &prepared) is valid (SPEC §2), all-quad, nothing inverted,
//     min SJ > 0;
//   - the mesh boundary is exactly the prepared boundary: as many boundary edges as prepared
//     segments, every prepared segment a boundary edge with the domain on its left, and the
//     prepared points are mesh vertices 0 .. n-1, bitwise;
//   - the prepared boundary has an even number of segments per connected component.
// Cases: a few hundred random star polygons with random star holes (fixed seeds), hard
// shapes (narrow channels, islands, spikes, slits, annuli, combs, spirals, several
// components), the forced fallback, the built-in shapes (validity and determinism), and the
// boundary preparation itself. Failures found are kept as MesherRegression.* tests with the
// shrunk region.
//
// Shrinking: PARAQUAD_MESHER_SHRINK=1 makes the random test shrink the first failure of every
// kind (delete holes, delete vertices, round coordinates while the failure persists) and
// print the result as C++ for a regression test.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "../support/random_regions.hpp"
#include "core/context.hpp"
#include "core/error.hpp"
#include "poly_reader.hpp"
#include "quadmesh/mesher.hpp"
#include "quadmesh/mesher_detail.hpp"
#include "quadmesh/quality.hpp"
#include "region/builtin.hpp"
#include "region/region.hpp"
#include "region/validate.hpp"

namespace paraquad {
namespace {

constexpr double kPi = std::numbers::pi;

// ---------------------------------------------------------------------------------------
// Shapes: rings as plain point lists, turned into validated regions.

using testing::Ring;  // tests/support/random_regions.hpp
using testing::Shape;
using testing::to_region;
using testing::validated;

/// The closed polyline through `corners`, every side cut into round(len / h) (>= 1) equal
/// pieces; corners stay vertices.
std::vector<Point> polyline(const std::vector<Point>& corners, double h) {
  std::vector<Point> out;
  const auto n = corners.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Point a = corners[i], b = corners[(i + 1) % n];
    const auto parts = std::max<long>(1, std::lround(distance(a, b) / h));
    for (long j = 0; j < parts; ++j) out.push_back(a + (double(j) / double(parts)) * (b - a));
  }
  return out;
}

/// A circle of `n` segments.
std::vector<Point> circle(Point c, double r, int n, double phase = 0) {
  std::vector<Point> out;
  for (int i = 0; i < n; ++i) {
    const double a = phase + 2 * kPi * i / n;
    out.push_back({c.x + r * std::cos(a), c.y + r * std::sin(a)});
  }
  return out;
}

std::vector<Point> rect(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

/// C++ source for the shape, for a regression test.
std::string num(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

std::string as_cpp(const Shape& s) {
  std::ostringstream o;
  o << "Shape{\"" << s.name << "\", {\n";
  for (const auto& r : s.rings) {
    o << "  Ring{{";
    for (std::size_t i = 0; i < r.pts.size(); ++i)
      o << (i ? ", " : "") << "{" << num(r.pts[i].x) << ", " << num(r.pts[i].y) << "}";
    o << "}, " << (r.hole ? "true" : "false") << ", " << r.polygon << "},\n";
  }
  o << "}}";
  return o.str();
}

std::string describe(const MeshOptions& o) {
  std::ostringstream s;
  s << "size=" << num(o.size) << " resample=" << o.resample
    << " feature_angle_deg=" << o.feature_angle_deg << " boundary_rows=" << o.boundary_rows
    << " smoothing_iterations=" << o.smoothing_iterations;
  return s.str();
}

// ---------------------------------------------------------------------------------------
// The properties.

bool same_bits(Point a, Point b) {
  return std::bit_cast<std::uint64_t>(a.x) == std::bit_cast<std::uint64_t>(b.x) &&
         std::bit_cast<std::uint64_t>(a.y) == std::bit_cast<std::uint64_t>(b.y);
}

/// Connected component (outer ring) of every ring of a validated / prepared region.
std::vector<std::int64_t> component_of(const Region& r) {
  std::vector<std::int64_t> c(r.n_rings());
  for (std::int64_t k = 0; k < r.n_rings(); ++k) c[k] = r.ring_is_hole[k] ? r.ring_parent[k] : k;
  return c;
}

/// Problems of the prepared boundary: odd components.
std::vector<std::string> check_prepared(const Region& prepared) {
  std::vector<std::string> out;
  if (static_cast<std::int64_t>(prepared.ring_parent.size()) != prepared.n_rings()) {
    out.push_back("prepared: ring_parent has the wrong size");
    return out;
  }
  // The prepared boundary is itself a valid region, already normalised.
  Region copy = prepared;
  try {
    const auto summary = validate_region(copy, Context{});
    if (summary.repeated_points_removed || summary.rings_reversed)
      out.push_back(
          "prepared: validation removed " + std::to_string(summary.repeated_points_removed) +
          " repeated points and reversed " + std::to_string(summary.rings_reversed) + " rings");
    if (copy.ring_parent != prepared.ring_parent) out.push_back("prepared: ring nesting changed");
  } catch (const InputError& e) {
    out.push_back(std::string("prepared: not a valid region: ") + e.what());
  }
  const auto comp = component_of(prepared);
  std::map<std::int64_t, std::int64_t> count;
  for (std::int64_t r = 0; r < prepared.n_rings(); ++r) count[comp[r]] += prepared.ring_size(r);
  for (const auto& [c, n] : count)
    if (n % 2)
      out.push_back("prepared: component of ring " + std::to_string(c) + " has " +
                    std::to_string(n) + " segments (odd)");
  return out;
}

/// Every property of `mesh` against its prepared boundary; empty when all hold.
std::vector<std::string> check_mesh(const QuadMesh& mesh, const Region& prepared) {
  std::vector<std::string> out;
  const MeshQuality q = assess_quality(mesh, &prepared);
  if (!q.valid) {
    std::string s = "assess_quality: invalid:";
    for (const auto& p : q.problems) s += " [" + p + "]";
    out.push_back(s);
  }
  if (q.n_non_quads != 0) out.push_back("n_non_quads = " + std::to_string(q.n_non_quads));
  if (q.inverted != 0) out.push_back("inverted = " + std::to_string(q.inverted));
  if (!(q.sj_min > 0)) out.push_back("sj_min = " + std::to_string(q.sj_min));
  const auto n = prepared.n_points();
  if (q.n_boundary_edges != n)
    out.push_back("boundary edges = " + std::to_string(q.n_boundary_edges) +
                  ", prepared points = " + std::to_string(n));
  // Vertices 0 .. n-1 are the prepared boundary points, bit for bit.
  if (mesh.n_vertices() < n) {
    out.push_back("the mesh has fewer vertices than the prepared boundary");
  } else {
    std::int64_t moved = 0, first = -1;
    for (std::int64_t i = 0; i < n; ++i)
      if (!same_bits(mesh.coords[i], prepared.points[i])) {
        ++moved;
        if (first < 0) first = i;
      }
    if (moved)
      out.push_back(std::to_string(moved) + " prepared boundary points are not mesh vertices " +
                    "0..n-1 bitwise (first: " + std::to_string(first) + ")");
  }
  // Every prepared segment is an edge of exactly one quad, with the domain on its left.
  std::map<std::pair<std::int64_t, std::int64_t>, int> directed;
  for (const auto& v : mesh.quads)
    for (int k = 0; k < 4; ++k) ++directed[{v[k], v[(k + 1) % 4]}];
  std::int64_t missing = 0, first_missing = -1;
  for (std::int64_t r = 0; r < prepared.n_rings(); ++r)
    for (auto i = prepared.ring_start[r]; i < prepared.ring_start[r + 1]; ++i) {
      const auto j = prepared.next_in_ring(r, i);
      const auto it = directed.find({i, j});
      const bool ok = it != directed.end() && it->second == 1 && !directed.count({j, i});
      if (!ok) {
        ++missing;
        if (first_missing < 0) first_missing = i;
      }
    }
  if (missing)
    out.push_back(std::to_string(missing) + " prepared segments are not a boundary edge of the " +
                  "mesh (first: segment " + std::to_string(first_missing) + ")");
  return out;
}

/// The failure, with numbers masked, so that a shrunk case can be checked to fail "the same
/// way".
std::string mask_digits(const std::string& s) {
  auto digit = [&](std::size_t i) {
    return i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]));
  };
  std::string o;
  for (std::size_t i = 0; i < s.size();) {
    if (digit(i) || ((s[i] == '-' || s[i] == '.') && digit(i + 1))) {
      // A number: digits, '.', and an exponent.
      ++i;
      while (i < s.size()) {
        if (digit(i) || s[i] == '.')
          ++i;
        else if ((s[i] == 'e' || s[i] == 'E') &&
                 (digit(i + 1) || ((s[i + 1] == '-' || s[i + 1] == '+') && digit(i + 2))))
          i += 2;
        else
          break;
      }
      o += '#';
    } else {
      o += s[i++];
    }
  }
  return o;
}

struct Outcome {
  std::vector<std::string> failures;  ///< empty: every property holds
  std::string kind;                   ///< the first failure, numbers masked
  MeshStats stats;
  Region prepared;
  QuadMesh mesh;
  bool ok() const { return failures.empty(); }
  /// The mesher said it could not close the region (an InternalError) and returned nothing:
  /// a refusal, not an invalid mesh. Known on thin spikes and slivers (issue 3, open).
  bool refused() const { return kind.find("could not be closed after") != std::string::npos; }
};

/// Prepares, meshes (the public path's steps, with `switches`) and checks a validated region.
Outcome run_case(const Region& region, const MeshOptions& options,
                 const detail::MesherTestSwitches& switches = {}) {
  Outcome o;
  try {
    o.prepared = prepare_boundary(region, options, o.stats).region;
  } catch (const std::exception& e) {
    o.failures.push_back(std::string("prepare_boundary threw: ") + e.what());
    o.kind = mask_digits(o.failures[0]);
    return o;
  }
  o.failures = check_prepared(o.prepared);
  try {
    o.mesh = detail::mesh_prepared_region_with(o.prepared, settle_sizing(region, options.size),
                                               options, switches, Context{}, o.stats);
    for (auto& f : check_mesh(o.mesh, o.prepared)) o.failures.push_back(std::move(f));
  } catch (const InternalError& e) {
    o.failures.push_back(std::string("InternalError: ") + e.what());
  } catch (const std::exception& e) {
    o.failures.push_back(std::string("exception: ") + e.what());
  }
  if (!o.failures.empty()) o.kind = mask_digits(o.failures[0]);
  return o;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += "\n    " + x;
  return s;
}

// ---------------------------------------------------------------------------------------
// Shrinking: the smallest shape we can find that still fails the same way.

/// x rounded to k decimals (k < 0: to 10^-k), the nearest double to the decimal.
double round_to(double x, int k) {
  return k >= 0 ? std::round(x * std::pow(10.0, k)) / std::pow(10.0, k)
                : std::round(x / std::pow(10.0, -k)) * std::pow(10.0, -k);
}

/// Shrinks (shape, options) while it still fails with the same kind of failure: whole rings,
/// chunks of vertices, then coarser coordinates and a rounder size.
using FailurePredicate = std::function<bool(const Region&, const MeshOptions&)>;

std::pair<Shape, MeshOptions> shrink_while(Shape s, MeshOptions options,
                                           const FailurePredicate& still) {
  auto fails = [&](const Shape& c, const MeshOptions& o) {
    Region r;
    try {
      r = validated(c);
    } catch (const InputError&) {
      return false;
    }
    return still(r, o);
  };
  bool progress = true;
  while (progress) {
    progress = false;
    // Whole rings (never the last one).
    for (std::size_t k = 0; k < s.rings.size() && s.rings.size() > 1; ++k) {
      Shape c = s;
      c.rings.erase(c.rings.begin() + static_cast<long>(k));
      if (fails(c, options)) s = c, progress = true, --k;
    }
    // Vertices, in chunks of decreasing size.
    for (std::size_t k = 0; k < s.rings.size(); ++k)
      for (std::size_t chunk = std::max<std::size_t>(1, s.rings[k].pts.size() / 2);; chunk /= 2) {
        for (std::size_t i = 0; i + chunk <= s.rings[k].pts.size();) {
          if (s.rings[k].pts.size() - chunk < 3) break;
          Shape c = s;
          auto& p = c.rings[k].pts;
          p.erase(p.begin() + static_cast<long>(i), p.begin() + static_cast<long>(i + chunk));
          if (fails(c, options))
            s = c, progress = true;
          else
            i += chunk;
        }
        if (chunk <= 1) break;
      }
  }
  // Coarser coordinates (coarsest first) while it still fails.
  Box box;
  for (const auto& r : s.rings)
    for (auto p : r.pts) box.add(p);
  const double scale = std::max(box.width(), box.height());
  const int k0 = -static_cast<int>(std::floor(std::log10(scale)));
  for (int k = k0 + 1; k <= k0 + 8; ++k) {
    Shape c = s;
    for (auto& r : c.rings)
      for (auto& p : r.pts) p = {round_to(p.x, k), round_to(p.y, k)};
    if (fails(c, options)) {
      s = c;
      break;
    }
  }
  // A rounder size.
  if (options.size > 0) {
    const int e = static_cast<int>(std::floor(std::log10(options.size)));
    for (int digits = 1; digits <= 4; ++digits) {
      MeshOptions o = options;
      o.size = round_to(options.size, digits - 1 - e);
      if (fails(s, o)) {
        options = o;
        break;
      }
    }
  }
  return {s, options};
}

std::pair<Shape, MeshOptions> shrink(const Shape& s, const MeshOptions& options,
                                     const std::string& kind) {
  return shrink_while(s, options, [&](const Region& r, const MeshOptions& o) {
    const auto out = run_case(r, o);
    return !out.ok() && out.kind == kind;
  });
}

void print_shrunk(const Shape& shape, const MeshOptions& options, const std::string& kind) {
  const auto [small, small_options] = shrink(shape, options, kind);
  const Outcome so = run_case(validated(small), small_options);
  std::cout << "shrunk " << shape.name << " (" << describe(small_options)
            << "):" << joined(so.failures) << "\n"
            << as_cpp(small) << "\n";
}

/// Asserts every property for `shape` meshed with `options`; returns the outcome.
Outcome expect_valid(const Shape& shape, const MeshOptions& options,
                     const detail::MesherTestSwitches& switches = {}) {
  Region region;
  try {
    region = validated(shape);
  } catch (const InputError& e) {
    ADD_FAILURE() << shape.name << ": the test shape is not a valid region: " << e.what();
    return {};
  }
  Outcome o = run_case(region, options, switches);
  EXPECT_TRUE(o.ok()) << shape.name << " (" << describe(options) << "): " << joined(o.failures);
  if (!o.ok() && std::getenv("PARAQUAD_MESHER_SHRINK")) print_shrunk(shape, options, o.kind);
  return o;
}

// ---------------------------------------------------------------------------------------
// The checker itself catches what it must (so that a passing test means something).

TEST(MesherProperties, CheckerCatchesBrokenMeshes) {
  // A 4 x 4 grid of unit squares, its 16 boundary points first in ring order.
  const Region prepared =
      validated(Shape{"grid", {Ring{polyline(rect(0, 0, 4, 4), 1.0), false, 0}}});
  ASSERT_EQ(prepared.n_points(), 16);
  QuadMesh m;
  std::map<std::pair<int, int>, std::int64_t> id;
  for (const Point p : prepared.points) {
    id[{int(p.x), int(p.y)}] = m.n_vertices();
    m.coords.push_back(p);
  }
  for (int j = 1; j < 4; ++j)
    for (int i = 1; i < 4; ++i) {
      id[{i, j}] = m.n_vertices();
      m.coords.push_back({double(i), double(j)});
    }
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i)
      m.quads.push_back({id[{i, j}], id[{i + 1, j}], id[{i + 1, j + 1}], id[{i, j + 1}]});
  m.vertex_tag.assign(m.coords.size(), 0);
  m.quad_part.assign(m.quads.size(), 0);
  ASSERT_TRUE(check_mesh(m, prepared).empty()) << joined(check_mesh(m, prepared));

  QuadMesh moved = m;  // a boundary vertex one ulp off: not bitwise the prepared point
  moved.coords[5].y = std::nextafter(moved.coords[5].y, 1e9);
  EXPECT_FALSE(check_mesh(moved, prepared).empty());
  QuadMesh flipped = m;  // one quad clockwise
  std::swap(flipped.quads[5][1], flipped.quads[5][3]);
  EXPECT_FALSE(check_mesh(flipped, prepared).empty());
  QuadMesh holed = m;  // an interior quad missing: 4 more boundary edges
  holed.quads.erase(holed.quads.begin() + 5);
  EXPECT_FALSE(check_mesh(holed, prepared).empty());
  QuadMesh renumbered = m;  // boundary vertices not first
  std::swap(renumbered.coords[0], renumbered.coords[20]);
  for (auto& q : renumbered.quads)
    for (auto& v : q) v = v == 0 ? 20 : v == 20 ? 0 : v;
  EXPECT_FALSE(check_mesh(renumbered, prepared).empty());
  QuadMesh odd_region = m;
  Region odd = prepared;  // a prepared boundary with an odd component is reported
  odd.points.pop_back();
  odd.segment_tag.pop_back();
  odd.vertex_source.pop_back();
  --odd.ring_start.back();
  EXPECT_FALSE(check_prepared(odd).empty());
}

// ---------------------------------------------------------------------------------------
// Random star polygons with star holes (tests/support/random_regions.hpp).

struct RandomCase {
  Shape shape;
  MeshOptions options;
};

/// Case `seed`: a star outer ring (8..200 vertices), 0..6 star holes placed by rejection
/// (validate_region), a random size in [0.5, 2] x the mean segment length, sometimes
/// resampled; sometimes far from the origin or at another scale.
RandomCase random_case(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  RandomCase c;
  c.shape = testing::random_star_shape(rng, "random:" + std::to_string(seed));
  // Where and how large.
  const double where = u(rng);
  double scale = 1.0;
  Point offset{0, 0};
  if (where < 0.15)
    scale = 1000.0, offset = {500000.0, 2000000.0};  // projected metres
  else if (where < 0.25)
    scale = 1e-3;
  for (auto& r : c.shape.rings)
    for (auto& p : r.pts) p = offset + scale * p;
  const Region region = validated(c.shape);
  c.options.size = mean_segment_length(region) * std::exp(std::log(0.5) + u(rng) * std::log(4.0));
  c.options.resample = u(rng) < 0.3;
  return c;
}

/// How many random cases: PARAQUAD_MESHER_CASES overrides the default.
int random_case_count(int fallback) {
  if (const char* s = std::getenv("PARAQUAD_MESHER_CASES")) return std::max(1, std::atoi(s));
  return fallback;
}

TEST(MesherRandom, StarPolygonsWithHoles) {
  const int n_cases = random_case_count(400);
  const bool shrinking = std::getenv("PARAQUAD_MESHER_SHRINK") != nullptr;
  const auto t0 = std::chrono::steady_clock::now();
  int passed = 0, odd_totals = 0, with_holes = 0, resampled = 0;
  std::int64_t total_quads = 0;
  std::map<std::string, std::vector<std::uint64_t>> failures_by_kind;
  double slowest_secs = 0;
  std::string slowest;
  for (int k = 0; k < n_cases; ++k) {
    const std::uint64_t seed = 0x9a7a9ad0000ULL + static_cast<std::uint64_t>(k);
    const RandomCase c = random_case(seed);
    const Region region = validated(c.shape);
    odd_totals += region.n_points() % 2;
    with_holes += region.n_rings() > 1;
    resampled += c.options.resample;
    const auto tc = std::chrono::steady_clock::now();
    const Outcome o = run_case(region, c.options);
    const double case_secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - tc).count();
    if (case_secs > slowest_secs) slowest_secs = case_secs, slowest = c.shape.name;
    if (o.ok()) {
      ++passed;
      total_quads += o.mesh.n_quads();
      // Determinism on a subset: the same input gives the same mesh, bit for bit.
      if (k % 10 == 0) {
        MeshStats s2;
        const QuadMesh again = mesh_region(region, c.options, Context{}, s2);
        bool same = again.quads == o.mesh.quads && again.coords.size() == o.mesh.coords.size();
        for (std::size_t i = 0; same && i < again.coords.size(); ++i)
          same = same_bits(again.coords[i], o.mesh.coords[i]);
        EXPECT_TRUE(same) << c.shape.name << ": two runs differ";
      }
      continue;
    }
    auto& seen = failures_by_kind[o.kind];
    seen.push_back(seed);
    // The first three of each kind are shown in full.
    if (seen.size() <= 3 && !o.refused())
      ADD_FAILURE() << c.shape.name << " (" << region.n_points() << " points, " << region.n_rings()
                    << " rings; " << describe(c.options) << "):" << joined(o.failures);
    if (shrinking && seen.size() == 1) print_shrunk(c.shape, c.options, o.kind);
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "random mesher cases: " << n_cases << " run, " << passed << " passed (" << with_holes
            << " with holes, " << odd_totals << " with an odd segment total, " << resampled
            << " resampled; " << total_quads << " quads) in " << secs << " s\n";
  for (const auto& [kind, seeds] : failures_by_kind) {
    std::cout << "  failure kind x" << seeds.size() << ": " << kind << "\n    seeds:";
    for (std::size_t i = 0; i < std::min<std::size_t>(seeds.size(), 8); ++i)
      std::cout << " 0x" << std::hex << seeds[i] << std::dec;
    std::cout << "\n";
  }
  // Every mesh the mesher returns is valid: any other failure fails the test. Refusals
  // (the mesher's own InternalError on spikes and slivers it cannot close yet) are held
  // under a ceiling that may only go down as the closure improves (issue 3).
  int refused = 0;
  for (const auto& [kind, seeds] : failures_by_kind)
    if (kind.find("could not be closed after") != std::string::npos)
      refused += static_cast<int>(seeds.size());
  // 58 of 400 before the size field and the closure fixes (issue 3), 5 after, 4 with the
  // local feature size in boundary preparation and the canonical triangle order, 0 with
  // sharp tips blunted when resampling and repair_quads (the ceiling keeps a margin of 1).
  const int kMaxRefusals = (n_cases + 399) / 400;
  EXPECT_EQ(passed + refused, n_cases)
      << n_cases - passed - refused << " random cases gave an invalid mesh or another error";
  EXPECT_LE(refused, kMaxRefusals) << "refusals rose above the ceiling";
  std::cout << "slowest case: " << slowest_secs << " s (" << slowest << ")\n";
}

// ---------------------------------------------------------------------------------------
// Hard shapes. Model size h = 1 throughout, boundaries sampled at about h.

MeshOptions with_size(double h, bool resample = false) {
  MeshOptions o;
  o.size = h;
  o.resample = resample;
  return o;
}

/// Two 10 x 10 squares joined by a corridor of width w and length 6 (at mid height).
Shape narrow_channel(double w) {
  const double y0 = 5 - 0.5 * w, y1 = 5 + 0.5 * w;
  return {"channel:w=" + std::to_string(w),
          {{polyline({{0, 0},
                      {10, 0},
                      {10, y0},
                      {16, y0},
                      {16, 0},
                      {26, 0},
                      {26, 10},
                      {16, 10},
                      {16, y1},
                      {10, y1},
                      {10, 10},
                      {0, 10}},
                     1.0),
            false}}};
}

/// A 20 x 20 square with small islands (holes) a few h wide: squares, triangles, circles.
Shape islands() {
  Shape s{"islands", {{polyline(rect(0, 0, 20, 20), 1.0), false}}};
  s.rings.push_back({polyline({{3, 3}, {3, 4}, {4, 4}, {4, 3}}, 1.0), true});    // 1 h square
  s.rings.push_back({polyline({{8, 3}, {8, 5}, {10, 5}, {10, 3}}, 1.0), true});  // 2 h square
  s.rings.push_back({{{14, 3}, {15.5, 6}, {17, 3}}, true});                      // triangle
  auto c1 = circle({5, 14}, 1.0, 6);
  std::reverse(c1.begin(), c1.end());
  s.rings.push_back({c1, true});
  auto c2 = circle({12, 12}, 1.5, 9);
  s.rings.push_back({c2, true});
  s.rings.push_back({polyline({{16, 15}, {17, 17.5}, {18, 15}, {17, 16}}, 1.0), true});  // arrow
  return s;
}

/// A star with `k` tips of angle `tip_deg`, tips at radius R, sampled at h = 1.
Shape spiky_star(int k, double tip_deg, double R = 12) {
  const double beta = kPi / k, t = std::tan(0.5 * tip_deg * kPi / 180);
  const double r = R * t / (std::sin(beta) + t * std::cos(beta));
  std::vector<Point> corners;
  for (int j = 0; j < k; ++j) {
    const double a = 2 * kPi * j / k;
    corners.push_back({R * std::cos(a), R * std::sin(a)});
    corners.push_back({r * std::cos(a + beta), r * std::sin(a + beta)});
  }
  return {"spikes:k=" + std::to_string(k) + ":tip=" + std::to_string(tip_deg),
          {{polyline(corners, 1.0), false}}};
}

/// A 20 x 20 square with a slit-like notch of width w and depth 15 from the top.
Shape thin_bay(double w) {
  const double x0 = 10 - 0.5 * w, x1 = 10 + 0.5 * w;
  return {
      "bay:w=" + std::to_string(w),
      {{polyline({{0, 0}, {20, 0}, {20, 20}, {x1, 20}, {x1, 5}, {x0, 5}, {x0, 20}, {0, 20}}, 1.0),
        false}}};
}

/// An annulus (R 10, r 5) with a tiny hole of radius `tiny` in its body.
Shape annulus_tiny_hole(double tiny) {
  Shape s{"annulus+tiny:r=" + std::to_string(tiny), {{circle({0, 0}, 10, 63), false}}};
  s.rings.push_back({circle({0, 0}, 5, 32), true});
  s.rings.push_back({circle({7.5, 0.3}, tiny, 5), true});
  return s;
}

/// A thin annulus: R 10, r = 10 - width.
Shape thin_annulus(double width) {
  Shape s{"thin-annulus:w=" + std::to_string(width), {{circle({0, 0}, 10, 64), false}}};
  s.rings.push_back({circle({0, 0}, 10 - width, 61, 0.03), true});
  return s;
}

/// A comb: a 3-high base with `teeth` teeth of width tw, length 8, gaps g.
Shape comb(int teeth, double tw, double g) {
  const double width = teeth * tw + (teeth - 1) * g;
  std::vector<Point> d{{0, 0}, {width, 0}};
  for (int t = teeth - 1; t >= 0; --t) {
    const double x0 = t * (tw + g), x1 = x0 + tw;
    if (t == teeth - 1)
      d.push_back({x1, 11});
    else
      d.push_back({x1, 3}), d.push_back({x1, 11});
    d.push_back({x0, 11});
    if (t > 0) d.push_back({x0, 3});
  }
  return {"comb:" + std::to_string(teeth) + ":tw=" + std::to_string(tw) + ":g=" + std::to_string(g),
          {{polyline(d, 1.0), false}}};
}

/// A corridor of width w along an Archimedean spiral (pitch 2 w, `turns` turns).
Shape spiral(double w, double turns) {
  const double b = 2 * w / (2 * kPi), r0 = 3 * w;
  std::vector<Point> left, right;
  double theta = 0;
  const double end = 2 * kPi * turns;
  while (theta <= end) {
    const double r = r0 + b * theta;
    const Point p{r * std::cos(theta), r * std::sin(theta)};
    const Point d{b * std::cos(theta) - r * std::sin(theta),
                  b * std::sin(theta) + r * std::cos(theta)};
    const Point nrm = (1.0 / norm(d)) * Point{-d.y, d.x};
    left.push_back(p + 0.5 * w * nrm);
    right.push_back(p - 0.5 * w * nrm);
    theta += 1.0 / r;  // arc length about h = 1 along the centre line
  }
  std::vector<Point> ring = right;
  ring.insert(ring.end(), left.rbegin(), left.rend());
  return {"spiral:w=" + std::to_string(w), {{ring, false}}};
}

/// Two separate components with an odd number of segments each: an 11-segment square, and
/// a 10-segment square with a 5-segment hole (15).
Shape two_odd_components() {
  Shape s{"two-odd-components", {}};
  s.rings.push_back(
      {{{0, 0}, {1, 0}, {2, 0}, {3, 0}, {3, 1}, {3, 2}, {3, 3}, {2, 3}, {1, 3}, {0, 3}, {0, 1.5}},
       false,
       0});
  s.rings.push_back({polyline(rect(6, 0, 11, 5), 1.0) /* 20 */, false, 1});
  s.rings.push_back({circle({8.5, 2.5}, 1.0, 5), true, 1});
  return s;
}

TEST(MesherHard, NarrowChannel) {
  for (double w : {0.5, 0.75, 1.0, 1.5, 2.0}) {
    SCOPED_TRACE("channel width " + std::to_string(w));
    expect_valid(narrow_channel(w), with_size(1.0));
    expect_valid(narrow_channel(w), with_size(1.0, true));
  }
}

TEST(MesherHard, Islands) {
  expect_valid(islands(), with_size(1.0));
  expect_valid(islands(), with_size(1.0, true));
  expect_valid(islands(), with_size(0.5));
}

TEST(MesherHard, SharpSpikes) {
  for (double tip : {5.0, 8.0, 10.0, 15.0})
    for (int k : {3, 5, 8}) {
      SCOPED_TRACE("tip " + std::to_string(tip) + " k " + std::to_string(k));
      expect_valid(spiky_star(k, tip), with_size(1.0));
    }
}

TEST(MesherHard, LongThinBay) {
  for (double w : {0.3, 0.5, 1.0, 1.5}) {
    SCOPED_TRACE("bay width " + std::to_string(w));
    expect_valid(thin_bay(w), with_size(1.0));
  }
}

TEST(MesherHard, AnnulusWithTinyHole) {
  for (double r : {0.05, 0.2, 0.5}) expect_valid(annulus_tiny_hole(r), with_size(1.0));
  for (double w : {0.5, 1.0, 2.0}) expect_valid(thin_annulus(w), with_size(1.0));
}

TEST(MesherHard, Comb) {
  expect_valid(comb(6, 1.5, 1.0), with_size(1.0));
  expect_valid(comb(6, 1.0, 0.5), with_size(1.0));
  expect_valid(comb(4, 3.0, 2.0), with_size(1.0, true));
}

TEST(MesherHard, SpiralCorridor) {
  expect_valid(spiral(2.0, 3), with_size(1.0));
  expect_valid(spiral(1.0, 2.5), with_size(1.0));
}

TEST(MesherHard, TwoOddComponents) {
  const Shape s = two_odd_components();
  const Region region = validated(s);
  ASSERT_EQ(region.n_rings(), 3);
  ASSERT_EQ(region.ring_size(0) % 2, 1);
  ASSERT_EQ((region.ring_size(1) + region.ring_size(2)) % 2, 1);
  const auto o = expect_valid(s, with_size(1.0));
  EXPECT_EQ(o.stats.segments_split_for_parity, 2);
}

TEST(MesherHard, NoSmoothingStillValid) {
  // Smoothing is an improvement, not a repair: the closure templates must already be valid.
  for (const Shape& s : {Shape{"square", {{polyline(rect(0, 0, 8, 8), 1.0), false}}},
                         narrow_channel(1.0), islands(), thin_bay(1.0)}) {
    MeshOptions o = with_size(1.0);
    o.smoothing_iterations = 0;
    expect_valid(s, o);
  }
}

// ---------------------------------------------------------------------------------------
// The fallback: everything closed by templates.

constexpr detail::MesherTestSwitches kForceFallback{.force_fallback = true};

TEST(MesherFallback, ForcedFallbackGivesValidMeshes) {
  for (const Shape& s : {narrow_channel(1.0), islands(), spiky_star(5, 10.0), thin_bay(0.5),
                         annulus_tiny_hole(0.2), comb(4, 1.5, 1.0), two_odd_components(),
                         Shape{"square", {{polyline(rect(0, 0, 6, 6), 1.0), false}}}}) {
    SCOPED_TRACE(s.name);
    // Known refusal (issue 3): the 0.5 h bay has only boundary points and slivers.
    if (s.name == "bay:w=0.500000") {
      const auto o = run_case(validated(s), with_size(1.0), kForceFallback);
      EXPECT_TRUE(o.ok() || o.refused()) << joined(o.failures);
      continue;
    }
    const auto o = expect_valid(s, with_size(1.0), kForceFallback);
    if (o.ok()) {
      EXPECT_GT(o.stats.fallback_fronts, 0) << s.name;
    }
  }
}

// ---------------------------------------------------------------------------------------
// The built-in shapes.

TEST(MesherBuiltin, KeyAndPipeValidAndDeterministic) {
  for (const char* name : {"builtin:key:1000", "builtin:pipe:1000"}) {
    SCOPED_TRACE(name);
    Region region = make_builtin(name);
    validate_region(region, Context{});
    const MeshOptions options;  // size: the mean segment length
    const Outcome a = run_case(region, options);
    EXPECT_TRUE(a.ok()) << name << ":" << joined(a.failures);
    const Outcome b = run_case(region, options);
    ASSERT_EQ(a.mesh.coords.size(), b.mesh.coords.size());
    for (std::size_t i = 0; i < a.mesh.coords.size(); ++i)
      ASSERT_TRUE(same_bits(a.mesh.coords[i], b.mesh.coords[i])) << "vertex " << i;
    EXPECT_EQ(a.mesh.quads, b.mesh.quads);
    EXPECT_EQ(a.stats.interior_points, b.stats.interior_points);
    EXPECT_EQ(a.stats.smoothing_moves, b.stats.smoothing_moves);
    std::cout << name << ": " << a.mesh.n_quads() << " quads, " << a.stats.leftover_triangles
              << " leftover triangles, " << a.stats.fallback_fronts << " fallback fronts\n";
  }
}

// The quality target on the built-in shapes (SJ min 0.35 / 0.34 before the worst
// quads were optimised, optimize_quads): min >= 0.40, mean >= 0.97 at 4 000 segments.
TEST(MesherBuiltin, KeyAndPipeWorstQuadAtLeast040) {
  for (const char* name :
       {"builtin:key:1000", "builtin:pipe:1000", "builtin:key", "builtin:pipe"}) {
    SCOPED_TRACE(name);
    Region region = make_builtin(name);
    validate_region(region, Context{});
    const Outcome o = run_case(region, MeshOptions{});
    ASSERT_TRUE(o.ok()) << joined(o.failures);
    const auto q = assess_quality(o.mesh, &o.prepared);
    EXPECT_GE(q.sj_min, 0.40);
    // The mean target is for 4 000 segments and more (the :1000 shapes are coarser).
    if (std::string(name).find(":1000") == std::string::npos) {
      EXPECT_GE(q.sj_mean, 0.97);
    }
    std::cout << name << ": SJ mean " << q.sj_mean << " min " << q.sj_min << "\n";
  }
}

// ---------------------------------------------------------------------------------------
// Boundary preparation.

TEST(MesherPrepare, OddTotalIsSplitOnce) {
  // A 4 x 4 square with 16 unit segments, one of its corners' neighbours removed: 15.
  Shape s{"odd-square", {{polyline(rect(0, 0, 4, 4), 1.0), false}}};
  s.rings[0].pts.erase(s.rings[0].pts.begin() + 1);
  const Region region = validated(s);
  ASSERT_EQ(region.n_points(), 15);
  MeshStats stats;
  const Region prepared = prepare_boundary(region, with_size(1.0), stats).region;
  EXPECT_EQ(stats.segments_split_for_parity, 1);
  EXPECT_EQ(prepared.n_points(), region.n_points() + 1);
  EXPECT_EQ(prepared.n_points() % 2, 0);
  EXPECT_TRUE(check_prepared(prepared).empty()) << joined(check_prepared(prepared));
  expect_valid(s, with_size(1.0));
}

TEST(MesherPrepare, EveryComponentEven) {
  const Region region = validated(two_odd_components());
  for (bool resample : {false, true}) {
    MeshStats stats;
    const Region prepared = prepare_boundary(region, with_size(1.0, resample), stats).region;
    if (!resample) {
      EXPECT_EQ(stats.segments_split_for_parity, 2);
      EXPECT_EQ(prepared.n_points(), region.n_points() + 2);
    }
    EXPECT_TRUE(check_prepared(prepared).empty()) << joined(check_prepared(prepared));
  }
  // An even total made of two odd rings of one component is left alone.
  Shape s{"even-of-odds", {{polyline(rect(0, 0, 6, 6), 1.0), false}}};
  s.rings[0].pts.pop_back();                          // 23
  s.rings.push_back({circle({3, 3}, 1.0, 7), true});  // +7 = 30
  const Region r2 = validated(s);
  ASSERT_EQ(r2.n_points() % 2, 0);
  MeshStats stats;
  const Region p2 = prepare_boundary(r2, with_size(1.0), stats).region;
  EXPECT_EQ(stats.segments_split_for_parity, 0);
  EXPECT_EQ(p2.n_points(), r2.n_points());
  expect_valid(s, with_size(1.0));
}

TEST(MesherPrepare, IslandInALakeIsItsOwnComponent) {
  Shape s{"island-in-lake", {}};
  s.rings.push_back({polyline(rect(0, 0, 12, 12), 1.0), false, 0});           // 48
  s.rings.push_back({polyline(rect(3, 3, 9, 9), 1.0), true, 0});              // 24
  s.rings.push_back({{{5, 5}, {7, 5}, {7, 7}, {6, 7.5}, {5, 7}}, false, 1});  // 5: odd island
  const Region region = validated(s);
  ASSERT_EQ(region.ring_parent[2], 1);
  MeshStats stats;
  const Region prepared = prepare_boundary(region, with_size(1.0), stats).region;
  EXPECT_EQ(stats.segments_split_for_parity, 1);
  EXPECT_TRUE(check_prepared(prepared).empty()) << joined(check_prepared(prepared));
  expect_valid(s, with_size(1.0));
}

TEST(MesherPrepare, ResampleKeepsFeatureVertices) {
  // A square with 3 segments per side, resampled at h = side / 5.5: the 4 corners (90°
  // turns, above the 20° feature angle) stay vertices, bitwise.
  const auto corners = rect(0, 0, 11, 11);
  const Shape s{"square", {{polyline(corners, 11.0 / 3), false}}};
  const Region region = validated(s);
  MeshOptions options = with_size(2.0, true);
  options.feature_angle_deg = 20;
  MeshStats stats;
  const Region prepared = prepare_boundary(region, options, stats).region;
  EXPECT_EQ(stats.rings_resampled, 1);
  EXPECT_GT(prepared.n_points(), region.n_points());
  for (const Point c : corners) {
    const bool kept = std::any_of(prepared.points.begin(), prepared.points.end(),
                                  [&](Point p) { return same_bits(p, c); });
    EXPECT_TRUE(kept) << "corner (" << c.x << ", " << c.y << ") lost by resampling";
  }
  // Every prepared segment within a reasonable factor of h.
  for (std::int64_t i = 0; i < prepared.n_points(); ++i) {
    const double l = distance(prepared.points[i], prepared.points[prepared.next_in_ring(0, i)]);
    EXPECT_GT(l, 0.5 * options.size);
    EXPECT_LT(l, 2.0 * options.size);
  }
  const auto o = expect_valid(s, options);
  for (const Point c : corners) {
    const bool vertex = std::any_of(o.mesh.coords.begin(), o.mesh.coords.end(),
                                    [&](Point p) { return same_bits(p, c); });
    EXPECT_TRUE(vertex) << "corner (" << c.x << ", " << c.y << ") is not a mesh vertex";
  }
  // A pentagon whose vertex (10, 0) turns by 30°, the others by 60° and 90°: resampled at
  // h = 0.7 with the 20° feature angle, all five stay vertices.
  const Point bend{10 + 8 * std::cos(kPi / 6), 8 * std::sin(kPi / 6)};
  const std::vector<Point> kc{{0, 0}, {10, 0}, bend, {bend.x, 12}, {0, 12}};
  const Shape kite{"bend30", {{polyline(kc, 1.0), false}}};
  const Region kr = validated(kite);
  MeshStats ks;
  const Region kp = prepare_boundary(kr, with_size(0.7, true), ks).region;
  for (const Point c : kc)
    EXPECT_TRUE(
        std::any_of(kp.points.begin(), kp.points.end(), [&](Point p) { return same_bits(p, c); }))
        << "kite corner (" << c.x << ", " << c.y << ") lost";
  expect_valid(kite, with_size(0.7, true));
}

// ---------------------------------------------------------------------------------------
// Regressions: failures found by the tests above, shrunk (PARAQUAD_MESHER_SHRINK=1) to small
// regions. Each asserts every property, like the tests it came from.

MeshOptions options_of(double size, bool resample = false, int smoothing = -1, int rows = -1) {
  MeshOptions o;
  o.size = size;
  o.resample = resample;
  if (smoothing >= 0) o.smoothing_iterations = smoothing;
  if (rows >= 0) o.boundary_rows = rows;
  return o;
}

// A thin triangle (from SharpSpikes, tip 8°), resampled at h = 1. The two triangles at the
// resampled side are leftovers, adjacent, but their union has a 180° corner (collinear
// resampled points), so they are not merged; the ear has no quad neighbour to start a path
// from and close_triangles throws "leftover triangle # has no partner to close with".
TEST(MesherRegression, EarNextToCollinearTriangleHasNoPartner) {
  expect_valid(
      Shape{"ear-collinear", {Ring{{{0.47, 0.81}, {-1.78, 1.73}, {-1.35, 0.87}}, false, 0}}},
      options_of(1.0));
  expect_valid(Shape{"comb-tip", {Ring{{{14, 3}, {14, 5}, {0, 1}}, false, 0}}}, options_of(1.0));
}

// An ear triangle whose only neighbour is a leftover triangle already merged with its other
// neighbour (or already a path end): "leftover triangle # has no partner to close with".
// (Found with boundary_rows = 2, pinned here.)
TEST(MesherRegression, EarNextToPairedTriangleHasNoPartner) {
  expect_valid(
      Shape{"ear-paired",
            {Ring{{{-4.4, -5.8}, {-3.6, -5.6}, {-3.4, -7.2}, {11.1, -1.7}, {0.8, 8.7}}, false, 0},
             Ring{{{4.4, -1.7}, {4.3, -1.7}, {3.8, -1.4}}, true, 0}}},
      options_of(0.373, false, -1, 2));
}

// A leftover triangle with three quad neighbours whose closure search finds no partner: every
// route is blocked by already-paired triangles. (boundary_rows = 2, pinned.)
TEST(MesherRegression, ClosurePathBlockedByPairedTriangles) {
  expect_valid(Shape{"blocked",
                     {Ring{{{-4.34, -8.51}, {-2.54, -9.19}, {10.02, 3.56}, {8.17, 4.92}}, false, 0},
                      Ring{{{4.31, -0.01},
                            {4.19, -0.17},
                            {4.33, -0.04},
                            {4.33, -0.09},
                            {4.37, -0.16},
                            {4.53, -0.11},
                            {4.59, -0.01},
                            {4.55, 0.28},
                            {4.32, 0.23}},
                           true,
                           0}}},
               options_of(0.3, false, -1, 2));
}

// The one-split-edge triangle template moves the split point toward the triangle's apex,
// i.e. into the triangle: the quad (a, m, b, apex) then has a reflex corner at m (SJ < 0)
// before smoothing. Without smoothing the mesher throws "quad # has scaled Jacobian <0 after
// closure and smoothing"; with smoothing most are repaired, but not all (second case, from
// random seed 0x9a7a9ad0036).
TEST(MesherRegression, TriangleTemplateIsNonConvex) {
  expect_valid(Shape{"template-no-smoothing", {Ring{{{24, 0}, {25, 0}, {26, 9}}, false, 0}}},
               options_of(1.0, false, 0));
  expect_valid(
      Shape{"template-smoothed",
            {Ring{{{2.6, -8.1}, {-6.3, 3.9}, {-7.3, -4.9}, {-3.5, -9.9}}, false, 0},
             Ring{{{-1.5, -5.1}, {-4.2, -3.6}, {-3.9, -5.6}, {-3.2, -5}, {-4, -5.8}}, true, 0}}},
      options_of(1.0, true));
}

// Resampling a tiny hole at h = 2 keeps only its feature vertices: the quadrilateral hole
// loses a vertex and its new chord crosses the neighbouring tiny hole, so the prepared
// boundary is not a valid region (CDT then: "boundary segment # was split").
TEST(MesherRegression, ResampledHoleCrossesNeighbourHole) {
  expect_valid(
      Shape{"resample-crossing",
            {Ring{{{5.324, -1.988}, {-4.091, 9.059}, {-5.075, 2.497}}, false, 0},
             Ring{{{-0.101, 3.5}, {0.037, 3.354}, {-0.038, 3.229}}, true, 0},
             Ring{{{-0.122, 3.248}, {-0.179, 3.272}, {-0.833, 3.023}, {0.013, 3.217}}, true, 0}}},
      options_of(2.0, true));
}

// force_fallback: no interior points and no pairing, so every cell is a triangle; the
// closure only merges convex adjacent pairs and its paths only cross quads, so any
// triangle left has no partner (and fallback_fronts can never become > 0).
TEST(MesherRegression, ForcedFallbackSquareHasNoPartner) {
  const MeshOptions o = options_of(1.0);
  const auto out =
      expect_valid(Shape{"fallback-square", {Ring{polyline(rect(0, 0, 3, 3), 1.0), false, 0}}}, o,
                   kForceFallback);
  if (out.ok()) {
    EXPECT_GT(out.stats.fallback_fronts, 0);
  }
}

// ---------------------------------------------------------------------------------------
// Real coastlines (issue 3: "the mesher refuses real coastlines").

/// Meshes a prepared region as given (mesh_prepared_region, as the parallel pipeline does)
/// and checks every property; returns the outcome.
Outcome expect_valid_as_given(const Region& prepared, const MeshOptions& options) {
  Outcome o;
  o.prepared = prepared;
  o.failures = check_prepared(prepared);
  try {
    o.mesh = mesh_prepared_region(prepared, settle_sizing(prepared, options.size), options,
                                  Context{}, o.stats);
    for (auto& f : check_mesh(o.mesh, prepared)) o.failures.push_back(std::move(f));
  } catch (const std::exception& e) {
    o.failures.push_back(std::string("exception: ") + e.what());
  }
  EXPECT_TRUE(o.failures.empty()) << prepared.source << ":" << joined(o.failures);
  return o;
}

/// Gulf of Mexico subregions as the pipeline (cvt-gp, k = 64) hands them to the mesher:
/// coastline sampled at about 150 m, h = 2 km, kept exactly as given. They were refused
/// ("could not be closed after 8 refinements"): slivers between the fine coast and the
/// coarse interior, a row point placed outside the domain (a gap-filling point whose origin
/// wedge faces away), closure rounds oscillating on facing one-split triangles.
TEST(MesherRegression, GulfSubregionsMeshAsGiven) {
  for (const char* name : {"gulf64_part9.rings", "gulf64_part3.rings"}) {
    SCOPED_TRACE(name);
    Region region = testing::read_rings_file(std::string(PARAQUAD_TEST_DIR) + "/data/" + name);
    validate_region(region, Context{});
    MeshOptions options;
    options.size = 2000;
    const auto o = expect_valid_as_given(region, options);
    if (o.failures.empty()) {
      const auto q = assess_quality(o.mesh, &region);
      std::cout << name << ": " << o.mesh.n_quads() << " quads, SJ mean " << q.sj_mean << " min "
                << q.sj_min << ", " << o.stats.refinements << " refinements\n";
    }
  }
}

/// The best mesh is not held while a soft round runs: when no later round beats it, it is
/// made again from its round's points (a replay). That is only right if a round is a
/// function of its points: with replay_best_round the final mesh is always dropped and made
/// again, and must come out the same, bit for bit, as the mesh that was held. On a graded
/// Gulf subregion (refinement rounds, kept points) and on the key (uniform size, lattice
/// core, points made again).
TEST(MesherReplay, BestRoundMadeAgainIsTheSame) {
  std::vector<std::pair<std::string, Region>> cases;
  cases.emplace_back("gulf64_part3", testing::read_rings_file(std::string(PARAQUAD_TEST_DIR) +
                                                              "/data/gulf64_part3.rings"));
  cases.emplace_back("key:1000", make_builtin("builtin:key:1000"));
  for (auto& [name, region] : cases) {
    SCOPED_TRACE(name);
    validate_region(region, Context{});
    MeshOptions options;
    if (name == "gulf64_part3") options.size = 2000;
    MeshStats held_stats, replayed_stats;
    const auto prepared = prepare_boundary(region, options, held_stats);
    replayed_stats = held_stats;
    const auto held = mesh_prepared_region(prepared, options, Context{}, held_stats);
    const auto replayed =
        detail::mesh_prepared_region_with(prepared.region, prepared.sizing, options,
                                          {.replay_best_round = true}, Context{}, replayed_stats);
    EXPECT_EQ(replayed_stats.refinements, held_stats.refinements + 1);
    ASSERT_EQ(held.coords.size(), replayed.coords.size());
    for (std::size_t i = 0; i < held.coords.size(); ++i)
      ASSERT_TRUE(same_bits(held.coords[i], replayed.coords[i])) << "vertex " << i;
    EXPECT_EQ(held.quads, replayed.quads);
    EXPECT_EQ(held.boundary_edges, replayed.boundary_edges);
    EXPECT_EQ(held_stats.fallback_fronts, replayed_stats.fallback_fronts);
    EXPECT_TRUE(assess_quality(replayed, &prepared.region).valid);
  }
}

// pipe_bay_quad_stuck_at_single_vertex_optimum: a cvt-gp subregion of builtin:pipe:4000
// (k = 256, part 50) whose mesh kept a quad of SJ 0.419 at a bay of the region boundary:
// each of its free corners stood at its own optimum, so moving one vertex at a time
// (optimize_quads) could not lift it; moving its four free vertices together gives 0.66
// (optimize_quads_jointly), and the part's worst quad is then at 0.55.
TEST(MesherRegression, PipeBayQuadStuckAtSingleVertexOptimum) {
  Region region =
      testing::read_rings_file(std::string(PARAQUAD_TEST_DIR) + "/data/pipe4000_k256_part50.rings");
  validate_region(region, Context{});
  MeshOptions options;
  options.size = 8.21257;
  const auto o = expect_valid_as_given(region, options);
  ASSERT_TRUE(o.failures.empty());
  EXPECT_GE(assess_quality(o.mesh, &region).sj_min, 0.5);
}

/// A wiggly closed coastline (a circle of radius 40 h with a 2 % wiggle every few vertices,
/// 2 000 vertices: spacing about h / 8) and a few tiny islands, meshed as given: the size
/// field grades from the boundary spacing up to h.
Shape wiggly_coast() {
  Shape s{"wiggly-coast", {}};
  std::vector<Point> outer;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * kPi * i / n;
    const double r = 40.0 * (1.0 + 0.02 * std::sin(37.0 * a) + 0.01 * std::sin(301.0 * a));
    outer.push_back({r * std::cos(a), r * std::sin(a)});
  }
  s.rings.push_back({outer, false, 0});
  for (int k = 0; k < 4; ++k) {
    auto c = circle({-20.0 + 12.0 * k, 5.0}, 0.1 + 0.3 * k, 10 + 2 * k);
    std::reverse(c.begin(), c.end());
    s.rings.push_back({c, true, 0});
  }
  return s;
}

TEST(MesherRegression, FineCoastMeshesAsGiven) {
  const Region region = validated(wiggly_coast());
  MeshOptions options;
  options.size = 1.0;
  const auto o = expect_valid_as_given(region, options);
  EXPECT_EQ(o.stats.refinements, 0);
}

TEST(MesherPrepare, WigglyCoastIsResampledNearH) {
  // Every wiggle turns by more than 20°, but features closer than h/2 are not kept: the
  // prepared ring has about perimeter / h points, and the tiny islands keep 6 (or fewer
  // if they had fewer).
  const Region region = validated(wiggly_coast());
  MeshStats stats;
  const Region prepared = prepare_boundary(region, with_size(2.0), stats).region;
  EXPECT_TRUE(check_prepared(prepared).empty()) << joined(check_prepared(prepared));
  const double perimeter = region_perimeter(region) - [&] {
    double islands = 0;
    for (std::int64_t r = 1; r < region.n_rings(); ++r)
      for (auto i = region.ring_start[r]; i < region.ring_start[r + 1]; ++i)
        islands += distance(region.points[i], region.points[region.next_in_ring(r, i)]);
    return islands;
  }();
  EXPECT_LT(prepared.ring_size(0), 2.0 * perimeter / 2.0);
  EXPECT_GT(prepared.ring_size(0), 0.5 * perimeter / 2.0);
  for (std::int64_t r = 1; r < prepared.n_rings(); ++r) {
    EXPECT_GE(prepared.ring_size(r), 6) << "island " << r;
    EXPECT_LE(prepared.ring_size(r), 7) << "island " << r;  // 6, or 7 after the parity split
  }
  expect_valid(wiggly_coast(), with_size(2.0));
}

// ---------------------------------------------------------------------------------------
// The local feature size in boundary preparation (issue 3: the Gulf of Mexico at h = 2 km,
// "could not be closed after 8 refinements"; a subregion with a vertex 0.25 m from a 220 m
// segment; slivers one quad wide between coarse chords).

/// A 20 x 10 box (its bottom one 20 h segment) with a triangular lake whose lowest vertex
/// comes within `gap` of the bottom: a pinch.
Shape pinch(double gap) {
  Shape s{"pinch:gap=" + std::to_string(gap), {{rect(0, 0, 20, 10), false}}};
  s.rings.push_back({{{10, gap}, {9, 3}, {11, 3}}, true});
  return s;
}

TEST(MesherRegression, PinchFootIsInserted) {
  // The vertex (10, 1e-4) is 1e-4 h from the bottom segment, whose end points are 10 h away:
  // before, the bottom was resampled at h, the size field saw nothing finer than the lake's
  // own segments and the pinch was left to slivers. Now the foot (10, 0) is inserted before
  // resampling and the spacing on both sides of the pinch is about the gap.
  const double gap = 1e-4;
  const Region region = validated(pinch(gap));
  MeshStats stats;
  const Region prepared = prepare_boundary(region, with_size(1.0), stats).region;
  EXPECT_TRUE(check_prepared(prepared).empty()) << joined(check_prepared(prepared));
  int left = 0, right = 0;  // bottom points within 20 gaps of the foot, on either side
  for (std::int64_t i = 0; i < prepared.ring_size(0); ++i) {
    const Point p = prepared.points[i];
    if (std::abs(p.y) > 1e-12 || std::abs(p.x - 10) > 20 * gap) continue;
    (p.x < 10 ? left : right) += 1;
  }
  EXPECT_GE(left, 1) << "the bottom is not refined toward the pinch";
  EXPECT_GE(right, 1) << "the bottom is not refined toward the pinch";
  EXPECT_GE(left + right, 3);
  const auto o = expect_valid(pinch(gap), with_size(1.0));
  if (o.failures.empty()) {
    const auto q = assess_quality(o.mesh, &o.prepared);
    EXPECT_GT(q.sj_min, 0.05);
  }
}

/// A 30 x 12 box with a 20 x 6 lake 0.2 h above its bottom: a channel 0.2 h wide and 20 h
/// long, every segment a single long side.
Shape thin_channel() {
  Shape s{"thin-channel", {{rect(0, 0, 30, 12), false}}};
  s.rings.push_back({{{5, 0.2}, {5, 6.2}, {25, 6.2}, {25, 0.2}}, true});
  return s;
}

TEST(MesherRegression, ThinChannelIsSampledAtItsWidth) {
  // Both sides of the channel were resampled at h: every triangle in it joined boundary
  // points only, and the quads there had corners of 180° (SJ near 0). Now both sides are
  // sampled at about the channel's width, and the rest of the boundary still at about h.
  const Region region = validated(thin_channel());
  MeshStats stats;
  const Region prepared = prepare_boundary(region, with_size(1.0), stats).region;
  EXPECT_TRUE(check_prepared(prepared).empty()) << joined(check_prepared(prepared));
  double in_channel = 0, elsewhere = INFINITY;
  for (std::int64_t r = 0; r < prepared.n_rings(); ++r)
    for (auto i = prepared.ring_start[r]; i < prepared.ring_start[r + 1]; ++i) {
      const Point a = prepared.points[i], b = prepared.points[prepared.next_in_ring(r, i)];
      const double l = distance(a, b);
      const Point m = 0.5 * (a + b);
      if (m.x > 8 && m.x < 22 && m.y < 0.5) in_channel = std::max(in_channel, l);
      if (m.y > 9) elsewhere = std::min(elsewhere, l);
    }
  EXPECT_LT(in_channel, 0.4) << "the channel's sides are sampled coarser than its width";
  EXPECT_GT(elsewhere, 0.5) << "the top side is refined although the box is wide there";
  const auto o = expect_valid(thin_channel(), with_size(1.0));
  if (o.failures.empty()) {
    const auto q = assess_quality(o.mesh, &o.prepared);
    EXPECT_GT(q.sj_min, 0.2);
  }
}

/// A 30 x 20 box with two islands a channel `gap` wide apart: a 2 x 2 square, which fits
/// h = 1 as given (every side within [h/2, 2h]), and a 4 x 4 square, which does not and
/// is resampled.
Shape channel_between_kept_and_resampled(double gap) {
  Shape s{"kept-and-resampled", {{rect(0, 0, 30, 20), false}}};
  s.rings.push_back({{{10, 10}, {10, 12}, {12, 12}, {12, 10}}, true});
  s.rings.push_back({{{12 + gap, 9}, {12 + gap, 13}, {16 + gap, 13}, {16 + gap, 9}}, true});
  return s;
}

TEST(MesherRegression, KeptSideOfAThinChannelIsSampledAtItsWidth) {
  // Sweep seed 82 (exit 3, "could not be closed after 8 refinements", for every method): a
  // channel 2.5 m wide between two islands at h = 680 m, one side resampled at the channel's
  // width (200 points), the other a single 470 m segment of an island kept as given. The
  // fan of slivers between them could not be closed. Now a ring kept as given has its
  // segments longer than two local spacings divided at that spacing, so both sides of the
  // channel are sampled alike, and the ring's own vertices are kept.
  const double gap = 0.01;
  const Region region = validated(channel_between_kept_and_resampled(gap));
  MeshStats stats;
  const Region prepared = prepare_boundary(region, with_size(1.0), stats).region;
  EXPECT_TRUE(check_prepared(prepared).empty()) << joined(check_prepared(prepared));
  double kept_side = 0;  // the longest segment on the small island's side of the channel
  int corners = 0;       // the small island's own vertices, kept
  for (std::int64_t r = 0; r < prepared.n_rings(); ++r)
    for (auto i = prepared.ring_start[r]; i < prepared.ring_start[r + 1]; ++i) {
      const Point a = prepared.points[i], b = prepared.points[prepared.next_in_ring(r, i)];
      if (a.x == 12 && b.x == 12) kept_side = std::max(kept_side, distance(a, b));
      for (const Point c : {Point{10, 10}, Point{10, 12}, Point{12, 12}, Point{12, 10}})
        corners += a == c;
    }
  EXPECT_GT(kept_side, 0.0);
  EXPECT_LT(kept_side, 4 * gap) << "the kept side is coarser than the channel's width";
  EXPECT_EQ(corners, 4);
  const auto o = expect_valid(channel_between_kept_and_resampled(gap), with_size(1.0));
  if (o.failures.empty()) {
    const auto q = assess_quality(o.mesh, &o.prepared);
    EXPECT_GT(q.sj_min, 0.2);
  }
}

TEST(MesherPrepare, ThinIslandIsNotRefined) {
  // The width that matters is the water's, not the land's: a long island 0.05 h thin in a
  // wide box keeps a spacing of about h along its sides.
  Shape s{"thin-island", {{rect(0, 0, 30, 20), false}}};
  s.rings.push_back({{{5, 10}, {5, 10.05}, {25, 10.05}, {25, 10}}, true});
  const Region region = validated(s);
  MeshStats stats;
  const Region prepared = prepare_boundary(region, with_size(1.0), stats).region;
  ASSERT_EQ(prepared.n_rings(), 2);
  EXPECT_LT(prepared.ring_size(1), 2 * 40 / 0.5) << "the island's sides are refined";
  EXPECT_GT(prepared.ring_size(1), 30);
  expect_valid(s, with_size(1.0));
}

TEST(MesherPrepare, ParitySplitStaysOnTheInputBoundary) {
  // A half disc: the arc finely sampled (resampled into chords), the diameter one segment.
  // When the prepared component is odd, its longest segment was split at its midpoint; on
  // the Gulf that was a 2 km chord of the coast, its midpoint 5.9 m off the input boundary
  // (quality --region INPUT: "1 boundary vertices are off the region boundary"). Now the
  // split goes to a segment whose midpoint is on the input boundary.
  std::vector<Point> ring;
  const int n = 400;
  for (int i = 0; i <= n; ++i) {
    const double a = kPi * i / n;
    ring.push_back({10 * std::cos(a), 10 * std::sin(a)});
  }
  const Shape s{"half-disc", {{ring, false}}};
  const Region region = validated(s);
  int splits = 0;
  for (double h = 0.9; h < 2.2; h += 0.05) {
    MeshStats stats;
    const Region prepared = prepare_boundary(region, with_size(h), stats).region;
    splits += static_cast<int>(stats.segments_split_for_parity);
    for (const Point p : prepared.points) {
      double d = INFINITY;
      for (std::int64_t i = 0; i < region.n_points(); ++i) {
        const Point a = region.points[i], b = region.points[region.next_in_ring(0, i)];
        const Point e = b - a;
        const double t = std::clamp(dot(p - a, e) / dot(e, e), 0.0, 1.0);
        d = std::min(d, distance(p, a + t * e));
      }
      ASSERT_LT(d, 1e-9) << "h = " << h << ": prepared point (" << p.x << ", " << p.y
                         << ") is off the input boundary";
    }
  }
  EXPECT_GT(splits, 0) << "no case had an odd component: the test does not test anything";
}

// ---------------------------------------------------------------------------------------
// SJ min 0.2 (issue 3: the Gulf of Mexico at h = 2 km had SJ min 0.018 and 45 quads below
// 0.2: tips of the resampled coast sharper than 11.5°, flat boundary vertices that one quad
// alone covered, quads with all four corners on the boundary).

/// The smallest interior angle (degrees) at a convex corner of the prepared boundary.
double sharpest_corner_deg(const Region& p) {
  double sharpest = 180;
  for (std::int64_t r = 0; r < p.n_rings(); ++r) {
    const auto b = p.ring_start[r], e = p.ring_start[r + 1];
    for (auto i = b; i < e; ++i) {
      const Point u = p.points[p.next_in_ring(r, i)] - p.points[i];
      const Point w = p.points[i == b ? e - 1 : i - 1] - p.points[i];
      const double a = std::atan2(cross(u, w), dot(u, w)) * 180 / kPi;
      if (a > 0) sharpest = std::min(sharpest, a);
    }
  }
  return sharpest;
}

/// Distance from q to the boundary of `r`.
double to_boundary(const Region& r, Point q) {
  double d = INFINITY;
  for (std::int64_t k = 0; k < r.n_rings(); ++k)
    for (auto i = r.ring_start[k]; i < r.ring_start[k + 1]; ++i) {
      const Point a = r.points[i], e = r.points[r.next_in_ring(k, i)] - a;
      const double t = std::clamp(dot(q - a, e) / dot(e, e), 0.0, 1.0);
      d = std::min(d, distance(q, a + t * e));
    }
  return d;
}

/// A 10 x 10 box with a spike of 5.7° (half-width 0.5 over 10) on its top, sampled at 0.25.
Shape spike_box(double sampling) {
  return {"spike-box",
          {{polyline({{0, 0}, {10, 0}, {10, 10}, {5.5, 10}, {5, 20}, {4.5, 10}, {0, 10}}, sampling),
            false}}};
}

TEST(MesherRegression, SpikeTipIsBluntedWhenResampling) {
  // The tip (5, 20) turns by more than the feature angle, so resampling kept it: a 5.7°
  // corner, and no quad there can have SJ above sin 5.7° = 0.1. Now a resampled ring's tip
  // sharper than 25° is replaced by two points on the input, about half a spacing from it.
  const Region region = validated(spike_box(0.25));
  MeshStats stats;
  const Region prepared = prepare_boundary(region, with_size(1.0), stats).region;
  EXPECT_EQ(stats.rings_resampled, 1);
  EXPECT_TRUE(check_prepared(prepared).empty()) << joined(check_prepared(prepared));
  EXPECT_GT(sharpest_corner_deg(prepared), 80.0);
  // The prepared points are on the input boundary; the tip is cut by less than h/2.
  for (const Point p : prepared.points) EXPECT_LT(to_boundary(region, p), 1e-9);
  EXPECT_LT(to_boundary(prepared, {5, 20}), 0.5);
  EXPECT_GT(to_boundary(prepared, {5, 20}), 0.0);
  const auto o = expect_valid(spike_box(0.25), with_size(1.0));
  if (o.ok()) {
    EXPECT_GE(assess_quality(o.mesh, &o.prepared).sj_min, 0.2);
  }
  // A ring kept as given (segments within [h/2, 2h], no resampling) keeps its sharp tip and
  // every vertex: they are the user's. (Its segments along the spike, where the spike is
  // thinner than they are long, are divided at the local spacing: points are added between
  // the given ones, in order, none moved.)
  const Region given = validated(spike_box(1.0));
  MeshStats given_stats;
  const Region kept = prepare_boundary(given, with_size(1.0), given_stats).region;
  EXPECT_EQ(given_stats.rings_resampled, 0);
  ASSERT_GE(kept.n_points(), given.n_points());
  std::int64_t next = 0;  // the given vertices found in order among the kept points
  for (std::int64_t i = 0; i < kept.n_points() && next < given.n_points(); ++i)
    if (same_bits(kept.points[i], given.points[next])) ++next;
  EXPECT_EQ(next, given.n_points());
  for (const Point p : kept.points) EXPECT_LT(to_boundary(given, p), 1e-9);
  EXPECT_LT(sharpest_corner_deg(kept), 6.0);
  expect_valid(spike_box(1.0), with_size(1.0));
}

/// The QuadMesh of `quads` over the points of a one-ring region followed by `interior`,
/// its ring as the boundary edges (as the mesher assembles it).
QuadMesh hand_mesh(const Region& region, const std::vector<Point>& interior,
                   const std::vector<std::array<std::int64_t, 4>>& quads) {
  QuadMesh m;
  m.coords = region.points;
  m.coords.insert(m.coords.end(), interior.begin(), interior.end());
  m.quads = quads;
  m.vertex_tag.assign(m.coords.size(), 0);
  m.quad_part.assign(quads.size(), 0);
  for (std::int64_t i = 0; i < region.n_points(); ++i) {
    m.boundary_edges.push_back({i, region.next_in_ring(0, i)});
    m.boundary_edge_tag.push_back(1);
    m.boundary_edge_ring.push_back(0);
    m.vertex_tag[i] = 1;
  }
  return m;
}

/// How many quads of `m` have vertex v.
int quads_at(const QuadMesh& m, std::int64_t v) {
  int n = 0;
  for (const auto& q : m.quads) n += std::count(q.begin(), q.end(), v) > 0;
  return n;
}

TEST(MesherRegression, FlatBoundaryVertexOfOneQuadIsSplit) {
  // Three quads around (1, 1); the bottom one alone covers the boundary vertex (1, -0.07),
  // a corner of 172°: SJ sin 8° = 0.139 whatever the free vertex does (optimize_quads cannot
  // lift it). The Gulf had 17 such quads. repair_quads re-pairs or refines there (the quads
  // around (1, 1) cut in three, or a quad's hexagon with its neighbour as three quads around
  // a new point) so that the flat vertex has two quads.
  const Region region =
      validated(Shape{"flat", {{{{0, 0}, {1, -0.07}, {2, 0}, {2, 2}, {1, 2}, {0, 2}}, false}}});
  ASSERT_EQ(region.n_points(), 6);
  QuadMesh m = hand_mesh(region, {{1, 1}}, {{0, 1, 2, 6}, {2, 3, 4, 6}, {4, 5, 0, 6}});
  const auto before = assess_quality(m, &region);
  ASSERT_TRUE(before.valid) << joined(before.problems);
  EXPECT_NEAR(before.sj_min, std::sin(2 * std::atan(0.07)), 1e-9);
  EXPECT_EQ(optimize_quads(m, 0.5, 4), 0);  // nothing a move can do
  EXPECT_GT(detail::repair_quads(m, 0.2, 4), 0);
  const auto after = assess_quality(m, &region);
  EXPECT_TRUE(after.valid) << joined(after.problems);
  EXPECT_GE(after.sj_min, 0.6);  // 0.671
  EXPECT_EQ(quads_at(m, 1), 2);
  EXPECT_GT(m.n_quads(), 3);
  std::cout << "flat vertex: " << m.n_quads() << " quads, SJ min " << after.sj_min << "\n";
  for (std::int64_t i = 0; i < region.n_points(); ++i)
    EXPECT_TRUE(same_bits(m.coords[i], region.points[i]));
  EXPECT_EQ(m.vertex_tag.size(), m.coords.size());
  EXPECT_EQ(m.quad_part.size(), m.quads.size());
}

TEST(MesherRegression, AllBoundaryQuadAtReflexCornerGetsAPoint) {
  // Two quads, every vertex on the boundary (a strip one quad wide round an island's tip, as
  // at (2949455, 1657305) in the Gulf): the reflex corner (0, 0) of 295° is split 176° + 119°
  // between them, SJ sin 4° = 0.070, and no vertex can move. repair_quads remeshes their
  // hexagon as three quads around a new point joined to (0, 0).
  const double a1 = 86 * kPi / 180, a2 = 151 * kPi / 180;
  const Region region = validated(Shape{"reflex",
                                        {{{{0, -1},
                                           {1, 0},
                                           {std::cos(a1), std::sin(a1)},
                                           {0, 0},
                                           {std::cos(a2), std::sin(a2)},
                                           {-1, -0.8}},
                                          false}}});
  ASSERT_EQ(region.n_points(), 6);
  QuadMesh m = hand_mesh(region, {}, {{0, 1, 2, 3}, {0, 3, 4, 5}});
  const auto before = assess_quality(m, &region);
  ASSERT_TRUE(before.valid) << joined(before.problems);
  EXPECT_NEAR(before.sj_min, std::sin(4 * kPi / 180), 1e-9);
  EXPECT_EQ(detail::repair_quads(m, 0.2, 4), 1);
  const auto after = assess_quality(m, &region);
  EXPECT_TRUE(after.valid) << joined(after.problems);
  EXPECT_GE(after.sj_min, 0.5);  // 0.530
  EXPECT_EQ(m.n_quads(), 3);
  EXPECT_EQ(m.n_vertices(), 7);
  EXPECT_EQ(quads_at(m, 3), 2);
  std::cout << "reflex corner: SJ min " << after.sj_min << "\n";
}

}  // namespace
}  // namespace paraquad
