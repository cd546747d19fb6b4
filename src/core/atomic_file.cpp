#include "core/atomic_file.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <system_error>

#include "core/error.hpp"

namespace paraquad {

namespace {

std::filesystem::path temporary_beside(const std::filesystem::path& path) {
  // The pid keeps two concurrent runs from sharing a temporary file. The extension
  // is kept so that writers that look at it (GDAL, Cairo) still see the right one.
  auto tmp = path;
  tmp.replace_filename(
      fmt::format(".{}.{}.tmp{}", path.stem().string(), ::getpid(), path.extension().string()));
  return tmp;
}

void commit(const std::filesystem::path& tmp, const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw InternalError(fmt::format("{}: cannot write the file: {}", path.string(), ec.message()));
  }
}

}  // namespace

void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write, bool binary) {
  const auto tmp = temporary_beside(path);
  try {
    std::ofstream out(tmp, binary ? std::ios::binary | std::ios::out : std::ios::out);
    if (!out) throw InternalError(fmt::format("{}: cannot create the file", path.string()));
    write(out);
    out.flush();
    if (!out) throw InternalError(fmt::format("{}: write failed (disk full?)", path.string()));
    out.close();
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
  commit(tmp, path);
}

void write_path_atomically(const std::filesystem::path& path,
                           const std::function<void(const std::filesystem::path&)>& write) {
  const auto tmp = temporary_beside(path);
  try {
    write(tmp);
    if (!std::filesystem::exists(tmp))
      throw InternalError(fmt::format("{}: the writer produced no file", path.string()));
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
  commit(tmp, path);
}

}  // namespace paraquad
