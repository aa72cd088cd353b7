// What run_scene carries between its loop and its summary, and across a checkpoint: everything
// beside the Simulation itself that the rest of the run depends on.
#pragma once

#include "scaleup/verify.hpp"

#include <climits>
#include <cstdio>
#include <string>

namespace scaleup::verify {

struct LoopState {
  bool settled = false;
  long settle_steps = 0;
  double settle_time_s = 0;
  long done = 0, sample_k = 0, next_sample = 0, dump_k = 0, next_dump = LONG_MAX, chunk = 20;
  bool spray_was_finished = false;
  double step_wall_s = 0;     // over all sessions of the run (a resumed one included)
  double earlier_wall_s = 0;  // wall time of the sessions before this one
  dem::Observables settled_bed{};
  RunResult result;  // rows, liquid series and snapshots so far; summary empty until the end
};

// Whether observe() fitted a free surface (angle and bend meaningful) and measured the fill
// level: its own flags, which a checkpoint carries, never a guess from zeros (a restored sample
// once lost them and a resumed run judged another regime). A NaN in a fitted angle counts as
// found, and finish_run checks every sample's values, so that no NaN is ever written.
inline bool surface_found(const dem::Observables& o) { return o.surface_fitted; }
inline bool fill_found(const dem::Observables& o) { return o.fill_measured; }

inline std::string short_number(double x) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.4g", x);
  return buffer;
}

// The summary, warnings and final checks of a run whose loop has ended (run_summary.cpp).
RunResult finish_run(const dem::Scene& scene, const RunOptions& options, dem::Simulation& sim,
                     LoopState& state, double sample_s, double session_wall_s);

// <prefix>.state.json names the <prefix>.<steps>.sim it belongs to, and is written after it, so a
// stop between the two leaves the previous pair intact (run_checkpoint.cpp).
void save_run_state(const std::string& prefix, const dem::Simulation& sim, const LoopState& state);
bool run_state_exists(const std::string& prefix);
dem::Simulation load_run_state(const std::string& prefix, const dem::Scene& scene,
                               LoopState& state);

}  // namespace scaleup::verify
