// scaleup/verify.hpp — what lib/verify offers: the pipeline of `scaleup verify` without the
// command line. One DEM run of a scene to its end (settle, rotate, sample, dump, checkpoint);
// many such runs over the cores; and verify_scale_up, which runs both scales of a design and
// returns their curves and the collapse verdict (lib/rsd). Options, printing and report files
// are the caller's (tools/).
#pragma once

#include "scaleup/dem.hpp"
#include "scaleup/rsd.hpp"
#include "scaleup/scaling.hpp"

#include <nlohmann/json.hpp>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace scaleup::verify {

// ------------------------------------------------------------------------------------ liquid

// The liquid side of a run (Sec. 4.1): water contents sampled into RSD curves by lib/rsd.
struct LiquidRow {
  double time_s, revolutions;
  std::optional<double> rsd_all, rsd_experiment, rsd_axial_bins;
  double mean_content;       // liquid / dry mass over the whole load
  double mean_pore_filling;  // liquid / pore capacity over the whole load (0..1+)
};

struct LiquidSeries {
  std::vector<LiquidRow> rows;
  rsd::Curve all, experiment, axial_bins;  // against revolutions (time kept alongside)
  double experiment_every_s = 300.0;       // Sec. 4.1: every 5 minutes unless the scene says
  double next_experiment_s = 0.0;          // rotation time of the next experiment sample
};

// The RSD of one sampling's contents (Eq. 11); nullopt with fewer than 2 values or before any
// liquid has landed on them (an RSD needs a positive mean).
std::optional<double> sampled_rsd(const std::vector<double>& contents);

// rsd.csv: time_s, revolutions, rsd_all, rsd_experiment, rsd_axial_bins, mean_content,
// mean_pore_filling_pct (empty where a sampler did not run).
std::string liquid_csv(const LiquidSeries& series);

// --------------------------------------------------------------------------------- one run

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
// when `stop_requested` says so (a signal), after which run_scene throws RunInterrupted. Without a
// path nothing is saved, but a stop request still ends the run with RunInterrupted.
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
  // Set (and nothing else) when a guard stopped this run and the batch kept going
  // (BatchOptions::guard_stops_run_only).
  std::optional<std::string> stopped_by_guard;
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

// What can be checked of a run's saved state (RunOptions::checkpoint.path) without its scene: the
// state's format and checksum, the .sim header and checksum. InputError naming the file, so that
// a resumed batch refuses a damaged folder before it starts (the run checks it all again).
void check_run_state(const std::string& prefix);

// The timeseries as CSV with a header line; a value observe() could not measure (no fitted
// surface, or a bed too shallow for its fill level) is left empty.
std::string timeseries_csv(const std::vector<TimeseriesRow>& rows);

// The number of steps a run of the scene takes at most (settling for the whole of run.settle).
// Steps the mechanics will take (settling included); with replay, those before the replay.
long planned_steps(const dem::Scene& scene);

// Throws std::runtime_error naming the first number in `value` that is not finite ("summary.json:
// angle_of_repose_deg is nan"), so that no NaN or inf is ever written.
void require_finite(const nlohmann::json& value, const std::string& file);


// ------------------------------------------------------------------------------ many runs

// Several independent runs (replicates x scales, sweep points) over the cores, resumable: each
// run checkpoints under its own prefix, and request_stop() makes all of them save and stop.
struct RunJob {
  std::string label;  // "lab seed 1", shown in messages
  dem::Scene scene;
  Interval sample_every;
  std::string checkpoint_prefix;  // empty: no checkpoints
  // Droplet replicates (RunOptions): a base run forks at fork_path; a replicate names its base
  // job, waits for that fork and starts from it. Both recast with recast_seed.
  std::string fork_path;
  int base_job = -1;
  std::optional<std::uint64_t> recast_seed;
};

// The rate that makes a plan's ETA the real time: eleven verify runs of bench/verdicts.sh (D/d
// 32, two fillings x two droplet seeds per scale) and Table 2 at the default fidelity ran 2.07 to
// 2.27 times faster than 4e6 predicted, two runs side by side at load about 2 (8.3e6 to 9.1e6
// per core). 8e6 leaves a margin for a busier machine. Replayed steps cost too little to count.
inline constexpr double particle_steps_per_core_second = 8e6;

struct RunPlan {
  int cores = 1;
  int workers = 1;          // runs at the same time
  int threads_per_run = 1;  // OpenMP threads of each
  double planned_particle_steps = 0;
  double eta_s = 0;  // at particle_steps_per_core_second
  std::vector<double> particle_steps;  // per job
};
// Independent runs side by side when there are two or more of them and two or more cores (each
// single-threaded: no synchronisation at all), else one run at a time on every core.
RunPlan plan_runs(const std::vector<RunJob>& jobs, int cores);

struct BatchOptions {
  double checkpoint_every_wall_s = 300.0;
  bool resume = false;
  // Called from the runs' threads, often (each run's progress); throttling is the caller's.
  std::function<void(std::size_t job, const RunProgress&)> progress;
  // A guard that stops one run stops only that run, which reports it in stopped_by_guard: a
  // benchmark that tries settings at the edge of stability keeps its other results.
  bool guard_stops_run_only = false;
};

// Results in job order. Throws RunInterrupted (after every run has saved its state) when a stop
// was requested, or the first run's error once the others have stopped (a guard's too, unless
// guard_stops_run_only).
std::vector<RunResult> run_jobs(const std::vector<RunJob>& jobs, const RunPlan& plan,
                                const BatchOptions& options);

// A stop for every run of run_jobs, checked between chunks of steps. request_stop is
// async-signal-safe (a lock-free flag), so a SIGINT handler may call it.
void request_stop() noexcept;
void clear_stop_request() noexcept;
bool stop_requested() noexcept;

// ---------------------------------------------------------------------------- both scales

// Sec. 4.1: the 95 % band of RSD at 100 % pore filling.
inline constexpr double paper_rsd_low = 0.09, paper_rsd_high = 0.109;

struct ScaleRuns {
  std::string name;  // "lab", "plant"
  dem::DrumScene built;
  std::vector<std::uint64_t> seeds;  // filling seed of each run
  std::vector<std::optional<std::uint64_t>> droplet_seeds;  // of each run that recasts droplets
  std::vector<RunResult> runs;  // one per entry of seeds
};

struct Analysis {
  // "scales": per scale, each run's figures and curve, the summaries (RSD at end of spray against
  // the paper's band, revolutions to RSD 0.1) and the replicate band; "verdict": the verdict with
  // its criteria. Every number finite; what cannot be computed is null with a reason.
  nlohmann::json report;
  // rsd::scale_up_verdict of the first scale (lab) against the second (plant); nullopt when the
  // curves cannot be compared (the report's verdict then says why: no collapse).
  std::optional<rsd::ScaleUpVerdict> verdict;
};
Analysis analyse_scales(const std::vector<ScaleRuns>& scales, const rsd::VerdictOptions& options);

// The verdict of any two sets of runs, `first` in the lab's place (its spray opens the window),
// as report.json's "verdict" holds it: how a study compares its points (sweep size: one D/d
// against the next) by the same criteria as a scale-up. nullopt and `why` when the curves cannot
// be compared.
std::optional<nlohmann::json> compare_runs(const ScaleRuns& first, const ScaleRuns& second,
                                           const rsd::VerdictOptions& options, std::string& why);

// Mean and standard deviation (n - 1; null with one run) of the numbers among one figure's
// values over replicate runs (nulls are runs without it), and how many there were.
nlohmann::json mean_and_spread(const std::vector<nlohmann::json>& values);

// "within", "above" or "below" the paper's 0.09-0.109 band.
std::string against_paper_band(double rsd);

// What the two scales' D/d (drum diameter / particle diameter) mean for the verdict: one
// sentence for report.json's particle_size.finding and report.txt.
std::string particle_size_finding(double lab_diameter_to_particle, double plant_diameter_to_particle);

// Both scales of a design (scaling's design_plant or check_proposal) simulated and judged.
struct VerifyRequest {
  DrumSetting lab, plant;
  dem::Fidelity fidelity;    // how each scale becomes a scene (dem::scene_for_drum)
  dem::ModelSettings model;  // contact and transfer law
  int fillings = 2;          // filling seeds per scale: the mechanics' part of the band
  int droplet_seeds = 1;     // droplet seeds per filling: the liquid's part, replayed
  std::uint64_t seed = 1;    // filling k runs seed + k at every scale
  rsd::VerdictOptions verdict;
  int cores = 0;  // 0: every hardware thread
  // Checkpoints and droplet forks go to work_dir/<scale>_seed<N>...; empty: none, which runs
  // one droplet seed only. With batch.resume, runs that saved a state there continue from it.
  std::string work_dir;
  BatchOptions batch;
};

// The scenes, seeds and jobs of a request, and their cost, before anything runs (a dry run).
// Throws InputError naming the field for a request it cannot run.
struct VerifyPlan {
  std::vector<ScaleRuns> scales;  // lab, plant; no runs yet
  std::vector<RunJob> jobs;       // mechanics runs first, then their droplet replicates
  std::vector<int> scale_of_job;
  RunPlan runs;
};
VerifyPlan plan_verify(const VerifyRequest& request);

struct VerifyResult {
  std::vector<ScaleRuns> scales;  // lab, plant, with their runs
  Analysis analysis;
  // The verdict's answer: false too where the curves could not be compared (no verdict).
  bool collapse() const { return analysis.verdict && analysis.verdict->collapse; }
};
// Runs a plan's jobs (RunInterrupted after a stop request, every run's state saved) and judges
// them; verify_scale_up plans and runs in one call.
VerifyResult run_plan(VerifyPlan plan, const VerifyRequest& request);
VerifyResult verify_scale_up(const VerifyRequest& request);

}  // namespace scaleup::verify
