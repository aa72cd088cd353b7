// Two-body collisions against Hertz theory and the restitution the contact law promises
// (issue #3, Tests; Johnson, Contact Mechanics, 1985, Sec. 11.4 for t_c).
#include "scenes.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using namespace scaleup::dem;
using namespace scaleup::dem::testing;

namespace {

struct Collision {
  double contact_time_s;     // between the two zero crossings of the overlap (interpolated)
  double speed_ratio;        // |relative normal velocity| after / before
  double energy_ratio;       // kinetic energy after / before
};

// Two spheres approaching head-on at relative speed v0 along x, the second `size_ratio` times
// the first's radius (equal by default), with the same momentum each.
Collision head_on(Scene scene, double v0, double dt, double size_ratio = 1.0) {
  scene.time_step_s = dt;
  const double r = 0.5 * scene.particle_size.mean_m, r1 = size_ratio * r;
  const double m1_over_m0 = size_ratio * size_ratio * size_ratio;
  const double gap = 0.2 * r;
  std::vector<ParticleState> two(2);
  two[0].position = Vec3(-r - gap, 0.0, 0.5);
  two[1].position = Vec3(r1 + gap, 0.0, 0.5);
  two[0].velocity = Vec3(v0 * m1_over_m0 / (1.0 + m1_over_m0), 0.0, 0.0);
  two[1].velocity = Vec3(-v0 / (1.0 + m1_over_m0), 0.0, 0.0);
  two[0].radius_m = r;
  two[1].radius_m = r1;
  Simulation sim(scene, two);
  const double e0 = sim.kinetic_energy_j();
  auto overlap = [&] {
    return r + r1 - (sim.positions()[1] - sim.positions()[0]).norm();
  };
  double previous = overlap(), t_in = -1.0, t_out = -1.0;
  for (long k = 0; k < 200000 && t_out < 0.0; ++k) {
    sim.step();
    const double now = overlap();
    const double t = sim.time_s();
    if (previous <= 0.0 && now > 0.0) t_in = t - dt * now / (now - previous);
    if (previous > 0.0 && now <= 0.0) t_out = t - dt * now / (now - previous);
    previous = now;
  }
  sim.step(5);  // let the last half-kick settle onto free flight
  const double v_after = (sim.velocities()[1] - sim.velocities()[0]).x();
  return {t_out - t_in, std::abs(v_after) / v0, sim.kinetic_energy_j() / e0};
}

double hertz_time(const Scene& s, double v0, double size_ratio = 1.0) {
  const double r = 0.5 * s.particle_size.mean_m;
  const double r1 = size_ratio * r;
  const double m = s.particle.density_kg_per_m3 * 4.0 / 3.0 * M_PI * r * r * r;
  const double m1 = m * size_ratio * size_ratio * size_ratio;
  return hertz_contact_time_s(m * m1 / (m + m1), r * r1 / (r + r1), effective_modulus_pa(s.particle, s.particle),
                              v0);
}

}  // namespace

// Energy error of an elastic collision, over `phases` initial gaps spread across one step's
// travel: where in a step the contact begins changes the error, so one run alone is not a trend.
struct EnergyError { double rms, max; };
EnergyError energy_error(const Scene& scene, double v0, double dt, int phases = 32) {
  double sum = 0.0, worst = 0.0;
  for (int k = 0; k < phases; ++k) {
    Scene s = scene;
    s.time_step_s = dt;
    const double r = 0.5 * s.particle_size.mean_m;
    const double gap = 0.2 * r + 0.5 * v0 * dt * k / phases;
    std::vector<ParticleState> two(2);
    two[0].position = Vec3(-r - gap, 0.0, 0.5);
    two[1].position = Vec3(r + gap, 0.0, 0.5);
    two[0].velocity = Vec3(0.5 * v0, 0.0, 0.0);
    two[1].velocity = Vec3(-0.5 * v0, 0.0, 0.0);
    two[0].radius_m = two[1].radius_m = r;
    Simulation sim(s, two);
    const double e0 = sim.kinetic_energy_j();
    sim.step(static_cast<long>((2.0 * gap / v0 + 3.0 * hertz_time(s, v0)) / dt));
    const double err = std::abs(sim.kinetic_energy_j() / e0 - 1.0);
    sum += err * err;
    worst = std::max(worst, err);
  }
  return {std::sqrt(sum / phases), worst};
}

TEST_CASE("elastic head-on collision lasts Hertz's contact time and returns its energy",
          "[dem][contact]") {
  const Scene scene = open_space(1.0);
  const double tr = rayleigh(scene);
  for (double v0 : {0.2, 1.0}) {
    const Collision c = head_on(scene, v0, tr / 100.0);
    // Hertz: t_c = 2.868 (m*^2 / (R* E*^2 v0))^(1/5); 1 % is the tolerance.
    INFO("v0 = " << v0 << " m/s");
    CHECK(c.contact_time_s == Approx(hertz_time(scene, v0)).epsilon(0.01));
  }
  // 1e-6 at T_R/100 (issue #3) for a drum's typical impact, 0.2 m/s, whatever the phase.
  CHECK(energy_error(scene, 0.2, tr / 100.0).max < 1e-6);

  // Velocity Verlet is second order; the error falls at least as dt^2 (measured: about dt^2.4,
  // the Hertz force's infinite curvature at zero overlap makes entry and exit slightly worse
  // behaved than a smooth force). Ratios per halving of 3.5 to 7 accept orders 1.8 to 2.8.
  const double v0 = 0.5;
  const double e25 = energy_error(scene, v0, tr / 25.0).rms;
  const double e50 = energy_error(scene, v0, tr / 50.0).rms;
  const double e100 = energy_error(scene, v0, tr / 100.0).rms;
  INFO("rms energy errors at T_R/25, /50, /100: " << e25 << " " << e50 << " " << e100);
  CHECK(e25 / e50 > 3.5);
  CHECK(e25 / e50 < 7.0);
  CHECK(e50 / e100 > 3.5);
  CHECK(e50 / e100 < 7.0);
}

// Unequal spheres take the reduced mass and radius of the pair: the pair pass gathers both per
// particle unless every particle is alike (forces.cpp, all_alike), and this bed is not.
TEST_CASE("a collision of unequal spheres follows Hertz and the input restitution", "[dem][contact]") {
  const double size_ratio = 1.6;
  for (double e : {0.3, 1.0}) {
    const Scene scene = open_space(e);
    const Collision c = head_on(scene, 0.5, rayleigh(scene) / 50.0, size_ratio);
    INFO("e = " << e << ": contact " << c.contact_time_s << " s, speed ratio " << c.speed_ratio);
    // Hertz's t_c with m* and R* of the pair, 1 % as for equal spheres; it is the elastic contact's
    // time (damping lengthens it), so the damped collision is checked for its restitution only.
    if (e == 1.0) CHECK(c.contact_time_s == Approx(hertz_time(scene, 0.5, size_ratio)).epsilon(0.01));
    CHECK(c.speed_ratio == Approx(e).epsilon(0.01));
  }
}

TEST_CASE("restitution between particles equals the input", "[dem][contact]") {
  for (double e : {0.1, 0.3, 0.5, 0.7, 0.9}) {
    for (double v0 : {0.1, 2.0}) {
      const Scene scene = open_space(e);
      const Collision c = head_on(scene, v0, rayleigh(scene) / 50.0);
      INFO("e = " << e << ", v0 = " << v0 << " m/s: measured " << c.speed_ratio);
      CHECK(c.speed_ratio == Approx(e).epsilon(0.01));
    }
  }
  // At the default step (0.2 T_R) the error is reported, not hidden (README, Contact law).
  for (double e : {0.1, 0.5, 0.9}) {
    const Scene scene = open_space(e);
    const Collision c = head_on(scene, 1.0, 0.2 * rayleigh(scene));
    WARN("restitution " << e << " at 0.2 T_R: measured " << c.speed_ratio);
    CHECK(c.speed_ratio == Approx(e).epsilon(0.05));
  }
}

TEST_CASE("restitution against the drum wall equals the input", "[dem][contact][wall]") {
  for (double e : {0.1, 0.3, 0.5, 0.7, 0.9}) {
    for (double v0 : {0.1, 2.0}) {
      Scene scene = open_space(e);
      scene.particle_count = 1;
      scene.time_step_s = rayleigh(scene) / 50.0;
      const double r = 0.5 * scene.particle_size.mean_m;
      const double drum_r = 0.5 * scene.drum_diameter_m;
      std::vector<ParticleState> one(1);
      one[0].position = Vec3(0.0, -drum_r + 1.2 * r, 0.5);
      one[0].velocity = Vec3(0.0, -v0, 0.0);
      one[0].radius_m = r;
      Simulation sim(scene, one);
      for (int k = 0; k < 100000 && !(sim.velocities()[0].y() > 0.0 && sim.wall_contacts() == 0); ++k)
        sim.step();
      const double measured = sim.velocities()[0].y() / v0;
      INFO("e = " << e << ", v0 = " << v0 << ": measured " << measured);
      CHECK(measured == Approx(e).epsilon(0.01));
    }
  }
}
