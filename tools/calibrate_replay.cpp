#include "calibrate_replay.hpp"

#include "scaleup/scaling.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <stdexcept>

namespace scaleup::cli {

namespace {

double seconds_per_revolution(const dem::Scene& scene) {
  return 2.0 * std::numbers::pi / scene.speed_rad_per_s;
}

Recording described(const dem::Scene& scene, const std::string& path, const dem::Simulation& sim) {
  Recording r;
  r.scene = scene;
  r.path = path;
  r.spray_start_rotation_s = scene.spray->start_delay_s;
  r.run_end_rotation_s = scene.revolutions * seconds_per_revolution(scene);
  r.particles = static_cast<long>(sim.size());
  r.status = sim.replay_status();
  return r;
}

bool replaying(const dem::Simulation& sim) {
  return sim.replay_status().phase == dem::Simulation::ReplayStatus::Phase::replaying;
}

}  // namespace

dem::Scene calibration_scene(dem::Scene scene) {
  if (!scene.replay || !scene.spray || !scene.liquid || !(scene.speed_rad_per_s > 0.0))
    throw std::logic_error("calibration_scene: needs a turning drum, spray, liquid and replay");
  const double delay_rev =
      scene.replay->max_wait_revolutions + scene.replay->record_revolutions + 0.1;
  scene.spray->start_delay_s = delay_rev * seconds_per_revolution(scene);
  scene.revolutions += delay_rev;
  return scene;
}

Recording record_replay(const dem::Scene& scene, const std::string& path, int threads) {
  if (std::filesystem::exists(path)) {
    try {
      dem::Simulation earlier = dem::Simulation::load_checkpoint(scene, path);
      if (replaying(earlier) && earlier.liquid_sprayed_kg() == 0.0) {
        Recording r = described(scene, path, earlier);
        r.reused = true;
        return r;
      }
    } catch (const InputError& e) {
      std::fprintf(stderr, "scaleup calibrate: recording again: %s\n", e.what());
    }
  }
  const auto start = std::chrono::steady_clock::now();
  dem::Simulation sim(scene);
  if (threads > 0) sim.set_threads(threads);
  sim.settle();
  // The replay begins by max_wait + record revolutions at the latest, before the spray starts.
  const long chunk = 200;
  while (!replaying(sim)) {
    if (sim.rotation_time_s() >= scene.spray->start_delay_s)
      throw std::logic_error("record_replay: the spray started before the replay");
    sim.step(chunk);
  }
  if (sim.liquid_sprayed_kg() != 0.0)
    throw std::logic_error("record_replay: liquid landed before the replay began");
  sim.save_checkpoint(path);
  Recording r = described(scene, path, sim);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

std::vector<std::vector<double>> replay_samples(const Recording& recording, double kappa,
                                                std::uint64_t droplet_seed,
                                                const std::vector<double>& times_since_spray_s) {
  dem::Simulation sim = dem::Simulation::load_checkpoint(recording.scene, recording.path);
  sim.set_threads(1);  // the candidates run side by side, one per core
  sim.set_transfer_coefficient(kappa);
  sim.reseed_droplets(droplet_seed);
  const double dt = sim.time_step().time_step_s;
  std::vector<std::vector<double>> out;
  out.reserve(times_since_spray_s.size());
  for (double t : times_since_spray_s) {
    const double target = recording.spray_start_rotation_s + t;
    if (target > recording.run_end_rotation_s * (1 + 1e-9))
      throw std::logic_error("replay_samples: a time after the end of the run");
    const long steps = std::lround((target - sim.rotation_time_s()) / dt);
    if (steps > 0) sim.step(steps);
    out.push_back(dem::water_contents(sim, dem::SamplingMode::experiment));
  }
  return out;
}

}  // namespace scaleup::cli
