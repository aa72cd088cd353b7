// What verify concludes from the runs of both scales: per-scale curves, summaries and band, and
// the collapse verdict of lib/rsd, as the report's "scales" and "verdict".
#include "scaleup/verify.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace scaleup::verify {

namespace {

using nlohmann::json;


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
                      {"rule", "opens at " + json(o.window_start).dump() +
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

std::string particle_size_finding(double lab_diameter_to_particle, double plant_diameter_to_particle) {
  if (auto note = diameter_to_particle_note(lab_diameter_to_particle, plant_diameter_to_particle))
    return *note;
  char b[96];
  std::snprintf(b, sizeof b, "both scales at D/d %.3g: the verdict judges the five groups alone",
                lab_diameter_to_particle);
  return b;
}

Analysis analyse_scales(const std::vector<ScaleRuns>& scales,
                        const rsd::VerdictOptions& options) {
  Analysis result;
  json& out = result.report;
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
      result.verdict =
          rsd::scale_up_verdict(replicates_of(scales[0]), replicates_of(scales[1]), options);
      v = verdict_json(*result.verdict, options);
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
  return result;
}

std::optional<json> compare_runs(const ScaleRuns& first, const ScaleRuns& second,
                                 const rsd::VerdictOptions& options, std::string& why) {
  try {
    return verdict_json(
        rsd::scale_up_verdict(replicates_of(first), replicates_of(second), options), options);
  } catch (const rsd::DataError& e) {
    why = e.what();
    return std::nullopt;
  }
}

}  // namespace scaleup::verify
