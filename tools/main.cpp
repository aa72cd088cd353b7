// scaleup: design a plant-scale impregnation drum from a lab drum and verify it by DEM.
#include "commands.hpp"
#include "option_checks.hpp"

#include "scaleup/dem.hpp"
#include "scaleup/scaling.hpp"

#include <cstdio>
#include <exception>
#include <string>

namespace {

std::string subcommand_names(const CLI::App& app) {
  std::string names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    names += (names.empty() ? "" : ", ") + sub->get_name();
  return names;
}

// CLI11 says only "A subcommand is required" for a misspelt, missing or unknown subcommand (or
// an unknown option before it); this names what was given and what is known. Returns the
// deepest command reached, whose subcommands a later CLI11 error may still need to name.
const CLI::App& check_subcommands(const CLI::App& app, int argc, char** argv) {
  const CLI::App* at = &app;
  int i = 1;
  for (; i < argc && !subcommand_names(*at).empty(); ++i) {
    const std::string arg = argv[i];
    const std::string shown = "\"" + scaleup::input_excerpt(arg) + "\"";
    if (arg.rfind('-', 0) == 0) {
      if (at->get_option_no_throw(arg.substr(0, arg.find('='))) != nullptr) return *at;
      throw scaleup::InputError("unknown option " + shown + "; expected a subcommand: one of " +
                                subcommand_names(*at));
    }
    const auto found = at->get_subcommands([&](const CLI::App* s) { return s->check_name(arg); });
    if (found.empty())
      throw scaleup::InputError("unknown subcommand " + shown + "; expected one of " +
                                subcommand_names(*at));
    at = found.front();
  }
  if (i == argc && !subcommand_names(*at).empty())
    throw scaleup::InputError((at == &app ? std::string() : at->get_name() + ": ") +
                              "a subcommand is required, one of " + subcommand_names(*at));
  return *at;
}

// CLI11's own messages echo what was typed: shown on one line, printable and bounded.
void print_usage_error(const CLI::ParseError& e, const CLI::App& reached) {
  std::string what = e.what();
  if (e.get_name() == "RequiredError" && what.rfind("A subcommand", 0) == 0)
    what = "a subcommand is required, one of " + subcommand_names(reached);
  std::fprintf(stderr, "scaleup: error: %s\n", scaleup::input_excerpt(what, 300).c_str());
}

// A library message is one line by contract; a stray newline must still not make it two.
std::string one_line(std::string what) {
  for (char& c : what)
    if (c == '\n' || c == '\r') c = ' ';
  return what;
}

}  // namespace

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
  scaleup::cli::add_calibrate_command(app);
  scaleup::cli::require_utf8(app);
  const CLI::App* reached = &app;
  try {
    reached = &check_subcommands(app, argc, argv);
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are ParseErrors too: they print to stdout and exit 0.
    if (e.get_exit_code() == 0) return app.exit(e);
    print_usage_error(e, *reached);
    return 2;
  } catch (const scaleup::InputError& e) {
    std::fprintf(stderr, "scaleup: error: %s\n", one_line(e.what()).c_str());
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
