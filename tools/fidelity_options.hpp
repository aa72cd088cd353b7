// The fidelity knobs of `verify` (and the runs of `bench fidelity`) as command-line options:
// one place that names them, checks them and turns them into a dem::Fidelity (issue 6).
#pragma once

#include "scaleup/dem.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <optional>
#include <string>

namespace scaleup::cli {

struct FidelityOptions {
  // Empty or unset: dem::Fidelity's default, which is verify's (README, "bench fidelity").
  std::string geometry = "slice", particle_diameter, settle, replay;
  std::optional<double> slice_width_factor, diameter_ratio, extra_revolutions;
  std::optional<double> rayleigh_fraction, shear_modulus_scale;
};

void add_fidelity_options(CLI::App* command, FidelityOptions& options);
// InputError names the option and its value.
dem::Fidelity fidelity_from(const FidelityOptions& options);
// For invocation.json, so that --resume rebuilds the same scenes.
nlohmann::json to_json(const FidelityOptions& options);
FidelityOptions fidelity_options_from(const nlohmann::json& saved);

}  // namespace scaleup::cli
