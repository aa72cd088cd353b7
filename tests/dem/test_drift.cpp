// Long-run drift (issue 6): what must stay conserved over the longest runs the suite affords.
// Errors that a short test cannot see (a secular energy drift of the integrator, a contact the
// neighbour list misses once in a thousand rebuilds, liquid lost to rounding in transfers that
// add up over 10^5 steps) grow with the run, so these runs are as long as the suite allows.
#include "scenes.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

using namespace scaleup::dem;
using namespace scaleup::dem::testing;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

TEST_CASE("drift: an elastic frictionless bed keeps its energy over 10^5 steps", "[dem][drift]") {
  const auto t0 = std::chrono::steady_clock::now();
  Simulation settled(dense_bed());
  settled.settle();
  Scene s = dense_bed();
  s.particle.restitution = 1.0;
  s.particle.static_friction = 0.0;
  s.particle.rolling_friction = 0.0;
  s.wall = s.particle;
  std::vector<ParticleState> ps = state_of(settled);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> stir(0.0, 0.1);
  for (ParticleState& p : ps) p.velocity = Vec3(stir(rng), stir(rng), stir(rng));
  Simulation sim(s, ps);
  const double e0 = mechanical_energy(sim), k0 = sim.kinetic_energy_j();
  const long samples = 200, chunk = 500;
  double fifth[5] = {0, 0, 0, 0, 0}, signed_last = 0;
  for (long k = 1; k <= samples; ++k) {
    sim.step(chunk);
    const double error = (mechanical_energy(sim) - e0) / k0;
    REQUIRE(std::isfinite(error));
    fifth[(k - 1) * 5 / samples] = std::max(fifth[(k - 1) * 5 / samples], std::abs(error));
    signed_last = error;
  }
  INFO("elastic bed: " << sim.size() << " particles, " << sim.steps() << " steps, "
       << sim.time_s() << " s; energy error per fifth " << fifth[0] << " " << fifth[1] << " "
       << fifth[2] << " " << fifth[3] << " " << fifth[4] << " last " << signed_last << "; "
       << seconds_since(t0) << " s wall");
  // Velocity Verlet is symplectic: its energy error stays bounded at O(dt^2) instead of growing
  // with the steps; the bed's chaotic motion moves it about, and a Hertz contact's onset (its
  // force is not smooth at delta = 0) makes it wander. Measured over stirring seeds 11-14, for
  // the scalar and a first vectorised contact loop, the largest error per fifth was 0.53-1.19 %,
  // in the first fifth 0.25-0.45 % (the present loop, seed 11: 1.10 % and 0.43 %). A force that is not conservative (a pair's forces not equal and
  // opposite, a wrong periodic image) or a contact the list misses adds a drift that grows with
  // the run: the bound leaves the wander room, and the second check asks that it not grow.
  CHECK(*std::max_element(fifth, fifth + 5) < 0.02);
  CHECK(fifth[4] < 4.0 * fifth[0]);
}

TEST_CASE("drift: a settled bed in a drum at rest gains no energy", "[dem][drift]") {
  const auto t0 = std::chrono::steady_clock::now();
  Simulation settled(dense_bed());
  settled.settle();
  Simulation sim(dense_bed(), state_of(settled));
  const double e0 = mechanical_energy(sim);
  const double mgd = sim.masses()[0] * 9.81 * table1_diameter_m;
  double gain = -INFINITY, kinetic = 0.0;
  for (int k = 1; k <= 100; ++k) {
    sim.step(500);
    gain = std::max(gain, mechanical_energy(sim) - e0);
    kinetic = std::max(kinetic, sim.kinetic_energy_j());
  }
  INFO("bed at rest: " << sim.steps() << " steps, " << sim.time_s() << " s; largest gain "
       << gain / (mgd * sim.size()) << " m g d per particle, largest kinetic "
       << kinetic / (mgd * sim.size()) << "; " << seconds_since(t0) << " s wall");
  // Contacts only take energy (damping, sliding) or store it in tangential springs, which start
  // empty here: kinetic + gravitational + normal elastic energy can only fall (measured: by
  // 9e-4 m g d per particle while the bed, which lost its tangential history, readjusts). A gain
  // above rounding would be energy made by the integrator.
  CHECK(gain < 1e-9 * std::abs(e0));
  // And the bed stays settled by settle()'s own criterion (measured: 1.9e-7 m g d per particle).
  CHECK(kinetic < Simulation::settle_energy_fraction * mgd * sim.size());
}

TEST_CASE("drift: liquid sprayed equals liquid held over a long spraying run",
          "[dem][drift][liquid]") {
  // tiny_spray_slice (data/experiments/scenes) at the step bound, with what makes the most
  // rounding: per_step transfer (every step while a particle is supersaturated), two nozzles and
  // 0.5 mm droplets (1.3e5 of them, eight times the 1 mm count), 10 revolutions.
  const auto t0 = std::chrono::steady_clock::now();
  Scene s;
  s.drum_diameter_m = 0.06;
  s.drum_length_m = 0.02;
  s.speed_rad_per_s = 20.0 * 2.0 * M_PI / 60.0;
  s.particle_size.mean_m = 5e-3;
  s.fill_level = 0.3;
  s.settle_max_s = 0.4;
  s.rayleigh_fraction = max_rayleigh_fraction;
  s.liquid = LiquidModel{};
  s.liquid->transfer = LiquidModel::Transfer::per_step;
  SprayModel spray;
  spray.flow_rate_m3_per_s = 3.0e-3 / 3600.0;
  spray.nozzles = {Nozzle{0.005, 0.0, 0.01}, Nozzle{0.015, 0.0, 0.01}};
  spray.droplet_diameter_m = 0.5e-3;
  s.spray = spray;
  Simulation sim(s);
  sim.settle();
  const double dt = sim.time_step().time_step_s;
  const long half_rev = std::lround(0.5 * 3.0 / dt);
  double worst = 0.0;
  while (sim.revolutions() < 10.0) {
    sim.step(half_rev);
    const double sprayed = sim.liquid_sprayed_kg();
    if (sprayed > 0.0) worst = std::max(worst, std::abs(sim.liquid_held_kg() - sprayed) / sprayed);
  }
  INFO("liquid: " << sim.size() << " particles, " << sim.steps() << " steps, spray ended at "
       << sim.spray_end_s().value_or(-1) << " s; worst relative error " << worst << "; "
       << seconds_since(t0) << " s wall");
  // The spray must have ended, with 10^5 steps of transfer and motion after it.
  REQUIRE(sim.spray_finished());
  CHECK(sim.time_s() - *sim.spray_end_s() > 1e5 * dt);
  // Issue #4's tolerance, held at every half revolution of 2.7e5 steps (measured: 3e-14, after
  // the fix in liquid.cpp that counts the droplets instead of summing their masses, which had
  // drifted to 2.3e-12 by 130 000 droplets of 0.5 mm).
  CHECK(worst <= 1e-12);
  CHECK(sim.liquid_sprayed_kg() == Approx(sim.spray_target_kg()).epsilon(1e-14));
}
