// `scaleup simulate SCENE.json --out DIR [--threads T] [--sample-every I] [--dump-every I]`: one
// DEM run of a scene, its summary, time series and snapshots.
#include "commands.hpp"
#include "option_checks.hpp"
#include "output_files.hpp"
#include "run_progress.hpp"
#include "scaleup/verify.hpp"

#include "scaleup/dem.hpp"
#include "scaleup/scaling.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <numbers>
#include <regex>
#include <string_view>

namespace scaleup::cli {

using verify::parse_interval;
using verify::RunProgress;
using verify::RunOptions;
using verify::RunResult;
using verify::run_scene;
using verify::timeseries_csv;
using verify::planned_steps;
using verify::require_finite;
using verify::liquid_csv;
namespace {

struct SimulateOptions {
  std::string scene_file, out_dir, sample_every = "0.05 rev", dump_every;
  int threads = 0;
  bool threads_given = false;
  bool dry_run = false;
};

// The progress line of one run: its phase, simulated time, revolutions, speed and ETA.
std::string progress_text(const RunProgress& p) {
  char line[200];
  if (std::string_view(p.phase) == "settling") {
    std::snprintf(line, sizeof line, "settling the bed (t = %.3f s simulated) ...",
                  p.simulated_time_s);
  } else {
    const std::string eta = p.eta_s >= 0 ? duration_text(p.eta_s) : "?";
    std::snprintf(line, sizeof line,
                  "t = %.3f s simulated, %.2f / %g rev, %.3g particle-steps/s, ETA %s",
                  p.simulated_time_s, p.revolutions, p.target_revolutions,
                  p.particle_steps_per_second, eta.c_str());
  }
  return line;
}

// Outputs of an earlier run in DIR would otherwise sit beside this run's and, if this one is
// stopped by a guard, pass for its result.
void remove_earlier_outputs(const std::string& dir) {
  static const std::regex snapshot(R"(snapshot_\d{6}\.vtk)");
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name == "summary.json" || name == "timeseries.csv" || name == "rsd.csv" ||
        std::regex_match(name, snapshot))
      std::filesystem::remove(entry.path(), ec);
  }
}

void print_dry_run(const dem::Scene& scene, int threads) {
  dem::Simulation sim(scene);  // fills the drum: a count that does not fit is refused here
  const dem::TimeStepPlan& plan = sim.time_step();
  const long steps = planned_steps(scene);
  nlohmann::json j;
  j["particles"] = sim.size();
  j.update(dem::to_json(plan));
  j["speed_rpm"] = scene.speed_rad_per_s * 60.0 / (2.0 * std::numbers::pi);
  j["froude"] = scene.speed_rad_per_s * scene.speed_rad_per_s * scene.drum_diameter_m /
                (2.0 * scene.gravity_m_per_s2);
  j["settle_max_s"] = scene.settle_max_s;
  j["revolutions"] = scene.revolutions;
  j["planned_steps"] = steps;
  j["planned_particle_steps"] = static_cast<double>(steps) * static_cast<double>(sim.size());
  j["threads"] = threads;
  require_finite(j, "--dry-run");
  std::printf("%s\n", j.dump(2).c_str());
}

// Refused while the command line is parsed, before the scene is read.
CLI::Option* interval_option(CLI::Option* option) {
  const std::string name = option->get_name();
  return option->check(CLI::Validator(
      [name](std::string& text) {
        parse_interval(name, text);
        return std::string();
      },
      ""));
}

void run_simulate(const SimulateOptions& o) {
  if (o.scene_file.empty())
    throw InputError("SCENE.json: missing (scaleup simulate SCENE.json --out DIR)");
  const nlohmann::json scene_json = read_json_file(o.scene_file);
  const dem::Scene scene = dem::read_scene(scene_json);
  RunOptions run;
  run.threads = o.threads_given ? o.threads : omp_get_max_threads();  // checked when parsed
  run.sample_every = parse_interval("--sample-every", o.sample_every);
  if (!o.dump_every.empty()) run.dump_every = parse_interval("--dump-every", o.dump_every);
  if (o.dry_run) return print_dry_run(scene, run.threads);
  if (o.out_dir.empty()) throw InputError("--out: missing (the directory for summary.json)");

  make_directory(o.out_dir);
  remove_earlier_outputs(o.out_dir);
  run.snapshot_dir = o.out_dir;
  run.scene_json = scene_json;
  RunResult result;
  {
    TerminalLine line;
    run.progress = [&line](const RunProgress& p) {
      if (line.due()) line.show(progress_text(p));
    };
    result = run_scene(scene, run);
  }
  // summary.json last: its presence says that the run finished and everything else is there.
  write_file_atomically(o.out_dir + "/timeseries.csv", timeseries_csv(result.rows));
  if (!result.liquid.rows.empty())
    write_file_atomically(o.out_dir + "/rsd.csv", liquid_csv(result.liquid));
  write_file_atomically(o.out_dir + "/summary.json", result.summary.dump(2) + "\n");

  for (const std::string& w : result.warnings)
    std::fprintf(stderr, "scaleup: warning: %s\n", w.c_str());
  const nlohmann::json& s = result.summary;
  const auto shown = [](const nlohmann::json& x) {
    return x.is_null() ? std::string("-") : x.dump();
  };
  std::printf(
      "%s: %ld particles, %ld steps of %.3g s, %.3g s simulated (%.3g rev), %.1f s wall on "
      "%d threads (%.3g particle-steps/s)\n",
      o.scene_file.c_str(), s["particles"].get<long>(), s["steps"].get<long>(),
      s["time_step_s"].get<double>(), s["simulated_time_s"].get<double>(),
      s["revolutions"].get<double>(), s["wall_time_s"].get<double>(), s["threads"].get<int>(),
      s["particle_steps_per_second"].get<double>());
  std::printf("angle of repose %s deg (std %s), regime %s at Fr = %.3g, fill level %s\n",
              shown(s["angle_of_repose_deg"]).c_str(), shown(s["angle_of_repose_std_deg"]).c_str(),
              s["regime"].get<std::string>().c_str(), s["froude"].get<double>(),
              shown(s["fill_level"]).c_str());
  std::printf("wrote %s/summary.json, timeseries.csv (%zu rows)", o.out_dir.c_str(),
              result.rows.size());
  if (!result.snapshots.empty()) std::printf(", %zu snapshots", result.snapshots.size());
  std::printf("\n");
}

}  // namespace

void add_simulate_command(CLI::App& app) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "simulate",
      "Run the DEM simulation of a scene: fill the drum, settle the bed with the drum at rest "
      "(up to run.settle), turn it for run.revolutions and write DIR/summary.json (averages over "
      "the last revolution, regime, time step, speed), DIR/timeseries.csv and, on request, VTK "
      "snapshots. Progress goes to stderr when it is a terminal. Exit codes: 0 done, 2 bad input "
      "(one line naming the key), 3 a guard stopped the run (no summary.json is written), 1 other "
      "failures. Files of an earlier run in DIR (summary.json, timeseries.csv, snapshot_*.vtk) are "
      "removed when the run starts.");
  cmd->add_option("SCENE.json", options->scene_file,
                  "scene: drum, speed, particles, material, wall, time_step, run, seed (quantities "
                  "with units; see data/experiments/scenes/)")
      ->type_name("FILE");
  cmd->add_option("--out", options->out_dir,
                  "output directory, created if missing: summary.json, timeseries.csv, "
                  "snapshot_NNNNNN.vtk (required unless --dry-run)")
      ->type_name("DIR");
  CLI::Option* threads = whole_in(
      cmd->add_option(
             "--threads", options->threads,
             "OpenMP threads for the force and integration loops (results are identical for "
             "any count); default: all available (OMP_NUM_THREADS or the cores)")
          ->type_name("T"),
      1, max_cores);
  interval_option(cmd->add_option("--sample-every", options->sample_every,
                  "interval of rotation between samples of the observables (timeseries.csv rows "
                  "and the last-revolution averages): revolutions (\"0.05 rev\") or time "
                  "(\"0.1 s\", \"20 ms\"); default 0.05 rev. The settled bed and the end are "
                  "always sampled")
      ->type_name("INTERVAL"));
  interval_option(cmd->add_option("--dump-every", options->dump_every,
                  "write a particle snapshot DIR/snapshot_NNNNNN.vtk (legacy VTK for ParaView: "
                  "positions in m, velocity in m/s, radius in m, id) every INTERVAL of rotation: "
                  "revolutions (\"0.5 rev\") or time (\"0.1 s\"); NNNNNN = k for the k-th "
                  "interval, 000000 = the settled bed when the drum starts; none by default")
      ->type_name("INTERVAL"));
  cmd->add_flag("--dry-run", options->dry_run,
                "read the scene, fill the drum and print the plan as JSON on stdout (particles, "
                "time step in s, Rayleigh and Hertz times in s, planned steps); run nothing, "
                "write nothing");
  cmd->callback([options, threads] {
    options->threads_given = threads->count() > 0;
    run_simulate(*options);
  });
}

}  // namespace scaleup::cli
