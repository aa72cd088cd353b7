// What replay (issue 6) saves: wall time per step of the mechanics (while waiting for steady
// flow and while recording) against wall time per replayed step, and the recording's size, on
// a spraying slice.
//   cmake --build build --target bench && ./build/bench/bench_replay [particles]
#include "scaleup/dem.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

using namespace scaleup::dem;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  Scene s;
  s.drum_diameter_m = 0.10;
  s.drum_length_m = 0.03;
  s.speed_rad_per_s = 30.0 * 2.0 * M_PI / 60.0;
  s.particle_size.mean_m = 4e-3;
  s.particle_count = argc > 1 ? std::atol(argv[1]) : 1200;
  s.settle_max_s = 0.4;
  LiquidModel liquid;
  liquid.mass_follows_liquid = false;
  s.liquid = liquid;
  SprayModel spray;
  spray.flow_rate_m3_per_s = 0.5e-3 / 3600.0;  // slow: the spray outlasts the benchmark
  spray.nozzles = {Nozzle{0.015, 0.0, 0.03}};
  s.spray = spray;
  ReplaySettings replay;
  replay.record_revolutions = 1.0;
  replay.max_wait_revolutions = 3.0;
  s.replay = replay;
  Simulation sim(s);
  sim.set_threads(1);
  sim.settle();
  const long per_revolution =
      std::lround(2.0 * M_PI / s.speed_rad_per_s / sim.time_step().time_step_s);
  using Phase = Simulation::ReplayStatus::Phase;
  double mechanics_s = 0, replay_s = 0;
  long mechanics_steps = 0, replay_steps = 0;
  const long chunk = per_revolution / 50;
  while (replay_steps < 3 * per_revolution) {
    const bool replaying = sim.replay_status().phase == Phase::replaying;
    const auto t0 = Clock::now();
    sim.step(chunk);
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    (replaying ? replay_s : mechanics_s) += wall;
    (replaying ? replay_steps : mechanics_steps) += chunk;
    if (sim.revolutions() > 20) break;
  }
  const Simulation::ReplayStatus r = sim.replay_status();
  const double mech_us = 1e6 * mechanics_s / mechanics_steps;
  const double replay_us = replay_steps > 0 ? 1e6 * replay_s / replay_steps : 0;
  std::printf("particles %zu, dt %.3e s, %ld steps per revolution, 1 thread\n", sim.size(),
              sim.time_step().time_step_s, per_revolution);
  std::printf("recorded from %.2f rev (steady %s), %ld steps, %ld contact events, %ld droplets, "
              "%.2f MiB (%.2f MiB per revolution per 1000 particles)\n",
              r.recording_start_revolutions, r.steady_detected ? "yes" : "no", r.recorded_steps,
              r.contact_events, r.droplet_hits, r.recording_mib,
              r.recording_mib / s.replay->record_revolutions / (sim.size() / 1000.0));
  std::printf("mechanics %.2f us/step (%ld steps), replay %.3f us/step (%ld steps): %.0fx "
              "cheaper; mean match distance %.2f d over %ld boundaries\n",
              mech_us, mechanics_steps, replay_us, replay_steps,
              replay_us > 0 ? mech_us / replay_us : 0.0,
              r.mean_match_distance_m / s.particle_size.mean_m, r.boundaries);
  return 0;
}
