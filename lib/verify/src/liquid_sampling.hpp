// How a run samples its liquid (Sec. 4.1, Sampling and Output): water contents into the RSD
// curves of LiquidSeries, and the figures a summary reports about the spray.
#pragma once

#include "scaleup/verify.hpp"

namespace scaleup::verify {

// Sets the experiment sampling interval from the scene (sampling.every, default 5 min).
LiquidSeries start_liquid_series(const dem::Scene& scene);

// Samples the contents now (no-op before any liquid has landed: an RSD needs a positive mean).
// The experiment sampler runs when its interval is due, or when `force_experiment`.
void sample_liquid(LiquidSeries& series, const dem::Simulation& sim, bool force_experiment);

// spray_end_s, spray_end_revolutions, liquid_sprayed_kg, liquid_held_kg, liquid_balance_error,
// rsd_at_end_of_spray, revolutions_to_rsd_0.1 (and its time), final_rsd, droplets.
void summarize_liquid(nlohmann::json& summary, const LiquidSeries& series,
                      const dem::Simulation& sim);

}  // namespace scaleup::verify
