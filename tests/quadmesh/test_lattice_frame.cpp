// Tests of the mesher's lattice frame (quadmesh/lattice_frame.hpp): its phase follows the
// region's straight sides parallel to it, so that the rows of the front and the lattice are
// one grid and a rectangle, an L or a turned L meshes as that grid (no singular vertex, every
// quad square). Before, the lattice was always half a cell off the box's corner: a
// 50 × 50-cell square meshed as 2 501 quads with two pairs of singular vertices at its
// corners (SJ min 0.76), the turned L with 10 (LatticePhase.HalfCellOffTheRowsLeftCornerPairs).
// A disc, or sides that disagree, keep the half cell.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "../support/random_regions.hpp"
#include "core/context.hpp"
#include "quadmesh/lattice_frame.hpp"
#include "quadmesh/mesher.hpp"
#include "quadmesh/quality.hpp"

namespace paraquad {
namespace {

/// The polygon through `corners` (closed), each side cut into pieces of length `step`
/// (rounded to a whole number), turned by `angle` about the origin and moved by `shift`.
Region polygon(const std::vector<Point>& corners, double step, double angle = 0,
               Point shift = {0, 0}) {
  testing::Shape s{"polygon", {}};
  std::vector<Point> pts;
  const double c = std::cos(angle), sn = std::sin(angle);
  for (std::size_t k = 0; k < corners.size(); ++k) {
    const Point a = corners[k], b = corners[(k + 1) % corners.size()];
    const auto n = std::max<long>(1, std::lround(distance(a, b) / step));
    for (long i = 0; i < n; ++i) {
      const Point p = a + (static_cast<double>(i) / static_cast<double>(n)) * (b - a);
      pts.push_back(Point{c * p.x - sn * p.y, sn * p.x + c * p.y} + shift);
    }
  }
  s.rings.push_back({pts, false, 0});
  return testing::validated(s);
}

/// The distance of x from the nearest multiple of h.
double off_grid(double x, double h) { return std::abs(x - h * std::round(x / h)); }

TEST(LatticeFrame, PhaseFollowsTheSidesParallelToIt) {
  // Sides at x = 0.3 + 2i, y = 0.7 + 2j: the lattice's nodes are on those lines.
  const Region r = polygon({{0, 0}, {40, 0}, {40, 30}, {0, 30}}, 2.0, 0, {0.3, 0.7});
  const LatticeFrame f = lattice_frame_of(r, 2.0);
  EXPECT_LT(off_grid(f.u0 - 0.3, 2.0), 1e-9) << f.u0;
  EXPECT_LT(off_grid(f.v0 - 0.7, 2.0), 1e-9) << f.v0;
}

TEST(LatticeFrame, DiscAndDisagreeingSidesKeepTheHalfCell) {
  testing::Shape s{"disc", {}};
  std::vector<Point> disc;
  for (int i = 0; i < 64; ++i)
    disc.push_back(
        {10 * std::cos(i * std::numbers::pi / 32), 10 * std::sin(i * std::numbers::pi / 32)});
  s.rings.push_back({disc, false, 0});
  auto box_of = [](const Region& region, const LatticeFrame& frame) {
    Box box;
    for (const Point& p : region.points) box.add(frame.to_frame(p));
    return box;
  };
  const Region d = testing::validated(s);
  LatticeFrame f = lattice_frame_of(d, 1.0);
  Box box = box_of(d, f);
  EXPECT_DOUBLE_EQ(f.u0, box.xmin + 0.5);
  EXPECT_DOUBLE_EQ(f.v0, box.ymin + 0.5);
  // Sides 101 apart at h = 2: the left side's phase is 0, the right side's half a cell, and
  // the top and bottom (cut at 2.02) run through every phase.
  const Region r = polygon({{0, 0}, {101, 0}, {101, 101}, {0, 101}}, 2.0);
  f = lattice_frame_of(r, 2.0);
  box = box_of(r, f);
  EXPECT_DOUBLE_EQ(f.u0, box.xmin + 1.0);
  EXPECT_DOUBLE_EQ(f.v0, box.ymin + 1.0);
}

struct Case {
  const char* name;
  Region region;
  std::int64_t quads;
};

TEST(LatticePhase, RectangleAndLShapesMeshAsOneGrid) {
  const std::vector<Point> l{{0, 0}, {120, 0}, {120, 40}, {40, 40}, {40, 90}, {0, 90}};
  const std::vector<Case> cases{
      {"square 100 x 100 at 2", polygon({{0, 0}, {100, 0}, {100, 100}, {0, 100}}, 2.0), 2500},
      {"L at 2", polygon(l, 2.0, 0, {1000, 1000}), 1700},
      {"L turned by 0.5 at 2", polygon(l, 2.0, 0.5), 1700},
      {"rectangle 60 x 36 turned by -0.3 at 3",
       polygon({{0, 0}, {60, 0}, {60, 36}, {0, 36}}, 3.0, -0.3), 240},
  };
  for (const auto& c : cases) {
    MeshOptions o;
    o.size = c.name[0] == 'r' ? 3.0 : 2.0;
    MeshStats stats;
    const QuadMesh mesh = mesh_region(c.region, o, Context{}, stats);
    const MeshQuality q = assess_quality(mesh, nullptr);
    ASSERT_TRUE(q.valid) << c.name;
    EXPECT_EQ(static_cast<std::int64_t>(mesh.quads.size()), c.quads) << c.name;
    EXPECT_EQ(q.singularities, 0) << c.name;
    EXPECT_GT(q.sj_min, 0.999) << c.name;
  }
}

}  // namespace
}  // namespace paraquad
