// paraquad — the sizing of a mesh (SPEC §1.6): the target quad edge length every stage
// after boundary preparation reads. It is settled once, by prepare_boundary (or, for a
// partition on its own, by settle_sizing) and handed down; no stage works it out again.
// Today one h everywhere.
#pragma once

#include "region/region.hpp"

namespace paraquad {

struct Sizing {
  double h = 0.0;  ///< target edge length, > 0
};

/// The default rule, the one place it is written: `requested` when it is > 0, else the
/// mean boundary segment length of `region`. Throws InputError when neither is a positive
/// finite length (an empty region).
Sizing settle_sizing(const Region& region, double requested);

}  // namespace paraquad
