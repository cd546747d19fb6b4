#include "io/vsi_text.hpp"

#include <cpl_error.h>
#include <cpl_vsi.h>
#include <fmt/format.h>

#include "core/error.hpp"

namespace paraquad {

std::string read_text_file(const std::string& path) {
  const bool gz = path.size() > 3 && path.compare(path.size() - 3, 3, ".gz") == 0;
  const std::string vsi = gz ? "/vsigzip/" + path : path;
  VSILFILE* f = VSIFOpenL(vsi.c_str(), "rb");
  if (!f) throw InputError(fmt::format("{}: cannot open the file", path));
  std::string text;
  char buf[1 << 16];
  for (;;) {
    const auto n = VSIFReadL(buf, 1, sizeof buf, f);
    text.append(buf, n);
    if (n < sizeof buf) break;
  }
  VSIFCloseL(f);
  return text;
}

}  // namespace paraquad
