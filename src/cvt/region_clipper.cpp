// paraquad — the region's boundary segments in an R-tree, for clipping and point location.
#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>

#include <algorithm>
#include <cmath>

#include "cvt/clipped_voronoi.hpp"

namespace paraquad::cvt_detail {
namespace {
namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;
using BPoint = bg::model::point<double, 2, bg::cs::cartesian>;
using BSegment = bg::model::segment<BPoint>;
using BBox = bg::model::box<BPoint>;
using Value = std::pair<BSegment, std::int64_t>;
}  // namespace

struct RegionClipper::Index {
  bgi::rtree<Value, bgi::rstar<16>> tree;
  // Point location grid over the bounds: per cell 1 inside, 0 outside, -1 when a boundary
  // segment comes near it (then the nearest segment decides).
  int nx = 0, ny = 0;
  double cell_w = 0.0, cell_h = 0.0;
  std::vector<std::int8_t> status;
};

RegionClipper::RegionClipper(const Region& region)
    : region_(region), bounds_(region_bounds(region)), index_(std::make_unique<Index>()) {
  std::vector<Value> values;
  values.reserve(region.points.size());
  segment_ring_.resize(region.points.size());
  for (std::int64_t r = 0; r < region.n_rings(); ++r)
    for (std::int64_t i = region.ring_start[r]; i < region.ring_start[r + 1]; ++i) {
      const Point a = region.points[i], b = region.points[region.next_in_ring(r, i)];
      values.emplace_back(BSegment(BPoint(a.x, a.y), BPoint(b.x, b.y)), i);
      segment_ring_[i] = r;
    }
  index_->tree = bgi::rtree<Value, bgi::rstar<16>>(values.begin(), values.end());  // packed
  build_location_grid();
}

// Most inside() calls come from cells the boundary does not meet (open water, once every
// iteration for every such cell): a nearest-segment query each (≈ 15 % of the CVT on the
// Gulf). A grid with about one cell per segment answers them instead: every grid cell that
// a segment comes near (its pieces' boxes, padded) is left to the nearest-segment rule; the
// others form connected areas free of boundary, each wholly inside or outside, decided once
// by that rule at one cell's centre. The answers are the rule's own.
void RegionClipper::build_location_grid() {
  Index& g = *index_;
  const double w = bounds_.width(), h = bounds_.height();
  if (!(w > 0 && h > 0) || region_.points.empty()) return;
  const double side = std::sqrt(w * h / static_cast<double>(region_.points.size()));
  g.nx = std::clamp(static_cast<int>(std::ceil(w / side)), 1, 4096);
  g.ny = std::clamp(static_cast<int>(std::ceil(h / side)), 1, 4096);
  g.cell_w = w / g.nx;
  g.cell_h = h / g.ny;
  g.status.assign(static_cast<std::size_t>(g.nx) * g.ny, 2);  // 2: not known yet
  const double pad = 1e-6 * std::max(g.cell_w, g.cell_h);
  auto column = [&](double x) { return std::clamp(static_cast<int>(std::floor((x - bounds_.xmin) / g.cell_w)), 0, g.nx - 1); };
  auto row = [&](double y) { return std::clamp(static_cast<int>(std::floor((y - bounds_.ymin) / g.cell_h)), 0, g.ny - 1); };
  for (std::int64_t r = 0; r < region_.n_rings(); ++r)
    for (std::int64_t i = region_.ring_start[r]; i < region_.ring_start[r + 1]; ++i) {
      const Point a = region_.points[i], b = region_.points[region_.next_in_ring(r, i)];
      // Pieces no longer than a cell, so that a long slanted segment marks only its cells.
      const int pieces = 1 + static_cast<int>(std::min(
                                 1e6, std::max(std::fabs(b.x - a.x) / g.cell_w,
                                               std::fabs(b.y - a.y) / g.cell_h)));
      for (int k = 0; k < pieces; ++k) {
        const Point p = a + (static_cast<double>(k) / pieces) * (b - a);
        const Point q = k + 1 == pieces ? b : a + (static_cast<double>(k + 1) / pieces) * (b - a);
        const int x0 = column(std::min(p.x, q.x) - pad), x1 = column(std::max(p.x, q.x) + pad);
        const int y0 = row(std::min(p.y, q.y) - pad), y1 = row(std::max(p.y, q.y) + pad);
        for (int y = y0; y <= y1; ++y)
          for (int x = x0; x <= x1; ++x) g.status[static_cast<std::size_t>(y) * g.nx + x] = -1;
      }
    }
  std::vector<std::size_t> stack;
  for (std::size_t c0 = 0; c0 < g.status.size(); ++c0) {
    if (g.status[c0] != 2) continue;
    const int x = static_cast<int>(c0 % g.nx), y = static_cast<int>(c0 / g.nx);
    const Point centre{bounds_.xmin + (x + 0.5) * g.cell_w, bounds_.ymin + (y + 0.5) * g.cell_h};
    const std::int8_t in = nearest_segment_inside(centre) ? 1 : 0;
    g.status[c0] = in;
    stack.assign(1, c0);
    while (!stack.empty()) {
      const std::size_t c = stack.back();
      stack.pop_back();
      const int cx = static_cast<int>(c % g.nx), cy = static_cast<int>(c / g.nx);
      const std::size_t around[4] = {cx > 0 ? c - 1 : c, cx + 1 < g.nx ? c + 1 : c,
                                     cy > 0 ? c - g.nx : c, cy + 1 < g.ny ? c + g.nx : c};
      for (const std::size_t n : around)
        if (g.status[n] == 2) g.status[n] = in, stack.push_back(n);
    }
  }
}

RegionClipper::~RegionClipper() = default;

void RegionClipper::segments_near(const Box& box, std::vector<std::int64_t>& out) const {
  out.clear();
  const BBox q(BPoint(box.xmin, box.ymin), BPoint(box.xmax, box.ymax));
  // One non-incremental query (the incremental iterator cost twice as much here).
  thread_local std::vector<Value> hits;
  hits.clear();
  index_->tree.query(bgi::intersects(q), std::back_inserter(hits));
  for (const Value& v : hits) out.push_back(v.second);
}

bool RegionClipper::inside(Point p) const {
  if (p.x < bounds_.xmin || p.x > bounds_.xmax || p.y < bounds_.ymin || p.y > bounds_.ymax)
    return false;
  const Index& g = *index_;
  if (!g.status.empty()) {
    const int x = std::clamp(static_cast<int>(std::floor((p.x - bounds_.xmin) / g.cell_w)), 0, g.nx - 1);
    const int y = std::clamp(static_cast<int>(std::floor((p.y - bounds_.ymin) / g.cell_h)), 0, g.ny - 1);
    const std::int8_t s = g.status[static_cast<std::size_t>(y) * g.nx + x];
    if (s >= 0) return s == 1;
  }
  return nearest_segment_inside(p);
}

bool RegionClipper::nearest_segment_inside(Point p) const {
  auto it = index_->tree.qbegin(bgi::nearest(BPoint(p.x, p.y), 1));
  if (it == index_->tree.qend()) return false;
  // The region lies to the left of every segment. At the nearest point of the nearest
  // segment the side of p is that of the segment — unless the nearest point is a vertex,
  // where both segments meeting there decide: at a convex corner p must be left of both,
  // at a reflex corner left of either.
  const std::int64_t s = it->second;
  const std::int64_t r = segment_ring_[s];
  const Point a = region_.points[s], b = region_.points[region_.next_in_ring(r, s)];
  const Point ab = b - a;
  const double len2 = dot(ab, ab);
  const double t = len2 > 0 ? dot(p - a, ab) / len2 : 0.0;
  if (t > 0.0 && t < 1.0) return cross(ab, p - a) > 0.0;
  // Vertex v = a (t ≤ 0) with the previous segment, or v = b (t ≥ 1) with the next one.
  Point u, v, w;
  if (t <= 0.0) {
    const std::int64_t prev = s == region_.ring_start[r] ? region_.ring_start[r + 1] - 1 : s - 1;
    u = region_.points[prev], v = a, w = b;
  } else {
    u = a, v = b, w = region_.points[region_.next_in_ring(r, region_.next_in_ring(r, s))];
  }
  const bool left_in = cross(v - u, p - u) > 0.0;
  const bool left_out = cross(w - v, p - v) > 0.0;
  return cross(v - u, w - v) >= 0.0 ? (left_in && left_out) : (left_in || left_out);
}

}  // namespace paraquad::cvt_detail
