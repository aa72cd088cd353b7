// scaleup: design a plant-scale impregnation drum from a lab drum and verify it by DEM.
#include "commands.hpp"

#include "scaleup/dem.hpp"
#include "scaleup/scaling.hpp"

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  CLI::App app{
      "scaleup: scale up dry impregnation in a rotating drum (Shen et al.: keep L/D, "
      "A_wetted/L^2, Fr, C_Q and fill level) and verify it by DEM simulation."};
  app.set_version_flag("--version", std::string("scaleup ") + SCALEUP_VERSION);
  app.require_subcommand(1);
  scaleup::cli::add_design_command(app);
  scaleup::cli::add_check_command(app);
  scaleup::cli::add_simulate_command(app);
  scaleup::cli::add_export_command(app);
  scaleup::cli::add_verify_command(app);
  scaleup::cli::add_sweep_command(app);
  scaleup::cli::add_bench_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const scaleup::InputError& e) {
    std::fprintf(stderr, "scaleup: error: %s\n", e.what());
    return 2;
  } catch (const scaleup::dem::GuardTripped& e) {
    std::fprintf(stderr, "scaleup: guard: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scaleup: failed: %s\n", e.what());
    return 1;
  }
  return 0;
}
