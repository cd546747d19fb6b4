// transform_for_output: see output_crs.hpp.
#include "io/output_crs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "io/ogr_loader.hpp"
#include "io/ogr_module.hpp"

namespace paraquad {

double transform_for_output(const std::string& from, const std::string& to,
                            std::span<Point> points, const std::string& option) {
  if (from.empty())
    throw InputError(fmt::format("{} {}: the mesh has no CRS (model units) to transform from",
                                 option, to));
  const auto transform = reinterpret_cast<ogr_module::TransformFunction>(
      ogr_module_symbol(option + " " + to, ogr_module::kTransformSymbol));
  constexpr std::size_t kBatch = std::size_t{1} << 16;
  std::vector<double> x, y, bx, by;
  double worst = 0.0;
  for (std::size_t first = 0; first < points.size(); first += kBatch) {
    const std::size_t n = std::min(kBatch, points.size() - first);
    x.resize(n), y.resize(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = points[first + i].x, y[i] = points[first + i].y;
    std::string error;
    transform(from.c_str(), to.c_str(), static_cast<std::int64_t>(n), x.data(), y.data(), &error);
    if (!error.empty()) throw InputError(fmt::format("{} {}: {}", option, to, error));
    bx = x, by = y;
    transform(to.c_str(), from.c_str(), static_cast<std::int64_t>(n), bx.data(), by.data(), &error);
    if (!error.empty()) throw InputError(fmt::format("{} {}: back to {}: {}", option, to, from, error));
    for (std::size_t i = 0; i < n; ++i) {
      const Point p = points[first + i];
      if (!std::isfinite(x[i]) || !std::isfinite(y[i]))
        throw InputError(fmt::format("{} {}: the node at ({:.10g}, {:.10g}) cannot be transformed "
                                     "from {}",
                                     option, to, p.x, p.y, from));
      const double e = std::hypot(bx[i] - p.x, by[i] - p.y);
      worst = std::max(worst, std::isfinite(e) ? e : INFINITY);
      points[first + i] = {x[i], y[i]};
    }
  }
  return worst;
}

}  // namespace paraquad
