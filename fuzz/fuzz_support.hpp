// paraquad — what every libFuzzer harness shares: the input as a file (the readers take a
// path, as the command line gives them), the property check, and a byte source.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <string>

namespace paraquad::fuzz {

/// Writes the input to one file per process and harness (under $TMPDIR, else /dev/shm,
/// else /tmp), named with `extension` since the readers dispatch on it; returns its path.
/// The file is rewritten for every input and removed at exit.
const std::string& input_file(const std::uint8_t* data, std::size_t size, const char* extension);

/// Runs `body` and enforces the property shared by every harness: it returns, or throws
/// InputError with a non-empty message (the clean refusal, exit 2). Anything else thrown
/// (InternalError, std::bad_alloc, std::length_error, ...) is a finding: printed, then
/// abort(), so that libFuzzer saves the input.
void expect_clean(const char* harness, const std::function<void()>& body);

/// Prints `what` and aborts: a property violated outside an exception.
[[noreturn]] void finding(const char* harness, const std::string& what);

/// Consumes the fuzzer's bytes from the front; past the end every read gives 0, so that
/// every input decodes to something.
class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  bool empty() const { return pos_ >= size_; }
  std::uint8_t u8() { return pos_ < size_ ? data_[pos_++] : 0; }
  std::uint16_t u16() { return static_cast<std::uint16_t>(u8() | (u8() << 8)); }
  std::uint32_t u32() { return u16() | (static_cast<std::uint32_t>(u16()) << 16); }
  std::uint64_t u64() { return u32() | (static_cast<std::uint64_t>(u32()) << 32); }
  /// A raw double: any bit pattern, NaN and infinities included.
  double raw_double() {
    const std::uint64_t bits = u64();
    double d;
    std::memcpy(&d, &bits, sizeof d);
    return d;
  }
  /// A fraction in [0, 1].
  double unit() { return u16() / 65535.0; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

}  // namespace paraquad::fuzz
