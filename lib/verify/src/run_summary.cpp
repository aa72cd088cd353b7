// The end of a run: averages over the last revolution, the warnings and the summary.
#include "liquid_sampling.hpp"
#include "run_state.hpp"

#include "scaleup/scaling.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace scaleup::verify {

namespace {

std::string num(double x) { return short_number(x); }

// What the steady-flow test compared, revolution by revolution, so that a report shows why the
// recording began where it did.
nlohmann::json steady_flow_log_json(const dem::Simulation& sim) {
  nlohmann::json rows = nlohmann::json::array();
  int revolution = 0;
  for (const dem::Simulation::RevolutionMeans& m : sim.steady_flow_log())
    rows.push_back({{"revolution", revolution++},
                    {"kinetic_energy_J", m.kinetic_energy_j},
                    {"kinetic_energy_error_J", m.kinetic_energy_error_j},
                    {"angle_deg", m.angle_valid ? nlohmann::json(m.angle_deg) : nlohmann::json()},
                    {"angle_error_deg",
                     m.angle_valid ? nlohmann::json(m.angle_error_deg) : nlohmann::json()}});
  return rows;
}

struct Averages {
  double angle_deg = 0, angle_std_deg = 0, bend_deg = 0, speed = 0, coordination = 0, slip = 0,
         airborne = 0, upper_half = 0;
  double angle_error_deg = 0, bend_error_deg = 0;  // RMS of the fits' standard errors
  int samples = 0, fitted = 0;
};

Averages average(const std::vector<dem::Observables>& window) {
  Averages a;
  a.samples = static_cast<int>(window.size());
  std::vector<double> angles;
  for (const dem::Observables& o : window) {
    a.speed += o.mean_speed_m_per_s;
    a.coordination += o.coordination_number;
    a.slip += o.wall_slip_ratio;
    a.airborne += o.airborne_fraction;
    a.upper_half += o.upper_half_fraction;
    if (!surface_found(o)) continue;
    angles.push_back(o.angle_of_repose_deg);
    a.bend_deg += o.surface_bend_deg;
    a.angle_error_deg += o.angle_error_deg * o.angle_error_deg;
    a.bend_error_deg += o.bend_error_deg * o.bend_error_deg;
  }
  const double n = std::max(1, a.samples);
  a.speed /= n;
  a.coordination /= n;
  a.slip /= n;
  a.airborne /= n;
  a.upper_half /= n;
  a.fitted = static_cast<int>(angles.size());
  if (a.fitted == 0) return a;
  for (double x : angles) a.angle_deg += x;
  a.angle_deg /= a.fitted;
  a.bend_deg /= a.fitted;
  a.angle_error_deg = std::sqrt(a.angle_error_deg / a.fitted);
  a.bend_error_deg = std::sqrt(a.bend_error_deg / a.fitted);
  double var = 0;
  for (double x : angles) var += (x - a.angle_deg) * (x - a.angle_deg);
  a.angle_std_deg = a.fitted > 1 ? std::sqrt(var / (a.fitted - 1)) : 0.0;
  return a;
}

}  // namespace

RunResult finish_run(const dem::Scene& scene, const RunOptions& options, dem::Simulation& sim,
                     LoopState& state, double sample_s, double session_wall_s) {
  const double dt = sim.time_step().time_step_s;
  const double n = static_cast<double>(sim.size());
  const bool settled = state.settled;
  const long settle_steps = state.settle_steps;
  const double settle_time_s = state.settle_time_s;
  const double step_wall_s = state.step_wall_s;
  const dem::Observables settled_bed = state.settled_bed;
  RunResult result = std::move(state.result);
  // The last revolution's samples, (R - 1, R]; with less than one revolution all rotation samples
  // after the start, and with none the settled bed alone. Sample steps are rounded to the time
  // step, so the one at R - 1 may lie a step either side of it: 1.5 steps keep it out.
  const double end_rev = sim.revolutions();
  const double from_rev = std::max(0.0, end_rev - 1.0);
  const double step_rev = scene.speed_rad_per_s * dt / (2.0 * std::numbers::pi);
  std::vector<dem::Observables> window;
  for (const TimeseriesRow& row : result.rows)
    if (row.revolutions > from_rev + 1.5 * step_rev) window.push_back(row.observed);
  if (window.empty()) window.push_back(result.rows.back().observed);
  const Averages avg = average(window);
  const double froude = scene.speed_rad_per_s * scene.speed_rad_per_s * scene.drum_diameter_m /
                        (2.0 * scene.gravity_m_per_s2);

  std::vector<std::string>& warnings = result.warnings;
  warnings.insert(warnings.end(), scene.warnings.begin(), scene.warnings.end());
  if (!settled)
    warnings.push_back(
        "the bed did not settle within run.settle = " + num(scene.settle_max_s) +
        " s (kinetic energy above the threshold): rotation started from a moving bed");
  if (!fill_found(settled_bed))
    warnings.push_back(
        "the settled bed's fill level could not be measured (no fitted surface, or "
        "a bed too shallow for its packing): fill_level is null");
  else if (scene.fill_level && std::abs(settled_bed.fill_level - *scene.fill_level) > 0.05)
    warnings.push_back("the settled fill level " + num(settled_bed.fill_level) +
                       " differs from the requested " + num(*scene.fill_level) +
                       " by more than 0.05: particles.packing_fraction (" +
                       num(scene.packing_fraction) + ") may not suit this material");
  if (avg.fitted == 0)
    warnings.push_back(
        "no free surface could be fitted in the last revolution's samples: "
        "angle_of_repose_deg is null");
  else if (avg.fitted < avg.samples)
    warnings.push_back(std::to_string(avg.samples - avg.fitted) + " of " +
                       std::to_string(avg.samples) + " averaged samples had no fitted surface " +
                       "and were left out of the angle of repose");

  const dem::TimeStepPlan& plan = sim.time_step();
  const auto or_null = [](bool known, double x) {
    return known ? nlohmann::json(x) : nlohmann::json();
  };
  nlohmann::json& s = result.summary;
  s["version"] = SCALEUP_VERSION;
  s["particles"] = sim.size();
  s["steps"] = sim.steps();
  s["settle_steps"] = settle_steps;
  s["rotation_steps"] = sim.steps() - settle_steps;
  s.update(dem::to_json(plan));
  s["speed_rpm"] = scene.speed_rad_per_s * 60.0 / (2.0 * std::numbers::pi);
  s["simulated_time_s"] = sim.time_s();
  s["settle_time_s"] = settle_time_s;
  s["settled"] = settled;
  s["revolutions"] = end_rev;
  s["requested_revolutions"] = scene.revolutions;
  s["wall_time_s"] = (state.earlier_wall_s + session_wall_s);
  s["step_wall_time_s"] = step_wall_s;
  s["threads"] = sim.threads();
  s["particle_steps_per_second"] = step_wall_s > 0 ? n * sim.steps() / step_wall_s : 0.0;
  s["angle_of_repose_deg"] = or_null(avg.fitted > 0, avg.angle_deg);
  s["angle_of_repose_std_deg"] = or_null(avg.fitted > 0, avg.angle_std_deg);
  s["surface_bend_deg"] = or_null(avg.fitted > 0, avg.bend_deg);
  // What the fits scatter by themselves, which the regime's swing and bend are held to.
  s["angle_fit_error_deg"] = or_null(avg.fitted > 0, avg.angle_error_deg);
  s["bend_fit_error_deg"] = or_null(avg.fitted > 0, avg.bend_error_deg);
  s["mean_speed_m_per_s"] = avg.speed;
  s["coordination_number"] = avg.coordination;
  s["wall_slip_ratio"] = avg.slip;
  s["airborne_fraction"] = avg.airborne;
  s["upper_half_fraction"] = avg.upper_half;
  s["fill_level"] = or_null(fill_found(settled_bed), settled_bed.fill_level);
  s["settled_angle_of_repose_deg"] =
      or_null(surface_found(settled_bed), settled_bed.angle_of_repose_deg);
  if (scene.fill_level) s["requested_fill_level"] = *scene.fill_level;
  s["regime"] = dem::judge_regime(window, froude);
  s["froude"] = froude;
  s["max_overlap_fraction"] = sim.max_overlap_fraction_seen();
  s["overlap_guard_fraction"] = dem::max_overlap_fraction;
  s["neighbour_rebuilds"] = sim.neighbour_rebuilds();
  s["sample_interval_s"] = sample_s;
  s["samples"] = result.rows.size();
  s["averaged_samples"] = avg.samples;
  s["averaged_from_revolution"] = from_rev;
  s["snapshots"] = result.snapshots.size();
  s["warnings"] = warnings;
  if (!options.scene_json.is_null()) s["scene"] = options.scene_json;
  if (scene.spray) {
    sample_liquid(result.liquid, sim, true);
    summarize_liquid(s, result.liquid, sim);
    if (!sim.spray_finished())
      warnings.push_back("the spray had not delivered its volume when the run ended: "
                         "give more run.revolutions");
    s["warnings"] = warnings;
  }
  if (scene.replay) {
    using Phase = dem::Simulation::ReplayStatus::Phase;
    const dem::Simulation::ReplayStatus r = sim.replay_status();
    const char* phase = r.phase == Phase::replaying   ? "replaying"
                        : r.phase == Phase::recording ? "recording"
                                                      : "waiting_for_steady_flow";
    s["replay"] = {{"phase", phase},
                   {"record_revolutions", scene.replay->record_revolutions},
                   {"steady_detected", r.steady_detected},
                   {"recording_start_revolutions", r.recording_start_revolutions},
                   {"replay_start_revolutions", r.replay_start_revolutions},
                   {"recorded_steps", r.recorded_steps},
                   {"contact_events", r.contact_events},
                   {"droplet_hits", r.droplet_hits},
                   {"recording_mib", r.recording_mib},
                   {"boundaries", r.boundaries},
                   {"mean_match_distance_m", r.mean_match_distance_m},
                   {"mass_follows_liquid", false},
                   {"steady_flow_log", steady_flow_log_json(sim)},
                   {"note", "after replay_start_revolutions the liquid moved over the recorded "
                            "flow; observables of those revolutions are the recording's"}};
    if (r.phase != Phase::replaying)
      warnings.push_back(std::string("replay: the run ended while ") + phase +
                         " (it was shorter than the wait for steady flow and the recording), so "
                         "every step was simulated directly");
    else if (!r.steady_detected)
      warnings.push_back("replay: the flow was not steady by max_wait_revolutions (" +
                         num(scene.replay->max_wait_revolutions) + "); recorded from there");
    s["warnings"] = warnings;
  }
  require_finite(s, "summary.json");
  for (const TimeseriesRow& row : result.rows) {
    const dem::Observables& o = row.observed;
    for (double x : {row.time_s, row.revolutions, o.kinetic_energy_j, o.angle_of_repose_deg,
                     o.mean_speed_m_per_s, o.coordination_number, o.wall_slip_ratio,
                     o.airborne_fraction, o.surface_bend_deg, o.fill_level, o.upper_half_fraction})
      if (!std::isfinite(x))
        throw std::runtime_error("timeseries.csv: a non-finite observable at t = " +
                                 num(row.time_s) + " s; nothing was written");
  }
  return result;
}


}  // namespace scaleup::verify
