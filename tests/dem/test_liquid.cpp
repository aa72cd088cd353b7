// Spray, absorption and transfer against what the model promises (issue #4, Tests).
#include "scenes.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>

using namespace scaleup::dem;
using namespace scaleup::dem::testing;

namespace {

double particle_mass(double r, const Material& m) {
  return m.density_kg_per_m3 * 4.0 / 3.0 * M_PI * r * r * r;
}

// RSD of all particles' contents (sigma with n - 1, Eq. 12, two-pass).
double rsd_all(const Simulation& sim) {
  const std::vector<double> c = water_contents(sim, SamplingMode::all);
  const double mean = std::accumulate(c.begin(), c.end(), 0.0) / c.size();
  double ss = 0.0;
  for (double x : c) ss += (x - mean) * (x - mean);
  return std::sqrt(ss / (c.size() - 1)) / mean;
}

// A two-sphere column resting on the (locally flat) bottom of a very large drum, the upper
// sphere holding twice its capacity: the scene made so, and the spheres.
std::vector<ParticleState> resting_column(Scene& s, double r, double capacity) {
  s.liquid->transfer = LiquidModel::Transfer::per_step;
  s.drum_diameter_m = 100.0;
  s.gravity_m_per_s2 = 9.81;
  std::vector<ParticleState> two(2);
  two[0].position = Vec3(0.0, -50.0 + 0.9999 * r, 0.5);
  two[1].position = Vec3(0.0, -50.0 + 2.9997 * r, 0.5);
  two[0].radius_m = two[1].radius_m = r;
  two[1].liquid_kg = 2.0 * capacity;
  return two;
}

}  // namespace

TEST_CASE("a particle under a nozzle receives Q t and fills when predicted", "[dem][liquid][spray]") {
  Scene s = open_space(0.5, 0.8, 0.1);
  s.drum_diameter_m = 0.2;
  s.drum_length_m = 0.05;
  s.gravity_m_per_s2 = 9.81;
  s.particle_count = 1;
  s.liquid = LiquidModel{};
  SprayModel spray;
  spray.flow_rate_m3_per_s = 6e-6 / 60.0;  // 6 mL/min: fills the 6.2 mm sphere in 1.1 s
  spray.nozzles = {Nozzle{0.025, 0.0, 2e-3}};
  spray.droplet_diameter_m = 0.2e-3;       // 4.2e-9 kg: fine grain against Q t
  s.spray = spray;
  const double r = 0.5 * s.particle_size.mean_m;
  std::vector<ParticleState> one(1);
  one[0].position = Vec3(0.0, -0.1 + r, 0.025);
  one[0].radius_m = r;
  Simulation sim(s, one);
  const double rate = spray.flow_rate_m3_per_s * 1000.0;  // kg/s
  const double droplet = 1000.0 * M_PI / 6.0 * std::pow(spray.droplet_diameter_m, 3);
  const double capacity = 0.6e-3 * particle_mass(r, s.particle) * 1000.0;
  sim.step(static_cast<long>(0.5 * capacity / rate / sim.time_step().time_step_s));
  // Q t to within one droplet (the spray releases whole droplets).
  CHECK(std::abs(sim.liquid_kg()[0] - rate * sim.time_s()) <= droplet + 1e-15);
  // Capacity 0.6 mL/g x m_dry is reached (and the spray stops) at capacity / (rho Q).
  CHECK(sim.liquid_capacity_kg(0) == Approx(capacity).epsilon(1e-12));
  sim.step(static_cast<long>(capacity / rate / sim.time_step().time_step_s));
  REQUIRE(sim.spray_end_s());
  CHECK(*sim.spray_end_s() == Approx(capacity / rate).margin(droplet / rate + 2.0 * sim.time_step().time_step_s));
  CHECK(sim.liquid_kg()[0] == Approx(capacity).epsilon(1e-12));
  // Its mass follows the liquid (mass_follows_liquid defaults to true).
  CHECK(sim.masses()[0] == Approx(particle_mass(r, s.particle) + capacity).epsilon(1e-12));
}

TEST_CASE("two particles in contact even out as kappa predicts", "[dem][liquid][transfer]") {
  const double kappa = 0.01;
  Scene s = open_space(0.5, 0.8, 0.0);
  s.liquid = LiquidModel{};
  s.liquid->transfer_coefficient = kappa;
  const double r = 0.5 * s.particle_size.mean_m;
  const double capacity = 0.6e-3 * particle_mass(r, s.particle) * 1000.0;

  SECTION("per_step: the difference falls by (1 - 2 kappa) every step of the contact") {
    Simulation sim(s, resting_column(s, r, capacity));
    long steps_in_contact = 0;
    for (int k = 0; k < 400; ++k) {
      sim.step();
      steps_in_contact += sim.touching_pairs();
    }
    REQUIRE(steps_in_contact == 400);
    const double expected = 2.0 * capacity * std::pow(1.0 - 2.0 * kappa, steps_in_contact);
    CHECK(sim.liquid_kg()[1] - sim.liquid_kg()[0] == Approx(expected).epsilon(1e-9));
    CHECK(sim.liquid_kg()[0] + sim.liquid_kg()[1] == Approx(2.0 * capacity).epsilon(1e-14));
  }
  SECTION("per_contact: one transfer when the contact begins, none while it lasts") {
    s.liquid->transfer = LiquidModel::Transfer::per_contact;
    std::vector<ParticleState> two(2);
    two[0].position = Vec3(-1.1 * r, 0.0, 0.5);
    two[1].position = Vec3(1.1 * r, 0.0, 0.5);
    two[0].velocity = Vec3(0.1, 0.0, 0.0);
    two[1].velocity = Vec3(-0.1, 0.0, 0.0);
    two[0].radius_m = two[1].radius_m = r;
    two[1].liquid_kg = 2.0 * capacity;
    Simulation sim(s, two);
    long steps_in_contact = 0;
    for (int k = 0; k < 4000; ++k) {
      sim.step();
      steps_in_contact += sim.touching_pairs();
    }
    REQUIRE(steps_in_contact > 10);       // one collision of many steps ...
    REQUIRE(sim.touching_pairs() == 0);   // ... and over
    CHECK(sim.liquid_kg()[1] - sim.liquid_kg()[0] ==
          Approx(2.0 * capacity * (1.0 - 2.0 * kappa)).epsilon(1e-12));
  }
}

TEST_CASE("a spraying slice conserves liquid, wets every particle and evens out",
          "[dem][liquid][slice]") {
  Scene s;
  s.drum_diameter_m = 0.06;
  s.drum_length_m = 0.02;
  s.speed_rad_per_s = 20.0 * 2.0 * M_PI / 60.0;
  s.particle_size.mean_m = 5e-3;
  s.fill_level = 0.3;
  s.settle_max_s = 0.6;
  s.liquid = LiquidModel{};
  SprayModel spray;
  spray.flow_rate_m3_per_s = 6.0e-3 / 3600.0;  // 6 L/h on ~0.01 kg: the spray ends in ~2 rev
  spray.nozzles = {Nozzle{0.01, 0.0, 0.02}};
  s.spray = spray;
  Simulation sim(s);
  sim.settle();
  const double dt = sim.time_step().time_step_s;
  std::vector<double> rsd_during;
  while (!sim.spray_finished()) {
    sim.step(static_cast<long>(0.5 / dt));
    if (sim.liquid_held_kg() > 0.0) rsd_during.push_back(rsd_all(sim));
    REQUIRE(sim.time_s() < 60.0);
  }
  const double rsd_end = rsd_all(sim);
  const double spray_revolutions = sim.revolutions();
  sim.step(static_cast<long>(2.0 * 60.0 / 20.0 / dt));  // two more revolutions
  const double rsd_final = rsd_all(sim);
  INFO("spray ended at " << spray_revolutions << " rev; RSD " << rsd_during.front() << " -> "
                         << rsd_end << " -> " << rsd_final);
  CHECK(spray_revolutions < 8.0);
  // Conservation to rounding: sprayed = held (1e-12 relative, issue #4).
  CHECK(std::abs(sim.liquid_held_kg() - sim.liquid_sprayed_kg()) <= 1e-12 * sim.liquid_sprayed_kg());
  CHECK(sim.liquid_sprayed_kg() == Approx(sim.spray_target_kg()).epsilon(1e-14));
  CHECK(rsd_end < rsd_during.front());
  CHECK(rsd_final < rsd_end);
  const auto liquid = sim.liquid_kg();
  CHECK(*std::min_element(liquid.begin(), liquid.end()) > 0.0);
}

TEST_CASE("the experiment sampler takes the top layer near each sampling point",
          "[dem][liquid][sampling]") {
  // A constructed bed: a flat-topped cubic stack in a periodic slice 40 diameters long. Top-layer
  // particles hold 1, 2, ... 5 units of liquid by the fifth of the slice they are in (the LL..RR
  // sampling points of Sec. 4.1 sit at the centres of those fifths); every particle below holds
  // 50 units, so a sample that reached below the top layer, or across into the next fifth, would
  // show it.
  Scene s;
  s.drum_diameter_m = 0.1;
  s.particle_size.mean_m = 4e-3;
  const double d = s.particle_size.mean_m, r = 0.5 * d, spacing = 0.999 * d;
  s.drum_length_m = 40.0 * spacing;
  s.speed_rad_per_s = 0.0;
  s.gravity_m_per_s2 = 0.0;
  s.liquid = LiquidModel{};
  const double unit = 1e-6, top_y = -0.01;
  std::vector<ParticleState> bed;
  for (double y = top_y; y > -0.045; y -= spacing)
    for (double x = -0.05; x < 0.05; x += spacing)
      for (int k = 0; k < 40; ++k) {
        if (std::hypot(x, y) > 0.05 - r) continue;
        ParticleState p;
        p.position = Vec3(x, y, (k + 0.5) * spacing);
        p.radius_m = r;
        p.liquid_kg = y == top_y ? unit * (1 + k / 8) : 50.0 * unit;
        bed.push_back(p);
      }
  s.particle_count = static_cast<long>(bed.size());
  Simulation sim(s, bed);
  const std::vector<double> samples = water_contents(sim, SamplingMode::experiment);
  REQUIRE(samples.size() == 5);
  const double dry = sim.dry_masses()[0];
  for (int k = 0; k < 5; ++k) CHECK(samples[k] == Approx((k + 1) * unit / dry).epsilon(1e-12));
  // The axial profile sees the whole depth: each fifth averages its top layer with 50 below.
  const std::vector<double> profile = water_contents(sim, SamplingMode::axial_bins);
  CHECK(profile.size() == 10);
  CHECK(profile.front() > 40.0 * unit / dry);
}

TEST_CASE("set_transfer_coefficient changes kappa from the next step on, within its bounds",
          "[dem][liquid][transfer]") {
  // The resting column of the per_step case above: the difference falls by (1 - 2 kappa) a step.
  Scene s = open_space(0.5, 0.8, 0.0);
  s.liquid = LiquidModel{};
  const double r = 0.5 * s.particle_size.mean_m;
  const double capacity = 0.6e-3 * particle_mass(r, s.particle) * 1000.0;
  Simulation sim(s, resting_column(s, r, capacity));
  sim.step(200);
  sim.set_transfer_coefficient(0.03);
  CHECK(sim.scene().liquid->transfer_coefficient == 0.03);
  sim.step(200);
  REQUIRE(sim.touching_pairs() == 1);
  const double expected = 2.0 * capacity * std::pow(1.0 - 0.02, 200) * std::pow(1.0 - 0.06, 200);
  // The difference of two contents near capacity (1e-4 kg) after 400 steps: rounding leaves it
  // good to about 1e-17 kg, 1e-6 of its 1.7e-11 kg.
  CHECK(sim.liquid_kg()[1] - sim.liquid_kg()[0] == Approx(expected).epsilon(1e-5));
  CHECK_THROWS_AS(sim.set_transfer_coefficient(0.6), scaleup::InputError);
  CHECK_THROWS_AS(sim.set_transfer_coefficient(-0.01), scaleup::InputError);
  CHECK_THROWS_AS(sim.set_transfer_coefficient(NAN), scaleup::InputError);
  CHECK(sim.scene().liquid->transfer_coefficient == 0.03);
  Scene dry = open_space(0.5);
  Simulation no_liquid(dry, std::vector<ParticleState>(1));
  CHECK_THROWS_AS(no_liquid.set_transfer_coefficient(0.01), scaleup::InputError);
}

TEST_CASE("a transfer that gives a particle more than it holds trips the guard",
          "[dem][liquid][transfer]") {
  // A supersaturated sphere touching three dry ones, per_step at kappa 0.5: it would give
  // 3 x 0.5 of its liquid in one pass (Q_tr = kappa (m_i - m_j) to each partner).
  Scene s = open_space(0.5);
  s.liquid = LiquidModel{};
  s.liquid->transfer = LiquidModel::Transfer::per_step;
  s.liquid->transfer_coefficient = 0.5;
  s.particle_count = 4;
  const double r = 0.5 * s.particle_size.mean_m;
  const double capacity = 0.6e-3 * particle_mass(r, s.particle) * 1000.0;
  std::vector<ParticleState> star(4);
  star[1].position = Vec3(1.99 * r, 0.0, 0.5);
  star[2].position = Vec3(-1.99 * r, 0.0, 0.5);
  star[3].position = Vec3(0.0, 1.99 * r, 0.5);
  star[0].position = Vec3(0.0, 0.0, 0.5);
  for (ParticleState& p : star) p.radius_m = r;
  star[0].liquid_kg = 2.0 * capacity;
  Simulation sim(s, star);
  CHECK_THROWS_WITH(sim.step(5), Catch::Matchers::Contains("fell below zero") &&
                                     Catch::Matchers::Contains("lower kappa"));
  // At kappa 0.1 it gives 0.3 of the difference: no guard.
  s.liquid->transfer_coefficient = 0.1;
  Simulation gentle(s, star);
  CHECK_NOTHROW(gentle.step(5));
  CHECK(gentle.liquid_kg()[0] > 0.0);
}
