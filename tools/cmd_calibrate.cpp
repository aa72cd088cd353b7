// `scaleup calibrate LAB.json --measured MEASURED.csv --out DIR`: the transfer coefficient kappa
// (Sec. 3) fitted to the user's own lab measurements, by replaying the liquid over one recorded
// flow of the lab drum for each candidate (issue 19). `--synthesize KAPPA` writes instead what
// the lab would measure if kappa were KAPPA: a check that a sampling plan can tell kappa at all.
#include "calibrate_fit.hpp"
#include "calibrate_report.hpp"
#include "commands.hpp"
#include "fidelity_options.hpp"
#include "option_checks.hpp"
#include "output_files.hpp"
#include "scaleup/verify.hpp"
#include "run_progress.hpp"

#include "scaleup/scaling.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <thread>

namespace scaleup::cli {

using verify::parse_interval;
namespace {

using nlohmann::json;

struct CalibrateOptions {
  std::string input_file, measured_file, out_dir, transfer, sample_every = "5 min";
  std::string flows = "own";  // synthetic experiments on fillings of their own, or the fit's
  FidelityOptions fidelity;
  // Two decades and a half around the paper's 0.01, a quarter decade apart.
  double kappa_min = 1e-3, kappa_max = 0.3;
  // Four fillings: the misfit needs their correlation between times, and two gave intervals that
  // missed the true kappa of synthetic data (README, calibrate).
  // One droplet seed per filling: the fillings give the spread (README, verify), and each seed
  // more costs as much as a filling more.
  // One instant per measured time: averaging five, 0.2 revolution apart, gave intervals that held
  // the true kappa of synthetic data on the fit's own flows 6 times in 12, one gave 12 in 12
  // (README, calibrate).
  int kappa_points = 11, refine_rounds = 4, fillings = 4, droplet_seeds = 1, instants = 1;
  int experiments = 3, cores = 0;
  long seed = 1;
  std::optional<double> synthesize;
  double noise = 0.0, shrinkage = 0.25;
  bool json_out = false;
};

constexpr Limits kappa_limits{0, dem::LiquidModel::max_transfer_coefficient, true, false};
constexpr Limits noise_limits{0, 1};

struct Setup {
  json input;
  dem::ModelSettings settings;
  dem::Fidelity fidelity;
  DrumSetting drum;
  dem::DrumScene lab;
  dem::Scene scene;  // calibration_scene of the lab's
  double run_after_spray_s = 0;
  std::vector<double> synthetic_times_s;  // with --synthesize: the sampling instants
};

// Every sampling of the run after the spray starts, `every` apart.
std::vector<double> sampling_times(const CalibrateOptions& o, const Setup& s) {
  const double every = parse_interval("--sample-every", o.sample_every)
                           .seconds(s.scene.speed_rad_per_s, "--sample-every");
  std::vector<double> times;
  for (long k = 1; k * every <= s.run_after_spray_s * (1 + 1e-9) && k <= 100000; ++k)
    times.push_back(static_cast<double>(k) * every);
  if (times.size() < 2)
    throw InputError("--sample-every = " + show_value(json(o.sample_every)) +
                     ": fewer than 2 samplings fit in the run (" +
                     json(std::round(s.run_after_spray_s)).dump() + " s after the spray starts)");
  return times;
}

Setup set_up(const CalibrateOptions& o) {
  if (o.input_file.empty()) throw InputError("LAB.json: missing (scaleup calibrate LAB.json ...)");
  if (o.out_dir.empty()) throw InputError("--out: missing (the calibration directory)");
  if (!o.synthesize && o.measured_file.empty())
    throw InputError("--measured: missing (the lab's CSV; or --synthesize KAPPA to make one)");
  if (!(o.kappa_min < o.kappa_max))
    throw InputError("--kappa-min = " + show_value(json(o.kappa_min)) +
                     ": must be below --kappa-max (" + show_value(json(o.kappa_max)) + ")");
  Setup s;
  s.input = read_json_file(o.input_file);
  json dem_block;
  const json lib_input = dem::without_dem_block(s.input, dem_block);
  s.settings = dem::read_model_settings(dem_block);
  if (o.transfer == "per_contact")
    s.settings.transfer = dem::LiquidModel::Transfer::per_contact;
  else if (o.transfer == "per_step")
    s.settings.transfer = dem::LiquidModel::Transfer::per_step;
  else if (o.transfer == "both" && o.synthesize)
    throw InputError(
        "--transfer = \"both\": synthetic data come from one law; give per_contact "
        "or per_step with --synthesize");
  else if (!o.transfer.empty() && o.transfer != "both")
    throw InputError("--transfer = " + show_value(json(o.transfer)) +
                     ": expected per_contact, per_step or both");
  s.fidelity = fidelity_from(o.fidelity);
  if (!s.fidelity.replay_revolutions)
    throw InputError(
        "--replay = off: calibrate replays the liquid over one recorded flow for "
        "every kappa; give --replay K (default 1)");
  s.drum = read_drum_setting(lib_input);
  s.lab = dem::scene_for_drum(s.drum, s.fidelity, s.settings, static_cast<std::uint64_t>(o.seed));
  s.scene = calibration_scene(s.lab.scene);
  s.run_after_spray_s =
      s.scene.revolutions * 2.0 * M_PI / s.scene.speed_rad_per_s - s.scene.spray->start_delay_s;
  if (o.synthesize) s.synthetic_times_s = sampling_times(o, s);
  if (o.flows != "own" && o.flows != "fit")
    throw InputError("--flows = " + show_value(json(o.flows)) + ": expected own or fit");
  return s;
}

void check_times(const Measurements& m, const Setup& s, const std::string& file) {
  for (const rsd::RsdPoint& p : m.points) {
    if (!(p.time_s > 0.0))
      throw InputError("--measured = " + file +
                       ": time 0 s: the RSD at the start of spraying "
                       "has no liquid to measure; give times after it");
    if (p.time_s > s.run_after_spray_s * (1 + 1e-9))
      throw InputError("--measured = " + file + ": time " + json(p.time_s).dump() +
                       " s is after the end of the simulated run (" +
                       json(std::round(s.run_after_spray_s)).dump() +
                       " s after the spray starts: the spray and the rotation after it; "
                       "lengthen it with --extra-revolutions)");
  }
}

std::vector<double> kappa_grid(const CalibrateOptions& o) {
  std::vector<double> k;
  const double a = std::log10(o.kappa_min), b = std::log10(o.kappa_max);
  for (int i = 0; i < o.kappa_points; ++i)
    k.push_back(std::pow(10.0, a + (b - a) * i / (o.kappa_points - 1)));
  return k;
}

// Fit and synthetic data draw their droplets from separate streams of the base seed.
std::uint64_t fit_seed(long base, int d) {
  return static_cast<std::uint64_t>(base) * 1000003ULL + 7919ULL * (d + 1);
}
std::uint64_t synthetic_seed(long base, int e) {
  return static_cast<std::uint64_t>(base) * 1000003ULL + 104729ULL * (e + 1) + 1;
}

int cores_of(const CalibrateOptions& o) {
  return o.cores > 0 ? o.cores : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

// The lab scene recorded with filling seeds first, first + 1, ...: each a flow of its own, side
// by side over the cores. DIR/<name>_seed<N>.ckpt, reused when it holds that very scene.
std::vector<Recording> record_fillings(const CalibrateOptions& o, const Setup& s,
                                       std::uint64_t first, int count, const std::string& name) {
  std::vector<Recording> recs(static_cast<std::size_t>(count));
  const int threads = std::max(1, cores_of(o) / count);
  run_on_cores(recs.size(), cores_of(o), [&](std::size_t i) {
    const std::uint64_t seed = first + i;
    const dem::Scene scene =
        calibration_scene(dem::scene_for_drum(s.drum, s.fidelity, s.settings, seed).scene);
    recs[i] = record_replay(
        scene, o.out_dir + "/" + name + "_seed" + std::to_string(seed) + ".ckpt", threads);
  });
  return recs;
}

// Each synthetic experiment is a lab run of its own: with flows "own", a filling apart from the
// fit's (seeds from base + 1000 on), as a lab's drums are; with "fit", the fit's first fillings,
// which checks the fit itself where the flow is known. Each draws droplets of its own.
void run_synthesize(const CalibrateOptions& o, const Setup& s, const std::string& mode) {
  const std::vector<double>& times = s.synthetic_times_s;
  const bool own = o.flows == "own";
  const std::vector<Recording> recs =
      record_fillings(o, s, static_cast<std::uint64_t>(o.seed) + (own ? 1000 : 0), o.experiments,
                      (own ? "synthetic_" : "recording_") + mode);
  std::vector<std::vector<std::vector<double>>> contents(recs.size());
  run_on_cores(contents.size(), cores_of(o), [&](std::size_t e) {
    contents[e] =
        replay_samples(recs[e], *o.synthesize, synthetic_seed(o.seed, static_cast<int>(e)), times);
  });
  std::mt19937_64 rng(static_cast<std::uint64_t>(o.seed) ^ 0x5eedULL);
  std::normal_distribution<double> unit(0.0, 1.0);
  const char* names[] = {"LL", "L", "C", "R", "RR"};
  std::string csv = "# scaleup calibrate --synthesize " + json(*o.synthesize).dump() +
                    ": the lab case " + input_excerpt(o.input_file, 200) +
                    " sampled as in Sec. 4.1, " + std::to_string(o.experiments) +
                    " experiment(s) on flows \"" + o.flows + "\", relative noise " +
                    json(o.noise).dump() + "\ntime_s,position,water_content_dry_basis,experiment\n";
  for (std::size_t k = 0; k < times.size(); ++k)
    for (int e = 0; e < o.experiments; ++e)
      for (std::size_t i = 0; i < contents[e][k].size(); ++i) {
        const double c = std::max(0.0, contents[e][k][i] * (1.0 + o.noise * unit(rng)));
        char line[160];
        std::snprintf(line, sizeof line, "%.9g,%s,%.9g,%d\n", times[k], i < 5 ? names[i] : "C", c,
                      e + 1);
        csv += line;
      }
  const std::string path = o.out_dir + "/synthetic_samples.csv";
  write_file_atomically(path, csv);
  std::printf("%s\n", path.c_str());
}

struct ModeFit {
  std::string mode;
  std::vector<Recording> recs;
  FitSettings fit;
  CalibrationResult result;
};

// The recordings of one transfer mode and the fit over them.
ModeFit fit_mode(const CalibrateOptions& o, Setup s, const Measurements& measured,
                 dem::LiquidModel::Transfer transfer) {
  ModeFit m;
  s.settings.transfer = transfer;
  m.mode = dem::transfer_name(transfer);
  m.recs =
      record_fillings(o, s, static_cast<std::uint64_t>(o.seed), o.fillings, "recording_" + m.mode);
  m.fit.kappas = kappa_grid(o);
  for (int d = 0; d < o.droplet_seeds; ++d) m.fit.droplet_seeds.push_back(fit_seed(o.seed, d));
  m.fit.instants = o.instants;
  m.fit.correlation_shrinkage = o.shrinkage;
  m.fit.cores = cores_of(o);
  const auto fit_start = std::chrono::steady_clock::now();
  CalibrationResult& result = m.result;
  result.candidates = profile_candidates(m.recs, measured, m.fit, o.refine_rounds);
  std::vector<double> kappas, chi2;
  for (const Candidate& c : result.candidates)
    if (!c.diverged) kappas.push_back(c.kappa), chi2.push_back(c.chi2);
  if (kappas.size() < 3)
    throw InputError("--kappa-max = " + show_value(json(o.kappa_max)) +
                     ": the transfer diverges "
                     "at all but " +
                     std::to_string(kappas.size()) + " of the kappas tried (" + m.mode +
                     "); give a smaller range");
  result.profile = rsd::profile_fit(kappas, chi2, measured.points.size(), "kappa");
  std::vector<double> grid;
  for (int g = 1; g <= 60; ++g) grid.push_back(s.run_after_spray_s * g / 60.0);
  const rsd::ProfileFit& p = result.profile;
  result.curves = curves_at(m.recs, measured, m.fit, {p.best, p.low, p.high}, grid);
  result.fit_wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - fit_start).count();
  result.evaluations =
      static_cast<int>((kappas.size() + 3) * m.recs.size() * m.fit.droplet_seeds.size());
  return m;
}

void run_calibrate(const CalibrateOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const Setup s = set_up(o);
  Measurements measured;
  if (!o.synthesize) {
    measured = read_measurements(o.measured_file);
    check_times(measured, s, input_excerpt(o.measured_file, 200));
  }
  make_directory(o.out_dir);
  std::fprintf(stderr,
               "scaleup calibrate: the lab slice (%ld particles) is recorded with %d "
               "filling(s), then replayed for each kappa\n",
               s.lab.scene.particle_count.value_or(0), o.synthesize ? o.experiments : o.fillings);
  if (o.synthesize) return run_synthesize(o, s, dem::transfer_name(s.settings.transfer));
  // With --transfer both, each law is fitted over recordings of its own (per_step's replay
  // needs the contacts' ends), and the one whose best fit misses the data least is kept.
  std::vector<ModeFit> fits;
  if (o.transfer == "both") {
    for (auto t : {dem::LiquidModel::Transfer::per_contact, dem::LiquidModel::Transfer::per_step})
      fits.push_back(fit_mode(o, s, measured, t));
  } else {
    fits.push_back(fit_mode(o, s, measured, s.settings.transfer));
  }
  std::size_t chosen = 0;
  for (std::size_t i = 1; i < fits.size(); ++i)
    if (fits[i].result.profile.chi2_min < fits[chosen].result.profile.chi2_min) chosen = i;
  ModeFit& m = fits[chosen];
  m.result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  json report = calibration_json(m.result, measured, m.fit, m.recs,
                                 {{"lab_case_file", o.input_file},
                                  {"lab_case", s.input},
                                  {"measured_file", o.measured_file},
                                  {"transfer", m.mode},
                                  {"fidelity", to_json(s.fidelity)},
                                  {"scene", s.lab.description},
                                  {"seed", o.seed},
                                  {"version", SCALEUP_VERSION}});
  json modes = json::array();
  for (const ModeFit& f : fits)
    modes.push_back({{"transfer", f.mode},
                     {"finding", f.result.profile.finding},
                     {"chi2_min", f.result.profile.chi2_min},
                     {"reduced_chi2", f.result.profile.reduced_chi2},
                     {"chosen", &f == &m}});
  report["transfer_modes"] = modes;
  write_calibration_outputs(o.out_dir, report, m.result, measured);
  std::fputs((o.json_out ? report.dump(2) + "\n" : calibration_text(report)).c_str(), stdout);
}

}  // namespace

void add_calibrate_command(CLI::App& app) {
  auto o = std::make_shared<CalibrateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate",
      "Fit the liquid-transfer coefficient kappa (Sec. 3) to lab measurements: the lab drum is "
      "simulated once with its flow recorded, the liquid replayed over it for each candidate "
      "kappa and sampled as the lab sampled (Sec. 4.1). Writes DIR/calibration.json (for verify "
      "and design --calibration), calibration.svg and calibration.csv.");
  cmd->add_option("LAB.json", o->input_file, "the lab case the measurements are of")
      ->type_name("FILE");
  cmd->add_option("--measured", o->measured_file,
                  "CSV of samples (time_s|time_min|time_h, position, water_content_dry_basis or "
                  "_wet_basis [, experiment]) or of RSD (time, rsd, rsd_std [, experiments])")
      ->type_name("FILE");
  cmd->add_option("--out", o->out_dir, "output directory (keeps the recording for a rerun)")
      ->type_name("DIR");
  add_fidelity_options(cmd, o->fidelity);
  number_in(cmd->add_option("--kappa-min", o->kappa_min, "smallest kappa tried (default 0.001)"),
            kappa_limits);
  number_in(cmd->add_option("--kappa-max", o->kappa_max, "largest kappa tried (default 0.3)"),
            kappa_limits);
  whole_in(
      cmd->add_option("--kappa-points", o->kappa_points, "kappas tried, log-spaced (default 11)"),
      3, 101);
  whole_in(cmd->add_option("--refine", o->refine_rounds,
                           "rounds that add kappas beside the best one so far (default 4)"),
           0, 20);
  whole_in(cmd->add_option("--fillings", o->fillings,
                           "recorded flows, each its own filling (default 4: the mechanics give "
                           "most of a run's spread, and its correlation between times)"),
           1, 100);
  whole_in(cmd->add_option("--droplet-seeds", o->droplet_seeds,
                           "replays per kappa and filling, each with its own droplets (default 1)"),
           1, 100);
  whole_in(cmd->add_option("--instants", o->instants,
                           "sampler readings 0.2 rev apart around each measured time (default 1)"),
           1, 50);
  number_in(cmd->add_option("--shrinkage", o->shrinkage,
                            "weight of no correlation in the fillings' correlation between times "
                            "(default 0.25; 1: times independent)"),
            Limits{0, 1, true, false});
  cmd->add_option("--transfer", o->transfer,
                  "per_contact, per_step or both (each fitted, the better kept; default: the "
                  "lab case's dem block, else per_contact)");
  whole_in(cmd->add_option("--seed", o->seed, "filling and droplet seed base (default 1)"), 0,
           max_seed);
  whole_in(cmd->add_option("--cores", o->cores, "cores to use (default: all)"), 1, max_cores);
  number_in(cmd->add_option("--synthesize", o->synthesize,
                            "write DIR/synthetic_samples.csv: what the lab would measure at this "
                            "kappa (no fit)"),
            kappa_limits);
  whole_in(cmd->add_option("--experiments", o->experiments,
                           "synthetic experiments, each its own filling and droplets (default 3)"),
           1, 100);
  number_in(cmd->add_option("--noise", o->noise,
                            "synthetic relative noise on each water content (default 0)"),
            noise_limits);
  cmd->add_option("--flows", o->flows,
                  "synthetic experiments on fillings of their own (own, default: as a lab's "
                  "drums) or on the fit's (fit: the fit checked where the flow is known)");
  cmd->add_option("--sample-every", o->sample_every,
                  "synthetic sampling interval (default \"5 min\", Sec. 4.1; or \"2 rev\")");
  cmd->add_flag("--json", o->json_out, "print calibration.json instead of the text");
  cmd->callback([o] { run_calibrate(*o); });
}

}  // namespace scaleup::cli
