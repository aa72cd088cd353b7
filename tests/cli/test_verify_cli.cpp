// `scaleup verify` through the real executable on a tiny coarse-grained case (about 160 spheres
// per slice, spray over two revolutions): its files, a proposal that breaks Fr and C_Q, checkpoint and
// resume through a real SIGINT, and its refusals. ctest runs each TEST_CASE in its own process,
// so what reads one run's files is one TEST_CASE with a SECTION per check: the run is made once.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cli/cli_run.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <thread>
#include <vector>

namespace scaleup_verify_cli {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace scaleup::testing::cli;
using Catch::Matchers::Contains;

const std::string lab = std::string(SCALEUP_DATA_DIR) + "/tiny_verify_lab.json";
const std::string tip_speed =
    std::string(SCALEUP_DATA_DIR) + "/tiny_verify_tip_speed_proposal.json";
const std::vector<std::string> tiny = {"--diameter-ratio", "16", "--settle", "0.3 s"};

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// Two replicates at each scale: shared by the sections that read its files.
const fs::path& replicated_run() {
  static const fs::path dir = [] {
    const fs::path d = fresh("verify_cli", "replicated");
    const Run r = run_scaleup(with({"verify", lab, "--scale", "2", "--replicates", "2", "--out",
                                    d.string(), "--json"},
                                   tiny));
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    return d;
  }();
  return dir;
}

void require_finite_numbers(const json& j, const std::string& path) {
  if (j.is_object())
    for (const auto& [k, v] : j.items()) require_finite_numbers(v, path + "." + k);
  else if (j.is_array())
    for (std::size_t i = 0; i < j.size(); ++i) require_finite_numbers(j[i], path);
  else if (j.is_number()) {
    INFO(path);
    REQUIRE(std::isfinite(j.get<double>()));
  }
}

// Well-formed XML (tags nest and close, attributes quoted): enough to catch a broken writer
// without an XML library. Returns the number of <path> elements.
int check_xml_and_count_paths(const std::string& text) {
  std::vector<std::string> open;
  int paths = 0;
  std::size_t i = 0;
  while ((i = text.find('<', i)) != std::string::npos) {
    const std::size_t end = text.find('>', i);
    REQUIRE(end != std::string::npos);
    std::string tag = text.substr(i + 1, end - i - 1);
    i = end + 1;
    if (tag.rfind("?", 0) == 0 || tag.rfind("!", 0) == 0) continue;
    REQUIRE(std::count(tag.begin(), tag.end(), '"') % 2 == 0);
    if (tag[0] == '/') {
      REQUIRE(!open.empty());
      REQUIRE(open.back() == tag.substr(1));
      open.pop_back();
      continue;
    }
    const std::string name = tag.substr(0, tag.find_first_of(" \t\n/"));
    if (name == "path") ++paths;
    if (tag.back() != '/') open.push_back(name);
  }
  REQUIRE(open.empty());
  return paths;
}

void check_files(const fs::path& d) {
  for (const char* f : {"report.json", "report.txt", "rsd.svg", "rsd_vs_time.svg",
                        "rsd_curves_lab.csv", "rsd_curves_plant.csv", "rsd_lab_seed1.csv",
                        "rsd_lab_seed2.csv", "rsd_plant_seed1.csv", "rsd_plant_seed2.csv"})
    CHECK(fs::exists(d / f));
  const json r = json::parse(slurp(d / "report.json"));
  for (const char* key : {"inputs", "design", "groups", "scales", "fidelity", "dem",
                          "particle_size", "verdict", "timings", "versions", "seeds"})
    CHECK(r.contains(key));
  require_finite_numbers(r, "report");
  REQUIRE(r["scales"].size() == 2);
  for (const json& s : r["scales"]) {
    CHECK(s["runs"].size() == 2);
    CHECK(s["seeds"] == json::array({1, 2}));
    CHECK(s["scene"]["particles"].get<long>() > 100);
    CHECK(s["scene"]["particles"].get<long>() < 400);
    CHECK(s["band"]["replicates"] == 2);
    CHECK(s["summary"]["rsd_at_end_of_spray"].is_number());
    const std::string band = s["summary"]["rsd_at_end_of_spray_against_paper"];
    CHECK((band == "within" || band == "above" || band == "below"));
    CHECK(s["summary"].contains("revolutions_to_rsd_0.1"));
  }
  // The same D/d at both scales, so the five groups alone are judged, and the report says so.
  CHECK(r["particle_size"]["diameter_to_particle"][0] == r["particle_size"]["diameter_to_particle"][1]);
  CHECK(r["particle_size"]["finding"].get<std::string>().find("five groups alone") != std::string::npos);
  const std::string words = r["verdict"]["words"];
  CHECK((words == "collapse" || words == "no collapse"));
  CHECK(r["verdict"]["tolerance_from_replicates"] == true);
  // The design's plant keeps every group: its curves' RMS distance lies within the band
  // (measured: 0.047 against 0.088 in Release; 0.020 against 0.156 and, under the sanitizers,
  // 0.062 against 0.101 with other rounding, which takes the chaotic runs elsewhere). Neither the
  // pointwise distance nor the end figures are asserted: with two runs of 159 spheres each
  // rounding moves them past their band and back (RSD at the spray's end 0.34 against 0.26, band
  // 0.025, in this build); bench/verdicts.sh judges the verdict at a scale that resolves it.
  bool product_same = true;
  for (const json& c : r["verdict"]["criteria"]) {
    if (c["name"] == "curve_rms_distance") CHECK(c["passed"] == true);
    if (c["question"] == "product_same") product_same = product_same && c["passed"].get<bool>();
  }
  CHECK(r["verdict"]["product_same"] == product_same);
  // The verdict in the figures an engineer decides by (lib/rsd scale_up_verdict), each with both
  // scales, its band from the two replicates and the tolerance it was held to.
  const json& v = r["verdict"];
  CHECK(v["collapse"] == (v["process_scales"].get<bool>() && v["product_same"].get<bool>()));
  REQUIRE(v["criteria"].size() == 5);
  bool any_band = false;
  for (const json& c : v["criteria"]) {
    for (const char* key : {"name", "question", "lab", "plant", "difference", "tolerance", "band",
                            "stated_tolerance", "passed", "note"})
      CHECK(c.contains(key));
    CHECK(c["tolerance"].get<double>() >= c["stated_tolerance"].get<double>());
    any_band = any_band || c["band"].get<double>() > 0;
  }
  CHECK(any_band);
  CHECK_THAT(v["band_source"].get<std::string>(), Contains("2 (lab) and 2 (plant) replicate runs"));
  // Spray ends after two revolutions: the window opens at a quarter of it.
  CHECK(v["window"]["from_revolution"].get<double>() == Approx(0.5).epsilon(0.05));
  CHECK(v["options"]["target_rsd"] == 0.1);
  const std::string text = slurp(d / "report.txt");
  CHECK(text.find("verdict: ") != std::string::npos);
  CHECK(text.find("particle size: both scales at D/d 16") != std::string::npos);
  CHECK(text.find("rsd_at_end_of_spray") != std::string::npos);
  CHECK(text.find("is the product the same") != std::string::npos);
}

void check_plots(const fs::path& d) {
  for (const char* f : {"rsd.svg", "rsd_vs_time.svg"}) {
    INFO(f);
    const std::string svg = slurp(d / f);
    CHECK(check_xml_and_count_paths(svg) == 2);  // lab and plant
    CHECK(svg.find("class=\"band\"") != std::string::npos);  // replicate bands
    CHECK(svg.find("RSD = 0.1") != std::string::npos);
    if (std::string(f) == "rsd.svg") CHECK(svg.find("verdict window") != std::string::npos);
    CHECK(svg.find("nan") == std::string::npos);
  }
  CHECK(slurp(d / "rsd.svg").find("Drum revolutions (-)") != std::string::npos);
  CHECK(slurp(d / "rsd_vs_time.svg").find("Rotation time (s)") != std::string::npos);
}

// The wrong rule of issue 17 on the tiny case: wall tip speed and spray time kept, so Fr halves,
// C_Q doubles and the plant sprays over half the lab's revolutions. Its RSD falls twice as fast in
// revolutions: the curves part far beyond their replicate band (measured: 0.32 against a tolerance
// of 0.05 with two runs per scale).
TEST_CASE("a proposal that breaks Fr and C_Q is reported with its broken groups and fails to scale",
          "[verify]") {
  const fs::path d = fresh("verify_cli", "broken");
  const Run r = run_scaleup(with({"verify", tip_speed, "--out", d.string(), "--json",
                                  "--replicates", "2", "--droplet-replicates", "2"},
                                 tiny));
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const json summary = json::parse(r.out);
  const json report = json::parse(slurp(d / "report.json"));
  CHECK(report["inputs"]["mode"] == "proposal");
  const json& groups = report["broken_groups"];
  for (const char* group : {"froude", "flow_rate_number"})
    CHECK(std::find(groups.begin(), groups.end(), group) != groups.end());
  CHECK(summary["broken_groups"] == groups);
  const json& v = report["verdict"];
  CHECK(v["collapse"] == false);
  CHECK(v["process_scales"] == false);
  CHECK_THAT(v["reason"].get<std::string>(), Contains("decided by curve_max_distance"));
  CHECK(v["criteria"][0]["difference"].get<double>() > 3 * v["criteria"][0]["tolerance"].get<double>());
  const double plant_rpm = report["scales"][1]["scene"]["speed_rpm"];
  CHECK(plant_rpm == Approx(10.0).epsilon(1e-6));
  // Two fillings, each with two droplet seeds over its recorded flow: the band covers both
  // sources, and each scale's spread is split between them.
  CHECK_THAT(v["band_source"].get<std::string>(), Contains("both sources"));
  for (const json& s : report["scales"]) {
    REQUIRE(s["runs"].size() == 4);
    CHECK(s["seeds"] == json::array({1, 2, 1, 2}));
    std::set<std::uint64_t> droplet_seeds;
    for (const json& run : s["runs"]) droplet_seeds.insert(run["droplet_seed"].get<std::uint64_t>());
    CHECK(droplet_seeds.size() == 4);
    const json& split = s["spread_sources"];
    CHECK(split["mechanics_runs"] == 2);
    CHECK(split["droplet_replicates"] == 2);
    CHECK(split["droplet_sd"].get<double>() > 0.0);
    CHECK(split["mechanics_share"].get<double>() >= 0.0);
    CHECK(split["mechanics_share"].get<double>() <= 1.0);
  }
  CHECK(slurp(d / "report.txt").find("% of the variance from the mechanics") != std::string::npos);
  // A finished batch resumed: every run, droplet replicates included, is read back, not rerun.
  const Run again = run_scaleup({"verify", "--resume", d.string(), "--json"});
  INFO(again.err);
  REQUIRE(again.exit_code == 0);
  const json resumed = json::parse(slurp(d / "report.json"));
  for (int s = 0; s < 2; ++s)
    for (int k = 0; k < 4; ++k)
      CHECK(resumed["scales"][s]["runs"][k]["curve"] == report["scales"][s]["runs"][k]["curve"]);
}

// Seed 1 of `replicated`'s runs, interrupted by a real SIGINT once both scales have checkpointed
// and resumed: the same curves, bit for bit.
void check_sigint_resume(const fs::path& replicated) {
  const fs::path d = fresh("verify_cli", "interrupted");
  const std::string command =
      command_line(with({"verify", lab, "--scale", "2", "--replicates", "1", "--out", d.string(),
                         "--checkpoint-every", "0.2 s"},
                        tiny)) +
      " >" + quoted(d.string() + ".out") + " 2>" + quoted(d.string() + ".err");
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Interrupt once both runs have written a periodic checkpoint, i.e. well inside the rotation.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline &&
         !(fs::exists(d / "checkpoints/lab_seed1.state.json") &&
           fs::exists(d / "checkpoints/plant_seed1.state.json")))
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  INFO(slurp(d.string() + ".err"));
  REQUIRE(WIFEXITED(status));
  REQUIRE(WEXITSTATUS(status) == 130);
  CHECK(!fs::exists(d / "report.json"));

  const Run resumed = run_scaleup({"verify", "--resume", d.string(), "--json"});
  INFO(resumed.err);
  REQUIRE(resumed.exit_code == 0);
  const json a = json::parse(slurp(d / "report.json"));
  const json b = json::parse(slurp(replicated / "report.json"));
  CHECK(a["timings"]["resumed"] == true);
  for (int s = 0; s < 2; ++s) {
    INFO("scale " << s);
    // Seed 1 of the replicated run is the same run: bit-identical curves and summaries.
    CHECK(a["scales"][s]["runs"][0]["curve"] == b["scales"][s]["runs"][0]["curve"]);
    CHECK(a["scales"][s]["runs"][0]["rsd_at_end_of_spray"] ==
          b["scales"][s]["runs"][0]["rsd_at_end_of_spray"]);
    CHECK(a["scales"][s]["runs"][0]["steps"] == b["scales"][s]["runs"][0]["steps"]);
  }
}

TEST_CASE("verify with replicates: every file, plots that parse, and a SIGINT resume that reproduces it",
          "[verify]") {
  const fs::path& d = replicated_run();
  SECTION("every file, with the documented keys and finite numbers") { check_files(d); }
  SECTION("plots that parse as XML and hold one path per curve") { check_plots(d); }
  SECTION("stopped by SIGINT, it resumes to the curves of the uninterrupted run") {
    check_sigint_resume(d);
  }
}

TEST_CASE("verify refuses bad input with one line, exit 2 and nothing on stdout", "[verify]") {
  const std::vector<std::vector<std::string>> cases = {
      {"verify", lab, "--scale", "2", "--geometry", "cube", "--out", "x"},
      {"verify", lab, "--out", "x"},
      {"verify", lab, "--scale", "2", "--particle-diameter", "5 mm", "--diameter-ratio", "10"},
      {"verify", tip_speed, "--scale", "2", "--out", "x"},
      {"verify", lab, "--scale", "2", "--particle-diameter", "9 cm", "--out", "x"},
  };
  for (const auto& args : cases) {
    const Run r = run_scaleup(args);
    INFO(args[3] + " " + r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.out.empty());
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  }
  // The dem block is read key by key: a typo is refused by name.
  const fs::path bad = fresh("verify_cli", "bad_dem").string() + ".json";
  json input = json::parse(slurp(lab));
  input["dem"] = {{"particle", {{"restitutoin", 0.5}}}};
  std::ofstream(bad) << input.dump();
  const Run r = run_scaleup({"verify", bad.string(), "--scale", "2", "--dry-run"});
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("dem.particle.restitutoin") != std::string::npos);
}

TEST_CASE("verify records its fidelity knobs and replays the steady flow", "[verify][replay]") {
  const fs::path d = fresh("verify_cli", "knobs");
  const Run r = run_scaleup(with({"verify", lab, "--scale", "2", "--out", d.string(), "--json",
                                  "--replicates", "1", "--replay", "1", "--shear-modulus-scale", "0.5",
                                  "--rayleigh-fraction", "0.3", "--extra-revolutions", "5"},
                                 tiny));
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const json report = json::parse(slurp(d / "report.json"));
  const json& f = report["fidelity"];
  CHECK(f["replay_revolutions"] == 1.0);
  CHECK(f["shear_modulus_scale"] == 0.5);
  CHECK(f["rayleigh_fraction"] == 0.3);
  for (const json& s : report["scales"]) {
    INFO(s["name"]);
    CHECK(s["scene"]["mass_follows_liquid"] == false);
    const json& replay = s["runs"][0]["replay"];
    CHECK(replay["phase"] == "replaying");
    CHECK(replay["boundaries"].get<int>() >= 1);
  }
  CHECK(slurp(d / "report.txt").find("replay 1 rev recorded") != std::string::npos);
  // Softer contacts lengthen the step as G^-1/2 (Rayleigh time ~ sqrt(rho / G)): 0.3 / (the
  // default fraction) x sqrt(2) times the default run's step, as its dry run plans it.
  const Run plain = run_scaleup(with({"verify", lab, "--scale", "2", "--dry-run"}, tiny));
  REQUIRE(plain.exit_code == 0);
  const json plan = json::parse(plain.out);
  const double fraction = plan["fidelity"]["rayleigh_fraction"];
  for (int i = 0; i < 2; ++i)
    CHECK(report["scales"][i]["scene"]["time_step_s"].get<double>() ==
          Approx(0.3 / fraction * std::sqrt(2.0) * plan["time_step_s"][i].get<double>())
              .epsilon(1e-9));
}

TEST_CASE("verify --geometry full simulates the whole drum with end walls", "[verify]") {
  const fs::path d = fresh("verify_cli", "full");
  const Run r = run_scaleup({"verify", lab, "--scale", "2", "--geometry", "full", "--replicates",
                             "1", "--diameter-ratio", "10", "--settle", "0.3 s",
                             "--extra-revolutions", "0.3", "--out", d.string(), "--json"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const json report = json::parse(slurp(d / "report.json"));
  CHECK(report["fidelity"]["geometry"] == "full");
  for (const json& s : report["scales"]) {
    INFO(s["name"]);
    CHECK(s["scene"]["axial_boundary"] == "walls");
    CHECK(s["scene"]["load_fraction"] == 1.0);
    // The whole drum's load and spray: the spray ends at the design's revolutions M Omega / Q.
    CHECK(s["summary"]["spray_end_revolutions"].get<double>() ==
          Approx(s["scene"]["spray_end_revolutions"].get<double>()).epsilon(0.02));
  }
}

TEST_CASE("verify refuses bad fidelity knobs by name", "[verify]") {
  const std::vector<std::vector<std::string>> cases = {
      {"--replay", "forever"}, {"--replay", "0"},  {"--shear-modulus-scale", "2"},
      {"--shear-modulus-scale", "-1"}, {"--rayleigh-fraction", "0.9"},
      {"--slice-width-factor", "0"}};
  for (const auto& c : cases) {
    const Run r = run_scaleup({"verify", lab, "--scale", "2", "--dry-run", c[0], c[1]});
    INFO(c[0] + " " + c[1] + ": " + r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.err.find(c[0].substr(2)) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  }
}

TEST_CASE("verify --dry-run plans without running", "[verify]") {
  const Run r = run_scaleup({"verify", lab, "--scale", "2", "--dry-run"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const json plan = json::parse(r.out);
  CHECK(plan["runs"] == 4);  // two fillings per scale by default
  CHECK(plan["time_step_s"].size() == 2);
  // Droplet replicates replay their base's recording: they add runs, not planned mechanics.
  const Run d = run_scaleup({"verify", lab, "--scale", "2", "--dry-run", "--droplet-replicates", "3"});
  REQUIRE(d.exit_code == 0);
  const json with_droplets = json::parse(d.out);
  CHECK(with_droplets["runs"] == 12);
  CHECK(with_droplets["planned_particle_steps"] == plan["planned_particle_steps"]);
  CHECK(plan["fidelity"].contains("rayleigh_fraction"));
  CHECK(plan["planned_particle_steps"].get<double>() > 0);
  CHECK(plan["eta_estimate_s"].get<double>() > 0);
}

}  // namespace scaleup_verify_cli
