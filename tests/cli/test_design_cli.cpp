// `scaleup design` through the real executable: the README's first command, --json, every
// accepted unit, and every rejected input of issue #2 (exit 2, one line naming the key, nothing
// on stdout).
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cli/cli_run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

namespace scaleup_design_cli {

namespace fs = std::filesystem;
using namespace scaleup::testing::cli;

std::string write_case(const nlohmann::json& j, const std::string& name) {
  const fs::path p = scratch_dir("design_cli") / name;
  std::ofstream(p) << j.dump(2);
  return p.string();
}

// A number with all its digits, then a unit: exact enough for 1e-12 comparisons.
std::string with_unit(double x, const char* unit) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.17g %s", x, unit);
  return buffer;
}

std::string data(const std::string& name) { return std::string(SCALEUP_DATA_DIR) + "/" + name; }

nlohmann::json table2_lab() {
  std::ifstream in(data("table2_lab.json"));
  return nlohmann::json::parse(in);
}

}  // namespace scaleup_design_cli

using namespace scaleup_design_cli;

TEST_CASE("design cli: the README's first command prints the Table 2 plant", "[cli][design]") {
  const Run r = run_scaleup({"design", data("table2_lab.json"), "--scale", "2"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.empty());
  // Errata: 12.02 rpm, 16.97 L/h, 13.6 kg, 15.0 cm spots, 8.08 L; equal revolutions (343.4).
  for (const char* part :
       {"12.02 rpm", "16.97 L/h", "13.600 kg", "15.00 cm", "8.080 L", "343.4", "cascading",
        "stated fill level 30.0 % but 1.70 kg fills "
        "17.4 %",
        "Omega ~ N^-1/2"})
    CHECK_THAT(r.out, Catch::Contains(part));
  CHECK_THAT(r.out, !Catch::Contains("nan") && !Catch::Contains("inf"));
}

TEST_CASE("design cli: --json is one document with the documented keys", "[cli][design]") {
  const Run r = run_scaleup({"design", data("table2_lab.json"), "--scale", "2", "--json"});
  REQUIRE(r.exit_code == 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  CHECK(j.at("scale_factor") == 2.0);
  CHECK(j.at("plant").at("speed_rpm").get<double>() == Approx(12.02).margin(0.005));
  CHECK(j.at("plant").at("flow_rate_L_per_h").get<double>() == Approx(16.97).margin(0.005));
  CHECK(j.at("plant").at("mass_kg").get<double>() == Approx(13.6).epsilon(1e-12));
  CHECK(j.at("plant").at("liquid_volume_L").get<double>() == Approx(8.08).epsilon(1e-12));
  CHECK(j.at("lab").at("spray_time_min").get<double>() == Approx(20.2).epsilon(1e-12));
  CHECK(j.at("groups").at("froude").get<double>() == Approx(0.0323).epsilon(0.002));
  CHECK(j.at("plant_groups").at("flow_rate_number").get<double>() ==
        Approx(5.85e-5).epsilon(0.002));
  CHECK(j.at("warnings").size() == 1);  // the 30 % fill
  CHECK(j.at("notes").is_array());
  // With limits the proposals come out too.
  const Run limited = run_scaleup(
      {"design", data("table2_lab.json"), "--scale", "2", "--max-flow-rate", "12", "--json"});
  REQUIRE(limited.exit_code == 0);
  const nlohmann::json l = nlohmann::json::parse(limited.out);
  REQUIRE(l.at("limit_proposals").size() == 2);
  CHECK(l.at("limit_proposals")[0].at("setting").at("flow_rate_L_per_h").get<double>() ==
        Approx(12.0).epsilon(1e-12));
  CHECK(l.at("limit_proposals")[0].at("broken_groups")[0] == "flow_rate_number");
  CHECK(l.at("plant").at("flow_rate_L_per_h").get<double>() == Approx(16.97).margin(0.005));
}

TEST_CASE("design cli: every accepted unit gives the same design", "[cli][design][units]") {
  const Run reference = run_scaleup({"design", data("table2_lab.json"), "--scale", "2", "--json"});
  REQUIRE(reference.exit_code == 0);
  const nlohmann::json want = nlohmann::json::parse(reference.out).at("plant");
  struct Variant {
    std::vector<std::string> path;
    nlohmann::json value;
  };
  const double pi = std::numbers::pi;
  const std::vector<Variant> variants = {
      {{"drum", "diameter"}, "0.2 m"},
      {{"drum", "diameter"}, "200 mm"},
      {{"drum", "diameter"}, "200000 um"},
      {{"drum", "diameter"}, 0.2},
      {{"drum", "length"}, "300 mm"},
      {{"speed"}, with_unit(17 * 2 * pi / 60, "rad/s")},
      {{"speed"}, with_unit(17.0 / 60.0, "rev/s")},
      {{"speed"}, 17 * 2 * pi / 60},
      {{"spray", "flow_rate"}, "0.05 L/min"},
      {{"spray", "flow_rate"}, "50 mL/min"},
      {{"spray", "flow_rate"}, with_unit(3.0 / 3.6, "mL/s")},
      {{"spray", "flow_rate"}, with_unit(3e-3 / 3600, "m^3/s")},
      {{"spray", "wetted_spot_diameter"}, "75 mm"},
      {{"load", "mass"}, "1700 g"},
      {{"load", "mass"}, 1.7},
      {{"load", "fill_level"}, 0.3},
      {{"material", "particle_density"}, "1.5 g/cm^3"},
      {{"material", "particle_density"}, "1.5 g/mL"},
      {{"material", "particle_density"}, 1500},
      {{"material", "pore_volume"}, "0.6 cm^3/g"},
      {{"material", "pore_volume"}, "6e-4 m^3/kg"},
      {{"material", "particle_diameter"}, "0.62 cm"},
      {{"material", "packing_fraction"}, "69 %"},
      {{"liquid", "volume"}, "1010 mL"},
      {{"liquid", "volume"}, "0.00101 m^3"},
  };
  for (const Variant& v : variants) {
    nlohmann::json j = table2_lab();
    nlohmann::json* at = &j;
    for (const std::string& key : v.path) at = &(*at)[key];
    *at = v.value;
    INFO(v.value.dump());
    const Run r = run_scaleup({"design", write_case(j, "units.json"), "--scale", "2", "--json"});
    REQUIRE(r.exit_code == 0);
    const nlohmann::json got = nlohmann::json::parse(r.out).at("plant");
    // Unit factors and decimal input round differently in the last bits only.
    for (const char* key : {"diameter_m", "length_m", "speed_rpm", "flow_rate_L_per_h", "mass_kg",
                            "wetted_spot_diameter_m", "liquid_volume_L"})
      CHECK(got.at(key).get<double>() == Approx(want.at(key).get<double>()).epsilon(1e-12));
  }
  // CLI options take units too, or a bare number in the unit their help names.
  for (const std::vector<std::string>& plant : {std::vector<std::string>{"--diameter", "40 cm"},
                                                {"--diameter", "0.4"},
                                                {"--diameter", "400 mm"},
                                                {"--scale", "200 %"}}) {
    std::vector<std::string> args{"design", data("table2_lab.json"), "--json"};
    args.insert(args.end(), plant.begin(), plant.end());
    const Run r = run_scaleup(args);
    INFO(plant[1]);
    REQUIRE(r.exit_code == 0);
    CHECK(nlohmann::json::parse(r.out).at("plant").at("speed_rpm").get<double>() ==
          Approx(want.at("speed_rpm").get<double>()).epsilon(1e-12));
  }
  for (const char* limit : {"10", "10 rpm", "1.0471975511965976 rad/s"}) {
    const Run r = run_scaleup(
        {"design", data("table2_lab.json"), "--scale", "2", "--json", "--max-rpm", limit});
    REQUIRE(r.exit_code == 0);
    CHECK(nlohmann::json::parse(r.out)
              .at("limit_proposals")[0]
              .at("setting")
              .at("speed_rpm")
              .get<double>() == Approx(10.0).epsilon(1e-9));
  }
}

namespace {
// Exit 2, nothing on stdout, and one line on stderr that names the key (and the value).
void expect_rejected(const std::vector<std::string>& args, const std::vector<std::string>& parts) {
  const Run r = run_scaleup(args);
  std::string shown;
  for (const std::string& a : args) shown += a + " ";
  INFO(shown << "\nstderr: " << r.err);
  CHECK(r.exit_code == 2);
  CHECK(r.out.empty());
  CHECK_THAT(r.err, Catch::StartsWith("scaleup: error: "));
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  for (const std::string& p : parts) CHECK_THAT(r.err, Catch::Contains(p));
}

void expect_case_rejected(const std::vector<std::string>& path, const nlohmann::json& value,
                          const std::vector<std::string>& parts, bool erase = false) {
  nlohmann::json j = table2_lab();
  nlohmann::json* at = &j;
  for (size_t i = 0; i + 1 < path.size(); ++i) at = &(*at)[path[i]];
  if (erase)
    at->erase(path.back());
  else
    (*at)[path.back()] = value;
  expect_rejected({"design", write_case(j, "rejected.json"), "--scale", "2"}, parts);
}
}  // namespace

TEST_CASE("design cli: every rejected lab-case input: exit 2, one line naming the key",
          "[cli][design][units]") {
  // Unknown keys, at the top and inside objects.
  expect_case_rejected({"spede"}, "17 rpm", {"spede = \"17 rpm\": unknown key"});
  expect_case_rejected({"drum", "diamter"}, "20 cm", {"drum.diamter", "unknown key"});
  expect_case_rejected({"spray", "nozle"}, 2, {"spray.nozle", "unknown key"});
  expect_case_rejected({"material", "colour"}, "white", {"material.colour", "unknown key"});
  expect_case_rejected({"liquid", "mass"}, "1 kg", {"liquid.mass", "unknown key"});
  // Missing keys.
  expect_case_rejected({"speed"}, nullptr, {"speed: missing"}, true);
  expect_case_rejected({"drum", "length"}, nullptr, {"drum.length: missing"}, true);
  expect_case_rejected({"material", "pore_volume"}, nullptr, {"material.pore_volume: missing"},
                       true);
  expect_case_rejected({"spray", "nozzles"}, nullptr, {"spray.nozzles: missing"}, true);
  expect_case_rejected({"material"}, nullptr, {"material: missing"}, true);
  expect_case_rejected({"load"}, nlohmann::json::object(), {"load.mass: missing"});
  // Unknown units and wrong dimensions.
  expect_case_rejected({"drum", "diameter"}, "20 qq",
                       {"drum.diameter = \"20 qq\"", "unknown unit"});
  expect_case_rejected({"speed"}, "17 cm", {"speed = \"17 cm\"", "length unit"});
  expect_case_rejected({"spray", "flow_rate"}, "3 kg", {"spray.flow_rate = \"3 kg\"", "mass unit"});
  expect_case_rejected({"material", "particle_density"}, "1500 kg",
                       {"material.particle_density", "mass unit"});
  expect_case_rejected({"material", "pore_volume"}, "0.6 L",
                       {"material.pore_volume", "volume unit"});
  expect_case_rejected({"liquid", "volume"}, "1.01 L/h", {"liquid.volume", "flow rate unit"});
  expect_case_rejected({"load", "mass"}, "1.7", {"load.mass = \"1.7\"", "no unit"});
  expect_case_rejected({"drum", "diameter"}, nlohmann::json::array(), {"drum.diameter = [... 0 items]"});
  // Non-finite values.
  expect_case_rejected({"drum", "diameter"}, "inf cm", {"drum.diameter = \"inf cm\"", "finite"});
  expect_case_rejected({"speed"}, "nan rpm", {"speed = \"nan rpm\"", "finite"});
  // Zero and negative values.
  expect_case_rejected({"drum", "diameter"}, 0, {"drum.diameter = 0", "greater than zero"});
  expect_case_rejected({"speed"}, "0 rpm", {"speed = \"0 rpm\"", "greater than zero"});
  expect_case_rejected({"load", "mass"}, "-1.7 kg",
                       {"load.mass = \"-1.7 kg\"", "greater than zero"});
  expect_case_rejected({"spray", "flow_rate"}, "-3 L/h", {"spray.flow_rate", "greater than zero"});
  expect_case_rejected({"liquid", "volume"}, "0 L", {"liquid.volume", "greater than zero"});
  expect_case_rejected({"material", "particle_diameter"}, "-6.2 mm",
                       {"material.particle_diameter", "greater than zero"});
  expect_case_rejected({"spray", "nozzles"}, 0, {"spray.nozzles = 0"});
  expect_case_rejected({"spray", "nozzles"}, 2.5, {"spray.nozzles = 2.5", "whole number"});
  expect_case_rejected({"spray", "nozzles"}, "two", {"spray.nozzles = \"two\""});
  // Fill level outside (0, 1), given or implied by the mass.
  for (const nlohmann::json& fill : {nlohmann::json(0), nlohmann::json(1), nlohmann::json(1.5),
                                     nlohmann::json(-0.2), nlohmann::json("120 %")})
    expect_case_rejected({"load", "fill_level"}, fill,
                         {"load.fill_level = " + fill.dump(), "(0, 1)"});
  expect_case_rejected({"load", "mass"}, "50 kg", {"load.mass = \"50 kg\"", "below 1"});
  // Packing fraction outside (0, 0.74].
  for (const nlohmann::json& phi :
       {nlohmann::json(0), nlohmann::json(0.75), nlohmann::json(-0.1), nlohmann::json("80 %")})
    expect_case_rejected({"material", "packing_fraction"}, phi,
                         {"material.packing_fraction = " + phi.dump(), "(0, 0.74]"});
  // A wetted area larger than the bed surface: 2 spots of 18 cm are 509 cm^2, the bed surface of
  // the 20 cm x 30 cm drum at 17.4 % fill is 16.8 cm x 30 cm = 505 cm^2.
  expect_case_rejected({"spray", "wetted_spot_diameter"}, "18 cm",
                       {"spray.wetted_spot_diameter = \"18 cm\"", "larger than the bed surface"});
  // Wrong types of the documentation keys and objects.
  expect_case_rejected({"notes"}, 5, {"notes = 5"});
  expect_case_rejected({"source"}, 1, {"source = 1"});
  expect_case_rejected({"drum"}, "big", {"drum = \"big\"", "expected an object"});
}

TEST_CASE("design cli: rejected files and options: exit 2, one line naming the option",
          "[cli][design]") {
  const std::string lab = data("table2_lab.json");
  // A number too large for a double, and text that is not JSON.
  std::ofstream(scratch_dir("design_cli") / "huge.json") << R"({"drum": {"diameter": 1e999}})";
  expect_rejected({"design", (scratch_dir("design_cli") / "huge.json").string(), "--scale", "2"},
                  {"huge.json", "not valid JSON"});
  std::ofstream(scratch_dir("design_cli") / "broken.json") << "{\"drum\": ";
  expect_rejected({"design", (scratch_dir("design_cli") / "broken.json").string(), "--scale", "2"},
                  {"broken.json", "not valid JSON"});
  expect_rejected({"design", "/nonexistent/lab.json", "--scale", "2"},
                  {"/nonexistent/lab.json", "cannot open"});
  expect_rejected({"design", "--scale", "2"}, {"LAB.json: missing"});
  for (const char* bad : {"0", "-2", "abc", "nan", "inf", "2 cm"})
    expect_rejected({"design", lab, "--scale", bad}, {std::string("--scale = \"") + bad + "\""});
  expect_rejected({"design", lab}, {"--scale or --diameter"});
  expect_rejected({"design", lab, "--scale", "2", "--diameter", "40 cm"},
                  {"--scale and --diameter"});
  expect_rejected({"design", lab, "--scale", "2", "--length", "60 cm"}, {"--length", "--diameter"});
  expect_rejected({"design", lab, "--diameter", "40 rpm"},
                  {"--diameter = \"40 rpm\"", "rotational"});
  expect_rejected({"design", lab, "--diameter", "0"}, {"--diameter = \"0\"", "greater than zero"});
  expect_rejected({"design", lab, "--diameter", "40 cm", "--length", "-1 m"},
                  {"--length = \"-1 m\""});
  for (const char* option : {"--max-rpm", "--min-rpm"})
    for (const char* bad : {"fast", "-5", "0", "10 L/h", "nan"})
      expect_rejected({"design", lab, "--scale", "2", option, bad},
                      {std::string(option) + " = \"" + bad + "\""});
  for (const char* option : {"--max-flow-rate", "--min-flow-rate"})
    for (const char* bad : {"lots", "-1", "0", "3 kg"})
      expect_rejected({"design", lab, "--scale", "2", option, bad},
                      {std::string(option) + " = \"" + bad + "\""});
  expect_rejected({"design", lab, "--scale", "2", "--min-rpm", "20", "--max-rpm", "10"},
                  {"--min-rpm = 20.00 rpm", "above --max-rpm"});
  expect_rejected({"design", lab, "--scale", "2", "--min-flow-rate", "20", "--max-flow-rate", "10"},
                  {"--min-flow-rate = 20.00 L/h", "above --max-flow-rate"});
}

TEST_CASE("design cli: design --help explains every option with its unit", "[cli][design]") {
  const Run r = run_scaleup({"design", "--help"});
  CHECK(r.exit_code == 0);
  for (const char* part :
       {"--scale", "--diameter", "--length", "--max-rpm", "--min-rpm", "--max-flow-rate",
        "--min-flow-rate", "--json", "in rpm", "in L/h", "bare number is in m", "LAB.json"})
    CHECK_THAT(r.out, Catch::Contains(part));
}
