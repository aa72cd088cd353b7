// What the commands that run DEM show while they run, and how they stop: one progress line on a
// terminal for all runs together, durations in words, and SIGINT/SIGTERM as a stop request.
#pragma once

#include "scaleup/verify.hpp"

#include <chrono>
#include <functional>
#include <cstddef>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace scaleup::cli {

// "45 s", "3 min 20 s", "2.5 h", "3.1 days".
std::string duration_text(double seconds);

// SIGINT and SIGTERM call verify::request_stop(): every run saves its state and run_jobs throws
// RunInterrupted. Clears an earlier request.
void install_stop_handlers();

// One line on a terminal's stderr, rewritten in place at most twice a second (a terminal redrawn
// faster only costs time) and erased when this object goes; nothing at all when stderr is a file
// or a pipe, so that logs and test captures hold only the messages that matter.
class TerminalLine {
 public:
  TerminalLine();
  ~TerminalLine();
  TerminalLine(const TerminalLine&) = delete;
  TerminalLine& operator=(const TerminalLine&) = delete;
  bool enabled() const { return enabled_; }
  // Whether a redraw is due now; if so, the caller's show() is counted as made now.
  bool due();
  void show(const std::string& text);

 private:
  bool enabled_, shown_ = false;
  std::chrono::steady_clock::time_point last_{};
};

// The terminal line for all runs of a batch together. progress() is what BatchOptions::progress
// takes.
class BatchProgress {
 public:
  explicit BatchProgress(std::size_t runs);
  void update(std::size_t job, const verify::RunProgress& p);
  std::function<void(std::size_t, const verify::RunProgress&)> progress() {
    return [this](std::size_t job, const verify::RunProgress& p) { update(job, p); };
  }

 private:
  TerminalLine line_;
  std::vector<double> fraction_;
  std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
};

}  // namespace scaleup::cli
