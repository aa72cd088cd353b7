// verify's options of the verdict (rsd::VerdictOptions): their command-line form, the ranges
// they accept and their record in invocation.json, read back by --resume.
#pragma once

#include "scaleup/rsd.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <string>

namespace scaleup::cli {

void add_verdict_options(CLI::App* command, rsd::VerdictOptions& options);

nlohmann::json to_json(const rsd::VerdictOptions& options);

// The options `saved` records (as to_json writes them), each checked as on the command line;
// InputError naming `file` and the key when one is missing, mistyped or out of range.
rsd::VerdictOptions verdict_options_from(const nlohmann::json& saved, const std::string& file);

}  // namespace scaleup::cli
