// The raster size rules (size_raster.hpp): the band read once through the OGR reader
// module, then sampled from memory by the inverse geotransform and bilinear interpolation.
#include "io/size_raster.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <numbers>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "io/ogr_loader.hpp"
#include "io/ogr_module.hpp"

namespace paraquad {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kM2Period = 12.42 * 3600.0;  ///< s
constexpr double kGravity = 9.81;             ///< m/s²

/// A raster in memory, shared (read only) by every copy of its sampler.
struct RasterGrid {
  std::string file;
  std::int64_t nx = 0, ny = 0;
  double gx = 0, gy = 0;  ///< the geotransform's origin (g0, g3)
  /// The inverse of the geotransform's linear part: (col, row) = inv · (x - gx, y - gy).
  double i11 = 1, i12 = 0, i21 = 0, i22 = 1;
  std::vector<float> values;  ///< NaN: no value
  bool transform = false;
  std::string region_crs, raster_crs_wkt;
  ogr_module::TransformFunction transform_points = nullptr;

  /// The bilinear value at p (raster coordinates), or NaN: see size_raster.hpp.
  double value(double x, double y) const {
    const double dx = x - gx, dy = y - gy;
    const double u = i11 * dx + i12 * dy, v = i21 * dx + i22 * dy;
    const auto fnx = static_cast<double>(nx), fny = static_cast<double>(ny);
    if (!(u >= 0.0 && u <= fnx && v >= 0.0 && v <= fny)) return kNaN;  // also for a NaN p
    const auto ci = std::min(static_cast<std::int64_t>(u), nx - 1);
    const auto cj = std::min(static_cast<std::int64_t>(v), ny - 1);
    if (std::isnan(values[cj * nx + ci])) return kNaN;
    const double fu = u - 0.5, fv = v - 0.5;
    const double fi = std::floor(fu), fj = std::floor(fv);
    const double tu = fu - fi, tv = fv - fj;
    const auto i0 = static_cast<std::int64_t>(fi), j0 = static_cast<std::int64_t>(fj);
    double sum = 0.0, weight = 0.0;
    for (int b = 0; b < 2; ++b) {
      const std::int64_t j = j0 + b;
      if (j < 0 || j >= ny) continue;
      const double wv = b ? tv : 1.0 - tv;
      for (int a = 0; a < 2; ++a) {
        const std::int64_t i = i0 + a;
        if (i < 0 || i >= nx) continue;
        const double w = (a ? tu : 1.0 - tu) * wv;
        const float c = values[j * nx + i];
        if (w == 0.0 || std::isnan(c)) continue;
        sum += w * c;
        weight += w;
      }
    }
    // Exact bilinear when all four are there (weight 1 up to rounding; not divided, so
    // that a linear function comes out exact).
    if (weight >= 1.0 - 1e-12) return sum;
    return sum / weight;
  }

  /// value() at every point, after transforming the batch to the raster's CRS.
  void sample(std::span<const Point> points, std::span<double> out) const {
    const std::size_t n = std::min(points.size(), out.size());
    if (n == 0) return;
    if (!transform) {
      for (std::size_t k = 0; k < n; ++k) out[k] = value(points[k].x, points[k].y);
      return;
    }
    std::vector<double> xs(n), ys(n);
    for (std::size_t k = 0; k < n; ++k) {
      xs[k] = points[k].x;
      ys[k] = points[k].y;
    }
    std::string error;
    // One transformation per batch, made by this call: OGRCoordinateTransformation objects
    // must not be shared between threads.
    transform_points(region_crs.c_str(), raster_crs_wkt.c_str(), static_cast<std::int64_t>(n),
                     xs.data(), ys.data(), &error);
    if (!error.empty()) throw InputError(fmt::format("{}: {}", file, error));
    for (std::size_t k = 0; k < n; ++k) out[k] = value(xs[k], ys[k]);
  }
};

std::shared_ptr<RasterGrid> load_raster(const std::string& path, const std::string& region_crs) {
  const auto read = reinterpret_cast<ogr_module::RasterReadFunction>(
      ogr_module_symbol(path, ogr_module::kRasterReadSymbol));
  ogr_module::Raster raster;
  read(path.c_str(), region_crs.c_str(), kMaxRasterCells, &raster);
  if (!raster.error.empty()) throw InputError(raster.error);
  auto grid = std::make_shared<RasterGrid>();
  grid->file = path;
  grid->nx = raster.nx;
  grid->ny = raster.ny;
  const auto& g = raster.geotransform;
  const double det = g[1] * g[5] - g[2] * g[4];
  if (!std::isfinite(det) || det == 0.0 || !std::isfinite(g[0]) || !std::isfinite(g[3]))
    throw InputError(
        fmt::format("{}: the raster's geotransform ({}, {}, {}, {}, {}, {}) cannot "
                    "be inverted",
                    path, g[0], g[1], g[2], g[3], g[4], g[5]));
  grid->gx = g[0];
  grid->gy = g[3];
  grid->i11 = g[5] / det;
  grid->i12 = -g[2] / det;
  grid->i21 = -g[4] / det;
  grid->i22 = g[1] / det;
  grid->values = std::move(raster.values);
  grid->transform = raster.transform;
  if (grid->transform) {
    grid->region_crs = region_crs;
    grid->raster_crs_wkt = std::move(raster.crs_wkt);
    grid->transform_points = reinterpret_cast<ogr_module::TransformFunction>(
        ogr_module_symbol(path, ogr_module::kTransformSymbol));
  }
  return grid;
}

}  // namespace

double wavelength_size(double depth, double wavelength) {
  if (!(depth > 0.0)) return kInf;  // land, a tidal flat, NaN (no value)
  return kM2Period * std::sqrt(kGravity * depth) / wavelength;
}

SampledRule raster_size_rule(const std::string& path, const std::string& region_crs) {
  auto loaded = load_raster(path, region_crs);
  // Cells <= 0 have no value (see the header), decided once here rather than per sample.
  for (auto& v : loaded->values)
    if (!(v > 0.0f)) v = std::numeric_limits<float>::quiet_NaN();
  std::shared_ptr<const RasterGrid> grid = std::move(loaded);
  return {fmt::format("size-field {}", path),
          [grid](std::span<const Point> points, std::span<double> out) {
            grid->sample(points, out);
            for (double& h : out)
              if (!(h > 0.0) || !std::isfinite(h)) h = kInf;
          }};
}

SampledRule wavelength_size_rule(const std::string& dem_path, const std::string& region_crs,
                                 double wavelength, double depth_sign) {
  if (!(wavelength > 0.0) || !std::isfinite(wavelength))
    throw InputError(
        fmt::format("--wavelength {}: must be a positive number (cells per M2 "
                    "tidal wavelength)",
                    wavelength));
  if (depth_sign != 1.0 && depth_sign != -1.0)
    throw InputError(
        fmt::format("{}: the depth sign must be +1 (depth positive down) or -1 "
                    "(elevations), not {}",
                    dem_path, depth_sign));
  std::shared_ptr<const RasterGrid> grid = load_raster(dem_path, region_crs);
  return {fmt::format("depth {} / {} per M2 wavelength", dem_path, wavelength),
          [grid, wavelength, depth_sign](std::span<const Point> points, std::span<double> out) {
            grid->sample(points, out);
            for (double& h : out) h = wavelength_size(depth_sign * h, wavelength);
          }};
}

std::function<std::int64_t(std::span<const Point>, std::span<double>)> node_depth_sampler(
    const std::string& dem_path, const std::string& region_crs, double depth_sign,
    double search_radius) {
  if (depth_sign != 1.0 && depth_sign != -1.0)
    throw InputError(
        fmt::format("{}: the depth sign must be +1 (depth positive down) or -1 "
                    "(elevations), not {}",
                    dem_path, depth_sign));
  if (!(search_radius >= 0.0) || !std::isfinite(search_radius))
    throw InputError(fmt::format("--depth-search {}: must be a distance >= 0", search_radius));
  std::shared_ptr<const RasterGrid> grid = load_raster(dem_path, region_crs);
  return [grid, depth_sign, search_radius](std::span<const Point> points,
                                           std::span<double> out) -> std::int64_t {
    const std::size_t n = std::min(points.size(), out.size());
    grid->sample(points.first(n), out.first(n));
    std::vector<std::size_t> missing;
    for (std::size_t i = 0; i < n; ++i)
      if (std::isnan(out[i]))
        missing.push_back(i);
      else
        out[i] *= depth_sign;
    // Circle by circle, every point still missing at once (one transformation per batch).
    constexpr int kCircles = 8, kProbes = 16;
    const std::size_t searching = missing.size();
    std::vector<Point> probes;
    std::vector<double> values;
    for (int c = 1; c <= kCircles && !missing.empty() && search_radius > 0; ++c) {
      const double r = search_radius * c / kCircles;
      probes.clear();
      for (const auto i : missing)
        for (int k = 0; k < kProbes; ++k) {
          const double a = 2.0 * std::numbers::pi * k / kProbes;
          probes.push_back({points[i].x + r * std::cos(a), points[i].y + r * std::sin(a)});
        }
      values.assign(probes.size(), kNaN);
      grid->sample(probes, values);
      std::vector<std::size_t> still;
      for (std::size_t m = 0; m < missing.size(); ++m) {
        bool found = false;
        for (int k = 0; k < kProbes && !found; ++k)
          if (const double v = values[m * kProbes + k]; !std::isnan(v)) {
            out[missing[m]] = depth_sign * v;
            found = true;
          }
        if (!found) still.push_back(missing[m]);
      }
      missing = std::move(still);
    }
    if (!missing.empty()) {
      const Point p = points[missing.front()];
      throw InputError(fmt::format(
          "{}: no depth for the node at ({:.10g}, {:.10g}) ({} nodes without one): it is "
          "outside the raster or on nodata, and no cell with a value lies within "
          "--depth-search {} of it",
          grid->file, p.x, p.y, missing.size(), search_radius));
    }
    return static_cast<std::int64_t>(searching);
  };
}

}  // namespace paraquad
