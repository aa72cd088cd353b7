// Chung & Ooi (2011), "Benchmark tests for verifying discrete element modelling codes at particle
// impact level", Granular Matter 13:643-656: materials, closed forms and single impacts run
// through the engine (dem::Simulation with one or two particles). Set-ups and references:
// ../shared/benchmarks/chung-ooi.md; the digitised curves are the paper's figures as
// KratosMultiphysics/Kratos keeps them (applications/DEMApplication/tests/DEM3D_chung_ooi_tests).
#pragma once

#include "scenes.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace scaleup::dem::chung_ooi {

// Paper Table 2.
struct Solid {
  const char* name;
  double youngs_pa, poisson, density;
};
inline constexpr Solid glass{"glass", 4.8e10, 0.20, 2800}, limestone{"limestone", 2.0e10, 0.25, 2500},
    al_alloy_2{"Al alloy", 7.0e10, 0.30, 2699}, mg_alloy{"Mg alloy", 4.0e10, 0.35, 1800},
    al_oxide{"Al oxide", 3.8e11, 0.23, 4000}, cast_iron{"cast iron", 1.0e11, 0.25, 7000},
    al_alloy{"Al alloy", 7.0e10, 0.33, 2700}, steel{"steel", 2.08e11, 0.30, 7850},
    polyethylene{"polyethylene", 1.0e9, 0.40, 1400}, nylon{"nylon", 2.5e9, 0.40, 1000},
    copper{"copper", 1.2e11, 0.35, 8900};

inline Material material(const Solid& s, double restitution, double friction) {
  Material m;
  m.density_kg_per_m3 = s.density;
  m.shear_modulus_pa = s.youngs_pa / (2.0 * (1.0 + s.poisson));
  m.poisson_ratio = s.poisson;
  m.restitution = restitution;
  m.static_friction = friction;
  m.rolling_friction = 0.0;
  return m;
}

// The paper's plane is rigid (E* = E / (1 - nu^2) of the sphere alone): the wall is the sphere's
// material 1e12 times stiffer, which leaves 1e-12 of the wall in 1/E* and 1/G*.
inline Material rigid(Material m) {
  m.shear_modulus_pa *= 1e12;
  return m;
}

inline double sphere_mass(const Solid& s, double r) { return s.density * 4.0 / 3.0 * M_PI * r * r * r; }

// Hertz's impact of two elastic bodies at relative speed v (Johnson, Contact Mechanics, 1985,
// Sec. 11.4): the largest overlap and force, and the duration t_c = 2.9432 delta_max / v.
struct Hertz {
  double overlap, force, duration;
};
inline Hertz hertz(double reduced_mass, double reduced_radius, double modulus, double v) {
  const double d = std::pow(15.0 * reduced_mass * v * v / (16.0 * modulus * std::sqrt(reduced_radius)), 0.4);
  return {d, 4.0 / 3.0 * modulus * std::sqrt(reduced_radius) * std::pow(d, 1.5), 2.9432 * d / v};
}

// Steps per Hertz contact time. The integration error of an impact falls as dt^2 (test_contact:
// about dt^2.4): at t_c / 500 the restitution came out 0.03 % high at e = 0.5 and 0.25 % at
// e = 0.05 without tension (damping ratio 1.8); at t_c / 1000, 0.01 % and 0.1 %, a tenth of the
// 1 % tolerance or less (test 3 checks it against t_c / 2000).
inline constexpr double steps_per_contact = 1000.0;

// A scene for one impact: no gravity, the drum at rest and 100 m across, so that its wall under a
// sphere near the bottom is a plane to R / 50 m in curvature (and the pair tests run far from it).
inline Scene impact_scene(const Material& particle, const Material& wall, NormalModel model,
                          const std::vector<double>& radii, double dt) {
  Scene s = testing::open_space(particle.restitution);
  s.drum_diameter_m = 100.0;
  s.drum_length_m = 4.0;
  s.particle = particle;
  s.wall = wall;
  s.normal_model = model;
  s.particle_count = static_cast<long>(radii.size());
  // The neighbour grid's cells follow the largest diameter, the skin the smallest.
  s.particle_size.kind = SizeDistribution::Kind::discrete;
  for (double r : radii) {
    s.particle_size.sizes_m.push_back(2.0 * r);
    s.particle_size.fractions.push_back(1.0 / static_cast<double>(radii.size()));
  }
  s.time_step_s = dt;
  return s;
}

struct Body {
  Vec3 position = Vec3::Zero(), velocity = Vec3::Zero(), spin = Vec3::Zero();
  double radius = 0.0;
  double liquid_kg = 0.0;  // only to make a body heavy (test 8)
};

// What an impact gave: each body's velocity and spin after it, the largest overlap, the largest
// force on body 0 (m |dv|/dt over a step: velocity Verlet's mean of the step's two forces, which
// at the peak is the force to (dt/t_c)^2) and the time between the overlap's zero crossings.
struct Impact {
  std::vector<Vec3> velocity, spin;
  double max_overlap = 0.0, max_force = 0.0, duration = 0.0;
};

// Steps `sim` through one impact whose overlap `overlap()` gives; returns once the overlap has
// closed again and two more steps have passed (the last kick applied).
template <class Overlap>
Impact run_impact(Simulation& sim, Overlap overlap) {
  const double dt = sim.time_step().time_step_s;
  const double m0 = sim.masses()[0];
  Impact out;
  double previous = overlap(), t_in = -1.0, t_out = -1.0;
  Vec3 v_before = sim.velocities()[0];
  for (long k = 0; k < 10'000'000 && t_out < 0.0; ++k) {
    sim.step();
    const double now = overlap(), t = sim.time_s();
    if (previous <= 0.0 && now > 0.0) t_in = t - dt * now / (now - previous);
    if (previous > 0.0 && now <= 0.0) t_out = t - dt * now / (now - previous);
    out.max_overlap = std::max(out.max_overlap, now);
    out.max_force = std::max(out.max_force, m0 * (sim.velocities()[0] - v_before).norm() / dt);
    v_before = sim.velocities()[0];
    previous = now;
  }
  sim.step(2);
  out.duration = t_out - t_in;
  out.velocity.assign(sim.velocities().begin(), sim.velocities().end());
  out.spin.assign(sim.angular_velocities().begin(), sim.angular_velocities().end());
  return out;
}

inline std::vector<ParticleState> states(const std::vector<Body>& bodies) {
  std::vector<ParticleState> out(bodies.size());
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    out[i].position = bodies[i].position;
    out[i].velocity = bodies[i].velocity;
    out[i].angular_velocity = bodies[i].spin;
    out[i].radius_m = bodies[i].radius;
    out[i].liquid_kg = bodies[i].liquid_kg;
  }
  return out;
}

// A sphere of radius r hitting the wall at the drum's bottom, where the wall's normal is +y:
// `velocity` (y < 0: towards it) and `spin` at first touch, a few steps after the start.
inline Impact wall_impact(const Material& particle, const Material& wall, NormalModel model, double r,
                          const Vec3& velocity, const Vec3& spin, double dt) {
  const Scene s = impact_scene(particle, wall, model, {r}, dt);
  const double drum_r = 0.5 * s.drum_diameter_m;
  Body b;
  b.position = Vec3(0.0, -drum_r + r + 5.0 * dt * std::abs(velocity.y()), 0.5 * s.drum_length_m);
  b.velocity = velocity;
  b.spin = spin;
  b.radius = r;
  Simulation sim(s, states({b}));
  return run_impact(sim, [&] {
    const Vec3 x = sim.positions()[0];
    return std::hypot(x.x(), x.y()) + r - drum_r;
  });
}

// Two spheres meeting along y (body 1 above body 0), each at its given velocity and spin.
// `enforce_bound` false: a step above the bed's stability bound (plan_time_step), to measure it.
inline Impact pair_impact(const Material& particle, NormalModel model, Body low, Body high, double dt,
                          bool enforce_bound = true) {
  Scene s = impact_scene(particle, rigid(particle), model, {low.radius, high.radius}, dt);
  s.enforce_time_step_bound = enforce_bound;
  const double approach = std::abs(low.velocity.y() - high.velocity.y());
  low.position = Vec3(0.0, 0.0, 0.5 * s.drum_length_m);
  high.position = low.position + Vec3(0.0, low.radius + high.radius + 5.0 * dt * approach, 0.0);
  const double reach = low.radius + high.radius;
  Simulation sim(s, states({low, high}));
  return run_impact(sim, [&] { return reach - (sim.positions()[1] - sim.positions()[0]).norm(); });
}

}  // namespace scaleup::dem::chung_ooi
