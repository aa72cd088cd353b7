// What `scaleup calibrate` writes: calibration.json (the fit, for people and for `verify
// --calibration`), calibration.txt (printed too), calibration.svg (measured points with their
// error bars, the fitted curve and the band between the interval's ends) and calibration.csv.
#pragma once

#include "calibrate_fit.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace scaleup::cli {

struct CalibrationResult {
  std::vector<Candidate> candidates;  // the grid, ascending in kappa
  rsd::ProfileFit profile;
  std::vector<CurveAt> curves;        // at the best kappa and the interval's two ends
  double fit_wall_s = 0, wall_s = 0;  // the fit after the recording; the whole command
  int evaluations = 0;                // replays of the liquid
};

// `context`: lab_case_file, lab_case, measured_file, transfer, fidelity, scene, seed, version.
nlohmann::json calibration_json(const CalibrationResult& result, const Measurements& measured,
                                const FitSettings& fit, const std::vector<Recording>& recordings,
                                const nlohmann::json& context);

std::string calibration_text(const nlohmann::json& calibration);

// All four files, each written atomically; calibration.json last, so that its presence means the
// others are complete.
void write_calibration_outputs(const std::string& dir, const nlohmann::json& calibration,
                               const CalibrationResult& result, const Measurements& measured);

}  // namespace scaleup::cli
