// lib/verify from C++, without the command line (issue 17, item 6): a lab case read, its plant
// designed by lib/scaling, both scales run and judged by verify_scale_up. `scaleup verify` is a
// thin layer over the same call, so on the same case it reports the same curves and criteria,
// number for number (runs are bit-identical for any thread count).
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cli/cli_run.hpp"
#include "scaleup/dem.hpp"
#include "scaleup/scaling.hpp"
#include "scaleup/verify.hpp"

#include <cmath>
#include <string>

namespace scaleup_verify_library {

using namespace scaleup;
using nlohmann::json;
namespace cli = scaleup::testing::cli;

const std::string lab_file = std::string(SCALEUP_DATA_DIR) + "/tiny_verify_lab.json";

// The tiny case of tests/cli/test_verify_cli.cpp (about 160 spheres per slice), plant at 2x.
verify::VerifyRequest tiny_request() {
  json dem_block;
  const json input = dem::without_dem_block(read_json_file(lab_file), dem_block);
  verify::VerifyRequest r;
  r.lab = read_drum_setting(input);
  PlantRequest plant;
  plant.scale = 2.0;
  r.plant = design_plant(r.lab, plant).plant;
  r.model = dem::read_model_settings(dem_block);
  r.fidelity.diameter_ratio = 16.0;
  r.fidelity.settle_max_s = 0.3;
  r.fillings = 1;
  r.cores = 2;
  return r;
}

TEST_CASE("verify_scale_up runs both scales of a design and judges them as scaleup verify does") {
  const verify::VerifyResult result = verify::verify_scale_up(tiny_request());
  REQUIRE(result.scales.size() == 2);
  for (const verify::ScaleRuns& s : result.scales) {
    REQUIRE(s.runs.size() == 1);
    CHECK(s.runs[0].liquid.all.size() > 10);
  }
  CHECK(result.scales[1].built.scene.drum_diameter_m ==
        Approx(2 * result.scales[0].built.scene.drum_diameter_m));
  REQUIRE(result.analysis.verdict.has_value());
  const rsd::ScaleUpVerdict& v = *result.analysis.verdict;
  CHECK_FALSE(v.criteria.empty());
  CHECK(result.collapse() == v.collapse);
  const json& mine = result.analysis.report;
  CHECK(mine["verdict"]["collapse"] == v.collapse);

  const auto dir = cli::fresh("verify_library", "cli");
  const cli::Run run = cli::run_scaleup({"verify", lab_file, "--scale", "2", "--replicates", "1",
                                         "--diameter-ratio", "16", "--settle", "0.3 s", "--cores",
                                         "2", "--out", dir.string(), "--json"});
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  const json theirs = json::parse(cli::slurp(dir / "report.json"));
  CHECK(theirs["verdict"]["criteria"] == mine["verdict"]["criteria"]);
  CHECK(theirs["verdict"]["collapse"] == mine["verdict"]["collapse"]);
  for (std::size_t i = 0; i < 2; ++i) {
    CHECK(theirs["scales"][i]["runs"][0]["curve"] == mine["scales"][i]["runs"][0]["curve"]);
    CHECK(theirs["scales"][i]["summary"] == mine["scales"][i]["summary"]);
  }
}

TEST_CASE("a verify plan is made without running, and what it cannot run is refused by name") {
  verify::VerifyRequest r = tiny_request();
  r.fillings = 2;
  r.droplet_seeds = 3;
  const verify::VerifyPlan plan = verify::plan_verify(r);
  // 2 scales x 2 fillings of mechanics, then 2 droplet replicates of each, replayed.
  REQUIRE(plan.jobs.size() == 12);
  for (std::size_t j = 0; j < 4; ++j) CHECK(plan.jobs[j].base_job == -1);
  for (std::size_t j = 4; j < 12; ++j) {
    CHECK(plan.jobs[j].base_job == static_cast<int>((j - 4) / 2));
    CHECK(plan.scale_of_job[j] == plan.scale_of_job[plan.jobs[j].base_job]);
  }
  CHECK(plan.scales[0].seeds == std::vector<std::uint64_t>{1, 2, 1, 1, 2, 2});
  CHECK(plan.runs.planned_particle_steps > 0);
  CHECK(plan.runs.particle_steps[4] == 0);  // a replay costs no mechanics
  // Replicates start from their base's saved state, which needs a folder.
  CHECK_THROWS_WITH(verify::run_plan(plan, r), Catch::Matchers::StartsWith("work_dir:"));
  r.fillings = 0;
  CHECK_THROWS_WITH(verify::plan_verify(r), Catch::Matchers::StartsWith("fillings = 0"));
}

TEST_CASE("the report says when the two scales differ in D/d, which the five groups do not keep") {
  using Catch::Matchers::Contains;
  // Coarse-grained to one D/d (within 10 %): the five groups alone are judged.
  CHECK_THAT(verify::particle_size_finding(32.3, 32.3), Contains("five groups alone"));
  CHECK_THAT(verify::particle_size_finding(32.3, 35.0), Contains("at D/d 32.3"));
  // Table 2 at the real size: the plant has twice the lab's D/d, and the measured shift is cited.
  const std::string real = verify::particle_size_finding(32.258, 64.516);
  CHECK_THAT(real, Contains("D/d: lab 32.3, plant 64.5"));
  CHECK_THAT(real, Contains("the plant's is 2 x the lab's"));
  CHECK_THAT(real, Contains("266 to 311 revolutions"));
  CHECK_THAT(real, Contains("--diameter-ratio"));
  // A plant with smaller particles than the lab's (D/d lower) is named the same way.
  CHECK_THAT(verify::particle_size_finding(40.0, 20.0), Contains("0.5 x the lab's"));
}

}  // namespace scaleup_verify_library
