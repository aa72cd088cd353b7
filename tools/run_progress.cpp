#include "run_progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>

namespace scaleup::cli {

namespace {
extern "C" void on_stop_signal(int) { verify::request_stop(); }
}  // namespace

std::string duration_text(double s) {
  char buffer[48];
  if (s < 120)
    std::snprintf(buffer, sizeof buffer, "%.0f s", s);
  else if (s < 7200)
    std::snprintf(buffer, sizeof buffer, "%.0f min %02.0f s", std::floor(s / 60), std::fmod(s, 60));
  else if (s < 3 * 86400)
    std::snprintf(buffer, sizeof buffer, "%.1f h", s / 3600);
  else
    std::snprintf(buffer, sizeof buffer, "%.1f days", s / 86400);
  return buffer;
}

void install_stop_handlers() {
  verify::clear_stop_request();
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

TerminalLine::TerminalLine() : enabled_(::isatty(STDERR_FILENO) == 1) {}

TerminalLine::~TerminalLine() {
  if (shown_) std::fputs("\r\033[K", stderr);  // leave the terminal clean for what follows
}

bool TerminalLine::due() {
  if (!enabled_) return false;
  const auto now = std::chrono::steady_clock::now();
  if (shown_ && now - last_ < std::chrono::milliseconds(500)) return false;
  last_ = now;
  shown_ = true;
  return true;
}

void TerminalLine::show(const std::string& text) {
  std::fprintf(stderr, "\r\033[K%s", text.c_str());
  std::fflush(stderr);
}

BatchProgress::BatchProgress(std::size_t runs)
    : fraction_(runs, 0.0), start_(std::chrono::steady_clock::now()) {}

void BatchProgress::update(std::size_t job, const verify::RunProgress& p) {
  if (!line_.enabled()) return;
  std::lock_guard<std::mutex> lock(mutex_);
  fraction_[job] =
      p.target_revolutions > 0 ? std::min(1.0, p.revolutions / p.target_revolutions) : 0.0;
  if (!line_.due()) return;
  double done = 0;
  for (double x : fraction_) done += x;
  done /= static_cast<double>(fraction_.size());
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  // Settling is not in the fraction, so the first estimate comes once rotation has begun.
  const std::string eta = done > 0.01 ? duration_text(elapsed * (1 - done) / done) : "?";
  char text[160];
  std::snprintf(text, sizeof text, "%zu runs: %.1f %% done, %s elapsed, ETA %s",
                fraction_.size(), 100.0 * done, duration_text(elapsed).c_str(), eta.c_str());
  line_.show(text);
}

}  // namespace scaleup::cli
