// mark_open_boundary: see open_boundary.hpp. The lines' segments go into an R-tree
// (Boost.Geometry); each boundary segment's ends and midpoint ask it for the nearest.
#include "io/open_boundary.hpp"

#include <fmt/format.h>

#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "io/ogr_loader.hpp"
#include "io/ogr_module.hpp"

namespace paraquad {

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;
using BgPoint = bg::model::d2::point_xy<double>;
using BgSegment = bg::model::segment<BgPoint>;

OpenBoundaryMarking mark_open_boundary(Region& region, const std::string& lines_path,
                                       double tolerance, std::int32_t tag,
                                       const std::string& attribute) {
  if (!(tolerance >= 0.0) || !std::isfinite(tolerance))
    throw InputError(fmt::format("--open-tolerance {}: must be a distance >= 0", tolerance));
  ogr_module::Result lines;
  reinterpret_cast<ogr_module::ReadLinesFunction>(
      ogr_module_symbol(lines_path, ogr_module::kReadLinesSymbol))(
      lines_path.c_str(), region.crs.c_str(), attribute.c_str(), &lines);
  if (!lines.error.empty()) throw InputError(lines.error);
  OpenBoundaryMarking marked;
  marked.notes = std::move(lines.notes);
  std::vector<BgSegment> segments;
  for (const auto& line : lines.rings)
    for (std::size_t i = 0; i + 3 < line.xy.size(); i += 2)
      segments.emplace_back(BgPoint(line.xy[i], line.xy[i + 1]),
                            BgPoint(line.xy[i + 2], line.xy[i + 3]));
  const bgi::rtree<BgSegment, bgi::rstar<16>> tree(segments.begin(), segments.end());

  Box box;
  for (const auto& p : region.points) box.add(p);
  const double tol =
      tolerance > 0 ? tolerance : 1e-9 * std::hypot(box.xmax - box.xmin, box.ymax - box.ymin);
  const auto near = [&](double x, double y) {
    const BgPoint p(x, y);
    for (auto it = tree.qbegin(bgi::nearest(p, 1)); it != tree.qend(); ++it)
      return bg::distance(p, *it) <= tol;
    return false;
  };
  marked.lines = static_cast<std::int64_t>(lines.rings.size());
  for (std::int64_t r = 0; r < region.n_rings(); ++r)
    for (auto i = region.ring_start[r]; i < region.ring_start[r + 1]; ++i) {
      const Point a = region.points[i], b = region.points[region.next_in_ring(r, i)];
      if (near(a.x, a.y) && near(b.x, b.y) && near(0.5 * (a.x + b.x), 0.5 * (a.y + b.y))) {
        region.segment_tag[i] = tag;
        ++marked.segments;
        marked.length += std::hypot(b.x - a.x, b.y - a.y);
      }
    }
  if (marked.segments == 0)
    throw InputError(fmt::format("{}: no boundary segment of {} lies within {:.6g} of its {} "
                                 "lines (give --open-tolerance D for lines drawn by hand)",
                                 lines_path, region.source, tol, marked.lines));
  return marked;
}

}  // namespace paraquad
