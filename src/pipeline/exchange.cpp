#include "pipeline/exchange.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <cstring>
#include <memory>

#include "core/error.hpp"

namespace paraquad {

std::int64_t Exchange::sum(std::int64_t v) {
  sum(std::span<std::int64_t>(&v, 1));
  return v;
}

bool Exchange::any(bool v) { return sum(std::int64_t{v ? 1 : 0}) != 0; }

void Exchange::throw_if_any(const std::string& error) {
  if (!any(!error.empty())) return;
  const auto all = allgather(std::vector<char>(error.begin(), error.end()));
  for (std::size_t r = 0; r < all.size(); ++r)
    if (!all[r].empty()) {
      const std::string text(all[r].begin(), all[r].end());
      throw InternalError(r == 0 ? text : fmt::format("process {}: {}", r, text));
    }
  throw InternalError("failed on another process");
}

std::vector<std::vector<char>> InProcessExchange::alltoall(
    const std::vector<std::vector<char>>& out) {
  return out;
}

std::vector<std::vector<char>> InProcessExchange::allgather(const std::vector<char>& mine) {
  return {mine};
}

std::int64_t InProcessExchange::write_file(const std::string& path,
                                           std::span<const FileSegment> segments) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "wb"),
                                                       &std::fclose);
  if (!file) throw InternalError(fmt::format("{}: cannot create the file", path));
  std::int64_t written = 0;
  bool ok = true;
  const auto sink = [&](const char* data, std::size_t n) {
    ok = ok && std::fwrite(data, 1, n, file.get()) == n;
    written += static_cast<std::int64_t>(n);
  };
  for (const auto& s : segments) s.produce(sink);
  std::FILE* f = file.release();
  ok = std::fclose(f) == 0 && ok;
  if (!ok) throw InternalError(fmt::format("{}: write failed (disk full?)", path));
  return written;
}

void ByteWriter::append(const void* data, std::size_t n) {
  const auto at = bytes.size();
  bytes.resize(at + n);
  if (n) std::memcpy(bytes.data() + at, data, n);
}

void ByteReader::take(void* to, std::size_t n) {
  if (n > bytes.size() - std::min(at, bytes.size()))
    throw InternalError("exchange: a message is shorter than its contents");
  if (n) std::memcpy(to, bytes.data() + at, n);
  at += n;
}

}  // namespace paraquad
