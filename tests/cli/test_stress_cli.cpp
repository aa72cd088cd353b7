// `scaleup simulate` on stress scenes (issue 6) through the real executable: high speed up to a
// centrifuging drum, extreme but valid materials, each at its step bound. A run exits 0 with a
// complete, finite summary and time series, or 3 at a guard with no summary; nothing else.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cli/cli_run.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace scaleup_stress_cli {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace scaleup::testing::cli;

// 200 spheres of 5 mm in a 6 cm slice, 2 cm wide (as test_simulate_cli's tiny scene), settled
// for 0.2 s and turned one revolution: 1-3 s of wall time each.
json stress_scene(const std::string& speed, double restitution, double friction,
                  double rayleigh_fraction) {
  json s = json::parse(R"({
    "source": "test_stress_cli",
    "drum": {"diameter": "6 cm", "length": "2 cm", "axial_boundary": "periodic"},
    "particles": {"diameter": "5 mm", "count": 200},
    "material": {"density": "1500 kg/m^3", "shear_modulus": "2e6 Pa", "poisson_ratio": 0.25,
                 "rolling_friction": 0.1},
    "run": {"settle": "0.2 s", "revolutions": 1},
    "seed": 4
  })");
  s["speed"] = speed;
  s["material"]["restitution"] = restitution;
  s["material"]["static_friction"] = friction;
  s["time_step"] = {{"rayleigh_fraction", rayleigh_fraction}};
  return s;
}

// Every number in the document is finite (JSON cannot hold NaN: the library would write null,
// which must then be one of the keys documented as nullable).
void check_finite(const json& j, const std::string& path) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) check_finite(v, path + "." + k);
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) check_finite(j[i], path + "[" + std::to_string(i) + "]");
  } else if (j.is_number()) {
    INFO(path);
    CHECK(std::isfinite(j.get<double>()));
  }
}

// The outputs of one run, checked whichever way it ended; the summary (null after a guard).
json check_run(const json& scene, const std::string& name) {
  const fs::path dir = fresh("stress_cli", name);
  const fs::path scene_file = dir.string() + ".json";
  std::ofstream(scene_file) << scene.dump(2);
  const Run r = run_scaleup({"simulate", scene_file.string(), "--out", dir.string(),
                             "--threads", "1", "--sample-every", "0.1 rev"});
  INFO(name << ": exit " << r.exit_code << "\n" << r.err);
  REQUIRE((r.exit_code == 0 || r.exit_code == 3));
  if (r.exit_code == 3) {
    CHECK(r.err.rfind("scaleup: guard: ", 0) == 0);
    CHECK(!fs::exists(dir / "summary.json"));
    CHECK(!fs::exists(dir / "timeseries.csv"));
    return nullptr;
  }
  const json s = json::parse(slurp(dir / "summary.json"));
  check_finite(s, "summary");
  for (const char* nullable : {"angle_of_repose_deg", "angle_of_repose_std_deg",
                               "surface_bend_deg", "fill_level", "settled_angle_of_repose_deg"})
    CHECK((s[nullable].is_null() || s[nullable].is_number()));
  CHECK(s["particles"] == 200);
  CHECK(s["revolutions"].get<double>() == Approx(1.0).margin(1e-3));
  CHECK(s["max_overlap_fraction"].get<double>() <= s["overlap_guard_fraction"].get<double>());
  for (const char* fraction : {"airborne_fraction", "upper_half_fraction"}) {
    CHECK(s[fraction].get<double>() >= 0.0);
    CHECK(s[fraction].get<double>() <= 1.0);
  }
  if (s["angle_of_repose_deg"].is_number()) {
    CHECK(s["angle_of_repose_deg"].get<double>() >= 0.0);
    CHECK(s["angle_of_repose_deg"].get<double>() <= 90.0);
  }
  // The time series: the header, then one full row per sample the summary counts, all finite.
  std::istringstream csv(slurp(dir / "timeseries.csv"));
  std::string line;
  std::getline(csv, line);
  const auto fields = [](const std::string& l) { return std::count(l.begin(), l.end(), ',') + 1; };
  const long columns = fields(line);
  long rows = 0;
  while (std::getline(csv, line)) {
    ++rows;
    INFO("row " << rows << ": " << line);
    CHECK(fields(line) == columns);
    CHECK(line.find("nan") == std::string::npos);
    CHECK(line.find("inf") == std::string::npos);
  }
  CHECK(rows == s["samples"].get<long>());
  return s;
}

}  // namespace scaleup_stress_cli

using namespace scaleup_stress_cli;

TEST_CASE("simulate: stress scenes finish with finite outputs or stop at a guard",
          "[simulate][stress]") {
  // The bound for e = 0.05 is 0.225 T_R (max_rayleigh_fraction_for); 0.5 for e >= 0.5.
  SECTION("50 rpm, restitution 0.05") {
    const json s = check_run(stress_scene("50 rpm", 0.05, 0.8, 0.225), "e005");
    CHECK(s["regime"] != "centrifuging");  // Fr = 0.084 (measured: slumping, 42 deg)
  }
  SECTION("Fr = 1 (173 rpm), restitution 0.99, friction 2") {
    check_run(stress_scene("172.7 rpm", 0.99, 2.0, 0.5), "fr1");  // measured: centrifuging
  }
  SECTION("30 rpm, no friction: a flat bed the wall slides under") {
    // A frictionless wall exerts no torque about the axis (measured: slip 1.007, 0.7 deg).
    const json s = check_run(stress_scene("30 rpm", 0.5, 0.0, 0.5), "mu0");
    CHECK(s["regime"] == "slipping");
    CHECK(s["upper_half_fraction"].get<double>() == 0.0);
  }
  SECTION("Fr = 3 (299 rpm): the bed centrifuges and a surface is rarely fitted") {
    // Measured: 40 % above the axis, a surface in 2 of the 10 last-revolution samples.
    const json s = check_run(stress_scene("299 rpm", 0.5, 0.8, 0.5), "fr3");
    CHECK(s["regime"] == "centrifuging");
  }
}
