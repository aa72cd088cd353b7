// Beds of many particles: settling, fill level, the rotating slice, and the guards.
#include "scenes.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>

using namespace scaleup::dem;
using namespace scaleup::dem::testing;

namespace {

Scene small_slice(double fill, double speed_rpm, double diameter_m = 4e-3) {
  Scene s;
  s.drum_diameter_m = 0.10;
  s.drum_length_m = 0.02;
  s.axial_boundary = AxialBoundary::periodic;
  s.speed_rad_per_s = speed_rpm * 2.0 * M_PI / 60.0;
  s.particle_size.mean_m = diameter_m;
  s.fill_level = fill;
  s.settle_max_s = 1.5;
  return s;  // Table 1 material by default
}

// Solid fraction of the bed's core: a box away from the wall and the free surface.
double core_packing(const Simulation& sim, double surface_y) {
  const double drum_r = 0.5 * sim.scene().drum_diameter_m, d = sim.scene().particle_size.mean_m;
  const double x_half = drum_r / 3.0, y_lo = -drum_r + 2.0 * d, y_hi = surface_y - 1.5 * d;
  INFO("core box y " << y_lo << " .. " << y_hi << " (surface " << surface_y << ")");
  REQUIRE(y_hi > y_lo + 2.0 * d);
  double solid = 0.0;
  for (std::size_t i = 0; i < sim.size(); ++i) {
    const Vec3& x = sim.positions()[i];
    if (std::abs(x.x()) < x_half && x.y() > y_lo && x.y() < y_hi)
      solid += 4.0 / 3.0 * M_PI * std::pow(sim.radii()[i], 3);
  }
  return solid / (2.0 * x_half * (y_hi - y_lo) * sim.scene().drum_length_m);
}

}  // namespace

struct SettledBed { double packing, fill_level, angle_deg; };

SettledBed settle_bed(Scene s) {
  Simulation sim(s);
  REQUIRE(sim.settle());
  const Observables o = observe(sim);
  const double drum_r = 0.5 * s.drum_diameter_m;
  // Height of a flat bed of this fill level: invert the segment area by bisection.
  double lo = -drum_r, hi = drum_r;
  for (int k = 0; k < 60; ++k) {
    const double h = 0.5 * (lo + hi);
    const double area = drum_r * drum_r * std::acos(-h / drum_r) + h * std::sqrt(drum_r * drum_r - h * h);
    (area / (M_PI * drum_r * drum_r) < o.fill_level ? lo : hi) = h;
  }
  return {core_packing(sim, lo), o.fill_level, o.angle_of_repose_deg};
}

TEST_CASE("a settled bed packs randomly and fills the drum as asked", "[dem][bed]") {
  SECTION("moderate friction: a random packing between loose and close") {
    Scene s = small_slice(0.3, 0.0);
    s.particle.static_friction = s.wall.static_friction = 0.3;
    s.particle.rolling_friction = s.wall.rolling_friction = 0.0;
    const SettledBed bed = settle_bed(s);
    INFO("core packing " << bed.packing << ", fill level " << bed.fill_level << ", angle " << bed.angle_deg);
    // Random packings of spheres: 0.55 (loose) to 0.64 (close), Scott & Kilgour 1969.
    CHECK(bed.packing > 0.55);
    CHECK(bed.packing < 0.64);
  }
  SECTION("Table 1 material: near random loose packing, and the requested fill level") {
    const SettledBed bed = settle_bed(small_slice(0.3, 0.0));
    INFO("core packing " << bed.packing << ", fill level " << bed.fill_level);
    // mu_s = 0.8 and mu_r = 0.1 pour close to the random-loose-packing limit of very frictional
    // spheres, 0.536 (Song, Wang & Makse, Nature 453, 629, 2008); measured here 0.545 +- 0.005.
    CHECK(bed.packing > 0.536);
    CHECK(bed.packing < 0.57);
    // The count came from Scene::packing_fraction (0.55, this measurement); within 5 %.
    CHECK(bed.fill_level == Approx(0.3).epsilon(0.05));
    CHECK(bed.angle_deg < 10.0);  // poured, not heaped: nearly flat
  }
}

TEST_CASE("a time step five times too large stops at a guard, not at a NaN", "[dem][guards]") {
  Scene s = small_slice(0.3, 20.0);
  s.rayleigh_fraction = 1.0;  // 5 x the default 0.2
  s.enforce_time_step_bound = false;
  Simulation sim(s);
  std::string message;
  try {
    sim.settle();
    sim.step(static_cast<long>(0.5 / sim.time_step().time_step_s));
  } catch (const GuardTripped& e) {
    message = e.what();
  }
  INFO(message);
  REQUIRE(!message.empty());
  CHECK_THAT(message, Catch::Contains("step") && Catch::Contains("particle") &&
                          Catch::Contains("time_step.rayleigh_fraction"));
  CHECK(message.find("nan") == std::string::npos);
}

TEST_CASE("the scene refuses a time step above the stability bound", "[dem][guards]") {
  Scene s = small_slice(0.3, 20.0);
  s.rayleigh_fraction = 1.0;
  CHECK_THROWS_WITH(plan_time_step(s), Catch::Contains("rayleigh_fraction") &&
                                            Catch::Contains("bound"));
}

TEST_CASE("overlapping initial positions are pushed apart or stopped, never NaN", "[dem][guards]") {
  Scene s = small_slice(0.3, 0.0);
  s.particle_count = 2;
  s.fill_level.reset();
  std::vector<ParticleState> two(2);
  const double r = 2e-3;
  two[0].position = Vec3(-0.2 * r, -0.02, 0.01);
  two[1].position = Vec3(0.2 * r, -0.02, 0.01);
  two[0].radius_m = two[1].radius_m = r;
  CHECK_THROWS_AS(Simulation(s, two).step(1), GuardTripped);
}

// The dynamic angle of repose of a slice turning at `rpm` from a settled bed: half a revolution
// to develop the flow, then the mean of 20 fitted surfaces over the next half (a quarter was too
// short: a rounding-level change of the contact loop moved the mean by degrees).
Scene turning_slice(double rpm, double rolling_friction) {
  Scene s = small_slice(0.3, rpm, 5e-3);
  s.drum_length_m = 0.022;
  s.particle.rolling_friction = rolling_friction;
  s.wall.rolling_friction = rolling_friction;
  return s;
}

double dynamic_angle_deg(Simulation& sim, double rpm) {
  const double dt = sim.time_step().time_step_s;
  const double revolution_s = 60.0 / rpm;
  sim.step(static_cast<long>(0.5 * revolution_s / dt));
  double sum = 0.0;
  int fitted = 0;
  for (int k = 0; k < 20; ++k) {
    sim.step(static_cast<long>(0.025 * revolution_s / dt));
    const Observables o = observe(sim);
    if (!o.surface_fitted) continue;
    sum += o.angle_of_repose_deg;
    ++fitted;
  }
  REQUIRE(fitted >= 10);
  return sum / fitted;
}

TEST_CASE("a turning slice rolls at a dynamic angle that rolling friction raises",
          "[dem][bed][rotating]") {
  // A coarse version of the Table 3 small slice (D = 10 cm, 5 mm spheres instead of 2.5 mm, so
  // that it runs in CI) at 25 rpm (Fr = 0.035, the rolling regime). Rolling resistance holds the
  // surface steeper (Zhou et al. 1999, Physica A 269:536, rolling friction raises the angle of
  // repose). Measured here: 49.6 degrees with Table 1's mu_r (EDEM type A: mu_r F_n R_i against
  // each particle's own spin, twice LIGGGHTS' cdt moment for equal spheres, hence above LIGGGHTS'
  // 35.8 on the real slice, issue #3) and 29.9 without (from the same settled bed); the bound
  // below keeps half that rise.
  // The angle's change with speed is not asserted: from 5 to 100 rpm this slice measured 48.3,
  // 47.6, 50.1, 46.4, 49.5, 51.9, 51.7 and 47.7 degrees (5, 12.7, 25, 40, 50, 60, 80, 100 rpm),
  // no trend above its avalanche noise of +-2.5 degrees at a few hundred particles.
  // One settled bed; the run without rolling friction starts from it too.
  Simulation rolling(turning_slice(25.0, Material{}.rolling_friction));
  rolling.settle();
  Simulation sliding(turning_slice(25.0, 0.0), state_of(rolling));
  const double with_rolling = dynamic_angle_deg(rolling, 25.0);
  const double without = dynamic_angle_deg(sliding, 25.0);
  WARN("25 rpm: dynamic angle " << with_rolling << " degrees with rolling friction, " << without
                                << " without");
  CHECK(with_rolling > without + 10.0);
  // Bounds: a rolling bed, neither slumping flat nor centrifuging.
  for (double a : {with_rolling, without}) {
    CHECK(a > 20.0);
    CHECK(a < 60.0);
  }
}

TEST_CASE("a slice narrower than the skin rule wants gets a thinner skin, not a refusal",
          "[dem][bed]") {
  // In a 1 m drum the skin rule asks for 0.5 d (12 steps at sqrt(g D)), a contact distance of
  // 1.5 d; a periodic slice 2.6 d long holds only 1.3 of them, and the list needs two.
  Scene s;
  s.drum_diameter_m = 1.0;
  s.particle_size.mean_m = 4e-3;
  s.drum_length_m = 2.6 * s.particle_size.mean_m;
  s.axial_boundary = AxialBoundary::periodic;
  s.particle_count = 60;
  s.speed_rad_per_s = 1.0;
  s.settle_max_s = 0.05;
  Simulation sim(s);
  sim.settle();
  sim.step(200);
  CHECK(sim.neighbour_rebuilds() > 0);
  for (std::size_t i = 0; i < sim.size(); ++i) CHECK(std::isfinite(sim.positions()[i].sum()));
  // What cannot hold one contact distance and a skin is still refused, with the reason.
  s.drum_length_m = 1.9 * s.particle_size.mean_m;
  CHECK_THROWS_WITH(Simulation(s), Catch::Contains("periodic slice shorter"));
}
