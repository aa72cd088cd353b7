#include "verify_report.hpp"

#include "output_files.hpp"
#include "svg_plot.hpp"

#include "scaleup/rsd.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace scaleup::cli {

namespace {

using nlohmann::json;

std::string fmt(const char* f, double x) {
  char b[64];
  std::snprintf(b, sizeof b, f, x);
  return b;
}
std::string shown(const json& x, const char* f = "%.3g") {
  return x.is_number() ? fmt(f, x.get<double>()) : std::string("-");
}

std::string fmt_row(const std::string& name, const std::string& lab, const std::string& plant,
                    const std::string& difference, const std::string& tolerance,
                    const std::string& outcome) {
  char b[256];
  std::snprintf(b, sizeof b, "  %-26s %10s %10s %11s %10s  %s\n", name.c_str(), lab.c_str(),
                plant.c_str(), difference.c_str(), tolerance.c_str(), outcome.c_str());
  return b;
}

json mean_of(const std::vector<json>& values) { return mean_and_spread(values)["mean"]; }

// Which filling (mechanics run) each run of one scale belongs to: the index of its filling seed
// among the scale's distinct ones, in order of appearance.
std::vector<std::size_t> fillings_of(const ScaleRuns& s) {
  std::vector<std::uint64_t> seen;
  std::vector<std::size_t> filling;
  for (const std::uint64_t seed : s.seeds) {
    const auto at = std::find(seen.begin(), seen.end(), seed);
    filling.push_back(static_cast<std::size_t>(at - seen.begin()));
    if (at == seen.end()) seen.push_back(seed);
  }
  return filling;
}

rsd::ScaleReplicates replicates_of(const ScaleRuns& s) {
  rsd::ScaleReplicates r;
  for (const RunResult& run : s.runs) {
    r.runs.push_back(run.liquid.all);
    const json end = run.summary.value("spray_end_revolutions", json());
    r.spray_end_revolutions.push_back(end.is_number() ? std::optional(end.get<double>())
                                                      : std::nullopt);
  }
  r.filling = fillings_of(s);
  return r;
}

json optional_number(const std::optional<double>& x) { return x ? json(*x) : json(); }

// The RSD the paper's sampler (five axial positions at the free surface, Sec. 4.1) reads at the
// end of spray, where the run takes one sample on purpose; null without a spray end or samples.
json experiment_rsd_at(const LiquidSeries& liquid, const json& spray_end_revolutions) {
  const rsd::Curve& c = liquid.experiment;
  if (!spray_end_revolutions.is_number() || c.size() == 0) return json();
  const double at = spray_end_revolutions.get<double>();
  if (at < c.revolutions.front() || at > c.revolutions.back()) return json();
  return c.size() == 1 ? json(c.rsd.front()) : json(rsd::rsd_at_revolution(c, at));
}

// Runs of one scale grouped by their filling (a mechanics run and its droplet replicates).
std::vector<std::vector<rsd::Curve>> groups_of(const ScaleRuns& s) {
  const std::vector<std::size_t> filling = fillings_of(s);
  std::vector<std::vector<rsd::Curve>> groups;
  for (std::size_t k = 0; k < s.runs.size(); ++k) {
    if (filling[k] == groups.size()) groups.emplace_back();
    groups[filling[k]].push_back(s.runs[k].liquid.all);
  }
  return groups;
}

// The split of the spread into its sources, when there are at least two of each.
std::optional<json> sources_of(const ScaleRuns& s, double from_revolution) {
  const auto groups = groups_of(s);
  if (groups.size() < 2 || groups.front().size() < 2) return std::nullopt;
  const rsd::SpreadSources x = rsd::spread_sources(groups, from_revolution);
  return json{{"mechanics_runs", x.groups},
              {"droplet_replicates", x.runs_per_group},
              {"from_revolution", x.from_revolution},
              {"to_revolution", x.to_revolution},
              {"droplet_sd", x.droplet_sd},
              {"mechanics_sd", x.mechanics_sd},
              {"mechanics_share", x.mechanics_share}};
}

json verdict_json(const rsd::ScaleUpVerdict& sv, const rsd::VerdictOptions& o) {
  json criteria = json::array();
  for (const rsd::VerdictCriterion& c : sv.criteria)
    criteria.push_back(
        {{"name", c.name},
         {"question", c.question == rsd::Question::process_scales ? "process_scales"
                                                                  : "product_same"},
         {"unit", c.unit},
         {"lab", optional_number(c.lab)},
         {"plant", optional_number(c.plant)},
         {"lab_spread", optional_number(c.lab_spread)},
         {"plant_spread", optional_number(c.plant_spread)},
         {"difference", optional_number(c.difference)},
         {"stated_tolerance", c.stated_tolerance},
         {"band", c.band},
         {"tolerance", c.tolerance},
         {"passed", c.passed},
         {"at_revolution", optional_number(c.at_revolution)},
         {"note", c.note}});
  return {{"collapse", sv.collapse},
          {"words", sv.collapse ? "collapse" : "no collapse"},
          {"process_scales", sv.process_scales},
          {"product_same", sv.product_same},
          {"reason", sv.reason},
          {"criteria", criteria},
          {"band_source", sv.band_source},
          {"tolerance_from_replicates", sv.lab_runs + sv.plant_runs > 2},
          {"window", {{"from_revolution", sv.window_from_revolution},
                      {"to_revolution", sv.window_to_revolution},
                      {"rule", "opens at " + fmt("%g", o.window_start) +
                                   " of the lab's spray (the paper's first sample, 5 of 20 "
                                   "min, Sec. 4.1) and runs to the end of the runs"}}},
          {"options", {{"target_rsd", o.target_rsd},
                       {"rsd_tolerance", o.rsd_tolerance},
                       {"rms_tolerance", o.rms_tolerance},
                       {"revolutions_tolerance", o.revolutions_tolerance},
                       {"window_start", o.window_start},
                       {"confidence", o.confidence}}},
          {"grid", {{"revolutions", sv.curves.revolutions}, {"tolerance", sv.curves.tolerance}}},
          {"criterion", "lib/rsd scale_up_verdict: collapse when every criterion is within "
                        "max(its stated tolerance, its replicate band)"}};
}

}  // namespace

json mean_and_spread(const std::vector<json>& values) {
  std::vector<double> x;
  for (const json& v : values)
    if (v.is_number()) x.push_back(v.get<double>());
  if (x.empty()) return {{"mean", json()}, {"sd", json()}, {"runs", 0}};
  double sum = 0.0, squares = 0.0;
  for (double v : x) sum += v;
  const double mean = sum / static_cast<double>(x.size());
  for (double v : x) squares += (v - mean) * (v - mean);
  const json sd = x.size() > 1 ? json(std::sqrt(squares / static_cast<double>(x.size() - 1)))
                               : json();
  return {{"mean", mean}, {"sd", sd}, {"runs", x.size()}};
}

std::string against_paper_band(double rsd) {
  return rsd < paper_rsd_low ? "below" : rsd > paper_rsd_high ? "above" : "within";
}

json analyse_scales(const std::vector<ScaleRuns>& scales, const rsd::VerdictOptions& options) {
  json out;
  std::vector<std::vector<rsd::Curve>> curves;
  std::vector<rsd::Curve> every;
  for (const ScaleRuns& s : scales) {
    curves.emplace_back();
    for (const RunResult& r : s.runs) {
      curves.back().push_back(r.liquid.all);
      every.push_back(r.liquid.all);
    }
  }
  std::vector<double> grid;
  std::string grid_error;
  try {
    grid = rsd::common_revolution_grid(every);
  } catch (const rsd::DataError& e) {
    grid_error = e.what();
  }
  json js = json::array();
  for (std::size_t i = 0; i < scales.size(); ++i) {
    const ScaleRuns& s = scales[i];
    json j;
    j["name"] = s.name;
    j["scene"] = s.built.description;
    j["seeds"] = s.seeds;
    std::vector<json> at_end, to_threshold, spray_end;
    json runs = json::array();
    for (std::size_t k = 0; k < s.runs.size(); ++k) {
      const json& sm = s.runs[k].summary;
      const rsd::Curve& c = s.runs[k].liquid.all;
      at_end.push_back(sm.value("rsd_at_end_of_spray", json()));
      to_threshold.push_back(sm.value("revolutions_to_rsd_0.1", json()));
      spray_end.push_back(sm.value("spray_end_revolutions", json()));
      runs.push_back({{"seed", s.seeds[k]},
                      {"rsd_at_end_of_spray_experiment_sampler",
                       experiment_rsd_at(s.runs[k].liquid, spray_end.back())},
                      {"droplet_seed", s.droplet_seeds[k] ? json(*s.droplet_seeds[k]) : json()},
                      {"rsd_at_end_of_spray", at_end.back()},
                      {"revolutions_to_rsd_0.1", to_threshold.back()},
                      {"spray_end_revolutions", spray_end.back()},
                      {"final_rsd", sm.value("final_rsd", json())},
                      {"regime", sm.value("regime", json())},
                      {"particles", sm["particles"]},
                      {"steps", sm["steps"]},
                      {"wall_time_s", sm["wall_time_s"]},
                      {"warnings", sm["warnings"]},
                      {"replay", sm.value("replay", json())},
                      {"curve", {{"revolutions", c.revolutions}, {"rsd", c.rsd}}}});
    }
    j["runs"] = runs;
    json summary;
    summary["spray_end_revolutions"] = mean_of(spray_end);
    summary["rsd_at_end_of_spray"] = mean_of(at_end);
    summary["rsd_at_end_of_spray_against_paper"] =
        summary["rsd_at_end_of_spray"].is_number()
            ? json(against_paper_band(summary["rsd_at_end_of_spray"].get<double>()))
            : json("spray not finished");
    summary["revolutions_to_rsd_0.1"] = mean_of(to_threshold);
    std::vector<json> sampled;
    for (const json& run : runs) sampled.push_back(run["rsd_at_end_of_spray_experiment_sampler"]);
    summary["rsd_at_end_of_spray_experiment_sampler"] = mean_of(sampled);
    if (!grid.empty()) {
      // The mean curve on the common grid is what the verdict compares; the band of the plots
      // and CSVs covers the whole range this scale's own runs share.
      const rsd::ReplicateBand common = rsd::replicate_band(curves[i], grid);
      rsd::Curve mean_curve;
      mean_curve.revolutions = common.revolutions;
      mean_curve.rsd = common.mean;
      mean_curve.time_s = common.revolutions;  // not used: a crossing here is read in revolutions
      const auto c = rsd::threshold_crossing(mean_curve);
      summary["mean_curve_revolutions_to_rsd_0.1"] = c ? json(c->revolutions) : json();
      const std::vector<double> own = rsd::common_revolution_grid(curves[i]);
      const rsd::ReplicateBand band = rsd::replicate_band(curves[i], own);
      const double rev_per_s = s.built.scene.speed_rad_per_s / (2 * std::numbers::pi);
      std::vector<double> time(own.size());
      for (std::size_t g = 0; g < own.size(); ++g) time[g] = own[g] / rev_per_s;
      j["band"] = {{"revolutions", band.revolutions}, {"rotation_time_s", time},
                   {"mean", band.mean},               {"min", band.min},
                   {"max", band.max},                 {"replicates", band.replicates}};
    }
    j["summary"] = summary;
    js.push_back(j);
  }
  out["scales"] = js;
  json v;
  if (!grid_error.empty()) {
    v = {{"collapse", false}, {"words", "no collapse"},
         {"reason", "no collapse: the curves cannot be compared: " + grid_error}};
  } else {
    try {
      v = verdict_json(rsd::scale_up_verdict(replicates_of(scales[0]), replicates_of(scales[1]),
                                             options),
                       options);
      for (std::size_t i = 0; i < scales.size(); ++i)
        if (const auto split = sources_of(scales[i], v["window"]["from_revolution"].get<double>()))
          js[i]["spread_sources"] = *split;
      out["scales"] = js;
    } catch (const rsd::DataError& e) {
      v = {{"collapse", false}, {"words", "no collapse"},
           {"reason", std::string("no collapse: the curves cannot be compared: ") + e.what()}};
    }
  }
  out["verdict"] = v;
  return out;
}

namespace {

void plot_files(const std::string& dir, const json& report) {
  report::Plot rev, time;
  rev.title = "RSD of particle liquid content against drum revolutions";
  rev.x_label = "Drum revolutions (-)";
  rev.y_label = "RSD of liquid content (-)";
  time.title = "RSD of particle liquid content against rotation time";
  time.x_label = "Rotation time (s)";
  time.y_label = rev.y_label;
  rev.y_min = time.y_min = 0.0;
  for (report::Plot* p : {&rev, &time}) p->hlines.push_back({0.1, "RSD = 0.1 (Sec. 4.1)", ""});
  const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd"};
  int c = 0;
  for (const json& s : report["scales"]) {
    if (!s.contains("band")) continue;
    const json& b = s["band"];
    const std::string colour = colours[c++ % 4];
    const std::string label = s["name"].get<std::string>() + " (D = " +
                              fmt("%.3g", s["scene"]["drum_diameter_m"].get<double>()) + " m, " +
                              std::to_string(b["replicates"].get<int>()) + " run(s))";
    report::Series series;
    series.label = label;
    series.colour = colour;
    series.x = b["revolutions"].get<std::vector<double>>();
    series.y = b["mean"].get<std::vector<double>>();
    if (b["replicates"].get<int>() > 1) {
      series.y_low = b["min"].get<std::vector<double>>();
      series.y_high = b["max"].get<std::vector<double>>();
    }
    rev.series.push_back(series);
    series.x = b["rotation_time_s"].get<std::vector<double>>();
    time.series.push_back(series);
    if (s["summary"]["spray_end_revolutions"].is_number())
      rev.vlines.push_back({s["summary"]["spray_end_revolutions"].get<double>(),
                            "end of spray, " + s["name"].get<std::string>(), colour});
  }
  const json& v = report["verdict"];
  if (v.contains("window"))
    rev.vlines.push_back({v["window"]["from_revolution"].get<double>(),
                          "compared from here (verdict window)", "#7f7f7f"});
  report::write_svg(dir + "/rsd.svg", rev);
  report::write_svg(dir + "/rsd_vs_time.svg", time);
}

void csv_files(const std::string& dir, const json& report, const std::vector<ScaleRuns>& scales) {
  for (const json& s : report["scales"]) {
    if (!s.contains("band")) continue;
    const json& b = s["band"];
    std::string csv = "revolutions,rotation_time_s,rsd_mean,rsd_min,rsd_max\n";
    for (std::size_t g = 0; g < b["revolutions"].size(); ++g) {
      csv += fmt("%.9g", b["revolutions"][g].get<double>());
      for (const char* key : {"rotation_time_s", "mean", "min", "max"}) {
        csv += ',';
        csv += fmt("%.9g", b[key][g].get<double>());
      }
      csv += "\n";
    }
    write_file_atomically(dir + "/rsd_curves_" + s["name"].get<std::string>() + ".csv", csv);
  }
  for (const ScaleRuns& s : scales)
    for (std::size_t k = 0; k < s.runs.size(); ++k)
      write_file_atomically(dir + "/rsd_" + s.name + "_seed" + std::to_string(s.seeds[k]) +
                                (s.droplet_seeds[k] ? "_droplets" + std::to_string(*s.droplet_seeds[k])
                                                    : std::string()) +
                                ".csv",
                            liquid_csv(s.runs[k].liquid));
}

}  // namespace

std::string verify_text(const json& r) {
  std::string t = "scaleup verify: " + r["inputs"]["input_file"].get<std::string>() + " (" +
                  r["inputs"]["mode"].get<std::string>() + ")\n";
  const json& f = r["fidelity"];
  t += "fidelity: geometry " + f["geometry"].get<std::string>() + " (width " +
       shown(f["slice_width_factor"]) + " x spot), particle size " +
       r["particle_size"]["mode"].get<std::string>() + ", time step " +
       shown(f["rayleigh_fraction"]) + " x Rayleigh, shear modulus x " +
       shown(f["shear_modulus_scale"]) + ", replay " +
       (f["replay_revolutions"].is_number() ? shown(f["replay_revolutions"]) + " rev recorded"
                                            : std::string("off")) +
       "\n";
  if (!r["broken_groups"].empty()) t += "broken groups: " + r["broken_groups"].dump() + "\n";
  for (const json& s : r["scales"]) {
    const json& sc = s["scene"];
    const json& sm = s["summary"];
    t += "  " + s["name"].get<std::string>() + ": D = " + shown(sc["drum_diameter_m"]) + " m, " +
         shown(sc["speed_rpm"]) + " rpm, " + std::to_string(sc["particles"].get<long>()) +
         " particles of " + shown(sc["particle_diameter_m"]) + " m, " +
         std::to_string(s["runs"].size()) + " run(s)\n";
    t += "    end of spray at " + shown(sm["spray_end_revolutions"]) + " rev, RSD there " +
         shown(sm["rsd_at_end_of_spray"]) + " (" +
         sm["rsd_at_end_of_spray_against_paper"].get<std::string>() +
         " the paper's 0.09-0.109), RSD 0.1 reached at " + shown(sm["revolutions_to_rsd_0.1"]) +
         " rev\n";
    if (s.contains("spread_sources")) {
      const json& x = s["spread_sources"];
      t += "    run-to-run spread of the RSD from " + shown(x["from_revolution"]) +
           " rev: droplets " + shown(x["droplet_sd"]) + ", mechanics " +
           shown(x["mechanics_sd"]) + " (" + fmt("%.0f", 100 * x["mechanics_share"].get<double>()) +
           " % of the variance from the mechanics)\n";
    }
  }
  const json& v = r["verdict"];
  t += "verdict: " + v["reason"].get<std::string>() + "\n";
  if (v.contains("criteria")) {
    t += "  band: " + v["band_source"].get<std::string>() + "; window " +
         shown(v["window"]["from_revolution"]) + " to " + shown(v["window"]["to_revolution"]) +
         " rev\n";
    t += fmt_row("criterion", "lab", "plant", "difference", "tolerance", "");
    for (const json& c : v["criteria"])
      t += fmt_row(c["name"].get<std::string>(), shown(c["lab"]), shown(c["plant"]),
                   shown(c["difference"]),
                   c["difference"].is_number() ? shown(c["tolerance"]) : std::string("-"),
                   std::string(c["passed"].get<bool>() ? "passed" : "FAILED") + " (" +
                       (c["question"] == "process_scales" ? "does the process scale"
                                                          : "is the product the same") +
                       ")");
  }
  t += "wall time " + shown(r["timings"]["wall_time_s"], "%.1f") + " s (" +
       std::to_string(r["timings"]["workers"].get<int>()) + " run(s) at a time)\n";
  return t;
}

void write_verify_outputs(const std::string& dir, const json& report,
                          const std::vector<ScaleRuns>& scales) {
  require_finite(report, "report.json");
  plot_files(dir, report);
  csv_files(dir, report, scales);
  write_file_atomically(dir + "/report.txt", verify_text(report));
  write_file_atomically(dir + "/report.json", report.dump(2) + "\n");
}

}  // namespace scaleup::cli
