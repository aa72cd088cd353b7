// Several independent DEM runs (replicates x scales, sweep points) over the cores, resumable:
// each run checkpoints under its own prefix, and SIGINT/SIGTERM make all of them save and stop.
#pragma once

#include "simulate_run.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace scaleup::cli {

struct RunJob {
  std::string label;              // "lab #1", shown in messages
  dem::Scene scene;
  Interval sample_every;
  std::string checkpoint_prefix;  // DIR/checkpoints/<name>
  // Droplet replicates (RunOptions): a base run forks at fork_path; a replicate names its base
  // job, waits for that fork and starts from it. Both recast with recast_seed.
  std::string fork_path;
  int base_job = -1;
  std::optional<std::uint64_t> recast_seed;
};

// The rate that makes --dry-run's ETA the real time: eleven verify runs of bench/verdicts.sh (D/d
// 32, two fillings x two droplet seeds per scale) and Table 2 at the default fidelity ran 2.07 to
// 2.27 times faster than 4e6 predicted, two runs side by side at load about 2 (8.3e6 to 9.1e6
// per core). 8e6 leaves a margin for a busier machine. Replayed steps cost too little to count.
inline constexpr double particle_steps_per_core_second = 8e6;

struct RunPlan {
  int cores = 1;
  int workers = 1;          // runs at the same time
  int threads_per_run = 1;  // OpenMP threads of each
  double planned_particle_steps = 0;
  double eta_s = 0;         // at particle_steps_per_core_second
  std::vector<double> particle_steps;  // per job
};
// Independent runs side by side when there are two or more of them and two or more cores (each
// single-threaded: no synchronisation at all), else one run at a time on every core.
RunPlan plan_runs(const std::vector<RunJob>& jobs, int cores);

struct BatchOptions {
  double checkpoint_every_wall_s = 300.0;
  bool resume = false;
};

// Results in job order. Throws RunInterrupted (after every run has saved its state) when a
// signal arrived, or the first run's error once the others have stopped.
std::vector<RunResult> run_jobs(const std::vector<RunJob>& jobs, const RunPlan& plan,
                                const BatchOptions& options);

// SIGINT and SIGTERM set a flag that every run checks between chunks of steps.
void install_stop_handlers();
bool stop_requested();

std::string duration_text(double seconds);

}  // namespace scaleup::cli
