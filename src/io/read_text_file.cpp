#include "io/read_text_file.hpp"

#include <fmt/format.h>
#include <zlib.h>

#include "core/error.hpp"

namespace paraquad {

std::string read_text_file(const std::string& path) {
  // zlib reads a plain file through the same calls, so one path serves both.
  gzFile f = gzopen(path.c_str(), "rb");
  if (!f) throw InputError(fmt::format("{}: cannot open the file", path));
  gzbuffer(f, 1 << 17);
  std::string text;
  char buf[1 << 16];
  for (;;) {
    const int n = gzread(f, buf, sizeof buf);
    if (n < 0) {
      int code = 0;
      const std::string why = gzerror(f, &code);
      gzclose(f);
      throw InputError(fmt::format("{}: cannot read the file: {}", path, why));
    }
    text.append(buf, static_cast<std::size_t>(n));
    if (n < static_cast<int>(sizeof buf)) break;
  }
  gzclose(f);
  return text;
}

}  // namespace paraquad
