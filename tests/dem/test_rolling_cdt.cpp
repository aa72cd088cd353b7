// LIGGGHTS' cdt rolling friction (scene rolling_model "cdt") against rigid-body mechanics:
// a constant moment mu_r F_n R* opposing the relative spin, perpendicular to the normal only,
// equal and opposite on a pair. Without sliding friction the spin decouples from translation, so
// the spin falls linearly at a rate given in closed form.
#include "scenes.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace scaleup::dem;
using namespace scaleup::dem::testing;

namespace {

constexpr double g = 9.81, mu_r = 0.1;

// Frictionless spheres on the bottom of a 100 m drum (locally a plane), cdt rolling friction.
Scene frictionless_cdt() {
  Scene s = open_space(0.5, 0.0, mu_r);
  s.drum_diameter_m = 100.0;
  s.gravity_m_per_s2 = g;
  s.rolling_model = RollingModel::cdt;
  s.time_step_s = 0.1 * rayleigh(s);
  return s;
}

double sphere_mass(const Scene& s, double r) {
  return s.particle.density_kg_per_m3 * 4.0 / 3.0 * M_PI * r * r * r;
}

// Static Hertz overlap under a load: F = 4/3 E* sqrt(R*) delta^3/2.
double static_overlap(double load, double modulus, double reduced_radius) {
  return std::pow(load / (4.0 / 3.0 * modulus * std::sqrt(reduced_radius)), 2.0 / 3.0);
}

Simulation one_on_wall(Scene s, const Vec3& spin, double& overlap) {
  s.particle_count = 1;
  const double r = 0.5 * s.particle_size.mean_m;
  overlap = static_overlap(sphere_mass(s, r) * g, effective_modulus_pa(s.particle, s.wall), r);
  std::vector<ParticleState> one(1);
  one[0].position = Vec3(0.0, -50.0 + r - overlap, 0.5);
  one[0].angular_velocity = spin;
  one[0].radius_m = r;
  return Simulation(s, one);
}

}  // namespace

TEST_CASE("cdt at a wall: the spin falls at mu_r m g (R - delta/2) / I, then stays near zero",
          "[dem][rolling][cdt]") {
  const Scene s = frictionless_cdt();
  const double r = 0.5 * s.particle_size.mean_m, w0 = 50.0;
  double overlap = 0.0;
  Simulation sim = one_on_wall(s, Vec3(w0, 0.0, 0.0), overlap);
  // I dw/dt = -mu_r F_el (R - delta/2), F_el = m g at rest, I = 2/5 m R^2.
  const double alpha = mu_r * g * (r - 0.5 * overlap) / (0.4 * r * r);
  const double t_stop = w0 / alpha, dt = sim.time_step().time_step_s;
  sim.step(static_cast<long>(0.5 * t_stop / dt));
  const double expected = w0 - alpha * sim.time_s();
  // 1 %: the contact's small vertical breathing (placed at the static overlap) modulates F_el.
  CHECK(sim.angular_velocities()[0].x() == Approx(expected).epsilon(0.01));
  sim.step(static_cast<long>(t_stop / dt));
  // A constant torque in an explicit step flips sign about zero; it never runs away from it.
  CHECK(std::abs(sim.angular_velocities()[0].x()) <= 2.0 * alpha * dt);
  CHECK(sim.positions()[0].x() == 0.0);  // no friction: the spin does not move the sphere
}

TEST_CASE("cdt leaves a spin about the contact normal alone; type A stops it",
          "[dem][rolling][cdt]") {
  Scene s = frictionless_cdt();
  const double w0 = 50.0;
  double overlap = 0.0;
  Simulation cdt = one_on_wall(s, Vec3(0.0, w0, 0.0), overlap);
  const long steps = static_cast<long>(0.05 / cdt.time_step().time_step_s);
  cdt.step(steps);
  CHECK(cdt.angular_velocities()[0].y() == Approx(w0).epsilon(1e-12));
  s.rolling_model = RollingModel::epsd_type_a;
  Simulation type_a = one_on_wall(s, Vec3(0.0, w0, 0.0), overlap);
  type_a.step(steps);
  CHECK(type_a.angular_velocities()[0].y() < 0.9 * w0);
}

TEST_CASE("cdt between two spheres: equal and opposite moments mu_r m g R*, total spin kept",
          "[dem][rolling][cdt]") {
  Scene s = frictionless_cdt();
  s.wall.rolling_friction = 0.0;  // only the pair resists: the lower sphere spins up freely
  s.particle_count = 2;
  const double r = 0.5 * s.particle_size.mean_m, m = sphere_mass(s, r), w0 = 50.0;
  const double e_pp = effective_modulus_pa(s.particle, s.particle);
  const double e_pw = effective_modulus_pa(s.particle, s.wall);
  const double wall_overlap = static_overlap(2.0 * m * g, e_pw, r);
  const double pair_overlap = static_overlap(m * g, e_pp, 0.5 * r);
  std::vector<ParticleState> two(2);
  two[0].position = Vec3(0.0, -50.0 + r - wall_overlap, 0.5);
  two[1].position = two[0].position + Vec3(0.0, 2.0 * r - pair_overlap, 0.0);
  two[1].angular_velocity = Vec3(0.0, 0.0, w0);  // the upper sphere spins about z
  two[0].radius_m = two[1].radius_m = r;
  Simulation sim(s, two);
  // I dw/dt = -+ mu_r F_el R*, F_el = m g (the upper sphere's weight), R* = R/2.
  const double alpha = mu_r * g * 0.5 * r / (0.4 * r * r);
  const double t_stop = w0 / (2.0 * alpha), dt = sim.time_step().time_step_s;
  sim.step(static_cast<long>(0.5 * t_stop / dt));
  const double t = sim.time_s();
  const double lower = sim.angular_velocities()[0].z(), upper = sim.angular_velocities()[1].z();
  CHECK(upper == Approx(w0 - alpha * t).epsilon(0.01));
  CHECK(lower == Approx(alpha * t).epsilon(0.01));
  CHECK(upper + lower == Approx(w0).epsilon(1e-12));  // equal inertias: the sum is conserved
  sim.step(static_cast<long>(t_stop / dt));
  // Both end spinning together at w0 / 2, to within the flip of one step.
  CHECK(std::abs(sim.angular_velocities()[1].z() - 0.5 * w0) <= 2.0 * alpha * dt);
}

TEST_CASE("scene key rolling_model selects the model; a bad value names the key",
          "[dem][rolling][scene]") {
  nlohmann::json j = {{"drum", {{"diameter", "10 cm"}, {"length", "4 cm"}}},
                      {"speed", "10 rpm"},
                      {"particles", {{"diameter", "5 mm"}, {"count", 100}}},
                      {"material",
                       {{"density", "1500 kg/m^3"}, {"shear_modulus", "2e6 Pa"},
                        {"poisson_ratio", 0.25}, {"restitution", 0.5}, {"static_friction", 0.8},
                        {"rolling_friction", 0.1}}}};
  CHECK(read_scene(j).rolling_model == RollingModel::epsd_type_a);
  j["rolling_model"] = "cdt";
  CHECK(read_scene(j).rolling_model == RollingModel::cdt);
  j["rolling_model"] = "type_b";
  CHECK_THROWS_WITH(read_scene(j), Catch::Contains("rolling_model"));
}
