// The liquid side of a run (issue #4, Sampling and Output): water contents sampled into RSD
// curves by lib/rsd, and the figures a summary reports about the spray.
#pragma once

#include "scaleup/dem.hpp"
#include "scaleup/rsd.hpp"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace scaleup::cli {

struct LiquidRow {
  double time_s, revolutions;
  std::optional<double> rsd_all, rsd_experiment, rsd_axial_bins;
  double mean_content;         // liquid / dry mass over the whole load
  double mean_pore_filling;    // liquid / pore capacity over the whole load (0..1+)
};

struct LiquidSeries {
  std::vector<LiquidRow> rows;
  rsd::Curve all, experiment, axial_bins;  // against revolutions (time kept alongside)
  double experiment_every_s = 300.0;       // Sec. 4.1: every 5 minutes unless the scene says
  double next_experiment_s = 0.0;          // rotation time of the next experiment sample
};

// The RSD of one sampling's contents (Eq. 11); nullopt with fewer than 2 values or before any
// liquid has landed on them (an RSD needs a positive mean).
std::optional<double> sampled_rsd(const std::vector<double>& contents);

// Sets the experiment sampling interval from the scene (sampling.every, default 5 min).
LiquidSeries start_liquid_series(const dem::Scene& scene);

// Samples the contents now (no-op before any liquid has landed: an RSD needs a positive mean).
// The experiment sampler runs when its interval is due, or when `force_experiment`.
void sample_liquid(LiquidSeries& series, const dem::Simulation& sim, bool force_experiment);

// spray_end_s, spray_end_revolutions, liquid_sprayed_kg, liquid_held_kg, liquid_balance_error,
// rsd_at_end_of_spray, revolutions_to_rsd_0.1 (and its time), final_rsd, droplets.
void summarize_liquid(nlohmann::json& summary, const LiquidSeries& series,
                      const dem::Simulation& sim);

// rsd.csv: time_s, revolutions, rsd_all, rsd_experiment, rsd_axial_bins, mean_content,
// mean_pore_filling_pct (empty where a sampler did not run).
std::string liquid_csv(const LiquidSeries& series);

}  // namespace scaleup::cli
