// paraquad — wall-clock and CPU timing and peak memory, for reports.
#pragma once

#include <chrono>

namespace paraquad {

/// CPU seconds this process has used so far, every thread together.
double process_cpu_seconds();

/// Seconds since construction: wall (steady clock) and the process's CPU time. A stage's
/// CPU over its wall time is how many cores it kept busy (idle worker threads spin a little
/// before they sleep: that counts too).
class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()), cpu_start_(process_cpu_seconds()) {}
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  double cpu_seconds() const { return process_cpu_seconds() - cpu_start_; }

 private:
  std::chrono::steady_clock::time_point start_;
  double cpu_start_;
};

/// Peak resident set size of this process so far, in MiB (getrusage).
double peak_rss_mb();

/// The machine's physical memory in bytes (sysconf), 0 when unknown.
double physical_memory_bytes();

}  // namespace paraquad
