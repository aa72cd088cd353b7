// verify::run_jobs (lib/verify/src/batch.cpp) when a guard stops one of its runs: by default the
// batch stops and throws that run's error; with guard_stops_run_only the other runs finish and the
// stopped one says why (what `scaleup bench fidelity` needs for a setting at the edge of
// stability, which would otherwise cost every other setting's result).
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "scaleup/dem.hpp"
#include "scaleup/scaling.hpp"
#include "scaleup/verify.hpp"

#include <string>
#include <vector>

namespace scaleup_verify_batch {

using namespace scaleup;
using nlohmann::json;

const std::string lab_file = std::string(SCALEUP_DATA_DIR) + "/tiny_verify_lab.json";

// Two short runs of the tiny lab slice (D/d 16); the first with five times the default time
// step and the bound that refuses it switched off, so that it overlaps past the guard.
std::vector<verify::RunJob> one_unstable_job() {
  json dem_block;
  const json input = dem::without_dem_block(read_json_file(lab_file), dem_block);
  const DrumSetting lab = read_drum_setting(input);
  dem::Fidelity f;
  f.diameter_ratio = 16.0;
  f.settle_max_s = 0.3;
  f.replay_revolutions.reset();
  const dem::ModelSettings model = dem::read_model_settings(dem_block);
  std::vector<verify::RunJob> jobs(2);
  for (int k = 0; k < 2; ++k) {
    jobs[k].label = "tiny lab " + std::to_string(k);
    jobs[k].scene = dem::scene_for_drum(lab, f, model, 1).scene;
    jobs[k].scene.revolutions = 0.5;
    jobs[k].sample_every = {verify::Interval::Unit::revolutions, 0.1};
  }
  jobs[0].scene.rayleigh_fraction = 1.0;
  jobs[0].scene.enforce_time_step_bound = false;
  return jobs;
}

TEST_CASE("a guard that stops one run stops the batch unless told to stop only that run",
          "[verify][batch]") {
  const std::vector<verify::RunJob> jobs = one_unstable_job();
  const verify::RunPlan plan = verify::plan_runs(jobs, 2);

  verify::BatchOptions stop_all;
  CHECK_THROWS_AS(verify::run_jobs(jobs, plan, stop_all), dem::GuardTripped);

  verify::BatchOptions keep_going;
  keep_going.guard_stops_run_only = true;
  const std::vector<verify::RunResult> r = verify::run_jobs(jobs, plan, keep_going);
  REQUIRE(r.size() == 2);
  REQUIRE(r[0].stopped_by_guard.has_value());
  CHECK_THAT(*r[0].stopped_by_guard, Catch::Contains("overlap") || Catch::Contains("guard"));
  CHECK(r[0].summary.is_null());
  CHECK_FALSE(r[1].stopped_by_guard.has_value());
  CHECK(r[1].summary.value("revolutions", 0.0) == Approx(0.5));
}

TEST_CASE("a stop request ends a run that has no checkpoint, saving nothing", "[verify][batch]") {
  // bench fidelity's runs have no checkpoint path; a signal must still end them (and a failed run
  // in run_jobs the others), not wait for every run to finish.
  std::vector<verify::RunJob> jobs = one_unstable_job();
  verify::RunOptions run;
  run.threads = 1;
  int asked = 0;
  run.checkpoint.stop_requested = [&asked] { return ++asked > 1; };
  CHECK_THROWS_AS(verify::run_scene(jobs[1].scene, run), verify::RunInterrupted);
  CHECK(asked == 2);
}

}  // namespace scaleup_verify_batch
