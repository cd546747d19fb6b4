#include "fuzz_support.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <typeinfo>

#include "core/error.hpp"

namespace paraquad::fuzz {

namespace {

std::string temp_dir() {
  if (const char* t = std::getenv("TMPDIR"); t && *t) return t;
  // /dev/shm keeps the per-input write off the disk: millions of executions.
  if (std::filesystem::is_directory("/dev/shm")) return "/dev/shm";
  return "/tmp";
}

// Removes the input file at exit (normal exit only: after a crash it is the input
// libFuzzer also saved, and harmless).
struct TempFile {
  std::string path;
  ~TempFile() {
    if (!path.empty()) std::remove(path.c_str());
  }
};

}  // namespace

const std::string& input_file(const std::uint8_t* data, std::size_t size, const char* extension) {
  static TempFile file;
  if (file.path.empty())
    file.path = temp_dir() + "/paraquad-fuzz-" + std::to_string(getpid()) + extension;
  std::ofstream out(file.path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) finding("input_file", "cannot write " + file.path + " (not a finding of paraquad)");
  return file.path;
}

void expect_clean(const char* harness, const std::function<void()>& body) {
  try {
    body();
  } catch (const InputError& e) {
    if (std::string(e.what()).empty()) finding(harness, "InputError with an empty message");
  } catch (const InternalError& e) {
    finding(harness, std::string("InternalError: ") + e.what());
  } catch (const std::exception& e) {
    finding(harness, std::string(typeid(e).name()) + ": " + e.what());
  }
}

void finding(const char* harness, const std::string& what) {
  std::fprintf(stderr, "\n==paraquad-fuzz== %s: FINDING: %s\n", harness, what.c_str());
  std::fflush(stderr);
  std::abort();
}

}  // namespace paraquad::fuzz
