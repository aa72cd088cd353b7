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
#include <numbers>
#include <numeric>
#include <stdexcept>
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
  std::vector<std::string> knobs{"all"}, rejudge;
  double scale = 2.0;
  int replicates = 3, cores = 0;
  long seed = 1;
  bool quick = false;
};

// As many seeds as the setting with the most runs takes (verify's fillings), and room to spare.
constexpr std::size_t max_knob_seeds = 16;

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
  if (!o.rejudge.empty() && o.knobs != std::vector<std::string>{"all"})
    fail("--rejudge judges the rows stored and runs no knob; give one of the two");
}

// Knob runs take the lowest seeds from the first on that no replicate took, so that each is as
// independent of the replicates as they are of each other (the floor is measured that way): a
// reference extended by replicates of later seeds leaves the earlier knob runs' seeds as they were.
std::vector<long> seeds_of_knob_runs(const std::vector<long>& replicate_seeds, long first) {
  std::vector<long> out;
  for (long seed = first; out.size() < max_knob_seeds; ++seed)
    if (std::find(replicate_seeds.begin(), replicate_seeds.end(), seed) == replicate_seeds.end())
      out.push_back(seed);
  return out;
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

// What the bench compares, read and checked before any run starts: the lab case and its plant,
// the settings, the reference's replicates (stored or to run) and the knob rows to judge again.
struct BenchSetup {
  double settle_s = 0;
  json input, identity;
  dem::ModelSettings settings;
  DrumSetting lab, plant;
  std::vector<KnobSetting> knobs;  // knobs[0] is the reference
  StoredReference stored;  // its runs empty where the replicates are still to run
  std::vector<long> knob_seeds;
  std::size_t most_seeds = 1;  // the most runs any knob setting takes
  std::vector<StoredKnobRow> rejudged;
};

BenchSetup set_up_bench(BenchOptions& o) {
  // The numeric options were checked while the command line was parsed (add_bench_command).
  if (o.out_dir.empty()) throw InputError("--out = \"\": give a directory");
  if (o.input_file.empty()) {
    o.input_file = o.quick ? quick_input : full_input;
    if (!o.quick && o.reference_file.empty()) o.reference_file = full_reference;
  }
  if (o.settle.empty()) o.settle = o.quick ? "0.2 s" : "1 s";
  BenchSetup b;
  b.settle_s = option_value("--settle", o.settle, Dimension::time, 1.0, settle_limits);
  check_knobs(o);

  json dem_block;
  b.input = read_json_file(o.input_file);
  const json lib_input = dem::without_dem_block(b.input, dem_block);
  b.settings = dem::read_model_settings(dem_block);
  b.lab = read_drum_setting(lib_input);
  PlantRequest request;
  request.scale = o.scale;
  b.plant = design_plant(b.lab, request).plant;

  const KnobScene knob_scene{b.lab.material.particle_diameter_m, b.lab.diameter_m};
  b.knobs = knob_settings(direct_reference(b.settle_s), knob_scene, o.quick);
  if (o.knobs != std::vector<std::string>{"all"})
    b.knobs = select_knobs(std::move(b.knobs), o.knobs);
  b.identity = reference_identity(b.input, o.scale, to_json(b.knobs[0].fidelity),
                                  to_json(b.settings), o.seed);
  if (!o.reference_file.empty()) {
    b.stored = read_stored_reference(o.reference_file, b.identity);
    o.replicates = static_cast<int>(b.stored.seeds.size());
  } else {
    for (int k = 0; k < o.replicates; ++k) b.stored.seeds.push_back(o.seed + k);
  }
  b.knob_seeds = seeds_of_knob_runs(b.stored.seeds, o.seed);
  const std::array<double, 2> revolutions_per_s{b.lab.speed_rad_per_s / (2 * std::numbers::pi),
                                                b.plant.speed_rad_per_s / (2 * std::numbers::pi)};
  for (const std::string& file : o.rejudge)
    for (StoredKnobRow& r :
         read_stored_knob_rows(file, b.identity, b.knobs, b.knob_seeds, revolutions_per_s))
      b.rejudged.push_back(std::move(r));
  if (!o.rejudge.empty()) {
    b.knobs.resize(1);
    for (const StoredKnobRow& r : b.rejudged) b.knobs.push_back(r.setting);
  }
  for (std::size_t i = 1; i < b.knobs.size(); ++i)
    b.most_seeds = std::max(b.most_seeds, static_cast<std::size_t>(b.knobs[i].seeds));
  if (b.most_seeds > b.knob_seeds.size())
    throw std::logic_error("bench fidelity: a setting has more seeds than are set aside");
  return b;
}

// The runs still to make: the replicates where none are stored, and each knob setting's seeds
// unless its rows are judged again.
std::vector<Planned> plan_bench(const BenchOptions& o, const BenchSetup& b) {
  std::vector<Planned> planned;
  const auto scene = [&](std::size_t i, int s, long seed) {
    return dem::scene_for_drum(s == 0 ? b.lab : b.plant, b.knobs[i].fidelity, b.settings,
                               static_cast<std::uint64_t>(seed));
  };
  for (std::size_t i = 0; i < b.knobs.size(); ++i)
    for (int s = 0; s < 2; ++s) {
      if (i == 0 && o.reference_file.empty()) {
        for (int k = 0; k < o.replicates; ++k)
          planned.push_back({i, s, k, scene(i, s, b.stored.seeds[k])});
      } else if (i > 0 && o.rejudge.empty()) {
        for (int k = 0; k < b.knobs[i].seeds; ++k)
          planned.push_back({i, s, k, scene(i, s, b.knob_seeds[k])});
      }
    }
  return planned;
}

void run_bench(BenchOptions o) {
  const auto start = std::chrono::steady_clock::now();
  const BenchSetup setup = set_up_bench(o);
  const std::vector<KnobSetting>& knobs = setup.knobs;
  const std::vector<Planned> planned = plan_bench(o, setup);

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
    if (!sorted.empty()) done = run_jobs(sorted, plan, batch);
  } catch (const RunInterrupted&) {
    std::fprintf(stderr, "scaleup: bench stopped by a signal; nothing written\n");
    std::exit(130);
  }

  BenchInput in;
  in.settings = knobs;
  in.reference = setup.stored.runs;
  std::vector<std::array<std::vector<ScaleRun>, 2>> knob_runs(o.rejudge.empty() ? knobs.size() - 1
                                                                                : 0);
  for (std::size_t n = 0; n < order.size(); ++n) {
    const Planned& p = planned[order[n]];
    const ScaleRun r = scale_run(done[n], p);
    auto& runs = p.setting == 0 ? in.reference[p.scale] : knob_runs[p.setting - 1][p.scale];
    if (runs.size() <= static_cast<std::size_t>(p.run)) runs.resize(p.run + 1);
    runs[p.run] = r;
  }
  for (const auto& runs : knob_runs) in.knobs.push_back({mean_of_seeds(runs[0]), mean_of_seeds(runs[1])});
  for (const StoredKnobRow& r : setup.rejudged) in.knobs.push_back(r.runs);
  json bench = analyse_bench(in);
  json scenes;
  for (int s = 0; s < 2; ++s)
    scenes[scale_names[s]] =
        dem::scene_for_drum(s == 0 ? setup.lab : setup.plant, knobs[0].fidelity, setup.settings,
                            static_cast<std::uint64_t>(setup.stored.seeds[0]))
            .description;
  const auto& knob_seeds = setup.knob_seeds;
  bench["reference"] = {
      {"input_file", o.input_file},
      {"input", setup.input},
      {"scale", o.scale},
      {"fidelity", to_json(knobs[0].fidelity)},
      {"scenes", scenes},
      {"dem", to_json(setup.settings)},
      {"seeds",
       {{"replicates", setup.stored.seeds},
        {"knob_runs", std::vector<long>(knob_seeds.begin(), knob_seeds.begin() + setup.most_seeds)},
        {"knob_runs_rule",
         "run k of a knob setting has knob_runs[k]: the lowest seeds from --seed on that no "
         "replicate has"}}},
      {"stored_file", o.reference_file.empty() ? json() : json(o.reference_file)},
      {"rejudged_files", o.rejudge}};
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (o.reference_file.empty()) {
    const json made_by = {{"command", command_text(o, setup.settle_s)},
                          {"scaleup_version", SCALEUP_VERSION},
                          {"finished_utc", utc_now_text()},
                          {"bench_wall_time_s", wall},
                          {"runs_at_a_time", plan.workers},
                          {"cores", cores}};
    write_file_atomically(
        o.out_dir + "/reference.json",
        stored_reference_json({in.reference, setup.stored.seeds}, setup.identity, made_by).dump(1) +
            "\n");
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
                         "replicate k uses seed + k, knob runs the lowest seeds from seed on "
                         "that no replicate uses"),
           0, max_seed);
  f->add_option("--rejudge", o->rejudge,
                "fidelity.json files of earlier benches of the same lab case, scale and settings: "
                "their knob rows judged again against this bench's reference, none rerun "
                "(comma-separated)")
      ->delimiter(',')
      ->type_name("FILES");
  quantity_in(f->add_option("--settle", o->settle,
                            "longest settling (default 1 s; 0.2 s with --quick)"),
              Dimension::time, settle_limits);
  f->callback([o] { run_bench(*o); });
}

}  // namespace scaleup::cli
