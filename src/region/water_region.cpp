// water_region: see water_region.hpp.
#include "region/water_region.hpp"

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/Polygon_with_holes_2.h>
#include <fmt/format.h>

#include <algorithm>
#include <iterator>

#include "core/error.hpp"

namespace paraquad {

namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using Polygon = CGAL::Polygon_2<K>;
using PolygonWithHoles = CGAL::Polygon_with_holes_2<K>;
using PolygonSet = CGAL::Polygon_set_2<K>;

std::string ring_name(const Region& r, std::int64_t ring) {
  const auto& s = r.ring_source[ring];
  if (s.feature < 0) return fmt::format("{}: ring {}", r.source, ring);
  return fmt::format("{}: feature {} polygon {} ring {}", r.source, s.feature, s.polygon, s.ring);
}

/// Ring `ring` of `r` as a CGAL polygon, counter-clockwise unless `clockwise`; repeated
/// points dropped. Throws InputError when it is not simple.
Polygon ring_polygon(const Region& r, std::int64_t ring, bool clockwise) {
  Polygon p;
  for (auto i = r.ring_start[ring]; i < r.ring_start[ring + 1]; ++i) {
    const K::Point_2 q(r.points[i].x, r.points[i].y);
    if (p.is_empty() || p.container().back() != q) p.push_back(q);
  }
  while (p.size() > 1 && p.container().front() == p.container().back()) p.container().pop_back();
  if (p.size() < 3 || !p.is_simple())
    throw InputError(fmt::format("{} is not a simple polygon ({} points): the land and the "
                                 "domain must be valid polygons",
                                 ring_name(r, ring), p.size()));
  if ((p.orientation() == CGAL::CLOCKWISE) != clockwise) p.reverse_orientation();
  return p;
}

/// Each outer ring of `r` with the holes that follow it.
std::vector<PolygonWithHoles> polygons(const Region& r) {
  std::vector<PolygonWithHoles> out;
  for (std::int64_t ring = 0; ring < r.n_rings(); ++ring) {
    if (!r.ring_is_hole[ring]) {
      out.emplace_back(ring_polygon(r, ring, false));
    } else if (!out.empty()) {
      out.back().add_hole(ring_polygon(r, ring, true));
    } else {
      throw InputError(fmt::format("{} is a hole before any outer ring", ring_name(r, ring)));
    }
  }
  return out;
}

double area(const PolygonWithHoles& p) {
  double a = CGAL::to_double(p.outer_boundary().area());
  for (auto h = p.holes_begin(); h != p.holes_end(); ++h) a += CGAL::to_double(h->area());
  return a;
}

}  // namespace

Region box_region(const Box& box, const std::string& crs) {
  Region r;
  r.source = fmt::format("domain [{:.10g}, {:.10g}] x [{:.10g}, {:.10g}]", box.xmin, box.xmax,
                         box.ymin, box.ymax);
  r.crs = crs;
  r.begin_ring(false);
  for (const Point p : {Point{box.xmin, box.ymin}, Point{box.xmax, box.ymin},
                        Point{box.xmax, box.ymax}, Point{box.xmin, box.ymax}})
    r.add_point(p);
  r.end_ring();
  return r;
}

WaterRegion water_region(const Region& land, const Region& domain, std::optional<Point> seed) {
  WaterRegion w;
  const auto land_polygons = polygons(land);
  const auto domain_polygons = polygons(domain);
  w.land_polygons = static_cast<std::int64_t>(land_polygons.size());
  PolygonSet land_set;
  land_set.join(land_polygons.begin(), land_polygons.end());
  PolygonSet water;
  water.join(domain_polygons.begin(), domain_polygons.end());
  water.difference(land_set);
  std::vector<PolygonWithHoles> pieces;
  water.polygons_with_holes(std::back_inserter(pieces));
  w.pieces = static_cast<std::int64_t>(pieces.size());
  if (pieces.empty())
    throw InputError(fmt::format("{}: no water inside the domain ({}): the land covers it all",
                                 land.source, domain.source));
  std::size_t keep = 0;
  if (seed) {
    const K::Point_2 s(seed->x, seed->y);
    keep = pieces.size();
    for (std::size_t i = 0; i < pieces.size() && keep == pieces.size(); ++i) {
      bool inside = pieces[i].outer_boundary().bounded_side(s) == CGAL::ON_BOUNDED_SIDE;
      for (auto h = pieces[i].holes_begin(); inside && h != pieces[i].holes_end(); ++h)
        inside = h->bounded_side(s) == CGAL::ON_UNBOUNDED_SIDE;
      if (inside) keep = i;
    }
    if (keep == pieces.size())
      throw InputError(fmt::format("--seed-point {:.10g},{:.10g}: not in the water inside the "
                                   "domain ({} pieces)",
                                   seed->x, seed->y, pieces.size()));
  } else {
    for (std::size_t i = 1; i < pieces.size(); ++i)
      if (area(pieces[i]) > area(pieces[keep])) keep = i;
  }
  for (std::size_t i = 0; i < pieces.size(); ++i)
    if (i != keep) ++w.pieces_dropped, w.area_dropped += area(pieces[i]);
  w.area_kept = area(pieces[keep]);
  if (w.pieces_dropped)
    w.notes.push_back(fmt::format(
        "{}: {} water pieces not connected to the {} one dropped ({:.6g} of area, {:.3g} of the "
        "water)",
        land.source, w.pieces_dropped, seed ? "seed point's" : "largest", w.area_dropped,
        w.area_dropped / (w.area_dropped + w.area_kept)));

  // The domain's edges, to tag the water's segments that lie on them.
  std::vector<K::Segment_2> domain_edges;
  for (const auto& d : domain_polygons) {
    const auto add = [&](const Polygon& p) {
      for (auto e = p.edges_begin(); e != p.edges_end(); ++e) domain_edges.push_back(*e);
    };
    add(d.outer_boundary());
    for (auto h = d.holes_begin(); h != d.holes_end(); ++h) add(*h);
  }
  const auto on_domain_edge = [&](const K::Point_2& a, const K::Point_2& b) {
    for (const auto& e : domain_edges)
      if (e.has_on(a) && e.has_on(b)) return true;
    return false;
  };
  Region& r = w.region;
  r.source = land.source + " within " + domain.source;
  r.crs = land.crs;
  const auto add_ring = [&](const Polygon& p, bool hole) {
    r.begin_ring(hole);
    const auto n = p.size();
    for (std::size_t i = 0; i < n; ++i) {
      const K::Point_2& a = p[i];
      const K::Point_2& b = p[(i + 1) % n];
      const bool open = on_domain_edge(a, b);
      w.open_segments += open;
      r.add_point({CGAL::to_double(a.x()), CGAL::to_double(a.y())}, open ? kDomainEdgeTag : 1);
    }
    r.end_ring();
  };
  add_ring(pieces[keep].outer_boundary(), false);
  for (auto h = pieces[keep].holes_begin(); h != pieces[keep].holes_end(); ++h) add_ring(*h, true);
  return w;
}

}  // namespace paraquad
