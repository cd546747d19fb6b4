// The library's regions: read_region, region_from_rings, and the Region handle.

#include <fmt/format.h>

#include <cmath>

#include "api_detail.hpp"
#include "core/context.hpp"
#include "io/region_io.hpp"
#include "region/validate.hpp"

// The public headers last (api_detail.hpp says why).
// clang-format off
#include "paraquad/region.hpp"
// clang-format on

namespace paraquad {
namespace {

/// Validates `region` (orienting its rings) and wraps it; InputError becomes InvalidRegion.
api::Region validated(detail::InternalRegion region) {
  detail::translate_errors(true, [&] {
    Context ctx;
    ctx.log = [](std::string_view) {};
    validate_region(region, ctx);
  });
  auto data = std::make_shared<detail::RegionData>();
  data->region = std::move(region);
  return api::Region(std::move(data));
}

}  // namespace

inline namespace api {

Region::Region(std::shared_ptr<const detail::RegionData> data) : data_(std::move(data)) {}

std::int64_t Region::n_rings() const { return data_->region.n_rings(); }
std::int64_t Region::n_segments() const { return data_->region.n_points(); }

Ring Region::ring(std::int64_t r) const {
  const auto& g = data_->region;
  if (r < 0 || r >= g.n_rings())
    throw InvalidInput(fmt::format("{}: no ring {} (it has {})", g.source, r, g.n_rings()));
  Ring ring;
  ring.reserve(static_cast<std::size_t>(g.ring_size(r)));
  for (auto i = g.ring_start[r]; i < g.ring_start[r + 1]; ++i)
    ring.push_back({g.points[i].x, g.points[i].y});
  return ring;
}

bool Region::is_hole(std::int64_t r) const {
  (void)ring(r);  // range check
  return data_->region.ring_is_hole[r] != 0;
}

double Region::area() const { return region_area(data_->region); }
std::string Region::source() const { return data_->region.source; }
std::string Region::crs() const { return data_->region.crs; }

Region read_region(const std::string& path, const ReadOptions& options) {
  detail::InternalRegion region;
  detail::translate_errors(true, [&] {
    Context ctx;
    ctx.log = [](std::string_view) {};
    region = paraquad::read_region(path, {options.layer, options.crs}, ctx);
  });
  return validated(std::move(region));
}

Region region_from_rings(const std::vector<Ring>& rings, const std::string& name,
                         const std::string& crs) {
  detail::InternalRegion region;
  region.source = name;
  region.crs = crs;
  region.ring_roles_from_nesting = true;  // holes by nesting, as for a Triangle .poly
  if (rings.empty()) throw InvalidRegion(fmt::format("{}: no rings", name));
  for (std::size_t r = 0; r < rings.size(); ++r) {
    const auto& ring = rings[r];
    if (ring.size() < 3)
      throw InvalidRegion(fmt::format("{}: ring {} has {} vertices (a ring needs at least 3)", name,
                                      r, ring.size()));
    region.begin_ring(false, RingSource{-1, 0, static_cast<std::int32_t>(r)});
    // A ring given closed (its last vertex repeating its first) is taken once.
    const std::size_t n =
        ring.size() > 3 && ring.front() == ring.back() ? ring.size() - 1 : ring.size();
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(ring[i][0]) || !std::isfinite(ring[i][1]))
        throw InvalidRegion(fmt::format("{}: ring {} vertex {}: coordinate not finite ({}, {})",
                                        name, r, i, ring[i][0], ring[i][1]));
      region.add_point({ring[i][0], ring[i][1]}, 1, static_cast<std::int64_t>(i));
    }
    region.end_ring();
  }
  return validated(std::move(region));
}

}  // namespace api
}  // namespace paraquad
