// The library's partition(): `paraquad partition` with the parts' polygons given back.

#include "api_detail.hpp"

// The public headers last (api_detail.hpp says why).
// clang-format off
#include "paraquad/partition.hpp"
// clang-format on

namespace paraquad {
inline namespace api {

PartitionResult partition(const Region& region, const PartitionOptions& options) {
  std::vector<std::string> args = detail::common_arguments(
      options.method, options.k, options.size, options.threads, options.seed, options.output);
  args.insert(args.end(), options.arguments.begin(), options.arguments.end());
  const detail::CommandResult r = detail::run_command("partition", region.data().region, args);
  PartitionResult out;
  for (const auto& p : r.parts) {
    PartPolygon polygon;
    polygon.part = p["part"].get<std::int32_t>();
    for (const auto& ring : p["rings"]) {
      Ring points;
      for (const auto& xy : ring) points.push_back({xy[0].get<double>(), xy[1].get<double>()});
      polygon.rings.push_back(std::move(points));
    }
    out.polygons.push_back(std::move(polygon));
  }
  out.report_json = r.report.dump(2);
  return out;
}

}  // namespace api
}  // namespace paraquad
