// transform_for_output: see output_crs.hpp.
#include "io/output_crs.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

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
  // Batches transformed on the worker threads (the module makes a transformation per call,
  // so calls may run at once); each point's image does not depend on the batching, and the
  // largest error and the first failing batch's message are the same whatever the threads.
  constexpr std::size_t kBatch = std::size_t{1} << 15;
  const std::size_t n_batches = (points.size() + kBatch - 1) / kBatch;
  std::vector<double> batch_worst(n_batches, 0.0);
  std::vector<std::string> batch_error(n_batches);
  tbb::parallel_for(std::size_t{0}, n_batches, [&](std::size_t k) {
    const std::size_t first = k * kBatch, n = std::min(kBatch, points.size() - first);
    std::vector<double> x(n), y(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = points[first + i].x, y[i] = points[first + i].y;
    std::string error;
    transform(from.c_str(), to.c_str(), static_cast<std::int64_t>(n), x.data(), y.data(), &error);
    if (!error.empty()) {
      batch_error[k] = fmt::format("{} {}: {}", option, to, error);
      return;
    }
    std::vector<double> bx = x, by = y;
    transform(to.c_str(), from.c_str(), static_cast<std::int64_t>(n), bx.data(), by.data(), &error);
    if (!error.empty()) {
      batch_error[k] = fmt::format("{} {}: back to {}: {}", option, to, from, error);
      return;
    }
    double worst = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const Point p = points[first + i];
      if (!std::isfinite(x[i]) || !std::isfinite(y[i])) {
        batch_error[k] = fmt::format(
            "{} {}: the node at ({:.10g}, {:.10g}) cannot be transformed from {}", option, to,
            p.x, p.y, from);
        return;
      }
      const double e = std::hypot(bx[i] - p.x, by[i] - p.y);
      worst = std::max(worst, std::isfinite(e) ? e : INFINITY);
    }
    // Written only when the whole batch succeeded: a failure leaves the points as given.
    for (std::size_t i = 0; i < n; ++i) points[first + i] = {x[i], y[i]};
    batch_worst[k] = worst;
  });
  double worst = 0.0;
  for (std::size_t k = 0; k < n_batches; ++k) {
    if (!batch_error[k].empty()) throw InputError(batch_error[k]);
    worst = std::max(worst, batch_worst[k]);
  }
  return worst;
}

}  // namespace paraquad
