// One DEM run of a scene as `scaleup simulate` does it (settle, rotate, sample, dump), kept apart
// from the command line so that `verify` can run the same loop on the scenes it generates.
#pragma once

#include "liquid_sampling.hpp"
#include "scaleup/dem.hpp"

#include <nlohmann/json.hpp>

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace scaleup::cli {

// An interval of drum rotation given in revolutions ("0.5 rev") or in time ("0.1 s", "20 ms").
struct Interval {
  enum class Unit { revolutions, seconds } unit = Unit::revolutions;
  double value = 0.05;
  // In seconds of rotation at the drum speed; refused (InputError naming `option`) when it is
  // given in revolutions and the drum does not turn.
  double seconds(double speed_rad_per_s, std::string_view option) const;
};

// "0.5 rev" / "0.5 revs" / "0.5 revolutions" or a time with its unit ("0.1 s", "100 ms",
// "0.01 min"). A bare number is refused: 0.5 could be either. InputError names the option.
Interval parse_interval(std::string_view option, const std::string& text);

struct RunProgress {
  const char* phase;        // "settling", "rotating"
  double simulated_time_s;  // since the start (settling included)
  double revolutions;       // since the drum started turning
  double target_revolutions;
  double particle_steps_per_second;  // so far, over the time spent stepping
  double eta_s;                      // wall time still needed; negative when not known yet
};

// A resumable run: its state is saved at chunk boundaries every `every_wall_s` of wall time and
// when `stop_requested` says so (a signal), after which run_scene throws RunInterrupted.
struct CheckpointOptions {
  std::string path;  // file prefix; empty: no checkpoints
  double every_wall_s = 300.0;
  std::function<bool()> stop_requested;
  bool resume = false;  // continue from the state at `path` when there is one
};

class RunInterrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RunOptions {
  int threads = 0;                     // 0: the library's default (all OpenMP threads)
  Interval sample_every{};             // observables; default 1/20 revolution
  std::optional<Interval> dump_every;  // VTK snapshots, none by default
  std::string snapshot_dir;            // where snapshot_NNNNNN.vtk go (needed with dumps)
  nlohmann::json scene_json;           // echoed as summary["scene"] (null: not echoed)
  std::function<void(const RunProgress&)> progress;  // called often; throttling is the caller's
  // > 0: steps between loop checks fixed, so that where the end-of-spray sample falls does not
  // depend on the wall clock; a resumed run then matches an uninterrupted one bit for bit.
  long fixed_chunk_steps = 0;
  CheckpointOptions checkpoint;
  // When set, the run takes this many threads from its next chunk on (runs side by side pass
  // their cores on as they finish; results do not depend on the thread count).
  const std::atomic<int>* threads_wanted = nullptr;
  // Replicates of the liquid over one flow (dem::Simulation::reseed_droplets). With fork_path,
  // the run saves its settled state at settled_fork(fork_path) and its state at fork_path once
  // it replays, then recasts its droplets with recast_seed. With start_from, it continues from
  // such a state, reseeding its droplets with recast_seed. Either needs recast_seed; the run's
  // own checkpoint, when there is one, comes first.
  std::string fork_path;
  std::string start_from;
  std::optional<std::uint64_t> recast_seed;
};

struct TimeseriesRow {
  double time_s;       // simulated time since the start, settling included
  double revolutions;  // since the drum started turning
  dem::Observables observed;
};

struct RunResult {
  nlohmann::json summary;  // every number finite (checked); see run_scene
  std::vector<TimeseriesRow> rows;
  std::vector<std::string> warnings;   // also in summary["warnings"]
  std::vector<std::string> snapshots;  // paths written, in order
  LiquidSeries liquid;                 // empty rows without a spray
};

// Builds the simulation, settles it, turns the drum for scene.revolutions revolutions, samples
// observe() at sample_every of rotation (and at its start and end) and writes snapshots at
// dump_every of rotation (index 0 = the settled bed). Averages are over the samples of the last
// revolution (all rotation samples when there is less than one); the regime is judge_regime() of
// those with Fr = Omega^2 D / (2 g).
// Throws InputError for a scene or an interval the run cannot use, dem::GuardTripped when a guard
// stops the run, std::runtime_error when a summary value is not finite. Writes no summary: that
// is the caller's, after it has the whole result.
RunResult run_scene(const dem::Scene& scene, const RunOptions& options);
inline std::string settled_fork(const std::string& fork_path) { return fork_path + "_settled"; }

// The timeseries as CSV with a header line; a value observe() could not measure (no fitted
// surface, or a bed too shallow for its fill level) is left empty.
std::string timeseries_csv(const std::vector<TimeseriesRow>& rows);

// The number of steps a run of the scene takes at most (settling for the whole of run.settle).
// Steps the mechanics will take (settling included); with replay, those before the replay.
long planned_steps(const dem::Scene& scene);

// Throws std::runtime_error naming the first number in `value` that is not finite ("summary.json:
// angle_of_repose_deg is nan"), so that no NaN or inf is ever written.
void require_finite(const nlohmann::json& value, const std::string& file);

}  // namespace scaleup::cli
