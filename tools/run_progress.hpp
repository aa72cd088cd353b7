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

// One line on a terminal's stderr for all runs together, at most twice a second; nothing when
// stderr is a file or pipe. progress() is what BatchOptions::progress takes; the line is erased
// when this object goes.
class BatchProgress {
 public:
  explicit BatchProgress(std::size_t runs);
  ~BatchProgress();
  BatchProgress(const BatchProgress&) = delete;
  BatchProgress& operator=(const BatchProgress&) = delete;
  void update(std::size_t job, const verify::RunProgress& p);
  std::function<void(std::size_t, const verify::RunProgress&)> progress() {
    return [this](std::size_t job, const verify::RunProgress& p) { update(job, p); };
  }

 private:
  bool enabled_, shown_ = false;
  std::vector<double> fraction_;
  std::chrono::steady_clock::time_point start_, last_{};
  std::mutex mutex_;
};

}  // namespace scaleup::cli
