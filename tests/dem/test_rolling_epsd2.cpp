// EPSD2 rolling resistance (scene rolling_model "epsd2"; Ai, Chen, Rotter & Ooi 2011, LIGGGHTS 3.8
// rolling_model_epsd2.h): the kernel against its definition, M_r = k_r x the accumulated
// rotation, k_r = 8 G* sqrt(R* delta) R*^2, held at mu_r R* |F_n|; a sphere on a wall against
// rigid-body mechanics (below mobilisation an undamped torsion spring, above it a constant
// moment); a pair's torques equal and opposite; a checkpoint mid-contact resumed bit for bit.
#include "../../lib/dem/src/contact_law.hpp"  // lib/dem internals: the kernel alone
#include "scenes.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace scaleup::dem;
using namespace scaleup::dem::testing;

namespace {

constexpr double g = 9.81, mu_r = 0.1;

// Frictionless spheres on the bottom of a 100 m drum (locally a plane), epsd2 rolling: without
// sliding friction the spin decouples from translation.
Scene frictionless_epsd2(double rolling = mu_r) {
  Scene s = open_space(0.5, 0.0, rolling);
  s.drum_diameter_m = 100.0;
  s.gravity_m_per_s2 = g;
  s.rolling_model = RollingModel::epsd2;
  s.time_step_s = 0.1 * rayleigh(s);
  return s;
}

double sphere_mass(const Scene& s, double r) { return s.particle.density_kg_per_m3 * 4.0 / 3.0 * M_PI * r * r * r; }

// Static Hertz overlap under a load: F = 4/3 E* sqrt(R*) delta^3/2.
double static_overlap(double load, double modulus, double reduced_radius) {
  return std::pow(load / (4.0 / 3.0 * modulus * std::sqrt(reduced_radius)), 2.0 / 3.0);
}

Simulation one_on_wall(const Scene& s, const Vec3& spin, double& overlap) {
  const double r = 0.5 * s.particle_size.mean_m;
  overlap = static_overlap(sphere_mass(s, r) * g, effective_modulus_pa(s.particle, s.wall), r);
  std::vector<ParticleState> one(1);
  one[0].position = Vec3(0.0, -50.0 + r - overlap, 0.5);
  one[0].angular_velocity = spin;
  one[0].radius_m = r;
  Scene single = s;
  single.particle_count = 1;
  return Simulation(single, one);
}

// The rolling stiffness at the wall at rest, k_r = 8 G* sqrt(R delta) R^2 (R* = R_i at a wall).
double wall_stiffness(const Scene& s, double overlap) {
  const double r = 0.5 * s.particle_size.mean_m;
  return 8.0 * effective_shear_modulus_pa(s.particle, s.wall) * std::sqrt(r * overlap) * r * r;
}

ContactConstants kernel_constants(double rolling) {
  ContactConstants c{};
  c.shear_modulus = 3e8;
  c.rolling = rolling;
  return c;
}

}  // namespace

TEST_CASE("epsd2 kernel: the torque is k_r times the rotation below the cap, the cap above it",
          "[dem][rolling][epsd2]") {
  const ContactConstants c = kernel_constants(mu_r);
  const double overlap = 2e-5, radius = 1.5e-3, f_n = 0.7, dt = 1e-8;
  const HertzSpring hs = hertz_spring(c, overlap, radius);
  const NormalForce fn{f_n, 0.0};
  const double k_r = 8.0 * c.shear_modulus * std::sqrt(radius * overlap) * radius * radius;
  const double cap = mu_r * radius * f_n;
  const V3 n{0.0, 0.0, 1.0};
  // A spin partly about the normal: only (2, -1, 0) rad/s turns the spring.
  const V3 spin{2.0, -1.0, 5.0};
  V3 spring{0.0, 0.0, 0.0};
  const int steps = 1000;  // k_r |w_t| N dt = 0.2 cap (k_r = 0.94 N m): still elastic
  V3 m{0.0, 0.0, 0.0};
  for (int k = 0; k < steps; ++k) m = epsd2_torque(c, hs, fn, radius, spin, n, spring, dt);
  const double angle = steps * dt;
  CHECK(m.x == Approx(k_r * 2.0 * angle).epsilon(1e-9));
  CHECK(m.y == Approx(-k_r * 1.0 * angle).epsilon(1e-9));
  CHECK(m.z == 0.0);  // (3) the spin about the normal adds nothing
  CHECK(spring.x == m.x);
  REQUIRE(std::sqrt(dot(m, m)) < cap);
  // Past full mobilisation the torque is held at the cap, along the accumulated rotation.
  for (int k = 0; k < 5 * steps; ++k) m = epsd2_torque(c, hs, fn, radius, spin, n, spring, dt);
  CHECK(std::sqrt(dot(m, m)) == Approx(cap).epsilon(1e-12));
  CHECK(m.x / m.y == Approx(-2.0).epsilon(1e-12));
  // Turning back unloads it elastically from the cap at once.
  const V3 held = m;
  m = epsd2_torque(c, hs, fn, radius, (-1.0) * spin, n, spring, dt);
  CHECK(m.x == Approx(held.x - k_r * 2.0 * dt).epsilon(1e-12));
  // A pure spin about the normal: no torque at all.
  V3 untouched{0.0, 0.0, 0.0};
  CHECK(dot(epsd2_torque(c, hs, fn, radius, V3{0.0, 0.0, 40.0}, n, untouched, dt), V3{1.0, 1.0, 1.0}) == 0.0);
  // (4) mu_r = 0: no torque, no stored spring, no NaN from the zero cap.
  V3 none{0.0, 0.0, 0.0};
  const V3 zero = epsd2_torque(kernel_constants(0.0), hs, fn, radius, spin, n, none, dt);
  CHECK((zero.x == 0.0 && zero.y == 0.0 && zero.z == 0.0 && none.x == 0.0 && none.y == 0.0));
}

TEST_CASE("epsd2 at a wall below mobilisation: an undamped torsion spring, w = w0 cos(t sqrt(k_r / I))",
          "[dem][rolling][epsd2]") {
  const Scene s = frictionless_epsd2();
  const double r = 0.5 * s.particle_size.mean_m, m = sphere_mass(s, r), inertia = 0.4 * m * r * r;
  const double k_r = wall_stiffness(s, static_overlap(m * g, effective_modulus_pa(s.particle, s.wall), r));
  // A fifth of the spin that would mobilise it: the spring's peak k_r theta = w0 sqrt(k_r I).
  const double w0 = 0.2 * mu_r * r * m * g / std::sqrt(k_r * inertia);
  double overlap = 0.0;
  Simulation sim = one_on_wall(s, Vec3(w0, 0.0, 0.0), overlap);
  const double omega = std::sqrt(k_r / inertia), period = 2.0 * M_PI / omega;
  const double dt = sim.time_step().time_step_s;
  const long half = std::lround(0.5 * period / dt);
  // Over 10 periods the spin swings between -+w0 and does not decay (no rolling dashpot).
  double high = 0.0, low = 0.0;
  for (long k = 0; k < 20 * half; ++k) {
    sim.step(1);
    high = std::max(high, sim.angular_velocities()[0].x());
    low = std::min(low, sim.angular_velocities()[0].x());
  }
  // 1 %: the explicit step's period error (w dt = 0.1 here) and the contact's small breathing,
  // which modulates k_r through sqrt(delta).
  CHECK(high == Approx(w0).epsilon(0.01));
  CHECK(low == Approx(-w0).epsilon(0.01));
  CHECK(sim.positions()[0].x() == 0.0);
}

TEST_CASE("epsd2 at a wall above mobilisation: the spin falls at mu_r m g R / I, then rocks below the cap",
          "[dem][rolling][epsd2]") {
  const Scene s = frictionless_epsd2();
  const double r = 0.5 * s.particle_size.mean_m, m = sphere_mass(s, r), inertia = 0.4 * m * r * r;
  const double w0 = 50.0;
  double overlap = 0.0;
  Simulation sim = one_on_wall(s, Vec3(w0, 0.0, 0.0), overlap);
  // I dw/dt = -mu_r |F_n| R, F_n = m g at rest, R* = R at a wall (LIGGGHTS' epsd2 takes radi).
  const double alpha = mu_r * m * g * r / inertia;
  const double t_stop = w0 / alpha, dt = sim.time_step().time_step_s;
  sim.step(static_cast<long>(0.5 * t_stop / dt));
  // 1 %: the breathing of F_n, and the few steps the spring takes to reach the cap.
  CHECK(sim.angular_velocities()[0].x() == Approx(w0 - alpha * sim.time_s()).epsilon(0.01));
  sim.step(static_cast<long>(t_stop / dt));
  // Stopped, it rocks on the spring: the most the cap's stored energy gives, M^2 / 2 k_r = I w^2 / 2.
  const double rocking = mu_r * m * g * r / std::sqrt(wall_stiffness(s, overlap) * inertia);
  CHECK(std::abs(sim.angular_velocities()[0].x()) <= 1.05 * rocking);
  CHECK(sim.positions()[0].x() == 0.0);
}

TEST_CASE("epsd2 leaves a spin about the contact normal alone; mu_r = 0 leaves every spin alone",
          "[dem][rolling][epsd2]") {
  const double w0 = 50.0;
  double overlap = 0.0;
  Simulation about_normal = one_on_wall(frictionless_epsd2(), Vec3(0.0, w0, 0.0), overlap);
  const long steps = static_cast<long>(0.05 / about_normal.time_step().time_step_s);
  about_normal.step(steps);
  CHECK(about_normal.angular_velocities()[0].y() == Approx(w0).epsilon(1e-12));
  // The epsd2 term compiled in (skip.rolling off) with mu_r = 0: the spin is untouched to the bit.
  Scene free = frictionless_epsd2(0.0);
  free.skip.rolling = false;
  Simulation rolling_free = one_on_wall(free, Vec3(w0, 0.0, 0.0), overlap);
  rolling_free.step(steps);
  CHECK(rolling_free.angular_velocities()[0].x() == w0);
}

TEST_CASE("epsd2 between two spheres: equal and opposite torques, the total spin kept",
          "[dem][rolling][epsd2]") {
  Scene s = frictionless_epsd2();
  s.wall.rolling_friction = 0.0;  // only the pair resists: the lower sphere turns freely
  s.particle_count = 2;
  const double r = 0.5 * s.particle_size.mean_m, m = sphere_mass(s, r), w0 = 50.0;
  const double wall_overlap = static_overlap(2.0 * m * g, effective_modulus_pa(s.particle, s.wall), r);
  const double pair_overlap = static_overlap(m * g, effective_modulus_pa(s.particle, s.particle), 0.5 * r);
  std::vector<ParticleState> two(2);
  two[0].position = Vec3(0.0, -50.0 + r - wall_overlap, 0.5);
  two[1].position = two[0].position + Vec3(0.0, 2.0 * r - pair_overlap, 0.0);
  two[1].angular_velocity = Vec3(0.0, 0.0, w0);  // the upper sphere spins about z, across the normal
  two[0].radius_m = two[1].radius_m = r;
  Simulation sim(s, two);
  // Mobilised: I dw/dt = -+ mu_r m g R*, R* = R / 2, until both turn at w0 / 2.
  const double alpha = mu_r * g * 0.5 * r / (0.4 * r * r);
  const double dt = sim.time_step().time_step_s;
  sim.step(static_cast<long>(0.25 * w0 / alpha / dt));
  const double lower = sim.angular_velocities()[0].z(), upper = sim.angular_velocities()[1].z();
  CHECK(upper == Approx(w0 - alpha * sim.time_s()).epsilon(0.01));
  CHECK(upper + lower == Approx(w0).epsilon(1e-12));  // equal inertias: the sum is conserved
}

TEST_CASE("a run with epsd2 resumed from a checkpoint mid-contact continues bit for bit",
          "[dem][rolling][epsd2][checkpoint]") {
  // A turning drum with end walls: pair, drum-wall and end-wall rolling springs all hold torque
  // when the checkpoint is written.
  Scene s;
  s.drum_diameter_m = 0.06;
  s.drum_length_m = 0.02;
  s.speed_rad_per_s = 2.0;
  s.particle_size.mean_m = 5e-3;
  s.particle_count = 150;
  s.particle.rolling_friction = 0.1;
  s.wall.rolling_friction = 0.1;
  s.rolling_model = RollingModel::epsd2;
  s.settle_max_s = 0.2;
  const ResumedRun run = straight_and_resumed(s, "checkpoint_epsd2_test.bin");
  CHECK(same_state(run.resumed, run.straight));
}

TEST_CASE("scene key rolling_model accepts epsd2", "[dem][rolling][scene][epsd2]") {
  nlohmann::json j = {{"drum", {{"diameter", "10 cm"}, {"length", "4 cm"}}},
                      {"speed", "10 rpm"},
                      {"particles", {{"diameter", "5 mm"}, {"count", 100}}},
                      {"material",
                       {{"density", "1500 kg/m^3"}, {"shear_modulus", "2e6 Pa"},
                        {"poisson_ratio", 0.25}, {"restitution", 0.5}, {"static_friction", 0.8},
                        {"rolling_friction", 0.1}}},
                      {"rolling_model", "epsd2"}};
  CHECK(read_scene(j).rolling_model == RollingModel::epsd2);
}
