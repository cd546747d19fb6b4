// paraquad — the run context handed to every stage: no global state.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

namespace paraquad {

/// What every stage may need from its caller: thread budget, seed, a log sink and a
/// progress sink. Stages never print directly; the CLI decides where messages go.
struct Context {
  int threads = 1;         ///< worker threads a stage may use
  std::uint64_t seed = 0;  ///< seed of every random choice
  /// Notes for the user (repairs made, fall-backs taken); default: dropped.
  std::function<void(std::string_view)> log = [](std::string_view) {};
  /// Progress of a long stage: (stage name, fraction done in [0, 1]); default: dropped.
  std::function<void(std::string_view, double)> progress = [](std::string_view, double) {};
};

}  // namespace paraquad
