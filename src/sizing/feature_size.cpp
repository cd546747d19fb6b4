// The medial axis of a region, sampled, for the feature-size rule (sizing/
// size_field_detail.hpp): Boost.Polygon's Voronoi diagram of the boundary segments.
#include <boost/polygon/point_data.hpp>
#include <boost/polygon/segment_data.hpp>
#include <boost/polygon/voronoi.hpp>
#include <cmath>

#include "sizing/size_field_detail.hpp"

namespace paraquad::sizing_detail {

namespace {

/// A Voronoi site in the region's coordinates: a boundary segment [a, b] (region points ia,
/// ib) or one of its endpoints (point a, index ia; ib = -1).
struct Site {
  Point a, b;
  std::int64_t ia = -1, ib = -1;
  bool point = false;
  Point nearest(Point q) const {
    if (point) return a;
    const Point d = b - a;
    const double l2 = dot(d, d);
    const double t = l2 > 0 ? std::clamp(dot(q - a, d) / l2, 0.0, 1.0) : 0.0;
    return a + t * d;
  }
  bool adjacent(const Site& o) const {
    return ia == o.ia || ia == o.ib || (ib >= 0 && (ib == o.ia || ib == o.ib));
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
    Site s{region.points[i], region.points[j], i, j, false};
    if (cell.contains_point()) {
      s.point = true;
      if (cell.source_category() == bp::SOURCE_CATEGORY_SEGMENT_END_POINT) {
        s.a = s.b;
        s.ia = s.ib;
      }
      s.ib = -1;
    }
    return s;
  };
  auto back = [&](const bp::voronoi_diagram<double>::vertex_type* v) {
    return Point{v->x() / scale + centre.x, v->y() / scale + centre.y};
  };
  const double cos_min = std::cos(min_angle_deg * M_PI / 180.0);
  std::vector<Point> samples;
  for (const auto& e : vd.edges()) {
    if (!e.is_primary() || !e.is_finite() || &e > e.twin()) continue;
    const Site s1 = site_of(*e.cell()), s2 = site_of(*e.twin()->cell());
    if (s1.adjacent(s2)) continue;
    const Point v0 = back(e.vertex0()), v1 = back(e.vertex1());
    const double chord = distance(v0, v1);
    samples.clear();
    if (e.is_linear() || s1.point == s2.point) {
      // At least 2 pieces, so that the middle sample (the inside test's) is no vertex.
      const auto n =
          std::max<std::int64_t>(2, static_cast<std::int64_t>(std::ceil(chord / spacing)));
      for (std::int64_t k = 0; k <= n; ++k)
        samples.push_back(v0 + (static_cast<double>(k) / static_cast<double>(n)) * (v1 - v0));
    } else {
      // A parabola: points equidistant from the point site P and the segment's line, by the
      // abscissa s along the line: height y = ((s - px)² + py²) / (2 py).
      const Site& ps = s1.point ? s1 : s2;
      const Site& ss = s1.point ? s2 : s1;
      const Point d = ss.b - ss.a;
      const double len = norm(d);
      const Point u = (1.0 / len) * d;
      Point nrm{-u.y, u.x};
      double py = dot(ps.a - ss.a, nrm);
      if (py < 0) {
        nrm = -1.0 * nrm;
        py = -py;
      }
      const double px = dot(ps.a - ss.a, u);
      const double a0 = dot(v0 - ss.a, u), a1 = dot(v1 - ss.a, u);
      const auto n =
          std::max<std::int64_t>(2, static_cast<std::int64_t>(std::ceil(1.5 * chord / spacing)));
      samples.push_back(v0);
      for (std::int64_t k = 1; k < n; ++k) {
        const double s = a0 + (a1 - a0) * static_cast<double>(k) / static_cast<double>(n);
        const double y = py > 0 ? ((s - px) * (s - px) + py * py) / (2 * py) : 0.0;
        samples.push_back(ss.a + s * u + y * nrm);
      }
      samples.push_back(v1);
    }
    // An edge never crosses the boundary (its sites are the boundary): one test for all.
    if (!locator.inside(samples[samples.size() / 2])) continue;
    for (const Point q : samples) {
      const Point a = s1.nearest(q) - q, b = s2.nearest(q) - q;
      const double la = norm(a), lb = norm(b);
      if (!(la > 0) || !(lb > 0)) continue;
      if (dot(a, b) < cos_min * la * lb) out.push_back(q);
    }
  }
  return out;
}

}  // namespace paraquad::sizing_detail
