// A calibration.json (written by `scaleup calibrate`) applied to the runs of `verify` and recorded
// in the reports of `verify` and `design --json`.
#pragma once

#include "scaleup/dem.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace scaleup::cli {

struct AppliedCalibration {
  std::string file;
  dem::LiquidModel law;   // kappa and transfer mode from the file's "applies"
  nlohmann::json record;  // what a report shows: the file, kappa, interval, finding, lab case
};

// Reads FILE's "applies": {"transfer_coefficient", "transfer"} by the transfer law's own bounds
// (dem::read_transfer_law). A calibration that could not tell kappa has "applies": null and is
// refused. InputError names the file and the key.
AppliedCalibration read_calibration(const std::string& path);

// The model settings with the calibrated law in place of the lab case's.
void apply_calibration(const AppliedCalibration& calibration, dem::ModelSettings& settings);

}  // namespace scaleup::cli
