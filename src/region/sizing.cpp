#include "region/sizing.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/error.hpp"

namespace paraquad {

Sizing settle_sizing(const Region& region, double requested) {
  const double h = requested > 0 ? requested : mean_segment_length(region);
  if (!(h > 0) || !std::isfinite(h))
    throw InputError(fmt::format("{}: no target size: --size {} and a mean segment length of {}",
                                 region.source, requested, mean_segment_length(region)));
  return {h};
}

}  // namespace paraquad
