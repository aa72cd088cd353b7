// `scaleup sweep froude` and `sweep size` on the tiny lab case: the slice runs, the fit, the plots
// and sweep.json.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cli/cli_run.hpp"

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace scaleup_sweep_cli {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace scaleup::testing::cli;

// The tiny verify case at four times its spray rate: a sweep point sprays for 1.5 s whatever its
// speed (half a revolution at 20 rpm), which is all these tests of the sweep's files need.
const std::string& fast_spray_lab() {
  static const std::string path = [] {
    nlohmann::json input =
        nlohmann::json::parse(slurp(std::string(SCALEUP_DATA_DIR) + "/tiny_verify_lab.json"));
    input["spray"]["flow_rate"] = "72 L/h";
    const fs::path p = scratch_dir("sweep_cli") / "fast_spray_lab.json";
    std::ofstream(p) << input.dump(2);
    return p.string();
  }();
  return path;
}

std::size_t count_paths(const std::string& svg) {
  std::size_t paths = 0;
  for (std::size_t i = 0; (i = svg.find("<path", i)) != std::string::npos; ++i) ++paths;
  return paths;
}

TEST_CASE("sweep froude fits RSD at end of spray against log10(Fr) over replicates", "[sweep]") {
  const fs::path d = fresh("sweep_cli", "out");
  const std::string command =
      command_line({"sweep", "froude", fast_spray_lab(), "--rpm", "5,10,20", "--replicates", "2",
                    "--settle", "0.3 s", "--out", d.string()}) +
      " >" + quoted(d.string() + ".out") + " 2>" + quoted(d.string() + ".err");
  const int status = std::system(command.c_str());
  INFO(slurp(d.string() + ".err"));
  REQUIRE(WIFEXITED(status));
  REQUIRE(WEXITSTATUS(status) == 0);
  const json sweep = json::parse(slurp(d / "sweep.json"));
  REQUIRE(sweep["points"].size() == 3);
  CHECK(sweep["replicates"] == 2);
  CHECK(sweep["fidelity"]["rayleigh_fraction"] == 0.35);  // verify's default fidelity
  double previous_froude = 0;
  for (const json& p : sweep["points"]) {
    CHECK(p["froude"].get<double>() > previous_froude);
    previous_froude = p["froude"];
    REQUIRE(p["runs"].size() == 2);
    CHECK(p["runs"][0]["seed"] == 1);
    CHECK(p["runs"][1]["seed"] == 2);
    CHECK(p["rsd_at_end_of_spray"].is_number());
    CHECK(p["rsd_at_end_of_spray_sd"].is_number());
    CHECK(p["regime"].is_string());
  }
  // Every run is a point of the fit, so its interval carries the run-to-run noise.
  const json& fit = sweep["fit"];
  CHECK(fit["points"] == 6);
  CHECK(fit["coefficients"].size() == 3);
  CHECK(fit["paper"]["optimal_froude"] == 0.009);
  const std::string svg = slurp(d / "rsd_vs_froude.svg");
  CHECK(svg.find("Fig. 14") != std::string::npos);  // the paper's optimum is drawn
  CHECK(count_paths(svg) >= 1);                     // the fitted parabola
}

TEST_CASE("sweep --dry-run prints the plan and writes nothing", "[sweep]") {
  const fs::path d = fresh("sweep_cli", "dry");
  const Run r = run_scaleup({"sweep", "froude", fast_spray_lab(), "--rpm", "5,10,20",
                             "--replicates", "3", "--settle", "0.3 s", "--dry-run"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const json plan = json::parse(r.out);
  CHECK(plan["runs"] == 9);
  CHECK(plan["particles"].size() == 9);
  CHECK(plan["eta_estimate_s"].get<double>() > 0);
  CHECK(!fs::exists(d / "sweep.json"));
}

TEST_CASE("sweep size runs each D/d at each drum size", "[sweep]") {
  const fs::path d = fresh("sweep_cli", "size");
  const Run r = run_scaleup({"sweep", "size", fast_spray_lab(), "--diameter-ratios", "12,16", "--scales", "1,1.5", "--settle", "0.3 s",
                             "--extra-revolutions", "0.5", "--out", d.string()});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const json sweep = json::parse(slurp(d / "sweep.json"));
  REQUIRE(sweep["points"].size() == 4);
  for (const json& p : sweep["points"]) {
    const double ratio = p["point"]["diameter_ratio"];
    // Coarse-grained with the same D/d at each drum size (Sec. 5.2, Fig. 15).
    CHECK(p["scene"]["diameter_to_particle"].get<double>() == Approx(ratio).epsilon(1e-9));
    CHECK(p["curve"]["rsd"].size() > 10);
    CHECK(p["rsd_at_end_of_spray"].is_number());
  }
  CHECK(count_paths(slurp(d / "rsd_vs_size.svg")) == 4);
  // At each drum size, D/d 12 against 16 by verify's criteria (one run each: the stated
  // tolerances alone).
  REQUIRE(sweep["comparisons"].size() == 2);
  for (std::size_t k = 0; k < 2; ++k) {
    const json& c = sweep["comparisons"][k];
    CHECK(c["scale"] == (k == 0 ? 1.0 : 1.5));
    CHECK(c["diameter_ratios"] == json::array({12.0, 16.0}));
    REQUIRE(c["verdict"].is_object());
    CHECK(c["verdict"]["process_scales"].is_boolean());
    bool has_max = false;
    for (const json& cr : c["verdict"]["criteria"]) has_max = has_max || cr["name"] == "curve_max_distance";
    CHECK(has_max);
  }
  CHECK(r.out.find("D/d 12 against 16 at scale 1.5: ") != std::string::npos);
}

TEST_CASE("sweep size draws the replicates' mean curve with its band", "[sweep]") {
  const fs::path d = fresh("sweep_cli", "size_replicates");
  const Run r = run_scaleup({"sweep", "size", fast_spray_lab(), "--diameter-ratios", "12",
                             "--scales", "1", "--replicates", "2", "--settle", "0.3 s",
                             "--extra-revolutions", "0.5", "--out", d.string()});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const json sweep = json::parse(slurp(d / "sweep.json"));
  REQUIRE(sweep["points"].size() == 1);
  const json& p = sweep["points"][0];
  REQUIRE(p["runs"].size() == 2);
  CHECK(p["rsd_at_end_of_spray_sd"].is_number());
  CHECK(slurp(d / "rsd_vs_size.svg").find("class=\"band\"") != std::string::npos);
}

TEST_CASE("sweep refuses bad input with one line naming the option", "[sweep]") {
  const std::string lab = std::string(SCALEUP_DATA_DIR) + "/tiny_verify_lab.json";
  const std::vector<std::vector<std::string>> cases = {
      {"sweep", "froude", lab, "--rpm", "5,-1", "--out", "x"},
      {"sweep", "froude", lab, "--out", "x"},
      {"sweep", "size", lab, "--diameter-ratios", "1", "--out", "x"},
      {"sweep", "size", lab, "--diameter-ratios", "12", "--scales", "0", "--out", "x"},
      {"sweep", "froude", lab, "--rpm", "5", "--settle", "1 kg", "--out", "x"},
      {"sweep", "froude", lab, "--rpm", "5", "--replicates", "0", "--out", "x"},
      {"sweep", "froude", lab, "--rpm", "5", "--rayleigh-fraction", "0.9", "--out", "x"},
      {"sweep", "size", lab, "--diameter-ratios", "12", "--diameter-ratio", "20", "--out", "x"}};
  const std::vector<std::string> names = {"--rpm",    "--rpm",        "--diameter-ratios",
                                          "--scales", "--settle",     "--replicates",
                                          "--rayleigh-fraction", "--diameter-ratio"};
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const Run r = run_scaleup(cases[k]);
    INFO(names[k] + ": " + r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.err.find(names[k]) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(!fs::exists("x/sweep.json"));
  }
}

}  // namespace scaleup_sweep_cli
