// read_ogr: opens the OGR reader module (libparaquad_ogr.so) on first use and builds the
// Region from the rings it returns (see ogr_module.hpp for why GDAL is not linked in).
#include "core/error.hpp"
#include "io/ogr_loader.hpp"
#include "io/ogr_module.hpp"
#include "io/region_io.hpp"

namespace paraquad {

Region read_ogr(const std::string& path, const RegionReadOptions& options, const Context& ctx) {
  ogr_module::Result result;
  reinterpret_cast<ogr_module::ReadFunction>(ogr_module_symbol(path, ogr_module::kReadSymbol))(
      path.c_str(), options.layer.c_str(), options.target_crs.c_str(), &result);
  for (const auto& note : result.notes) ctx.log(note);
  if (!result.error.empty()) throw InputError(result.error);
  Region region;
  region.source = path;
  region.crs = result.crs;
  for (const auto& ring : result.rings) {
    region.begin_ring(ring.is_hole, {ring.feature, ring.polygon, ring.ring});
    const auto n = static_cast<std::int64_t>(ring.xy.size() / 2);
    for (std::int64_t i = 0; i < n; ++i)
      region.add_point({ring.xy[2 * i], ring.xy[2 * i + 1]}, 1, i);
    region.end_ring();
  }
  return region;
}

}  // namespace paraquad
