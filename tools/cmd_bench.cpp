// `scaleup bench fidelity [LAB.json] --out DIR`: the direct coupled run of a reduced lab slice and
// its 2x plant as the reference (replicated for its noise floor), every fidelity knob at several
// settings against it, and DIR/fidelity.json and fidelity.svg with the table and Pareto front.
#include "commands.hpp"
#include "fidelity_bench.hpp"
#include "fidelity_reference.hpp"
#include "option_checks.hpp"
#include "output_files.hpp"
#include "run_progress.hpp"

#include "scaleup/scaling.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <numeric>
#include <thread>

namespace scaleup::cli {

using verify::Interval;
using verify::RunInterrupted;
using verify::RunResult;
using verify::BatchOptions;
using verify::require_finite;
using verify::RunJob;
using verify::RunPlan;
using verify::plan_runs;
using verify::run_jobs;
namespace {

using nlohmann::json;

struct BenchOptions {
  std::string input_file, out_dir = "bench", settle, reference_file;
  std::vector<std::string> knobs{"all"};
  double scale = 2.0;
  int replicates = 3, cores = 0;
  long seed = 1;
  bool quick = false;
};

constexpr Limits plant_scale_limits{1, scale_limits.high, true, false, "", 1.0,
                                    "the plant is the larger drum"};

// The default reference resolves 0.02 in RSD at both scales (README, "bench fidelity"); its
// replicates are stored (bench/fidelity_reference.sh makes them), as rerunning them would take
// about 40 minutes on two cores.
constexpr const char* full_input = "data/experiments/fidelity_reference_d30_lab.json";
constexpr const char* full_reference = "data/experiments/fidelity_reference_d30_runs.json";
constexpr const char* quick_input = "data/experiments/fidelity_quick_lab.json";

std::string utc_now_text() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return b;
}

std::string joined(const std::vector<std::string>& items, const char* separator) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : separator) + item;
  return out;
}

// The command that gives the same runs, written from the options as they were taken.
std::string command_text(const BenchOptions& o, double settle_s) {
  char b[160];
  std::snprintf(b, sizeof b, " --scale %.17g --replicates %d --seed %ld --settle \"%.10g s\"",
                o.scale, o.replicates, o.seed, settle_s);
  return "scaleup bench fidelity " + o.input_file + b + (o.quick ? " --quick" : "") +
         " --knobs " + joined(o.knobs, ",");
}

// --knobs: "all", "none", or knob names; InputError naming the option and the value otherwise.
void check_knobs(const BenchOptions& o) {
  const std::string shown = joined(o.knobs, ",");
  const auto fail = [&](const std::string& why) {
    throw InputError("--knobs = \"" + input_excerpt(shown, 80) + "\": " + why);
  };
  if (o.knobs.empty()) fail("name at least one knob, all or none");
  const std::vector<std::string>& names = knob_names();
  for (const std::string& k : o.knobs) {
    const bool alone = k == "all" || k == "none";
    if (alone && o.knobs.size() > 1) fail("\"" + k + "\" stands alone");
    if (!alone && std::find(names.begin(), names.end(), k) == names.end())
      fail("\"" + input_excerpt(k) + "\" is no knob; all, none, " + joined(names, ", "));
  }
  if (o.knobs == std::vector<std::string>{"none"} && !o.reference_file.empty())
    fail("with --reference there would be nothing to run");
}

struct Planned {
  std::size_t setting;
  int scale;
  int run;  // the reference's replicate, or which of a knob setting's seeds
  dem::DrumScene built;
};

ScaleRun scale_run(const RunResult& r, const Planned& p) {
  ScaleRun s;
  s.particles = p.built.scene.particle_count.value_or(0);
  if (r.stopped_by_guard) {
    // The reference must run: without it there is nothing to compare with.
    if (p.setting == 0) throw dem::GuardTripped(*r.stopped_by_guard);
    s.stopped_by_guard = *r.stopped_by_guard;
    return s;
  }
  s.curve = r.liquid.all;
  s.wall_s = r.summary.value("wall_time_s", 0.0);
  // Mechanics only: replayed steps cost next to nothing (bench_replay: ~5000x less).
  double steps = r.summary.value("steps", 0L);
  const json& replay = r.summary.value("replay", json());
  if (replay.is_object() && replay["phase"] == "replaying") {
    const double revolutions = r.summary["revolutions"];
    const double rotation = r.summary["rotation_steps"];
    steps = r.summary["settle_steps"].get<double>() +
            rotation * replay["replay_start_revolutions"].get<double>() / revolutions;
  }
  s.particle_steps = steps * static_cast<double>(s.particles);
  if (r.summary.contains("spray_end_revolutions") && r.summary["spray_end_revolutions"].is_number())
    s.spray_end_revolutions = r.summary["spray_end_revolutions"].get<double>();
  rsd::check_curve(s.curve, 2, "the RSD curve of " + p.built.description.dump());
  return s;
}

void run_bench(BenchOptions o) {
  const auto start = std::chrono::steady_clock::now();
  // The numeric options were checked while the command line was parsed (add_bench_command).
  if (o.out_dir.empty()) throw InputError("--out = \"\": give a directory");
  if (o.input_file.empty()) {
    o.input_file = o.quick ? quick_input : full_input;
    if (!o.quick && o.reference_file.empty()) o.reference_file = full_reference;
  }
  if (o.settle.empty()) o.settle = o.quick ? "0.2 s" : "1 s";
  const double settle = option_value("--settle", o.settle, Dimension::time, 1.0, settle_limits);
  check_knobs(o);

  json dem_block;
  const json input = read_json_file(o.input_file);
  const json lib_input = dem::without_dem_block(input, dem_block);
  const dem::ModelSettings settings = dem::read_model_settings(dem_block);
  const DrumSetting lab = read_drum_setting(lib_input);
  PlantRequest request;
  request.scale = o.scale;
  const DrumSetting plant = design_plant(lab, request).plant;

  const KnobScene knob_scene{lab.material.particle_diameter_m, lab.diameter_m};
  std::vector<KnobSetting> knobs = knob_settings(direct_reference(settle), knob_scene, o.quick);
  if (o.knobs != std::vector<std::string>{"all"}) knobs = select_knobs(std::move(knobs), o.knobs);
  const json identity = reference_identity(input, o.scale, to_json(knobs[0].fidelity),
                                           to_json(settings), o.seed);
  // A stored reference is read (and refused) before any run starts.
  ReferenceRuns stored;
  if (!o.reference_file.empty()) {
    stored = read_stored_reference(o.reference_file, identity);
    o.replicates = static_cast<int>(std::min(stored[0].size(), stored[1].size()));
    for (auto& runs : stored) runs.resize(static_cast<std::size_t>(o.replicates));
  }
  std::vector<Planned> planned;
  const auto seed_of = [&](int k) { return static_cast<std::uint64_t>(o.seed + k); };
  for (std::size_t i = 0; i < knobs.size(); ++i)
    for (int s = 0; s < 2; ++s) {
      const DrumSetting& drum = s == 0 ? lab : plant;
      if (i == 0) {
        if (!o.reference_file.empty()) continue;
        for (int k = 0; k < o.replicates; ++k)
          planned.push_back({i, s, k, dem::scene_for_drum(drum, knobs[i].fidelity, settings, seed_of(k))});
      } else {
        // Seeds of their own, so that a knob run is as independent of the reference replicates
        // as they are of each other (the noise floor is measured that way).
        for (int k = 0; k < knobs[i].seeds; ++k)
          planned.push_back({i, s, k, dem::scene_for_drum(drum, knobs[i].fidelity, settings,
                                                          seed_of(o.replicates + k))});
      }
    }

  std::vector<RunJob> jobs;
  for (const Planned& p : planned) {
    const KnobSetting& k = knobs[p.setting];
    RunJob& job = jobs.emplace_back();
    job.label = k.knob + " " + k.setting + " " + scale_names[p.scale];
    job.scene = p.built.scene;
    job.sample_every = {Interval::Unit::revolutions,
                        p.built.scene.revolutions / k.fidelity.samples_per_run};
  }
  // Longest first, so that the last run to finish is a short one and no core idles long.
  const int cores = o.cores > 0 ? o.cores
                                : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const RunPlan unordered = plan_runs(jobs, cores);
  std::vector<std::size_t> order(jobs.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return unordered.particle_steps[a] > unordered.particle_steps[b];
  });
  std::vector<RunJob> sorted;
  for (std::size_t j : order) sorted.push_back(jobs[j]);
  const RunPlan plan = plan_runs(sorted, cores);
  // The folder before the plan line: a --out that cannot be made is then the only line.
  make_directory(o.out_dir);
  std::fprintf(stderr, "scaleup bench fidelity: %zu settings, %zu runs (%d at a time), %.3g "
               "particle-steps planned, about %s\n", knobs.size(), jobs.size(), plan.workers,
               plan.planned_particle_steps, duration_text(plan.eta_s).c_str());
  install_stop_handlers();
  std::vector<RunResult> done;
  try {
    BatchProgress progress(sorted.size());
    BatchOptions batch{1e9, false, progress.progress()};
    batch.guard_stops_run_only = true;
    done = run_jobs(sorted, plan, batch);
  } catch (const RunInterrupted&) {
    std::fprintf(stderr, "scaleup: bench stopped by a signal; nothing written\n");
    std::exit(130);
  }

  BenchInput in;
  in.settings = knobs;
  in.reference = stored;
  std::vector<std::array<std::vector<ScaleRun>, 2>> knob_runs(knobs.size() - 1);
  for (std::size_t n = 0; n < order.size(); ++n) {
    const Planned& p = planned[order[n]];
    const ScaleRun r = scale_run(done[n], p);
    auto& runs = p.setting == 0 ? in.reference[p.scale] : knob_runs[p.setting - 1][p.scale];
    if (runs.size() <= static_cast<std::size_t>(p.run)) runs.resize(p.run + 1);
    runs[p.run] = r;
  }
  for (const auto& runs : knob_runs) in.knobs.push_back({mean_of_seeds(runs[0]), mean_of_seeds(runs[1])});
  json bench = analyse_bench(in);
  json scenes;
  for (int s = 0; s < 2; ++s)
    scenes[scale_names[s]] =
        dem::scene_for_drum(s == 0 ? lab : plant, knobs[0].fidelity, settings, seed_of(0))
            .description;
  bench["reference"] = {{"input_file", o.input_file}, {"input", input}, {"scale", o.scale},
                        {"fidelity", to_json(knobs[0].fidelity)}, {"scenes", scenes},
                        {"dem", to_json(settings)},
                        {"seeds", {{"replicates", {o.seed, o.seed + o.replicates - 1}},
                                   {"knob_runs", o.seed + o.replicates},
                                   {"knob_runs_rule", "a setting of several seeds runs knob_runs "
                                                      "+ k, k < its seeds"}}},
                        {"stored_file", o.reference_file.empty() ? json() : json(o.reference_file)}};
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (o.reference_file.empty()) {
    const json made_by = {{"command", command_text(o, settle)}, {"scaleup_version", SCALEUP_VERSION},
                          {"finished_utc", utc_now_text()}, {"bench_wall_time_s", wall},
                          {"runs_at_a_time", plan.workers}, {"cores", cores}};
    write_file_atomically(o.out_dir + "/reference.json",
                          stored_reference_json(in.reference, identity, made_by).dump(1) + "\n");
  }
  bench["timings"] = {{"total_wall_time_s", wall}, {"runs", jobs.size()},
                      {"workers", plan.workers}, {"cores", cores},
                      {"planned_particle_steps", plan.planned_particle_steps}};
  bench["quick"] = o.quick;
  bench["error_definition"] =
      "max |dRSD|: the largest absolute difference of the RSD-against-revolutions curve from the "
      "reference's mean curve over their common range (201 points); d rev to 0.1: the difference "
      "in revolutions to RSD 0.1 (Sec. 4.1)";
  bench["versions"] = {{"scaleup", SCALEUP_VERSION}};
  require_finite(bench, "fidelity.json");
  report::write_svg(o.out_dir + "/fidelity.svg", bench_plot(bench));
  write_file_atomically(o.out_dir + "/fidelity.json", bench.dump(2) + "\n");
  std::printf("%s", bench_table(bench).c_str());
  std::printf("bench: %s on %d core(s); wrote %s/fidelity.json and fidelity.svg\n",
              duration_text(wall).c_str(), cores, o.out_dir.c_str());
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks of the simulation itself");
  bench->require_subcommand(1);
  CLI::App* f = bench->add_subcommand(
      "fidelity",
      "Each fidelity knob of verify (softer contacts, time step, coarse-graining, slice width, "
      "replay) at several settings against the direct coupled run of a reduced lab slice and its "
      "plant: wall time, max |dRSD| at both scales, revolutions to RSD 0.1, the replicate noise "
      "floor, the Pareto front and the default it recommends. Writes DIR/fidelity.json and "
      "fidelity.svg. Exit codes: 0 done, 2 bad input, 3 a guard stopped a run, 130 stopped.");
  f->add_option("LAB.json", o->input_file,
                std::string("reference lab case (default ") + full_input + " with the runs "
                    "stored in " + full_reference + ", or " + quick_input + " with --quick)");
  f->add_option("--out", o->out_dir, "output directory (default bench)")->type_name("DIR");
  // At least 2: the noise floor compares replicates.
  whole_in(f->add_option("--replicates", o->replicates,
                         "reference runs per scale, for the noise floor (default 3; at least 2)"),
           2, max_replicates);
  f->add_flag("--quick", o->quick, "a tiny scene and three knob settings (the test suite's)");
  f->add_option("--reference", o->reference_file,
                "a reference.json written by an earlier bench of the same lab case, scale, seed "
                "and settling: its replicates (and their number) instead of new ones")
      ->type_name("FILE");
  f->add_option("--knobs", o->knobs,
                "which knobs to run, comma-separated (default all; none: the reference only), " +
                    joined(knob_names(), ", "))
      ->delimiter(',')
      ->type_name("LIST");
  whole_in(f->add_option("--cores", o->cores, "cores to use (default: all)"), 1, max_cores);
  number_in(f->add_option("--scale", o->scale, "plant / lab diameter ratio (default 2)"),
            plant_scale_limits);
  whole_in(f->add_option("--seed", o->seed,
                         "replicate k uses seed + k, knob runs seed + replicates"),
           0, max_seed);
  quantity_in(f->add_option("--settle", o->settle,
                            "longest settling (default 1 s; 0.2 s with --quick)"),
              Dimension::time, settle_limits);
  f->callback([o] { run_bench(*o); });
}

}  // namespace scaleup::cli
