// The lab measurements `scaleup calibrate` fits: a CSV of sampled water contents (the paper's
// Sec. 4.1 procedure) or of RSD against time, read into RSD points with their uncertainties.
#pragma once

#include "scaleup/rsd.hpp"

#include <string>
#include <vector>

namespace scaleup::cli {

// Two layouts, told apart by their header (columns in any order, names exact, lower case):
// - samples: a time column, "position" (LL, L, C, R, RR or an axial fraction 0..1), a water
//   content as "water_content_dry_basis" (g liquid per g dry support) or "water_content_wet_basis"
//   (per g of wet sample, the paper's normalisation: turned into dry basis as w / (1 - w)), and
//   optionally "experiment" (a replicate's name). The RSD at a time is that of one experiment's
//   samples (Eq. 11); with several experiments, their mean, with the standard deviation between
//   them over sqrt(count) as its uncertainty (Fig. 8's error bars); with one, McKay's standard
//   error (rsd::rsd_standard_error).
// - rsd: a time column, "rsd", "rsd_std" (one standard deviation of the rsd as given) and
//   optionally "experiments" (how many the rsd is the mean of: its uncertainty is then rsd_std
//   over the square root of that).
// The time column is "time_s", "time_min" or "time_h", measured from the start of spraying.
// Blank lines and lines starting with # are skipped.
struct Measurements {
  enum class Layout { samples, rsd } layout = Layout::samples;
  std::vector<rsd::RsdPoint> points;  // ascending in time, one per distinct time
  std::vector<int> samples;           // per point: samples (samples layout) or experiments
  std::vector<int> experiments;       // per point
  long rows = 0;
  std::string time_column, content_column;  // content_column empty for the rsd layout
};

// Throws InputError "FILE: line N, column C: why" (or "FILE: why") for anything it cannot use:
// unknown, missing or duplicated columns, a row with too few or too many fields, a value that is
// not a finite number, a negative content or time, a time with fewer than 2 samples in an
// experiment or a zero mean, fewer than 2 distinct times, more than max_rows rows.
Measurements read_measurements(const std::string& path);
Measurements parse_measurements(const std::string& text, const std::string& file);

inline constexpr long max_measurement_rows = 100'000;

}  // namespace scaleup::cli
