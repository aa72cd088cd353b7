// Both scales of a design run and judged (Secs. 4.3, 5.1): the scenes of each filling seed, the
// droplet replicates that replay each filling's flow, the runs over the cores, and the verdict.
#include "scaleup/verify.hpp"

#include <algorithm>
#include <string>
#include <thread>
#include <utility>

namespace scaleup::verify {

namespace {

// Droplet replicate d of the mechanics run with filling seed `seed`: its own stream, apart from
// every other run's (the filling seeds of a verify are small consecutive numbers).
std::uint64_t droplet_seed(std::uint64_t seed, int d) {
  return seed * 1000003ULL + static_cast<std::uint64_t>(d) + 1;
}

void check_request(const VerifyRequest& r) {
  if (r.fillings < 1)
    throw InputError("fillings = " + std::to_string(r.fillings) + ": at least one per scale");
  if (r.droplet_seeds < 1)
    throw InputError("droplet_seeds = " + std::to_string(r.droplet_seeds) + ": at least one");
  if (r.cores < 0) throw InputError("cores = " + std::to_string(r.cores) + ": 0 (all) or more");
}

}  // namespace

VerifyPlan plan_verify(const VerifyRequest& request) {
  check_request(request);
  VerifyPlan plan;
  plan.scales.resize(2);
  std::vector<std::uint64_t> filling_seed_of_job;
  const std::string dir = request.work_dir.empty() ? "" : request.work_dir + "/";
  // The mechanics runs first, then their droplet replicates, which start from their forks.
  for (int i = 0; i < 2; ++i) {
    ScaleRuns& s = plan.scales[i];
    s.name = i == 0 ? "lab" : "plant";
    for (int k = 0; k < request.fillings; ++k) {
      const std::uint64_t seed = request.seed + static_cast<std::uint64_t>(k);
      dem::DrumScene b = dem::scene_for_drum(i == 0 ? request.lab : request.plant,
                                             request.fidelity, request.model, seed);
      RunJob job;
      job.label = s.name + " seed " + std::to_string(seed);
      job.scene = b.scene;
      job.sample_every = {Interval::Unit::revolutions,
                          b.scene.revolutions / request.fidelity.samples_per_run};
      if (!dir.empty()) job.checkpoint_prefix = dir + s.name + "_seed" + std::to_string(seed);
      if (request.droplet_seeds > 1) {
        job.fork_path = job.checkpoint_prefix + "_fork";
        job.recast_seed = droplet_seed(seed, 0);
      }
      plan.jobs.push_back(job);
      plan.scale_of_job.push_back(i);
      filling_seed_of_job.push_back(seed);
      s.seeds.push_back(seed);
      s.droplet_seeds.push_back(job.recast_seed);
      if (k == 0) s.built = std::move(b);
    }
  }
  const std::size_t mechanics_runs = plan.jobs.size();
  for (std::size_t base = 0; base < mechanics_runs; ++base)
    for (int d = 1; d < request.droplet_seeds; ++d) {
      RunJob job = plan.jobs[base];
      job.label += " droplets " + std::to_string(d);
      job.checkpoint_prefix += "_droplets" + std::to_string(d);
      job.fork_path.clear();
      job.base_job = static_cast<int>(base);
      job.recast_seed = droplet_seed(filling_seed_of_job[base], d);
      plan.jobs.push_back(job);
      plan.scale_of_job.push_back(plan.scale_of_job[base]);
      ScaleRuns& s = plan.scales[plan.scale_of_job[base]];
      s.seeds.push_back(filling_seed_of_job[base]);
      s.droplet_seeds.push_back(job.recast_seed);
    }
  const int cores = request.cores > 0
                        ? request.cores
                        : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  plan.runs = plan_runs(plan.jobs, cores);
  return plan;
}

VerifyResult run_plan(VerifyPlan plan, const VerifyRequest& request) {
  if (request.droplet_seeds > 1 && request.work_dir.empty())
    throw InputError("work_dir: droplet replicates start from a saved state; give a folder");
  std::vector<RunResult> results = run_jobs(plan.jobs, plan.runs, request.batch);
  VerifyResult out;
  out.scales = std::move(plan.scales);
  // Each scale's runs in the order of its seeds (mechanics runs, then droplet replicates).
  for (std::size_t j = 0; j < results.size(); ++j)
    out.scales[plan.scale_of_job[j]].runs.push_back(std::move(results[j]));
  out.analysis = analyse_scales(out.scales, request.verdict);
  return out;
}

VerifyResult verify_scale_up(const VerifyRequest& request) {
  return run_plan(plan_verify(request), request);
}

}  // namespace scaleup::verify
