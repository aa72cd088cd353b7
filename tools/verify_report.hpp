// What `verify` concludes from its runs, and the files it writes: report.json, report.txt,
// rsd.svg, rsd_vs_time.svg and the curve CSVs.
#pragma once

#include "scaleup/dem.hpp"
#include "simulate_run.hpp"

#include "scaleup/rsd.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace scaleup::cli {

// Sec. 4.1: the 95 % band of RSD at 100 % pore filling.
inline constexpr double paper_rsd_low = 0.09, paper_rsd_high = 0.109;

struct ScaleRuns {
  std::string name;  // "lab", "plant"
  dem::DrumScene built;
  std::vector<std::uint64_t> seeds;  // filling seed of each run
  std::vector<std::optional<std::uint64_t>> droplet_seeds;  // of each run that recasts droplets
  std::vector<RunResult> runs;  // one per entry of seeds
};

// Per-scale curves (each run and the replicate band on the common grid), the summaries (RSD at
// end of spray against the paper's band, revolutions to RSD 0.1) and the collapse verdict.
// Every number finite; what cannot be computed is null with a reason.
// The verdict is rsd::scale_up_verdict of the first scale (lab) against the second (plant).
nlohmann::json analyse_scales(const std::vector<ScaleRuns>& scales,
                              const rsd::VerdictOptions& options);

// Mean and standard deviation (n - 1; null with one run) of the numbers among one figure's
// values over replicate runs (nulls are runs without it), and how many there were: verify's
// per-scale summaries and sweep's per-point rows.
nlohmann::json mean_and_spread(const std::vector<nlohmann::json>& values);

// "within", "above" or "below" the paper's 0.09-0.109 band.
std::string against_paper_band(double rsd);

// Writes the plots and CSVs of `report["scales"]`, then report.txt and report.json (last: its
// presence says that everything else is there). Each file atomically.
void write_verify_outputs(const std::string& dir, const nlohmann::json& report,
                          const std::vector<ScaleRuns>& scales);

// The short text of report.txt, also the stdout summary without --json.
std::string verify_text(const nlohmann::json& report);

}  // namespace scaleup::cli
