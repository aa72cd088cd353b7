// Conservation and determinism (issue #3, Tests).
#include "scenes.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

using namespace scaleup::dem;
using namespace scaleup::dem::testing;

namespace {

// A cloud of colliding spheres in the middle of a periodic slice of a wide drum, with no
// gravity: nothing but particle-particle contacts acts, for as long as none reaches the wall.
std::vector<ParticleState> cloud(const Scene& s, int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double r = 0.5 * s.particle_size.mean_m;
  const int side = static_cast<int>(std::ceil(std::cbrt(count)));
  std::vector<ParticleState> out;
  for (int i = 0; out.size() < static_cast<std::size_t>(count); ++i) {
    ParticleState p;
    const int a = i % side, b = (i / side) % side, c = i / (side * side);
    p.position = Vec3((a - side / 2) * 2.2 * r, (b - side / 2) * 2.2 * r, (c + 0.5) * s.drum_length_m / side);
    p.velocity = Vec3(u(rng), u(rng), u(rng)) * 0.3;
    p.angular_velocity = Vec3(u(rng), u(rng), u(rng)) * 30.0;
    p.radius_m = r * (1.0 + 0.1 * u(rng));
    out.push_back(p);
  }
  return out;
}

// Long enough along z for `count` particles on the cloud's cubic lattice.
Scene periodic_box(int count) {
  Scene s = open_space(0.5, 0.8, 0.1);
  s.drum_diameter_m = 0.5;
  s.axial_boundary = AxialBoundary::periodic;
  s.drum_length_m = std::ceil(std::cbrt(count)) * 2.4 * 0.5 * table1_diameter_m * 1.2;
  s.particle_size.kind = SizeDistribution::Kind::normal;
  s.particle_size.std_m = 0.05 * table1_diameter_m;
  return s;
}

}  // namespace

TEST_CASE("linear momentum is conserved in a periodic cloud of colliding particles",
          "[dem][conservation]") {
  const Scene s = periodic_box(512);
  Simulation sim(s, cloud(s, 512, 7));
  auto momentum = [&] {
    Vec3 p = Vec3::Zero();
    double scale = 0.0;
    for (std::size_t i = 0; i < sim.size(); ++i) {
      p += sim.masses()[i] * sim.velocities()[i];
      scale += sim.masses()[i] * sim.velocities()[i].norm();
    }
    return std::pair{p, scale};
  };
  const auto [p0, scale] = momentum();
  sim.step(3000);
  REQUIRE(sim.wall_contacts() == 0);
  CHECK(sim.touching_pairs() > 0);
  const auto [p1, unused] = momentum();
  // Pair forces are equal and opposite by construction; only rounding remains.
  CHECK((p1 - p0).norm() < 1e-12 * scale);
}

TEST_CASE("runs are bit-identical for 1 and 2 threads", "[dem][threads]") {
  const Scene s = periodic_box(2744);
  // Above the size below which the loops run serially (particles.hpp), so two threads do work.
  Simulation one(s, cloud(s, 2744, 3));
  Simulation two(s, cloud(s, 2744, 3));
  one.set_threads(1);
  two.set_threads(2);
  one.step(400);
  two.step(400);
  // The pair pass writes each particle from one thread and gathers partners in pair order,
  // so the sums are the same to the last bit (README, Parallelism).
  bool identical = true;
  for (std::size_t i = 0; i < one.size(); ++i)
    identical = identical && one.positions()[i] == two.positions()[i] &&
                one.velocities()[i] == two.velocities()[i] &&
                one.angular_velocities()[i] == two.angular_velocities()[i];
  CHECK(identical);
  CHECK(one.neighbour_rebuilds() == two.neighbour_rebuilds());
}

TEST_CASE("a run resumed from a checkpoint continues bit for bit", "[dem][checkpoint]") {
  Scene s;
  s.drum_diameter_m = 0.06;
  s.drum_length_m = 0.02;
  s.speed_rad_per_s = 2.0;
  s.particle_size.mean_m = 5e-3;
  s.particle_count = 150;
  s.settle_max_s = 0.2;
  s.liquid = LiquidModel{};
  SprayModel spray;
  spray.flow_rate_m3_per_s = 1e-5;
  spray.nozzles = {Nozzle{0.01, 0.0, 0.02}};
  s.spray = spray;
  const ResumedRun run = straight_and_resumed(s, "checkpoint_test.bin");
  CHECK(same_state(run.resumed, run.straight));
  CHECK(run.resumed.droplets_cast() == run.straight.droplets_cast());
  CHECK(run.straight.droplets_cast() > 0);
}

TEST_CASE("a run of steps in one call is bit-identical to the same steps one at a time",
          "[dem][threads]") {
  // Within one call the force pass runs each next step's first kick and drift (Impl::run); it
  // must stop doing so for a step with liquid work after it: the spray here starts mid-run, and
  // its drops change the masses and move liquid between touching particles.
  Scene s = sprayed_rolling_bed();
  s.spray->start_delay_s = 0.01;
  // One settled bed, and its checkpoint as the other's start (bit for bit: the test above).
  Simulation whole(s);
  whole.settle();
  const std::string path = "one_call_test.bin";
  whole.save_checkpoint(path);
  Simulation single = Simulation::load_checkpoint(s, path);
  std::remove(path.c_str());
  whole.set_threads(2);
  single.set_threads(2);
  const long steps = static_cast<long>(0.02 / whole.time_step().time_step_s);
  whole.step(steps);
  for (long k = 0; k < steps; ++k) single.step(1);
  REQUIRE(whole.droplets_cast() > 0);
  REQUIRE(whole.supersaturated() > 0);
  bool identical = whole.time_s() == single.time_s();
  for (std::size_t i = 0; i < whole.size(); ++i)
    identical = identical && whole.positions()[i] == single.positions()[i] &&
                whole.velocities()[i] == single.velocities()[i] &&
                whole.angular_velocities()[i] == single.angular_velocities()[i] &&
                whole.liquid_kg()[i] == single.liquid_kg()[i];
  CHECK(identical);
  CHECK(whole.neighbour_rebuilds() == single.neighbour_rebuilds());
}
