// `scaleup export liggghts` and what a deck cannot hold (issue 15): every part of the scene the
// deck does not carry is named in its header and on stderr, and step counts too large for a deck,
// or an --out folder that cannot be used, are refused with one line and exit 2.
#include "cli/cli_run.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace scaleup_export_limits_cli {

namespace fs = std::filesystem;
using namespace scaleup::testing::cli;

const std::string slice = std::string(SCALEUP_DATA_DIR) + "/scenes/table3_small_slice.json";

fs::path scratch_dir() { return scaleup::testing::cli::scratch_dir("export_limits_cli"); }

fs::path write_scene(const std::string& name, const nlohmann::json& j) {
  const fs::path p = scratch_dir() / name;
  std::ofstream(p) << j.dump(2);
  return p;
}

// The items of the deck header's "Not carried" block, without their "# - ".
std::vector<std::string> omitted_items(const std::string& deck) {
  std::vector<std::string> items;
  std::istringstream lines(deck);
  bool in_block = false;
  for (std::string line; std::getline(lines, line) && line.rfind("#", 0) == 0;) {
    if (line.find("Not carried by this deck") != std::string::npos) in_block = true;
    else if (in_block && line.rfind("# - ", 0) == 0) items.push_back(line.substr(4));
  }
  return items;
}

TEST_CASE("export liggghts: what the deck does not carry is named in its header and on stderr",
          "[export]") {
  nlohmann::json scene = nlohmann::json::parse(slurp(std::string(SCALEUP_DATA_DIR) +
                                                     "/scenes/tiny_spray_slice.json"));
  scene["liquid"]["mass_follows_liquid"] = false;
  scene["replay"] = {{"record_revolutions", 1}};
  scene["particles"]["diameter"] = {
      {"distribution", "normal"}, {"mean", "5 mm"}, {"std", "0.5 mm"}};
  const fs::path dir = scratch_dir() / "lossy";
  const Run r = run_scaleup(
      {"export", "liggghts", write_scene("lossy.json", scene).string(), "--out", dir.string()});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const std::vector<std::string> items = omitted_items(slurp(dir / "in.drum"));
  std::string expected_err;
  for (const std::string& item : items) expected_err += "scaleup: note: in.drum: " + item + "\n";
  CHECK(r.err == expected_err);
  REQUIRE(items.size() == 6);
  CHECK_THAT(items[0], Catch::StartsWith("spray (1 nozzle(s), 3 L/h, 1 mm droplets): not carried"));
  CHECK_THAT(items[1], Catch::StartsWith("liquid (pore volume 0.6 mL/g") &&
                           Catch::Contains("mass_follows_liquid false"));
  CHECK_THAT(items[2], Catch::StartsWith("sampling ("));
  CHECK_THAT(items[3], Catch::StartsWith("replay (record 1 revolution(s)): not carried"));
  CHECK_THAT(items[4], Catch::StartsWith("particles.diameter normal (mean 5 mm, std 0.5 mm)"));
  CHECK_THAT(items[5], Catch::StartsWith("rolling_model epsd_type_a"));

  // A cdt scene without spray: everything carried, nothing said.
  scene = nlohmann::json::parse(slurp(slice));
  scene["rolling_model"] = "cdt";
  const Run plain = run_scaleup({"export", "liggghts", write_scene("plain.json", scene).string(),
                                 "--out", (scratch_dir() / "plain").string()});
  REQUIRE(plain.exit_code == 0);
  CHECK(plain.err.empty());
  CHECK_THAT(slurp(scratch_dir() / "plain" / "in.drum"),
             Catch::Contains("# Every part of the scene is carried by this deck."));
}

TEST_CASE("export liggghts: step counts past 1e12 and unusable --out folders exit 2", "[export]") {
  const fs::path file = scratch_dir() / "a_file";
  std::ofstream(file) << "x";
  const std::string out = (scratch_dir() / "huge").string();
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--out", out, "--revolutions", "1e8"},
       "scaleup: error: --revolutions = 1e8: 2.01e+13 steps, more than the 1e+12 a deck may run\n"},
      {{"--out", out, "--revolutions", "1e300"}, "scaleup: error: --revolutions = "},
      {{"--out", out, "--settle", "1e8 s"},
       "scaleup: error: --settle = 1e8 s: 4.27e+12 steps, more than the 1e+12 a deck may run\n"},
      {{"--out", out, "--dump-every", "1e7 rev"},
       "scaleup: error: --dump-every = 1e7 rev: 2.01e+12 steps, more than the 1e+12 a deck may "
       "run\n"},
      {{"--out", out, "--bench-steps", "2000000000000"}, "scaleup: error: --bench-steps = "},
      {{"--out", file.string()},
       "scaleup: error: --out = " + file.string() + ": exists and is not a directory\n"},
      {{"--out", (file / "sub").string()},
       "scaleup: error: --out = " + (file / "sub").string() + ": " + file.string() +
           " is a file, not a directory\n"},
  };
  for (const auto& [args, message] : cases) {
    std::vector<std::string> all{"export", "liggghts", slice};
    all.insert(all.end(), args.begin(), args.end());
    const Run r = run_scaleup(all);
    INFO(args.back() << ": " << r.err);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Catch::StartsWith(message));
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(r.out.empty());
  }
  CHECK_FALSE(fs::exists(out));
}

}  // namespace scaleup_export_limits_cli
