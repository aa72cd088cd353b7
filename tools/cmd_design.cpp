// `scaleup design LAB.json (--scale N | --diameter D [--length L]) [limits] [--json]`:
// the plant settings that keep the lab drum's five dimensionless groups (issue #2).
#include "calibration_file.hpp"
#include "commands.hpp"
#include "design_text.hpp"
#include "option_checks.hpp"

#include "scaleup/scaling.hpp"

#include <cstdio>
#include <memory>

namespace scaleup::cli {
namespace {

constexpr double L_per_h_to_m3_per_s = 1e-3 / 3600.0;
constexpr Limits flow_rate_limits{0, 1e6 * L_per_h_to_m3_per_s, true, false, "L/h",
                                  L_per_h_to_m3_per_s};

struct DesignOptions {
  std::string lab_file, calibration;
  PlantRequest request;  // every quantity checked and in SI while the command line is parsed
  bool json = false;
};

void run_design(const DesignOptions& o) {
  if (o.lab_file.empty()) throw InputError("LAB.json: missing (scaleup design LAB.json --scale N)");
  const DrumSetting lab = read_drum_setting(read_json_file(o.lab_file));
  const Design design = design_plant(lab, o.request);
  // The whole document is built, and checked for non-finite numbers by to_json, before
  // anything is printed: an error leaves stdout empty, and the table shows what the JSON shows.
  nlohmann::json document = to_json(design);
  // The design itself needs no kappa; the report records which transfer law its verify will use.
  if (!o.calibration.empty()) document["calibration"] = read_calibration(o.calibration).record;
  std::string out = o.json ? document.dump(2) + "\n" : design_text(design, o.lab_file);
  if (!o.json && document.contains("calibration")) {
    char kappa[32];
    std::snprintf(kappa, sizeof kappa, "%.3g",
                  document["calibration"]["transfer_coefficient"].get<double>());
    out += std::string("\nTransfer law for verify: kappa = ") + kappa + " (" +
           document["calibration"]["transfer"].get<std::string>() + ") from " + o.calibration +
           "\n";
  }
  std::fputs(out.c_str(), stdout);
}

}  // namespace

void add_design_command(CLI::App& app) {
  auto options = std::make_shared<DesignOptions>();
  CLI::App* cmd = app.add_subcommand(
      "design",
      "Plant settings from a lab case: keep the five groups of Shen et al. (L/D, A_wetted/L^2, "
      "Fr = Omega^2 D/2g, C_Q = Q/(Omega D^3), fill level) and report regime, spray flux, "
      "equipment limits and the lab case's consistency.");
  cmd->add_option("LAB.json", options->lab_file,
                  "lab case (JSON; quantities as SI numbers or strings with units, see "
                  "data/experiments/README.md)")
      ->type_name("FILE");
  PlantRequest& r = options->request;
  add_quantity(cmd, "--scale", r.scale, Dimension::dimensionless, 1.0, scale_limits,
               "scale factor N = D_plant/D_lab = L_plant/L_lab (a number > 0, or a percentage); "
               "the plant is geometrically similar")
      ->type_name("N");
  add_quantity(cmd, "--diameter", r.diameter_m, Dimension::length, 1.0, drum_length_limits,
               "plant drum diameter with a unit ('40 cm', '0.4 m'; a bare number is in m); "
               "instead of --scale")
      ->type_name("LENGTH");
  add_quantity(cmd, "--length", r.length_m, Dimension::length, 1.0, drum_length_limits,
               "plant drum length with a unit ('60 cm'; a bare number is in m); only with "
               "--diameter. Then the plant is not similar: Fr, C_Q, FL and Pi2 are kept, "
               "Pi1 = L/D is not")
      ->type_name("LENGTH");
  EquipmentLimits& lim = r.limits;
  add_quantity(cmd, "--max-rpm", lim.max_speed_rad_per_s, Dimension::angular_speed, rpm_si,
               speed_limits,
               "highest drum speed the drive gives, in rpm (or with a unit: '1.2 rad/s')")
      ->type_name("RPM");
  add_quantity(cmd, "--min-rpm", lim.min_speed_rad_per_s, Dimension::angular_speed, rpm_si,
               speed_limits, "lowest drum speed the drive gives, in rpm (or with a unit)")
      ->type_name("RPM");
  add_quantity(cmd, "--max-flow-rate", lim.max_flow_rate_m3_per_s, Dimension::flow_rate,
               L_per_h_to_m3_per_s, flow_rate_limits,
               "highest flow rate the pump gives, in L/h (or with a unit: '300 mL/min')")
      ->type_name("L/h");
  add_quantity(cmd, "--min-flow-rate", lim.min_flow_rate_m3_per_s, Dimension::flow_rate,
               L_per_h_to_m3_per_s, flow_rate_limits,
               "lowest flow rate the pump gives, in L/h (or with a unit)")
      ->type_name("L/h");
  cmd->add_option("--calibration", options->calibration,
                  "a calibration.json of scaleup calibrate, recorded in the --json report")
      ->type_name("FILE");
  cmd->add_flag("--json", options->json,
                "print one JSON document (SI units in the key names) instead of the table");
  cmd->callback([options] { run_design(*options); });
}

}  // namespace scaleup::cli
