// Many independent runs over the cores: a queue of jobs, cores passed on as runs finish, droplet
// replicates started from their base run's fork, and one stop for all.
#include "scaleup/verify.hpp"

#include "run_state.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <memory>
#include <thread>

namespace scaleup::verify {

namespace {

std::atomic<bool> stop_flag{false};
static_assert(std::atomic<bool>::is_always_lock_free, "a signal handler sets the stop flag");

}  // namespace

void request_stop() noexcept { stop_flag.store(true); }
void clear_stop_request() noexcept { stop_flag.store(false); }
bool stop_requested() noexcept { return stop_flag.load(); }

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
      if (options.progress)
        run.progress = [&options, i](const RunProgress& p) { options.progress(i, p); };
      run.fork_path = jobs[i].fork_path;
      run.recast_seed = jobs[i].recast_seed;
      try {
        run.start_from = fork_for(jobs[i]);
        results[i] = run_scene(jobs[i].scene, run);
      } catch (const RunInterrupted&) {
        errors[i] = std::current_exception();
      } catch (const dem::GuardTripped& e) {
        if (!options.guard_stops_run_only) {
          errors[i] = std::current_exception();
          failed.store(true);
        } else {
          results[i] = RunResult{};
          results[i].stopped_by_guard = e.what();
        }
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

}  // namespace scaleup::verify
