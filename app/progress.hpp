// paraquad CLI — progress of long stages on stderr, only when stderr is a terminal.
#pragma once

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>

namespace paraquad::cli {

/// Shows "stage … 3.4 s" (or a bar when the stage reports fractions) for any stage that
/// runs longer than a second (PARAQUAD_PROGRESS_DELAY seconds, when set: the tests set 0,
/// so that what they see does not depend on the machine's speed), redrawn a few times a
/// second by a ticker thread. Silent when stderr is not a terminal, so logs and tests see
/// nothing of it.
class ProgressDisplay {
 public:
  /// `enabled` false: never shown (the library's quiet sessions).
  explicit ProgressDisplay(bool enabled = true);
  ~ProgressDisplay();
  ProgressDisplay(const ProgressDisplay&) = delete;
  ProgressDisplay& operator=(const ProgressDisplay&) = delete;

  /// Starts (or continues) a stage; `fraction` < 0 when unknown.
  void update(std::string_view stage, double fraction = -1.0);
  /// Ends the current stage (clears its line).
  void finish();

 private:
  void run();
  void draw_locked();
  bool enabled_ = false;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::string stage_;
  double fraction_ = -1.0;
  double started_ = 0.0;
  double delay_s_ = 1.0;
  bool drawn_ = false;
  bool stop_ = false;
  std::thread ticker_;
};

}  // namespace paraquad::cli
