// paraquad benchmarks — the named inputs they share: "gulf" (the bundled Gulf of Mexico) or
// a built-in shape ("key", "pipe", "key:20000", …), validated.
#pragma once

#include <string>

#include "io/region_io.hpp"
#include "region/builtin.hpp"
#include "region/validate.hpp"

namespace paraquad::bench {

/// The validated region called `name`.
inline Region load_input(const std::string& name) {
  Region r =
      name == "gulf"
          ? read_region(std::string(PARAQUAD_DATA_DIR) + "/gulf_of_mexico.poly.gz", {}, Context{})
          : make_builtin("builtin:" + name);
  validate_region(r, Context{});
  return r;
}

}  // namespace paraquad::bench
