// The medial axis of a region, sampled, for the feature-size rule (sizing/
// size_field_detail.hpp): Boost.Polygon's Voronoi diagram of the boundary segments.
#include <boost/polygon/point_data.hpp>
#include <boost/polygon/segment_data.hpp>
#include <boost/polygon/voronoi.hpp>
#include <cmath>

#include "sizing/size_field_detail.hpp"

namespace paraquad::sizing_detail {

namespace {

/// A Voronoi site in the region's coordinates: a boundary segment [a, b] or one of its
/// endpoints (the point a).
struct Site {
  Point a, b;
  bool point = false;
  Point nearest(Point q) const {
    if (point) return a;
    const Point d = b - a;
    const double l2 = dot(d, d);
    const double t = l2 > 0 ? std::clamp(dot(q - a, d) / l2, 0.0, 1.0) : 0.0;
    return a + t * d;
  }
};

}  // namespace

std::vector<Point> medial_axis_samples(const Region& region, const RegionLocator& locator,
                                       double spacing, double min_angle_deg) {
  namespace bp = boost::polygon;
  const Box box = region_bounds(region);
  std::vector<Point> out;
  if (box.empty()) return out;
  // Integer input: the box's centre at 0, its larger half-side at 2^30.
  const Point centre{0.5 * (box.xmin + box.xmax), 0.5 * (box.ymin + box.ymax)};
  const double half = 0.5 * std::max(box.width(), box.height());
  if (!(half > 0)) return out;
  const double scale = std::ldexp(1.0, 30) / half;
  auto to_int = [&](Point p) {
    return bp::point_data<int>(static_cast<int>(std::lround((p.x - centre.x) * scale)),
                               static_cast<int>(std::lround((p.y - centre.y) * scale)));
  };
  std::vector<bp::segment_data<int>> segments;
  std::vector<std::pair<std::int64_t, std::int64_t>> ends;  // region point indices
  for (std::int64_t r = 0; r < region.n_rings(); ++r)
    for (auto i = region.ring_start[r]; i < region.ring_start[r + 1]; ++i) {
      const auto j = region.next_in_ring(r, i);
      const auto p = to_int(region.points[i]), q = to_int(region.points[j]);
      if (p == q) continue;
      segments.emplace_back(p, q);
      ends.emplace_back(i, j);
    }
  bp::voronoi_diagram<double> vd;
  bp::construct_voronoi(segments.begin(), segments.end(), &vd);

  auto site_of = [&](const bp::voronoi_diagram<double>::cell_type& cell) {
    const auto k = cell.source_index();
    const auto [i, j] = ends[k];
    Site s{region.points[i], region.points[j], false};
    if (cell.contains_point()) {
      s.point = true;
      if (cell.source_category() == bp::SOURCE_CATEGORY_SEGMENT_END_POINT) s.a = s.b;
    }
    return s;
  };
  auto back = [&](const bp::voronoi_diagram<double>::vertex_type* v) {
    return Point{v->x() / scale + centre.x, v->y() / scale + centre.y};
  };
  const double cos_min = std::cos(min_angle_deg * M_PI / 180.0);
  const double diagonal = std::hypot(box.width(), box.height());
  for (const auto& e : vd.edges()) {
    if (!e.is_primary() || !e.is_finite() || &e > e.twin()) continue;
    const Site s1 = site_of(*e.cell()), s2 = site_of(*e.twin()->cell());
    const Point v0 = back(e.vertex0()), v1 = back(e.vertex1());
    const double chord = distance(v0, v1);
    if (!(chord <= diagonal)) continue;  // longer than the region: outside it
    // The edge's point at t in [0, 1]: a line, or a parabola (points equidistant from the
    // point site P and the segment's line, by their abscissa s along the line: height
    // y = ((s - px)² + py²) / (2 py)).
    const bool curved = !e.is_linear() && s1.point != s2.point;
    const Site& ps = s1.point ? s1 : s2;
    const Site& ss = s1.point ? s2 : s1;
    Point u{}, nrm{};
    double px = 0, py = 0, a0 = 0, a1 = 0;
    if (curved) {
      u = (1.0 / norm(ss.b - ss.a)) * (ss.b - ss.a);
      nrm = {-u.y, u.x};
      py = dot(ps.a - ss.a, nrm);
      if (py < 0) {
        nrm = -1.0 * nrm;
        py = -py;
      }
      px = dot(ps.a - ss.a, u);
      a0 = dot(v0 - ss.a, u);
      a1 = dot(v1 - ss.a, u);
    }
    auto point_at = [&](double t) {
      if (t == 0) return v0;
      if (t == 1) return v1;
      if (!curved || !(py > 0)) return v0 + t * (v1 - v0);
      const double s = a0 + (a1 - a0) * t;
      return ss.a + s * u + (((s - px) * (s - px) + py * py) / (2 * py)) * nrm;
    };
    // An edge never crosses the boundary (its sites are the boundary): one test for all, at
    // its middle (never a vertex, which may be on the boundary).
    if (!locator.inside(point_at(0.5))) continue;
    const auto n = std::max<std::int64_t>(
        2, static_cast<std::int64_t>(std::ceil((curved ? 1.5 : 1.0) * chord / spacing)));
    for (std::int64_t k = 0; k <= n; ++k) {
      const Point q = point_at(static_cast<double>(k) / static_cast<double>(n));
      const Point a = s1.nearest(q) - q, b = s2.nearest(q) - q;
      const double la = norm(a), lb = norm(b);
      if (!(la > 0) || !(lb > 0)) continue;
      if (dot(a, b) < cos_min * la * lb) out.push_back(q);
    }
  }
  return out;
}

}  // namespace paraquad::sizing_detail
