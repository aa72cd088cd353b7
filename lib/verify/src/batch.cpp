#include "verify_runs.hpp"

#include "simulate_run_state.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>

namespace scaleup::cli {

namespace {

std::atomic<bool> stop_flag{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");

extern "C" void on_stop_signal(int) { stop_flag.store(true); }

// One line on a terminal's stderr for all runs together; nothing when stderr is a file or pipe.
class BatchProgress {
 public:
  explicit BatchProgress(std::size_t runs)
      : enabled_(::isatty(STDERR_FILENO) == 1), fraction_(runs, 0.0), rate_(runs, 0.0),
        start_(std::chrono::steady_clock::now()) {}
  ~BatchProgress() {
    if (shown_) std::fputs("\r\033[K", stderr);
  }
  void update(std::size_t job, const RunProgress& p) {
    if (!enabled_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    fraction_[job] = p.target_revolutions > 0 ? std::min(1.0, p.revolutions / p.target_revolutions)
                                              : 0.0;
    const auto now = std::chrono::steady_clock::now();
    if (shown_ && now - last_ < std::chrono::milliseconds(500)) return;
    last_ = now;
    shown_ = true;
    double done = 0;
    for (double x : fraction_) done += x;
    done /= static_cast<double>(fraction_.size());
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    // Settling is not in the fraction, so the first estimate comes once rotation has begun.
    const std::string eta = done > 0.01 ? duration_text(elapsed * (1 - done) / done) : "?";
    std::fprintf(stderr, "\r\033[K%zu runs: %.1f %% done, %s elapsed, ETA %s",
                 fraction_.size(), 100.0 * done, duration_text(elapsed).c_str(), eta.c_str());
    std::fflush(stderr);
  }

 private:
  bool enabled_, shown_ = false;
  std::vector<double> fraction_, rate_;
  std::chrono::steady_clock::time_point start_, last_{};
  std::mutex mutex_;
};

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
  stop_flag.store(false);
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

bool stop_requested() { return stop_flag.load(); }

RunPlan plan_runs(const std::vector<RunJob>& jobs, int cores) {
  RunPlan plan;
  plan.cores = std::max(1, cores);
  const int runs = static_cast<int>(jobs.size());
  if (runs >= 2 && plan.cores >= 2) {
    plan.workers = std::min(runs, plan.cores);
    plan.threads_per_run = 1;
  } else {
    plan.workers = 1;
    plan.threads_per_run = plan.cores;
  }
  double longest = 0;
  for (const RunJob& job : jobs) {
    // A droplet replicate replays its base's recording: about 1/5000 of a mechanics step each.
    const double steps = job.base_job >= 0 ? 0.0
                                           : static_cast<double>(planned_steps(job.scene)) *
                                                 static_cast<double>(job.scene.particle_count.value_or(0));
    plan.particle_steps.push_back(steps);
    plan.planned_particle_steps += steps;
    longest = std::max(longest, steps);
  }
  // Threads of one run share its work with some loss; side by side runs lose nothing, and the
  // longest takes over the cores of those that finish first (run_jobs).
  const double rate = particle_steps_per_core_second *
                      (plan.workers > 1 ? plan.workers : 0.7 * plan.threads_per_run + 0.3);
  plan.eta_s = std::max(plan.planned_particle_steps / rate,
                        longest / particle_steps_per_core_second / (0.7 * plan.cores + 0.3));
  return plan;
}

std::vector<RunResult> run_jobs(const std::vector<RunJob>& jobs, const RunPlan& plan,
                                const BatchOptions& options) {
  std::vector<RunResult> results(jobs.size());
  std::vector<std::exception_ptr> errors(jobs.size());
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  BatchProgress progress(jobs.size());
  // Side by side runs of unequal size (a lab slice and an eight times larger plant slice) would
  // leave cores idle once the small ones finish: the last runs take over their cores.
  std::atomic<int> threads_wanted{plan.threads_per_run};
  std::atomic<int> running{0};
  const std::unique_ptr<std::atomic<bool>[]> finished(new std::atomic<bool>[jobs.size()]);
  for (std::size_t i = 0; i < jobs.size(); ++i) finished[i] = false;
  // A droplet replicate starts from its base's state once that replays, or, if it never does,
  // from its settled bed once it has finished: wait for one, unless this run has its own
  // checkpoint to resume or the batch is stopping.
  auto fork_for = [&](const RunJob& job) -> std::string {
    if (job.base_job < 0) return "";
    const std::string& fork = jobs[job.base_job].fork_path;
    for (;;) {
      if (options.resume && run_state_exists(job.checkpoint_prefix)) return "";
      if (run_state_exists(fork)) return fork;
      if (finished[job.base_job]) return settled_fork(fork);
      if (stop_flag.load() || failed.load()) throw RunInterrupted(job.label + ": not started");
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  };
  auto worker = [&] {
    for (std::size_t i = next++; i < jobs.size(); i = next++) {
      ++running;
      RunOptions run;
      run.threads = plan.threads_per_run;
      run.threads_wanted = &threads_wanted;
      run.sample_every = jobs[i].sample_every;
      run.fixed_chunk_steps = 50;
      run.checkpoint.path = jobs[i].checkpoint_prefix;
      run.checkpoint.every_wall_s = options.checkpoint_every_wall_s;
      run.checkpoint.resume = options.resume;
      // A failed run stops the others too, so that its error is not held back for hours.
      run.checkpoint.stop_requested = [&] { return stop_flag.load() || failed.load(); };
      run.progress = [&progress, i](const RunProgress& p) { progress.update(i, p); };
      run.fork_path = jobs[i].fork_path;
      run.recast_seed = jobs[i].recast_seed;
      try {
        run.start_from = fork_for(jobs[i]);
        results[i] = run_scene(jobs[i].scene, run);
      } catch (const RunInterrupted&) {
        errors[i] = std::current_exception();
      } catch (...) {
        errors[i] = std::current_exception();
        failed.store(true);
      }
      finished[i] = true;
      const int still = --running;
      if (next.load() >= jobs.size() && still > 0)
        threads_wanted.store(std::max(plan.threads_per_run, plan.cores / still));
    }
  };
  std::vector<std::thread> threads;
  for (int w = 1; w < plan.workers; ++w) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();
  std::exception_ptr interrupted;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (!errors[i]) continue;
    try {
      std::rethrow_exception(errors[i]);
    } catch (const RunInterrupted&) {
      if (!interrupted) interrupted = errors[i];
    } catch (...) {
      throw;  // the run that failed, not one that it stopped
    }
  }
  if (interrupted) std::rethrow_exception(interrupted);
  return results;
}

}  // namespace scaleup::cli
