// Where the time step stops being safe (issue #3: the refusal bound is established here; issue #6
// asks for the limits per contact configuration). Energy after an elastic impact measures both
// accuracy and stability: the explicit step first loses accuracy, then gains energy without bound.
#include "scenes.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <map>
#include <random>

using namespace scaleup::dem;
using namespace scaleup::dem::testing;

namespace {

enum class Impact { head_on, oblique, wall };

// Largest relative change of kinetic energy over 8 phases of the contact's start within a step
// (infinity when a guard stopped the run, which is what the guards are for).
double energy_change(Impact kind, double stiffness_factor, double fraction, double v0) {
  Scene s = open_space(1.0, kind == Impact::oblique ? 0.8 : 0.0);
  s.particle.shear_modulus_pa *= stiffness_factor;
  s.wall = s.particle;
  s.enforce_time_step_bound = false;
  s.rayleigh_fraction = fraction;
  const double r = 0.5 * s.particle_size.mean_m;
  const double dt = fraction * rayleigh(s);
  double worst = 0.0;
  for (int k = 0; k < 8; ++k) {
    const double gap = 0.2 * r + 0.5 * v0 * dt * k / 8.0;
    std::vector<ParticleState> ps(kind == Impact::wall ? 1 : 2);
    if (kind == Impact::wall) {
      s.particle_count = 1;
      ps[0].position = Vec3(0.0, -0.5 * s.drum_diameter_m + r + gap, 0.5);
      ps[0].velocity = Vec3(0.0, -v0, 0.0);
    } else {
      const double offset = kind == Impact::oblique ? r : 0.0;  // 30 degrees off centre
      ps[0].position = Vec3(-r - gap, -0.5 * offset, 0.5);
      ps[1].position = Vec3(r + gap, 0.5 * offset, 0.5);
      ps[0].velocity = Vec3(0.5 * v0, 0.0, 0.0);
      ps[1].velocity = Vec3(-0.5 * v0, 0.0, 0.0);
    }
    for (auto& p : ps) p.radius_m = r;
    try {
      Simulation sim(s, ps);
      const double e0 = sim.kinetic_energy_j();
      sim.step(static_cast<long>((4.0 * gap / v0 + 0.01) / dt));
      // Friction may only take energy: an oblique impact that gains it is unstable too.
      const double change = sim.kinetic_energy_j() / e0 - 1.0;
      worst = std::max(worst, kind == Impact::oblique ? std::max(change, 0.0) : std::abs(change));
    } catch (const GuardTripped&) {
      return INFINITY;
    }
  }
  return worst;
}

// The settled bed of each stiffness, settled once at the default step (0.2 T_R) and reused.
const std::vector<ParticleState>& settled_bed(double stiffness_factor) {
  static std::map<double, std::vector<ParticleState>> beds;
  auto it = beds.find(stiffness_factor);
  if (it == beds.end()) {
    Simulation sim(dense_bed(stiffness_factor));
    sim.settle();
    it = beds.emplace(stiffness_factor, state_of(sim)).first;
  }
  return it->second;
}

// The dense bed made elastic and frictionless, stirred with random velocities (0.1 m/s rms per
// component), run for 0.1 s at `fraction`: the largest |E(t) - E(0)| of its mechanical energy
// (ten samples) over the stirring kinetic energy. Every particle keeps 4-6 enduring contacts,
// so this is the configuration whose highest contact frequency is largest (infinity: a guard).
double dense_bed_energy_error(double stiffness_factor, double fraction) {
  Scene s = dense_bed(stiffness_factor);
  s.particle.restitution = 1.0;
  s.particle.static_friction = 0.0;
  s.particle.rolling_friction = 0.0;
  s.wall = s.particle;
  s.enforce_time_step_bound = false;
  s.rayleigh_fraction = fraction;
  std::vector<ParticleState> ps = settled_bed(stiffness_factor);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> stir(0.0, 0.1);
  for (ParticleState& p : ps) {
    p.velocity = Vec3(stir(rng), stir(rng), stir(rng));
    p.angular_velocity.setZero();
  }
  try {
    Simulation sim(s, ps);
    const double e0 = mechanical_energy(sim), k0 = sim.kinetic_energy_j();
    const long steps = std::max(1L, std::lround(0.01 / sim.time_step().time_step_s));
    double worst = 0.0;
    for (int k = 0; k < 10; ++k) {
      sim.step(steps);
      const double error = std::abs(mechanical_energy(sim) - e0) / k0;
      if (!std::isfinite(error)) return INFINITY;
      worst = std::max(worst, error);
    }
    return worst;
  } catch (const GuardTripped&) {
    return INFINITY;
  }
}

// The settled bed of the given material, restarted at `fraction` with the drum at rest for
// 0.1 s: its final kinetic energy per particle over m g d. A stable step keeps it at the settled
// level (about 1e-6); an unstable one lets it grow without bound (infinity: a guard).
double dense_bed_restlessness(double restitution, double fraction) {
  Scene s = dense_bed();
  s.particle.restitution = restitution;
  s.wall = s.particle;
  s.enforce_time_step_bound = false;
  s.rayleigh_fraction = fraction;
  try {
    Simulation sim(s, settled_bed(1.0));
    sim.step(std::max(1L, std::lround(0.1 / sim.time_step().time_step_s)));
    const double m = sim.masses()[0];
    const double scale = m * s.gravity_m_per_s2 * s.particle_size.mean_m * sim.size();
    const double ratio = sim.kinetic_energy_j() / scale;
    return std::isfinite(ratio) ? ratio : INFINITY;
  } catch (const GuardTripped&) {
    return INFINITY;
  }
}

}  // namespace

// Not part of the suite (hidden tag; run with `test_dem "[.measure]"`): prints, for every
// configuration and material, the energy error at each step fraction, which is where the
// numbers quoted in the tests below come from.
TEST_CASE("measure the stability limits of every contact configuration", "[.measure]") {
  const std::vector<double> fractions = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9,
                                         1.0, 1.1, 1.2, 1.3, 1.5, 1.7, 2.0};
  const char* names[] = {"head-on", "oblique", "wall"};
  for (double stiffness : {1.0, 10.0, 100.0}) {
    for (Impact kind : {Impact::head_on, Impact::oblique, Impact::wall}) {
      std::printf("%-8s x%-4g", names[static_cast<int>(kind)], stiffness);
      for (double f : fractions) std::printf(" %g:%.3g", f, energy_change(kind, stiffness, f, 2.0));
      std::printf("\n");
    }
    std::printf("dense    x%-4g", stiffness);
    for (double f : fractions) std::printf(" %g:%.3g", f, dense_bed_energy_error(stiffness, f));
    std::printf("\n");
  }
  for (double e : {1.0, 0.9, 0.5, 0.3, 0.2, 0.1, 0.05, 0.02}) {
    std::printf("at rest  e=%-4g", e);
    for (double f : {0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7, 0.8, 0.9})
      std::printf(" %g:%.3g", f, dense_bed_restlessness(e, f));
    std::printf("\n");
  }
  std::fflush(stdout);
}

// The limits measured by the test above (2 m/s impacts; the dense bed stirred at 0.1 m/s rms),
// as the step fraction of T_R where the energy error first exceeds 1 % / where it runs away
// (grows past 100 %, or a guard stops the run):
//                 Table 1 material    10x stiffer      100x stiffer
//   head-on         0.3 / 0.9          0.4 / 1.2         0.5 / 1.5
//   oblique         0.4 / 0.8          0.3 / 1.0         0.5 / 1.2
//   wall            0.3 / 1.1          0.5 / 1.3         0.8 / 1.7
//   dense bed       0.4 / 1.1          0.6 / 1.5         0.8 / 2.0
// Errors at 0.2 T_R: 0.1-0.4 %; at 0.5 T_R: 1-7 % (Table 1), 0.4-2.6 % (100x). The bound, 0.5,
// is 0.6 x the lowest runaway (oblique, Table 1). A settled bed with friction and damping at
// rest is the tighter case: it runs away from 0.65-0.7 T_R at e = 0.5, 0.5 at e = 0.3, 0.4 at
// 0.2, 0.35 at 0.1, 0.3 at 0.05, 0.25 at 0.02 (above 0.9 at e = 0.9 and 1), which is why the
// bound falls with the restitution (max_rayleigh_fraction_for).
TEST_CASE("the refusal bound sits below the measured stability limits", "[dem][stability]") {
  const double v0 = 2.0;
  for (double stiffness : {1.0, 10.0, 100.0}) {
    for (Impact kind : {Impact::head_on, Impact::oblique, Impact::wall}) {
      INFO("stiffness x" << stiffness << ", configuration " << static_cast<int>(kind));
      CHECK(energy_change(kind, stiffness, 0.2, v0) < 0.01);
      CHECK(energy_change(kind, stiffness, max_rayleigh_fraction, v0) < 0.10);
    }
    // Past the limit the step is unstable: the energy runs away (or a guard stops it).
    CHECK(energy_change(Impact::head_on, stiffness, 2.0, v0) > 1.0);
  }
  CHECK(energy_change(Impact::head_on, 1.0, 2.0 * max_rayleigh_fraction, v0) > 0.1);
}

TEST_CASE("a dense bed keeps its energy at the bound and runs away past the limit",
          "[dem][stability]") {
  for (double stiffness : {1.0, 10.0, 100.0}) {
    INFO("stiffness x" << stiffness);
    CHECK(dense_bed_energy_error(stiffness, 0.2) < 0.01);                    // 0.06-0.3 %
    CHECK(dense_bed_energy_error(stiffness, max_rayleigh_fraction) < 0.05);  // 0.4-2.1 %
    CHECK(dense_bed_energy_error(stiffness, 2.0) > 1.0);                     // a guard
  }
}

TEST_CASE("a damped bed at rest stays at rest at the bound for its restitution",
          "[dem][stability]") {
  CHECK(max_rayleigh_fraction_for(0.5) == max_rayleigh_fraction);
  CHECK(max_rayleigh_fraction_for(1.0) == max_rayleigh_fraction);
  for (double e : {0.5, 0.3, 0.1, 0.05}) {
    const double bound = max_rayleigh_fraction_for(e);
    INFO("restitution " << e << ", bound " << bound << " T_R");
    // At rest the bed's kinetic energy is its settled residue (1e-8 m g d per particle at e = 0.5,
    // 1e-12 at e = 0.05), the same at any stable step; an unstable one multiplies it.
    const double settled = dense_bed_restlessness(e, 0.2);
    CHECK(dense_bed_restlessness(e, bound) < 2.0 * settled);
    // The limit lies within 1.4 x the bound: the bound is not needlessly low, and the test can
    // tell a stable step from an unstable one.
    CHECK(dense_bed_restlessness(e, 1.4 * bound) > 100.0 * settled);
  }
}

TEST_CASE("a strongly damped scene is refused above its lower bound, naming it",
          "[dem][stability]") {
  Scene s = dense_bed();
  s.particle.restitution = 0.05;
  s.wall = s.particle;
  s.rayleigh_fraction = 0.3;  // accepted by the constant 0.5; runs away (measured above)
  CHECK_THROWS_WITH(plan_time_step(s), Catch::Contains("stable bound is 0.225") &&
                                           Catch::Contains("restitution 0.05"));
  s.rayleigh_fraction = 0.2;
  CHECK_NOTHROW(plan_time_step(s));
  s.wall.restitution = 0.5;  // the particle pairs still are damped that strongly
  s.rayleigh_fraction = 0.3;
  CHECK_THROWS(plan_time_step(s));
}
