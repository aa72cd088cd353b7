// The files `verify` writes from its result: report.json, report.txt, rsd.svg, rsd_vs_time.svg and
// the curve CSVs.
#pragma once

#include "scaleup/verify.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace scaleup::cli {

// Writes the plots and CSVs of `report["scales"]`, then report.txt and report.json (last: its
// presence says that everything else is there). Each file atomically.
void write_verify_outputs(const std::string& dir, const nlohmann::json& report,
                          const std::vector<verify::ScaleRuns>& scales);

// The short text of report.txt, also the stdout summary without --json.
std::string verify_text(const nlohmann::json& report);

}  // namespace scaleup::cli
