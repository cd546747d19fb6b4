#include "progress.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>

namespace paraquad::cli {

namespace {
double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

ProgressDisplay::ProgressDisplay(bool enabled)
    : enabled_(enabled && ::isatty(STDERR_FILENO) == 1) {
  if (const char* delay = std::getenv("PARAQUAD_PROGRESS_DELAY")) delay_s_ = std::atof(delay);
  if (enabled_) ticker_ = std::thread([this] { run(); });
}

ProgressDisplay::~ProgressDisplay() {
  if (!enabled_) return;
  finish();
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  ticker_.join();
}

void ProgressDisplay::update(std::string_view stage, double fraction) {
  if (!enabled_) return;
  std::lock_guard lock(mutex_);
  if (stage != stage_) {
    if (drawn_) std::fputs("\r\033[K", stderr);
    drawn_ = false;
    stage_ = stage;
    started_ = now_s();
  }
  fraction_ = fraction;
}

void ProgressDisplay::finish() {
  if (!enabled_) return;
  std::lock_guard lock(mutex_);
  if (drawn_) std::fputs("\r\033[K", stderr);
  drawn_ = false;
  stage_.clear();
}

void ProgressDisplay::draw_locked() {
  const double elapsed = now_s() - started_;
  if (stage_.empty() || elapsed < delay_s_) return;
  if (fraction_ >= 0) {
    const int width = 30, filled = static_cast<int>(fraction_ * width + 0.5);
    std::fprintf(stderr, "\r\033[K%s [%.*s%*s] %3d%% %.1f s", stage_.c_str(), filled,
                 "##############################", width - filled, "",
                 static_cast<int>(fraction_ * 100 + 0.5), elapsed);
  } else {
    std::fprintf(stderr, "\r\033[K%s ... %.1f s", stage_.c_str(), elapsed);
  }
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressDisplay::run() {
  std::unique_lock lock(mutex_);
  while (!stop_) {
    wake_.wait_for(lock, std::chrono::milliseconds(200));
    if (!stop_) draw_locked();
  }
}

}  // namespace paraquad::cli
