// What each skip of unused work saves (issue 6): the same scene from the same settled bed, run
// with the skip (Scene::skip, the default) and without it (the general path, the term present
// and doing nothing), alternating, best of the rounds; and whether the two end bit-identical.
//   cmake --build build --target bench && ./build/bench/bench_skips [steps] [particles] [rounds]
// One thread: the ratios are of the work itself, not of how well it parallelises.
#include "scaleup/dem.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

using namespace scaleup::dem;

namespace {

// Table 3's small slice (10 cm, periodic, 2.5 mm, 12.7 rpm), shortened to `particles`.
Scene slice(long particles) {
  Scene s;
  s.drum_diameter_m = 0.10;
  s.drum_length_m = 0.04 * particles / 8000.0;
  s.axial_boundary = AxialBoundary::periodic;
  s.speed_rad_per_s = 12.7 * 2.0 * M_PI / 60.0;
  s.particle_size.mean_m = 2.5e-3;
  s.particle_count = particles;
  s.settle_max_s = 0.5;
  return s;
}

// A bed settled and turning for 0.2 s.
std::vector<ParticleState> rolling_bed(const Scene& s) {
  Simulation sim(s);
  sim.settle();
  sim.step(static_cast<long>(0.2 / sim.time_step().time_step_s));
  std::vector<ParticleState> out(sim.size());
  for (std::size_t i = 0; i < sim.size(); ++i) {
    out[i].position = sim.positions()[i];
    out[i].velocity = sim.velocities()[i];
    out[i].angular_velocity = sim.angular_velocities()[i];
    out[i].radius_m = sim.radii()[i];
  }
  return out;
}

struct Run {
  double seconds;
  std::vector<double> state;  // positions, velocities, spins, liquid: what is compared
};

Run run(const Scene& s, const std::vector<ParticleState>& start, long steps) {
  Simulation sim(s, start);
  sim.set_threads(1);
  const auto a = std::chrono::steady_clock::now();
  sim.step(steps);
  Run r{std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count(), {}};
  for (auto span : {sim.positions(), sim.velocities(), sim.angular_velocities()})
    for (const Vec3& v : span) r.state.insert(r.state.end(), v.data(), v.data() + 3);
  for (double kg : sim.liquid_kg()) r.state.push_back(kg);
  return r;
}

// One start for every case (settled with Table 1 material): the cases differ only in the terms
// they use, and a start is just an initial condition for each.
std::vector<ParticleState> start;

void compare(const char* name, const Scene& base, const std::function<void(SkipUnused&)>& general,
             long steps, int rounds) {
  Scene off = base;
  general(off.skip);
  double best_on = 1e300, best_off = 1e300;
  Run on_run, off_run;
  for (int k = 0; k < rounds; ++k) {
    on_run = run(base, start, steps);
    off_run = run(off, start, steps);
    best_on = std::min(best_on, on_run.seconds);
    best_off = std::min(best_off, off_run.seconds);
  }
  const bool bits = on_run.state.size() == off_run.state.size() &&
                    std::memcmp(on_run.state.data(), off_run.state.data(),
                                on_run.state.size() * sizeof(double)) == 0;
  double diff = 0.0;
  for (std::size_t i = 0; i < on_run.state.size(); ++i)
    diff = std::max(diff, std::abs(on_run.state[i] - off_run.state[i]));
  const double rate = static_cast<double>(steps) * start.size() / best_on / 1e6;
  std::printf("%-44s skip %6.2f s  general %6.2f s  speed-up %.3fx  (%.2f M p-steps/s)  %s",
              name, best_on, best_off, best_off / best_on, rate,
              bits ? "bit-identical" : "DIFFERENT");
  if (!bits) std::printf(" (max |difference| %.3g)", diff);
  std::printf("\n");
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const long steps = argc > 1 ? std::atol(argv[1]) : 2000;
  const long particles = argc > 2 ? std::atol(argv[2]) : 4000;
  const int rounds = argc > 3 ? std::atoi(argv[3]) : 3;
  std::printf("Table 3 small slice cut to %ld particles (W scaled), %ld steps from a turning bed, "
              "1 thread, best of %d alternating rounds\n",
              particles, steps, rounds);
  start = rolling_bed(slice(particles));

  // Table 1 material, periodic: the general path tests end walls placed at -+infinity.
  compare("end walls, periodic slice", slice(particles),
          [](SkipUnused& k) { k.end_walls = false; }, steps, rounds);

  Scene no_rolling = slice(particles);
  no_rolling.particle.rolling_friction = no_rolling.wall.rolling_friction = 0.0;
  compare("rolling term, mu_r = 0 (type A)", no_rolling,
          [](SkipUnused& k) { k.rolling = false; }, steps, rounds);
  no_rolling.rolling_model = RollingModel::cdt;
  compare("rolling term, mu_r = 0 (cdt)", no_rolling,
          [](SkipUnused& k) { k.rolling = false; }, steps, rounds);

  Scene smooth = no_rolling;
  smooth.rolling_model = RollingModel::epsd_type_a;
  smooth.particle.static_friction = smooth.wall.static_friction = 0.0;
  compare("tangential history, mu_s = 0 (and mu_r = 0)", smooth,
          [](SkipUnused& k) { k.friction = false; }, steps, rounds);

  // Liquid model with the spray not yet started: the transfer pass has nothing to move.
  Scene wet = slice(particles);
  wet.liquid = LiquidModel{};
  wet.spray = SprayModel{};
  wet.spray->nozzles.push_back(Nozzle{0.5 * wet.drum_length_m, 0.0, 0.02});
  wet.spray->start_delay_s = 1e3;
  compare("liquid transfer, before the spray", wet,
          [](SkipUnused& k) { k.liquid = false; }, steps, rounds);

  Scene all_off = slice(particles);
  all_off.particle.rolling_friction = all_off.wall.rolling_friction = 0.0;
  all_off.particle.static_friction = all_off.wall.static_friction = 0.0;
  all_off.liquid = wet.liquid;
  all_off.spray = wet.spray;
  compare("all four, mu_s = mu_r = 0, dry so far", all_off, [](SkipUnused& k) { k = {false, false, false, false}; },
          steps, rounds);
  return 0;
}
