#include "io/read_text_file.hpp"

#include <fmt/format.h>
#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "core/error.hpp"

namespace paraquad {

void check_input_file(const std::string& path, bool directory_ok) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (status.type() == std::filesystem::file_type::not_found)
    throw InputError(fmt::format("{}: no such file", path));
  if (ec) throw InputError(fmt::format("{}: cannot be read: {}", path, ec.message()));
  if (std::filesystem::is_directory(status) && !directory_ok)
    throw InputError(fmt::format("{}: is a directory, not a file", path));
  if (::access(path.c_str(), R_OK) != 0)
    throw InputError(fmt::format("{}: cannot be read: {}", path, std::strerror(errno)));
}

std::string read_text_file(const std::string& path) {
  check_input_file(path);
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
