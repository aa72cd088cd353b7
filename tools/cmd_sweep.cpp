// `scaleup sweep froude LAB.json --rpm 1,5,... --out DIR` (Sec. 5.2, Fig. 14) and
// `scaleup sweep size LAB.json --diameter-ratios 10,20,40 --out DIR` (Sec. 5.2, Fig. 15): each
// point one slice run of the lab case.
#include "commands.hpp"
#include "fidelity_options.hpp"
#include "option_checks.hpp"
#include "output_files.hpp"
#include "scaleup/dem.hpp"
#include "svg_plot.hpp"
#include "verify_report.hpp"
#include "run_progress.hpp"

#include "scaleup/rsd.hpp"
#include "scaleup/scaling.hpp"

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <thread>

namespace scaleup::cli {

using verify::Interval;
using verify::RunInterrupted;
using verify::RunResult;
using verify::require_finite;
using verify::RunJob;
using verify::RunPlan;
using verify::plan_runs;
using verify::run_jobs;
using verify::mean_and_spread;
namespace {

using nlohmann::json;

// --rpm is a bare number in rpm: speed_limits, read in rpm.
constexpr Limits rpm_limits{0, speed_limits.high / rpm_si, true, false, "rpm"};
// Sec. 5.2, Fig. 14: the 2nd-order fit of RSD at the end of spray against log10(Fr) on the
// D = 20 cm slice, 1-50 rpm at 3 L/h, has its minimum at Fr = 0.009.
constexpr double paper_optimal_froude = 0.009;

struct SweepOptions {
  std::string lab_file, out_dir;
  FidelityOptions fidelity;  // verify's knobs and defaults
  std::vector<double> rpm, diameter_ratios, scales{1.0, 2.0};
  int replicates = 1, cores = 0;
  long seed = 1;
  bool dry_run = false;
};

// One run: the sweep value it belongs to (`value`, an index into the rows) and its filling seed.
struct Point {
  json label;
  std::size_t value = 0;
  std::uint64_t seed = 0;
  dem::DrumScene built;
};

// Every sweep value `replicates` times, replicate k with seed + k.
template <class Build>
std::vector<Point> replicated(std::size_t values, const SweepOptions& o, Build&& build) {
  std::vector<Point> points;
  for (std::size_t v = 0; v < values; ++v)
    for (int k = 0; k < o.replicates; ++k) {
      Point p = build(v, static_cast<std::uint64_t>(o.seed) + k);
      p.value = v;
      p.seed = static_cast<std::uint64_t>(o.seed) + k;
      points.push_back(std::move(p));
    }
  return points;
}

// The runs, or, with --dry-run, the plan on stdout and no runs (nullopt).
std::optional<std::vector<RunResult>> run_points(const std::vector<Point>& points,
                                                 const SweepOptions& o, const std::string& kind) {
  std::vector<RunJob> jobs;
  for (std::size_t i = 0; i < points.size(); ++i) {
    RunJob& job = jobs.emplace_back();
    job.label = kind + " " + points[i].label.dump() + " seed " + std::to_string(points[i].seed);
    job.scene = points[i].built.scene;
    job.sample_every = {Interval::Unit::revolutions, points[i].built.scene.revolutions / 100};
    job.checkpoint_prefix = o.out_dir + "/checkpoints/point" + std::to_string(i);
  }
  const int cores = o.cores > 0 ? o.cores
                                : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const RunPlan plan = plan_runs(jobs, cores);
  if (o.dry_run) {
    json particles = json::array();
    for (const Point& p : points) particles.push_back(p.built.description["particles"]);
    std::printf("%s\n", json{{"runs", jobs.size()},
                              {"replicates", o.replicates},
                              {"workers", plan.workers},
                              {"threads_per_run", plan.threads_per_run},
                              {"planned_particle_steps", plan.planned_particle_steps},
                              {"eta_estimate_s", plan.eta_s},
                              {"particles", particles},
                              {"fidelity", to_json(fidelity_from(o.fidelity))}}
                             .dump(2)
                             .c_str());
    return std::nullopt;
  }
  std::fprintf(stderr, "scaleup sweep: %zu runs (%d at a time), %.3g particle-steps planned, "
               "about %s\n", jobs.size(), plan.workers, plan.planned_particle_steps,
               duration_text(plan.eta_s).c_str());
  make_directory(o.out_dir + "/checkpoints");
  install_stop_handlers();
  try {
    BatchProgress progress(jobs.size());
    return run_jobs(jobs, plan, {300.0, false, progress.progress()});
  } catch (const RunInterrupted&) {
    std::fprintf(stderr, "scaleup: sweep stopped by a signal\n");
    std::exit(130);
  }
}

DrumSetting read_lab(const SweepOptions& o, dem::ModelSettings& dem) {
  if (o.lab_file.empty()) throw InputError("LAB.json: missing");
  json dem_block;
  const json input = dem::without_dem_block(read_json_file(o.lab_file), dem_block);
  dem = dem::read_model_settings(dem_block);
  if (o.out_dir.empty() && !o.dry_run) throw InputError("--out: missing (the sweep directory)");
  return read_drum_setting(input);
}

json curve_json(const rsd::Curve& c) { return {{"revolutions", c.revolutions}, {"rsd", c.rsd}}; }

// The fit of RSD at the end of spray against log10(Fr) over every run (replicates as repeated
// points, so that the interval of the optimum carries the run-to-run noise), drawn on `plot`.
json froude_fit(const std::vector<double>& fr, const std::vector<double>& at_end,
                report::Plot& plot) {
  plot.vlines.push_back({paper_optimal_froude, "paper's optimum Fr = 0.009 (Fig. 14)", "#7f7f7f"});
  json paper = {{"optimal_froude", paper_optimal_froude}, {"source", "Sec. 5.2, Fig. 14"}};
  try {
    const rsd::FroudeFit fit = rsd::fit_rsd_against_log_froude(fr, at_end);
    json jf = {{"coefficients", fit.coefficients},
               {"curvature_significant", fit.curvature_significant},
               {"residual_standard_deviation", fit.residual_standard_deviation},
               {"points", fr.size()},
               {"note", fit.note},
               {"paper", paper}};
    if (fit.optimum) {
      jf["optimal_froude"] = fit.optimum->froude;
      jf["optimal_froude_interval"] = {fit.optimum->froude_low, fit.optimum->froude_high};
      jf["rsd_at_optimum"] = fit.optimum->rsd;
      jf["paper_within_interval"] = fit.optimum->froude_low <= paper_optimal_froude &&
                                    paper_optimal_froude <= fit.optimum->froude_high;
      plot.vlines.push_back({fit.optimum->froude, "optimal Fr (this fit)", ""});
    }
    report::Series curve{"2nd-order fit in log10(Fr)", {}, {}, std::nullopt, std::nullopt, "",
                         true, false, true, {}, {}};
    const double lo = std::log10(*std::min_element(fr.begin(), fr.end()));
    const double hi = std::log10(*std::max_element(fr.begin(), fr.end()));
    for (int k = 0; k <= 50; ++k) {
      const double x = std::pow(10.0, lo + (hi - lo) * k / 50);
      curve.x.push_back(x), curve.y.push_back(fit.rsd_at(x));
    }
    plot.series.push_back(curve);
    return jf;
  } catch (const rsd::DataError& e) {
    return {{"note", std::string("no fit: ") + e.what()}, {"paper", paper}};
  }
}

void run_froude(const SweepOptions& o) {
  dem::ModelSettings dem;
  const DrumSetting lab = read_lab(o, dem);
  if (o.rpm.empty()) throw InputError("--rpm: give the speeds, e.g. 1,5,10,15,20,25,50");
  const dem::Fidelity f = fidelity_from(o.fidelity);
  const std::vector<Point> points = replicated(o.rpm.size(), o, [&](std::size_t v, auto seed) {
    DrumSetting s = lab;  // the spray rate stays the lab's (Sec. 5.2: 3 L/h at every speed)
    s.speed_rad_per_s = o.rpm[v] * 2 * std::numbers::pi / 60;
    return Point{json(o.rpm[v]), 0, 0, dem::scene_for_drum(s, f, dem, seed)};
  });
  if (!o.dry_run) make_directory(o.out_dir);
  const auto results = run_points(points, o, "rpm");
  if (!results) return;
  std::vector<double> fr, at_end;
  json rows = json::array();
  for (std::size_t v = 0; v < o.rpm.size(); ++v) {
    json runs = json::array();
    std::vector<json> figures;
    double froude = 0.0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (points[i].value != v) continue;
      const json& sm = (*results)[i].summary;
      froude = sm["froude"];
      figures.push_back(sm.value("rsd_at_end_of_spray", json()));
      runs.push_back({{"seed", points[i].seed}, {"rsd_at_end_of_spray", figures.back()},
                      {"regime", sm["regime"]}, {"curve", curve_json((*results)[i].liquid.all)}});
      if (figures.back().is_number()) fr.push_back(froude), at_end.push_back(figures.back());
    }
    const json spread = mean_and_spread(figures);
    rows.push_back({{"rpm", o.rpm[v]}, {"froude", froude},
                    {"rsd_at_end_of_spray", spread["mean"]},
                    {"rsd_at_end_of_spray_sd", spread["sd"]}, {"regime", runs[0]["regime"]},
                    {"scene", points[v * o.replicates].built.description}, {"runs", runs}});
  }
  json sweep = {{"lab_file", o.lab_file}, {"points", rows}, {"fidelity", to_json(f)},
                {"replicates", o.replicates}};
  report::Plot plot;
  plot.title = "RSD at end of spray against the Froude number (Sec. 5.2, Fig. 14)";
  plot.x_label = "Froude number Fr = Omega^2 D / (2 g) (-)";
  plot.y_label = "RSD at end of spray (-)";
  plot.log_x = true;
  plot.series.push_back({"simulated (every run)", fr, at_end, std::nullopt, std::nullopt, "",
                         false, true, false, {}, {}});
  sweep["fit"] = froude_fit(fr, at_end, plot);
  plot.hlines.push_back({0.1, "RSD = 0.1 (Sec. 4.1)", ""});
  require_finite(sweep, "sweep.json");
  report::write_svg(o.out_dir + "/rsd_vs_froude.svg", plot);
  write_file_atomically(o.out_dir + "/sweep.json", sweep.dump(2) + "\n");
  std::printf("%s\n", sweep["fit"].dump(2).c_str());
}

// The runs of one sweep value, as the verdict reads a scale's.
verify::ScaleRuns runs_of(std::size_t value, const std::vector<Point>& points,
                          const std::vector<RunResult>& results) {
  verify::ScaleRuns s;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i].value != value) continue;
    if (s.runs.empty()) s.name = points[i].label.dump(), s.built = points[i].built;
    s.seeds.push_back(points[i].seed);
    s.droplet_seeds.push_back(std::nullopt);
    s.runs.push_back(results[i]);
  }
  return s;
}

// Fig. 15A's "as uniform after the same revolutions", read by verify's own criteria: at each drum
// size, each D/d against the next, the smaller one in the lab's place. Its "process_scales" says
// whether the two curves collapse in revolutions within their replicate band; the time to RSD 0.1
// alone would not (near 0.1 the curves fall by about 0.002 a revolution, so 0.02 in RSD reads as
// ten revolutions).
json size_comparisons(const SweepOptions& o, const std::vector<Point>& points,
                      const std::vector<RunResult>& results) {
  const std::size_t sizes = o.scales.size();
  std::vector<verify::ScaleRuns> by_value;  // each point's runs, gathered once
  for (std::size_t v = 0; v < o.diameter_ratios.size() * sizes; ++v)
    by_value.push_back(runs_of(v, points, results));
  json out = json::array();
  for (std::size_t s = 0; s < sizes; ++s)
    for (std::size_t r = 0; r + 1 < o.diameter_ratios.size(); ++r) {
      std::string why;
      const std::optional<json> verdict = verify::compare_runs(
          by_value[r * sizes + s], by_value[(r + 1) * sizes + s], {}, why);
      json pair = {{"scale", o.scales[s]},
                   {"diameter_ratios", {o.diameter_ratios[r], o.diameter_ratios[r + 1]}},
                   {"verdict", verdict ? *verdict : json()}};
      if (!verdict) pair["reason"] = why;
      std::printf("D/d %g against %g at scale %g: %s\n", o.diameter_ratios[r],
                  o.diameter_ratios[r + 1], o.scales[s],
                  verdict ? (*verdict)["reason"].get<std::string>().c_str() : why.c_str());
      out.push_back(pair);
    }
  return out;
}

void run_size(const SweepOptions& o) {
  dem::ModelSettings dem;
  const DrumSetting lab = read_lab(o, dem);
  if (o.diameter_ratios.empty()) throw InputError("--diameter-ratios: give D/d values");
  if (!o.fidelity.particle_diameter.empty() || o.fidelity.diameter_ratio)
    throw InputError("--particle-diameter, --diameter-ratio: sweep size sets D/d from "
                     "--diameter-ratios");
  const std::size_t sizes = o.scales.size();
  const std::vector<Point> points =
      replicated(o.diameter_ratios.size() * sizes, o, [&](std::size_t v, auto seed) {
        const double ratio = o.diameter_ratios[v / sizes], n = o.scales[v % sizes];
        dem::Fidelity f = fidelity_from(o.fidelity);
        f.diameter_ratio = ratio;
        PlantRequest request;
        request.scale = n;
        const DrumSetting s = n == 1.0 ? lab : design_plant(lab, request).plant;
        return Point{json{{"diameter_ratio", ratio}, {"scale", n}}, 0, 0,
                     dem::scene_for_drum(s, f, dem, seed)};
      });
  if (!o.dry_run) make_directory(o.out_dir);
  const auto results = run_points(points, o, "size");
  if (!results) return;
  report::Plot plot;
  plot.title = "RSD against revolutions by D/d and drum size (Sec. 5.2, Fig. 15)";
  plot.x_label = "Drum revolutions (-)";
  plot.y_label = "RSD of liquid content (-)";
  plot.hlines.push_back({0.1, "RSD = 0.1 (Sec. 4.1)", ""});
  json rows = json::array();
  for (std::size_t v = 0; v < o.diameter_ratios.size() * sizes; ++v) {
    std::vector<rsd::Curve> curves;
    std::vector<json> at_end, to_threshold;
    json runs = json::array();
    const Point* first = nullptr;
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (points[i].value != v) continue;
      if (!first) first = &points[i];
      const json& sm = (*results)[i].summary;
      curves.push_back((*results)[i].liquid.all);
      at_end.push_back(sm.value("rsd_at_end_of_spray", json()));
      to_threshold.push_back(sm.value("revolutions_to_rsd_0.1", json()));
      runs.push_back({{"seed", points[i].seed}, {"rsd_at_end_of_spray", at_end.back()},
                      {"revolutions_to_rsd_0.1", to_threshold.back()},
                      {"curve", curve_json(curves.back())}});
    }
    // The replicates' mean curve on their common range (one run: that run's own curve).
    const std::vector<double> grid = rsd::common_revolution_grid(curves);
    const rsd::ReplicateBand band = rsd::replicate_band(curves, grid);
    char label[96];
    std::snprintf(label, sizeof label, "D/d = %g, D = %.3g m", first->label["diameter_ratio"].get<double>(),
                  first->built.scene.drum_diameter_m);
    report::Series series{label, band.revolutions, band.mean, std::nullopt, std::nullopt, "",
                          first->label["scale"].get<double>() != 1.0, false, true, {}, {}};
    if (band.replicates > 1) series.y_low = band.min, series.y_high = band.max;
    plot.series.push_back(series);
    const json end = mean_and_spread(at_end), threshold = mean_and_spread(to_threshold);
    rows.push_back({{"point", first->label}, {"scene", first->built.description},
                    {"rsd_at_end_of_spray", end["mean"]}, {"rsd_at_end_of_spray_sd", end["sd"]},
                    {"revolutions_to_rsd_0.1", threshold["mean"]},
                    {"revolutions_to_rsd_0.1_sd", threshold["sd"]},
                    {"curve", {{"revolutions", band.revolutions}, {"rsd", band.mean}}},
                    {"runs", runs}});
  }
  json sweep = {{"lab_file", o.lab_file}, {"points", rows}, {"replicates", o.replicates},
                {"comparisons", size_comparisons(o, points, *results)},
                {"finding", "Sec. 5.2: particle size stops mattering above D/d of about 10"}};
  require_finite(sweep, "sweep.json");
  report::write_svg(o.out_dir + "/rsd_vs_size.svg", plot);
  write_file_atomically(o.out_dir + "/sweep.json", sweep.dump(2) + "\n");
  std::printf("wrote %s/sweep.json and rsd_vs_size.svg (%zu runs)\n", o.out_dir.c_str(),
              points.size());
}

void common(CLI::App* cmd, SweepOptions& o) {
  cmd->add_option("LAB.json", o.lab_file, "lab case")->required();
  cmd->add_option("--out", o.out_dir, "output directory (not needed with --dry-run)");
  add_fidelity_options(cmd, o.fidelity);
  whole_in(cmd->add_option("--replicates", o.replicates,
                           "filling seeds per point (default 1): replicate k uses seed + k"),
           1, max_replicates);
  whole_in(cmd->add_option("--seed", o.seed, "seed of the first replicate (default 1)"), 0,
           max_seed);
  whole_in(cmd->add_option("--cores", o.cores, "cores to use (default: all)"), 1, max_cores);
  cmd->add_flag("--dry-run", o.dry_run, "print the plan (runs, particles, ETA) only");
}

}  // namespace

void add_sweep_command(CLI::App& app) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* sweep = app.add_subcommand(
      "sweep", "Parameter studies of Sec. 5.2 on slices, at verify's fidelity unless told");
  sweep->require_subcommand(1);
  CLI::App* froude = sweep->add_subcommand(
      "froude", "RSD at end of spray against log10(Fr), its 2nd-order fit and the optimal Fr");
  common(froude, *o);
  number_in(froude->add_option("--rpm", o->rpm, "speeds in rpm")->delimiter(','), rpm_limits);
  froude->callback([o] { run_froude(*o); });
  CLI::App* size = sweep->add_subcommand("size", "RSD curves for several D/d and drum sizes");
  common(size, *o);
  number_in(size->add_option("--diameter-ratios", o->diameter_ratios, "D/d values")
                ->delimiter(','),
            diameter_ratio_limits);
  number_in(size->add_option("--scales", o->scales, "drum scale factors (default 1,2)")
                ->delimiter(','),
            scale_limits);
  size->callback([o] { run_size(*o); });
}

}  // namespace scaleup::cli
