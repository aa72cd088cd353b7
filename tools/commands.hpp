// The subcommands of `scaleup`; each file tools/cmd_<name>.cpp adds one to the app.
#pragma once

#include <CLI/CLI.hpp>

namespace scaleup::cli {

void add_design_command(CLI::App& app);
void add_check_command(CLI::App& app);
void add_simulate_command(CLI::App& app);
void add_export_command(CLI::App& app);
void add_verify_command(CLI::App& app);
void add_sweep_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_calibrate_command(CLI::App& app);

}  // namespace scaleup::cli
