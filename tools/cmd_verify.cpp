// `scaleup verify (LAB.json (--scale N | --diameter D [--length L]) | PROPOSAL.json) --out DIR`:
// the design's two scales simulated by DEM, and whether their RSD curves collapse (Secs. 4.3, 5.1).
#include "calibration_file.hpp"
#include "commands.hpp"
#include "fidelity_options.hpp"
#include "option_checks.hpp"
#include "output_files.hpp"
#include "scaleup/dem.hpp"
#include "scaleup/verify.hpp"
#include "run_progress.hpp"
#include "verdict_options.hpp"
#include "verify_report.hpp"

#include "scaleup/scaling.hpp"

#include <chrono>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>

namespace scaleup::cli {
namespace {

using nlohmann::json;

struct VerifyOptions {
  std::string input_file, out_dir, resume_dir, tolerance = "2%", checkpoint_every = "5 min";
  std::string calibration;  // a calibration.json whose kappa and transfer mode the runs take
  FidelityOptions fidelity;
  rsd::VerdictOptions verdict;
  std::optional<double> scale;
  std::string diameter, length;
  // Two fillings by default: the mechanics give 95-99 % of the replicate spread (README, verify).
  int replicates = 2, droplet_replicates = 1, cores = 0;
  long seed = 1;
  bool json_out = false, dry_run = false;
};

json options_json(const VerifyOptions& o) {
  return {{"input_file", o.input_file}, {"tolerance", o.tolerance},
          {"checkpoint_every", o.checkpoint_every}, {"fidelity", to_json(o.fidelity)},
          {"scale", o.scale ? json(*o.scale) : json()}, {"diameter", o.diameter},
          {"length", o.length}, {"replicates", o.replicates},
          {"droplet_replicates", o.droplet_replicates}, {"seed", o.seed},
          {"verdict", to_json(o.verdict)}, {"calibration", o.calibration}};
}

// invocation.json is a file in the user's folder by the time it is read back: each field is
// read with its type checked (a missing key or a wrong type read past an array once), and a bad
// one is refused naming the file and the key.
struct SavedOptions {
  const json& j;
  std::string file;

  [[noreturn]] void fail(const std::string& key, const char* why) const {
    throw InputError(file + ": options" + (key.empty() ? "" : "." + key) + ": " + why +
                     " (damaged; start the run again without --resume)");
  }
  const json& at(const char* key) const {
    const auto it = j.find(key);
    if (it == j.end()) fail(key, "missing");
    return *it;
  }
  std::string text(const char* key) const {
    const json& v = at(key);
    if (!v.is_string()) fail(key, "expected a string");
    return v.get<std::string>();
  }
  std::int64_t integer(const char* key, std::int64_t lo, std::int64_t hi) const {
    const json& v = at(key);
    if (!v.is_number_integer()) fail(key, "expected an integer");
    if (v.is_number_unsigned() ? v.get<std::uint64_t>() > static_cast<std::uint64_t>(hi)
                               : v.get<std::int64_t>() < lo || v.get<std::int64_t>() > hi)
      fail(key, "out of range");
    return v.get<std::int64_t>();
  }
  // Keys fidelity_options_from reads, with their types, taken from what options_json writes.
  void check_fidelity() const {
    const json& f = at("fidelity");
    if (!f.is_object()) fail("fidelity", "expected an object");
    const json defaults = to_json(FidelityOptions{});  // kept: items() only refers to it
    for (const auto& [key, default_value] : defaults.items()) {
      const auto it = f.find(key);
      if (it == f.end()) continue;  // fidelity_options_from keeps the default
      const bool is_text = default_value.is_string();
      if (is_text ? !it->is_string() : !(it->is_null() || it->is_number()))
        fail("fidelity." + key, is_text ? "expected a string" : "expected a number or null");
    }
  }
};

VerifyOptions options_from(const json& j, const VerifyOptions& given, const std::string& file) {
  const SavedOptions saved{j, file};
  if (!j.is_object()) saved.fail("", "expected an object");
  VerifyOptions o = given;
  o.input_file = saved.text("input_file");
  o.tolerance = saved.text("tolerance");
  o.checkpoint_every = saved.text("checkpoint_every");
  saved.check_fidelity();
  o.fidelity = fidelity_options_from(j.at("fidelity"));
  const json& scale = saved.at("scale");
  if (!scale.is_null() && !(scale.is_number() && std::isfinite(scale.get<double>())))
    saved.fail("scale", "expected a number or null");
  o.scale = scale.is_null() ? std::nullopt : std::optional<double>(scale.get<double>());
  o.diameter = saved.text("diameter");
  o.length = saved.text("length");
  o.replicates = static_cast<int>(saved.integer("replicates", INT_MIN, INT_MAX));
  o.droplet_replicates = static_cast<int>(saved.integer("droplet_replicates", INT_MIN, INT_MAX));
  o.seed = static_cast<long>(saved.integer("seed", LONG_MIN, LONG_MAX));
  o.verdict = verdict_options_from(saved.at("verdict"), file);
  // Absent in a folder written before --calibration existed: the lab case's own law.
  o.calibration = j.contains("calibration") ? saved.text("calibration") : "";
  return o;
}

// For a run's checkpoints, in wall time.
constexpr Limits checkpoint_limits{0, 7 * 24 * 3600, true, false, "h", 3600};

double option_length(const std::string& option, const std::string& text) {
  return option_value(option, text, Dimension::length, 1.0, drum_length_limits);
}

struct Scales {
  DrumSetting lab, plant;
  json design;
  std::vector<std::string> broken_groups;
  std::string mode;
};

Scales design_scales(const json& input, const VerifyOptions& o) {
  Scales s;
  if (input.is_object() && input.contains("lab") && input.contains("plant")) {
    if (o.scale || !o.diameter.empty() || !o.length.empty())
      throw InputError("--scale/--diameter/--length: a proposal states its plant; give none");
    const double tol =
        option_value("--tolerance", o.tolerance, Dimension::dimensionless, 1.0, tolerance_limits);
    const CheckReport r = check_proposal(input, tol);
    s.lab = r.lab, s.plant = r.plant, s.design = to_json(r), s.mode = "proposal";
    for (const Comparison& c : r.groups)
      if (!c.kept) s.broken_groups.push_back(c.key);
    return s;
  }
  PlantRequest request;
  if (o.scale) request.scale = checked("--scale", *o.scale, scale_limits);
  if (!o.diameter.empty()) request.diameter_m = option_length("--diameter", o.diameter);
  if (!o.length.empty()) request.length_m = option_length("--length", o.length);
  // --length first: without --diameter it is the option that is wrong, not a missing --scale.
  if (request.length_m && !request.diameter_m)
    throw InputError("--length: only with --diameter");
  if (!request.scale && !request.diameter_m)
    throw InputError("--scale or --diameter: give one for a lab case (or give a PROPOSAL.json)");
  if (request.scale && request.diameter_m)
    throw InputError("--scale and --diameter: give one of them");
  s.lab = read_drum_setting(input);
  const Design d = design_plant(s.lab, request);
  s.plant = d.plant, s.design = to_json(d), s.mode = "lab case, designed plant";
  return s;
}

void remove_earlier_outputs(const std::string& dir) {
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("report.", 0) == 0 || n.rfind("rsd", 0) == 0 || n == "invocation.json")
      std::filesystem::remove(e.path(), ec);
  }
  std::filesystem::remove_all(std::filesystem::path(dir) / "checkpoints", ec);
}

void run_verify(VerifyOptions o) {
  const auto start = std::chrono::steady_clock::now();
  json input, dem_block;
  const bool resume = !o.resume_dir.empty();
  if (resume) {
    const std::string file = o.resume_dir + "/invocation.json";
    const json inv = read_json_file(file);
    if (!inv.is_object() || !inv.contains("options") || !inv.contains("input"))
      throw InputError(file + ": expected an object with \"options\" and \"input\" (damaged; "
                       "start the run again without --resume)");
    o = options_from(inv.at("options"), o, file);
    input = inv.at("input");
    o.out_dir = o.resume_dir;
    // Checked before the plan is printed, so that a damaged checkpoint gives one line.
    std::error_code ec;
    const std::string suffix = ".state.json";
    for (const auto& e : std::filesystem::directory_iterator(o.resume_dir + "/checkpoints", ec)) {
      const std::string p = e.path().string();
      const std::size_t stem = p.size() - std::min(p.size(), suffix.size());
      if (stem > 0 && p.compare(stem, std::string::npos, suffix) == 0)
        verify::check_run_state(p.substr(0, stem));
    }
  } else {
    if (o.input_file.empty()) throw InputError("INPUT.json: missing (or give --resume DIR)");
    input = read_json_file(o.input_file);
  }
  // Checked on the command line too; again here for the options a resumed run reads back.
  checked_whole("--replicates", o.replicates, 1, max_replicates);
  checked_whole("--droplet-replicates", o.droplet_replicates, 1, max_replicates);
  checked_whole("--seed", o.seed, 0, max_seed);
  const json lib_input = dem::without_dem_block(input, dem_block);
  dem::ModelSettings dem_settings = dem::read_model_settings(dem_block);
  json calibration;  // null: the lab case's own transfer law
  if (!o.calibration.empty()) {
    const AppliedCalibration c = read_calibration(o.calibration);
    apply_calibration(c, dem_settings);
    calibration = c.record;
  }
  const dem::Fidelity fidelity = fidelity_from(o.fidelity);
  const double checkpoint_s = option_value("--checkpoint-every", o.checkpoint_every,
                                           Dimension::time, 1.0, checkpoint_limits);
  const Scales sc = design_scales(lib_input, o);
  if (!o.dry_run && o.out_dir.empty()) throw InputError("--out: missing (the report directory)");

  verify::VerifyRequest request;
  request.lab = sc.lab;
  request.plant = sc.plant;
  request.fidelity = fidelity;
  request.model = dem_settings;
  request.fillings = o.replicates;
  request.droplet_seeds = o.droplet_replicates;
  request.seed = static_cast<std::uint64_t>(o.seed);
  request.verdict = o.verdict;
  request.cores = o.cores;
  if (!o.out_dir.empty()) request.work_dir = o.out_dir + "/checkpoints";
  request.batch.checkpoint_every_wall_s = checkpoint_s;
  request.batch.resume = resume;
  verify::VerifyPlan vplan = verify::plan_verify(request);
  const verify::RunPlan plan = vplan.runs;
  const std::vector<verify::ScaleRuns>& planned_scales = vplan.scales;
  json planned = {{"runs", vplan.jobs.size()},
                  {"workers", plan.workers},
                  {"threads_per_run", plan.threads_per_run},
                  {"planned_particle_steps", plan.planned_particle_steps},
                  {"eta_estimate_s", plan.eta_s},
                  {"particles", {planned_scales[0].built.description["particles"],
                                 planned_scales[1].built.description["particles"]}},
                  {"run_revolutions", {planned_scales[0].built.scene.revolutions,
                                       planned_scales[1].built.scene.revolutions}},
                  {"time_step_s", {planned_scales[0].built.description["time_step_s"],
                                   planned_scales[1].built.description["time_step_s"]}},
                  {"fidelity", to_json(fidelity)},
                  {"calibration", calibration}};
  if (o.dry_run) {
    std::printf("%s\n", planned.dump(2).c_str());
    return;
  }
  // The folder before the plan line: a --out that cannot be made is then the only line.
  make_directory(o.out_dir);
  std::fprintf(stderr, "scaleup verify: %zu runs (%d at a time, %d thread(s) each), %.3g "
               "particle-steps planned, about %s at %.0e particle-steps/s per core\n",
               vplan.jobs.size(), plan.workers, plan.threads_per_run, plan.planned_particle_steps,
               duration_text(plan.eta_s).c_str(), verify::particle_steps_per_core_second);
  if (!resume) {
    remove_earlier_outputs(o.out_dir);
    make_directory(o.out_dir + "/checkpoints");
    write_file_atomically(o.out_dir + "/invocation.json",
                          json{{"options", options_json(o)}, {"input", input}}.dump(2) + "\n");
  }
  install_stop_handlers();
  verify::VerifyResult result;
  BatchProgress progress(vplan.jobs.size());
  request.batch.progress = progress.progress();
  try {
    result = verify::run_plan(std::move(vplan), request);
  } catch (const verify::RunInterrupted& e) {
    std::fprintf(stderr, "scaleup: stopped by a signal; every run saved its state in %s/"
                 "checkpoints: continue with scaleup verify --resume %s\n",
                 o.out_dir.c_str(), o.out_dir.c_str());
    std::fflush(stdout);
    std::exit(130);
  }
  request.batch.progress = nullptr;  // the request is not to call a line that is done with
  const std::vector<verify::ScaleRuns>& scales = result.scales;
  json report = result.analysis.report;
  report["inputs"] = {{"input_file", o.input_file}, {"mode", sc.mode},
                      {"options", options_json(o)}, {"input", input}};
  report["design"] = sc.design;
  report["groups"] = sc.design.contains("groups") ? sc.design["groups"] : json();
  report["broken_groups"] = sc.broken_groups;
  report["fidelity"] = to_json(fidelity);
  report["dem"] = to_json(dem_settings);
  report["calibration"] = calibration;
  const json& lab_dd = scales[0].built.description["diameter_to_particle"];
  const json& plant_dd = scales[1].built.description["diameter_to_particle"];
  report["particle_size"] = {{"mode", scales[0].built.particle_size_mode},
                             {"diameter_to_particle", {lab_dd, plant_dd}},
                             {"finding", verify::particle_size_finding(lab_dd.get<double>(), plant_dd.get<double>())}};
  report["seeds"] = {{"base", o.seed}, {"rule", "replicate k runs seed base + k at every scale"}};
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report["timings"] = planned;
  report["timings"].erase("calibration");  // the report has its own "calibration"
  report["timings"]["wall_time_s"] = wall;
  report["timings"]["resumed"] = resume;
  report["versions"] = {{"scaleup", SCALEUP_VERSION}};
  write_verify_outputs(o.out_dir, report, scales);
  if (o.json_out) {
    json summary = {{"verdict", report["verdict"]["words"]},
                    {"reason", report["verdict"]["reason"]},
                    {"broken_groups", report["broken_groups"]},
                    {"report", o.out_dir + "/report.json"}};
    for (const json& s : report["scales"]) summary[s["name"].get<std::string>()] = s["summary"];
    std::printf("%s\n", summary.dump(2).c_str());
  } else {
    std::printf("%s", verify_text(report).c_str());
  }
}

}  // namespace

void add_verify_command(CLI::App& app) {
  auto o = std::make_shared<VerifyOptions>();
  CLI::App* cmd = app.add_subcommand(
      "verify",
      "Simulate the lab and the plant of a design (or the two settings of a proposal) by DEM and "
      "say whether their RSD-against-revolutions curves collapse (Secs. 4.3, 5.1). Writes DIR/"
      "report.json, report.txt, rsd.svg, rsd_vs_time.svg and CSVs; checkpoints in DIR/"
      "checkpoints every --checkpoint-every and on SIGINT/SIGTERM (exit 130; continue with "
      "--resume DIR). Exit codes: 0 done, 2 bad input, 3 a guard stopped a run, 130 stopped.");
  cmd->add_option("INPUT.json", o->input_file, "lab case, or proposal {\"lab\", \"plant\"}");
  number_in(cmd->add_option("--scale", o->scale, "plant / lab diameter ratio N (lab case)"),
            scale_limits);
  quantity_in(cmd->add_option("--diameter", o->diameter,
                              "plant diameter, e.g. \"40 cm\" (lab case)"),
              Dimension::length, drum_length_limits);
  quantity_in(cmd->add_option("--length", o->length, "plant length (with --diameter)"),
              Dimension::length, drum_length_limits);
  cmd->add_option("--out", o->out_dir, "report directory, created if missing")->type_name("DIR");
  cmd->add_flag("--json", o->json_out, "the stdout summary as JSON");
  add_fidelity_options(cmd, o->fidelity);
  whole_in(cmd->add_option("--replicates", o->replicates,
                           "filling seeds per scale (default 2: the noise band of the mechanics)"),
           1, max_replicates);
  whole_in(cmd->add_option("--droplet-replicates", o->droplet_replicates,
                           "droplet seeds per run (default 1): replicates of the liquid over "
                           "each run's flow, which cost a replay once the run replays"),
           1, max_replicates);
  whole_in(cmd->add_option("--seed", o->seed, "base seed: replicate k uses seed + k (default 1)"),
           0, max_seed);
  quantity_in(cmd->add_option("--tolerance", o->tolerance,
                              "group tolerance of a proposal (default 2%)"),
              Dimension::dimensionless, tolerance_limits);
  add_verdict_options(cmd, o->verdict);
  cmd->add_option("--calibration", o->calibration,
                  "a calibration.json of scaleup calibrate: its kappa and transfer mode replace "
                  "the lab case's")
      ->type_name("FILE");
  whole_in(cmd->add_option("--cores", o->cores, "cores to use (default: all)"), 1, max_cores);
  quantity_in(cmd->add_option("--checkpoint-every", o->checkpoint_every,
                              "wall time (default \"5 min\")"),
              Dimension::time, checkpoint_limits);
  cmd->add_option("--resume", o->resume_dir, "continue the stopped run in DIR")->type_name("DIR");
  cmd->add_flag("--dry-run", o->dry_run, "print the plan (particles, particle-steps, ETA) only");
  cmd->callback([o] { run_verify(*o); });
}

}  // namespace scaleup::cli
