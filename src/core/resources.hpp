// paraquad — wall-clock timing and peak memory, for reports.
#pragma once

#include <chrono>

namespace paraquad {

/// Seconds since construction (steady clock).
class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

/// Peak resident set size of this process so far, in MiB (getrusage).
double peak_rss_mb();

/// The machine's physical memory in bytes (sysconf), 0 when unknown.
double physical_memory_bytes();

}  // namespace paraquad
