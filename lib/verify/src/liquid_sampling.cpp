#include "liquid_sampling.hpp"

#include <cmath>
#include <cstdio>
#include <numeric>

namespace scaleup::verify {

std::optional<double> sampled_rsd(const std::vector<double>& contents) {
  if (contents.size() < 2) return std::nullopt;
  const double sum = std::accumulate(contents.begin(), contents.end(), 0.0);
  if (!(sum > 0.0)) return std::nullopt;  // nothing has landed here yet
  return rsd::relative_standard_deviation(contents);
}

LiquidSeries start_liquid_series(const dem::Scene& scene) {
  LiquidSeries series;
  const dem::Sampling& sm = scene.sampling;
  if (sm.every_s) series.experiment_every_s = *sm.every_s;
  else if (sm.every_revolutions && scene.speed_rad_per_s > 0.0)
    series.experiment_every_s = *sm.every_revolutions * 2.0 * M_PI / scene.speed_rad_per_s;
  return series;
}

namespace {

void append(rsd::Curve& curve, const LiquidRow& row, const std::optional<double>& value) {
  // Curves need strictly increasing abscissae; a second sample at the same instant is dropped.
  if (!value || (!curve.revolutions.empty() && row.revolutions <= curve.revolutions.back())) return;
  curve.revolutions.push_back(row.revolutions);
  curve.time_s.push_back(row.time_s);
  curve.rsd.push_back(*value);
}
}  // namespace

void sample_liquid(LiquidSeries& series, const dem::Simulation& sim, bool force_experiment) {
  if (!sim.spray_started() || sim.liquid_held_kg() <= 0.0) return;
  LiquidRow row{};
  row.time_s = sim.time_s();
  row.revolutions = sim.revolutions();
  row.rsd_all = sampled_rsd(dem::water_contents(sim, dem::SamplingMode::all));
  row.rsd_axial_bins = sampled_rsd(dem::water_contents(sim, dem::SamplingMode::axial_bins));
  if (force_experiment || sim.rotation_time_s() >= series.next_experiment_s) {
    row.rsd_experiment = sampled_rsd(dem::water_contents(sim, dem::SamplingMode::experiment));
    while (series.next_experiment_s <= sim.rotation_time_s())
      series.next_experiment_s += series.experiment_every_s;
  }
  double dry = 0.0, capacity = 0.0;
  for (std::size_t i = 0; i < sim.size(); ++i) {
    dry += sim.dry_masses()[i];
    capacity += sim.liquid_capacity_kg(i);
  }
  row.mean_content = sim.liquid_held_kg() / dry;
  row.mean_pore_filling = sim.liquid_held_kg() / capacity;
  if (!series.rows.empty() && series.rows.back().time_s == row.time_s) {
    // A second sample of the same instant (end of run after a regular sample) adds only what
    // the first lacked.
    if (!series.rows.back().rsd_experiment) series.rows.back().rsd_experiment = row.rsd_experiment;
    append(series.experiment, series.rows.back(), row.rsd_experiment);
    return;
  }
  series.rows.push_back(row);
  append(series.all, row, row.rsd_all);
  append(series.experiment, row, row.rsd_experiment);
  append(series.axial_bins, row, row.rsd_axial_bins);
}

void summarize_liquid(nlohmann::json& s, const LiquidSeries& series, const dem::Simulation& sim) {
  const double sprayed = sim.liquid_sprayed_kg(), held = sim.liquid_held_kg();
  s["liquid_sprayed_kg"] = sprayed;
  s["liquid_held_kg"] = held;
  s["liquid_target_kg"] = sim.spray_target_kg();
  s["liquid_balance_error"] = sprayed > 0.0 ? (held - sprayed) / sprayed : 0.0;
  s["droplets"] = sim.droplets_cast();
  const double rev_per_s = sim.scene().speed_rad_per_s / (2.0 * M_PI);
  if (auto end = sim.spray_end_s()) {
    const double end_rev = rev_per_s * (*end - (sim.time_s() - sim.rotation_time_s()));
    s["spray_end_s"] = *end;
    s["spray_end_revolutions"] = end_rev;
    if (series.all.size() >= 2 && end_rev >= series.all.revolutions.front() &&
        end_rev <= series.all.revolutions.back())
      s["rsd_at_end_of_spray"] = rsd::rsd_at_revolution(series.all, end_rev);
  } else {
    s["spray_end_s"] = nullptr;
    s["spray_end_revolutions"] = nullptr;
  }
  if (series.all.size() > 0) {
    s["final_rsd"] = series.all.rsd.back();
    if (auto c = rsd::threshold_crossing(series.all)) {
      s["revolutions_to_rsd_0.1"] = c->revolutions;
      s["time_to_rsd_0.1_s"] = c->time_s;
    } else {
      s["revolutions_to_rsd_0.1"] = nullptr;
    }
  }
  if (series.experiment.size() > 0) s["final_rsd_experiment"] = series.experiment.rsd.back();
}

std::string liquid_csv(const LiquidSeries& series) {
  std::string out =
      "time_s,revolutions,rsd_all,rsd_experiment,rsd_axial_bins,mean_content,mean_pore_filling_pct\n";
  char buf[64];
  auto cell = [&](const std::optional<double>& v) {
    if (!v) return std::string();
    std::snprintf(buf, sizeof buf, "%.9g", *v);
    return std::string(buf);
  };
  for (const LiquidRow& r : series.rows)
    out += cell(r.time_s) + "," + cell(r.revolutions) + "," + cell(r.rsd_all) + "," +
           cell(r.rsd_experiment) + "," + cell(r.rsd_axial_bins) + "," + cell(r.mean_content) +
           "," + cell(100.0 * r.mean_pore_filling) + "\n";
  return out;
}

}  // namespace scaleup::verify
