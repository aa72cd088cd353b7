// `scaleup sweep froude LAB.json --rpm 1,5,... --out DIR` (Sec. 5.2, Fig. 14) and
// `scaleup sweep size LAB.json --diameter-ratios 10,20,40 --out DIR` (Sec. 5.2, Fig. 15): each
// point one slice run of the lab case.
#include "commands.hpp"
#include "option_checks.hpp"
#include "output_files.hpp"
#include "scene_builder.hpp"
#include "svg_plot.hpp"
#include "verify_runs.hpp"

#include "scaleup/rsd.hpp"
#include "scaleup/scaling.hpp"

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <thread>

namespace scaleup::cli {
namespace {

using nlohmann::json;

// --rpm is a bare number in rpm: speed_limits, read in rpm.
constexpr Limits rpm_limits{0, speed_limits.high / rpm_si, true, false, "rpm"};

struct SweepOptions {
  std::string lab_file, out_dir, settle = "1 s", particle_diameter;
  std::vector<double> rpm, diameter_ratios, scales{1.0, 2.0};
  std::optional<double> extra_revolutions;
  long seed = 1;
};

struct Point {
  json label;
  BuiltScene built;
};

std::vector<RunResult> run_points(const std::vector<Point>& points, const SweepOptions& o,
                                  const std::string& kind) {
  std::vector<RunJob> jobs;
  for (std::size_t i = 0; i < points.size(); ++i) {
    RunJob& job = jobs.emplace_back();
    job.label = kind + " " + points[i].label.dump();
    job.scene = points[i].built.scene;
    job.sample_every = {Interval::Unit::revolutions, points[i].built.scene.revolutions / 100};
    job.checkpoint_prefix = o.out_dir + "/checkpoints/point" + std::to_string(i);
  }
  const RunPlan plan =
      plan_runs(jobs, std::max(1, static_cast<int>(std::thread::hardware_concurrency())));
  std::fprintf(stderr, "scaleup sweep: %zu runs, %.3g particle-steps planned, about %s\n",
               jobs.size(), plan.planned_particle_steps, duration_text(plan.eta_s).c_str());
  make_directory(o.out_dir + "/checkpoints");
  install_stop_handlers();
  try {
    return run_jobs(jobs, plan, {300.0, false});
  } catch (const RunInterrupted&) {
    std::fprintf(stderr, "scaleup: sweep stopped by a signal\n");
    std::exit(130);
  }
}

Fidelity fidelity_of(const SweepOptions& o) {
  Fidelity f;
  // Each was checked while the command line was parsed (add_sweep_command); this converts.
  f.settle_max_s = option_value("--settle", o.settle, Dimension::time, 1.0, settle_limits);
  f.extra_revolutions = o.extra_revolutions;
  if (!o.particle_diameter.empty())
    f.particle_diameter_m = option_value("--particle-diameter", o.particle_diameter,
                                         Dimension::length, 1.0, particle_diameter_limits);
  return f;
}

DrumSetting read_lab(const SweepOptions& o, DemSettings& dem) {
  if (o.lab_file.empty()) throw InputError("LAB.json: missing");
  json dem_block;
  const json input = without_dem_block(read_json_file(o.lab_file), dem_block);
  dem = read_dem_settings(dem_block);
  if (o.out_dir.empty()) throw InputError("--out: missing (the sweep directory)");
  return read_drum_setting(input);
}

json curve_json(const rsd::Curve& c) { return {{"revolutions", c.revolutions}, {"rsd", c.rsd}}; }

void run_froude(const SweepOptions& o) {
  DemSettings dem;
  const DrumSetting lab = read_lab(o, dem);
  if (o.rpm.empty()) throw InputError("--rpm: give the speeds, e.g. 1,5,10,15,20,25,50");
  const Fidelity f = fidelity_of(o);
  std::vector<Point> points;
  for (double r : o.rpm) {
    DrumSetting s = lab;  // the spray rate stays the lab's (Sec. 5.2: 3 L/h at every speed)
    s.speed_rad_per_s = r * 2 * std::numbers::pi / 60;
    points.push_back({json(r), build_scene(s, f, dem, o.seed)});
  }
  make_directory(o.out_dir);
  const std::vector<RunResult> results = run_points(points, o, "rpm");
  std::vector<double> fr, at_end;
  json rows = json::array();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const json& sm = results[i].summary;
    const double froude = sm["froude"];
    rows.push_back({{"rpm", o.rpm[i]}, {"froude", froude},
                    {"rsd_at_end_of_spray", sm.value("rsd_at_end_of_spray", json())},
                    {"regime", sm["regime"]}, {"scene", points[i].built.description},
                    {"curve", curve_json(results[i].liquid.all)}});
    if (sm.contains("rsd_at_end_of_spray") && sm["rsd_at_end_of_spray"].is_number())
      fr.push_back(froude), at_end.push_back(sm["rsd_at_end_of_spray"]);
  }
  json sweep = {{"lab_file", o.lab_file}, {"points", rows}, {"fidelity", to_json(f)}};
  report::Plot plot;
  plot.title = "RSD at end of spray against the Froude number (Sec. 5.2)";
  plot.x_label = "Froude number Fr = Omega^2 D / (2 g) (-)";
  plot.y_label = "RSD at end of spray (-)";
  plot.log_x = true;
  plot.series.push_back({"simulated", fr, at_end, std::nullopt, std::nullopt, "", false, true,
                           true, {}});
  try {
    const rsd::FroudeFit fit = rsd::fit_rsd_against_log_froude(fr, at_end);
    json jf = {{"coefficients", fit.coefficients}, {"curvature_significant",
               fit.curvature_significant}, {"note", fit.note}};
    if (fit.optimum) {
      jf["optimal_froude"] = fit.optimum->froude;
      jf["optimal_froude_interval"] = {fit.optimum->froude_low, fit.optimum->froude_high};
      jf["rsd_at_optimum"] = fit.optimum->rsd;
      plot.vlines.push_back({fit.optimum->froude, "optimal Fr", ""});
    }
    report::Series curve{"2nd-order fit in log10(Fr)", {}, {}, std::nullopt, std::nullopt, "",
                         true, false, true, {}};
    const double lo = std::log10(*std::min_element(fr.begin(), fr.end()));
    const double hi = std::log10(*std::max_element(fr.begin(), fr.end()));
    for (int k = 0; k <= 50; ++k) {
      const double x = std::pow(10.0, lo + (hi - lo) * k / 50);
      curve.x.push_back(x), curve.y.push_back(fit.rsd_at(x));
    }
    plot.series.push_back(curve);
    sweep["fit"] = jf;
  } catch (const rsd::DataError& e) {
    sweep["fit"] = {{"note", std::string("no fit: ") + e.what()}};
  }
  plot.hlines.push_back({0.1, "RSD = 0.1 (Sec. 4.1)", ""});
  require_finite(sweep, "sweep.json");
  report::write_svg(o.out_dir + "/rsd_vs_froude.svg", plot);
  write_file_atomically(o.out_dir + "/sweep.json", sweep.dump(2) + "\n");
  std::printf("%s\n", sweep["fit"].dump(2).c_str());
}

void run_size(const SweepOptions& o) {
  DemSettings dem;
  const DrumSetting lab = read_lab(o, dem);
  if (o.diameter_ratios.empty()) throw InputError("--diameter-ratios: give D/d values");
  std::vector<Point> points;
  for (double ratio : o.diameter_ratios)
    for (double n : o.scales) {
      Fidelity f = fidelity_of(o);
      f.diameter_ratio = ratio;
      PlantRequest request;
      request.scale = n;
      const DrumSetting s = n == 1.0 ? lab : design_plant(lab, request).plant;
      points.push_back({json{{"diameter_ratio", ratio}, {"scale", n}},
                        build_scene(s, f, dem, o.seed)});
    }
  make_directory(o.out_dir);
  const std::vector<RunResult> results = run_points(points, o, "size");
  report::Plot plot;
  plot.title = "RSD against revolutions by D/d and drum size (Sec. 5.2, Fig. 15)";
  plot.x_label = "Drum revolutions (-)";
  plot.y_label = "RSD of liquid content (-)";
  plot.hlines.push_back({0.1, "RSD = 0.1 (Sec. 4.1)", ""});
  json rows = json::array();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const rsd::Curve& c = results[i].liquid.all;
    const json& sm = results[i].summary;
    char label[96];
    std::snprintf(label, sizeof label, "D/d = %g, D = %.3g m",
                  points[i].label["diameter_ratio"].get<double>(),
                  points[i].built.scene.drum_diameter_m);
    plot.series.push_back({label, c.revolutions, c.rsd, std::nullopt, std::nullopt, "",
                           points[i].label["scale"].get<double>() != 1.0, false, true, {}});
    rows.push_back({{"point", points[i].label}, {"scene", points[i].built.description},
                    {"rsd_at_end_of_spray", sm.value("rsd_at_end_of_spray", json())},
                    {"revolutions_to_rsd_0.1", sm.value("revolutions_to_rsd_0.1", json())},
                    {"curve", curve_json(c)}});
  }
  json sweep = {{"lab_file", o.lab_file}, {"points", rows},
                {"finding", "Sec. 5.2: particle size stops mattering above D/d of about 10"}};
  require_finite(sweep, "sweep.json");
  report::write_svg(o.out_dir + "/rsd_vs_size.svg", plot);
  write_file_atomically(o.out_dir + "/sweep.json", sweep.dump(2) + "\n");
  std::printf("wrote %s/sweep.json and rsd_vs_size.svg (%zu runs)\n", o.out_dir.c_str(),
              points.size());
}

void common(CLI::App* cmd, SweepOptions& o) {
  cmd->add_option("LAB.json", o.lab_file, "lab case")->required();
  cmd->add_option("--out", o.out_dir, "output directory")->required();
  quantity_in(cmd->add_option("--settle", o.settle, "longest settling (default 1 s)"),
              Dimension::time, settle_limits);
  number_in(cmd->add_option("--extra-revolutions", o.extra_revolutions, "after the end of spray"),
            extra_revolutions_limits);
  whole_in(cmd->add_option("--seed", o.seed, "seed of every run (default 1)"), 0, max_seed);
}

}  // namespace

void add_sweep_command(CLI::App& app) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* sweep = app.add_subcommand("sweep", "Parameter studies of Sec. 5.2 on slices");
  sweep->require_subcommand(1);
  CLI::App* froude = sweep->add_subcommand(
      "froude", "RSD at end of spray against log10(Fr), its 2nd-order fit and the optimal Fr");
  common(froude, *o);
  number_in(froude->add_option("--rpm", o->rpm, "speeds in rpm")->delimiter(','), rpm_limits);
  quantity_in(froude->add_option("--particle-diameter", o->particle_diameter, "coarse-grained d"),
              Dimension::length, particle_diameter_limits);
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
