// Small scenes for the DEM tests: a drum large enough that its wall is far away (or locally
// flat), without gravity unless a test wants it.
#pragma once

#include "scaleup/dem.hpp"

#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace scaleup::dem::testing {

inline constexpr double table1_diameter_m = 6.2e-3;  // Table 1

inline Scene open_space(double restitution, double friction = 0.0, double rolling = 0.0) {
  Scene s;
  s.drum_diameter_m = 10.0;
  s.drum_length_m = 1.0;
  s.axial_boundary = AxialBoundary::walls;
  s.speed_rad_per_s = 0.0;
  s.particle_size.mean_m = table1_diameter_m;
  s.particle_count = 2;
  s.particle.restitution = restitution;
  s.particle.static_friction = friction;
  s.particle.rolling_friction = rolling;
  s.wall = s.particle;
  s.gravity_m_per_s2 = 0.0;
  return s;
}

inline double rayleigh(const Scene& s) {
  return rayleigh_time_s(0.5 * s.particle_size.mean_m, s.particle);
}

// What a run has reached, as the starting state of a new Simulation (another material, another
// time step): tangential histories are not carried, so a frictional bed readjusts slightly.
inline std::vector<ParticleState> state_of(const Simulation& sim) {
  std::vector<ParticleState> out(sim.size());
  for (std::size_t i = 0; i < sim.size(); ++i) {
    out[i].position = sim.positions()[i];
    out[i].velocity = sim.velocities()[i];
    out[i].angular_velocity = sim.angular_velocities()[i];
    out[i].radius_m = sim.radii()[i];
    if (!sim.liquid_kg().empty()) out[i].liquid_kg = sim.liquid_kg()[i];
  }
  return out;
}

// A dense bed: Table 1 spheres (6.2 mm) at fill level 0.4 in a static periodic slice of an
// 8 cm drum, 4.8 diameters long: about 270 particles, 7 layers deep, most with 4-6 contacts.
inline Scene dense_bed(double stiffness_factor = 1.0) {
  Scene s;
  s.drum_diameter_m = 0.08;
  s.drum_length_m = 0.03;
  s.axial_boundary = AxialBoundary::periodic;
  s.speed_rad_per_s = 0.0;
  s.particle_size.mean_m = table1_diameter_m;
  s.fill_level = 0.4;
  s.particle.shear_modulus_pa *= stiffness_factor;
  s.wall = s.particle;
  s.settle_max_s = 0.5;
  return s;
}

// Kinetic + gravitational + Hertz elastic energy (the normal force's potential, 8/15 E* sqrt(R*)
// delta^5/2, pairs and cylinder wall; periodic slice, no end walls). Conserved exactly by the
// equations of motion of an elastic, frictionless bed; the integrator's drift is what is left.
inline double mechanical_energy(const Simulation& sim) {
  const Scene& s = sim.scene();
  const double e_pp = effective_modulus_pa(s.particle, s.particle);
  const double e_pw = effective_modulus_pa(s.particle, s.wall);
  const double length = s.drum_length_m, drum_r = 0.5 * s.drum_diameter_m;
  const auto x = sim.positions();
  const auto r = sim.radii();
  const auto m = sim.masses();
  double e = sim.kinetic_energy_j();
  for (std::size_t i = 0; i < sim.size(); ++i) {
    e += m[i] * s.gravity_m_per_s2 * x[i].y();
    const double wall = std::hypot(x[i].x(), x[i].y()) + r[i] - drum_r;
    if (wall > 0.0) e += 8.0 / 15.0 * e_pw * std::sqrt(r[i]) * std::pow(wall, 2.5);
    for (std::size_t j = i + 1; j < sim.size(); ++j) {
      Vec3 d = x[i] - x[j];
      d.z() -= length * std::round(d.z() / length);
      const double overlap = r[i] + r[j] - d.norm();
      if (overlap > 0.0)
        e += 8.0 / 15.0 * e_pp * std::sqrt(r[i] * r[j] / (r[i] + r[j])) * std::pow(overlap, 2.5);
    }
  }
  return e;
}

// A frictional bed of 2400 spheres (above the size from which the sort runs) in a turning
// periodic slice, settled and rolling: most particles hold contacts whose tangential springs
// live across many rebuilds. Sprayed with drops large enough to oversaturate the sphere they
// hit, so that the liquid moves between touching particles too (and the masses with it). The
// material is 10x softer than Table 1's so that settling takes few steps; the bookkeeping under
// test does not depend on the stiffness.
inline Scene sprayed_rolling_bed(bool sort = true) {
  Scene s;
  s.drum_diameter_m = 0.1;
  s.drum_length_m = 0.02;
  s.axial_boundary = AxialBoundary::periodic;
  s.speed_rad_per_s = 2.0;
  s.particle_size.mean_m = 3e-3;
  s.particle_count = 2400;
  s.particle.shear_modulus_pa *= 0.1;
  s.particle.rolling_friction = 0.05;
  s.wall = s.particle;
  s.rolling_model = RollingModel::cdt;
  s.settle_max_s = 0.3;
  s.liquid = LiquidModel{};
  SprayModel spray;
  spray.flow_rate_m3_per_s = 2e-5;
  spray.droplet_diameter_m = 3e-3;
  spray.nozzles = {Nozzle{0.01, 0.0, 0.03}};
  s.spray = spray;
  s.sort_in_space = sort;
  return s;
}

// A run checkpointed mid-way and its continuation from the checkpoint: the settled scene stepped
// 2000 steps, saved to `path`, stepped 3000 more; and a run loaded from `path` stepped as far.
struct ResumedRun {
  Simulation straight, resumed;
};
inline ResumedRun straight_and_resumed(const Scene& s, const std::string& path) {
  Simulation straight(s);
  straight.settle();
  straight.step(2000);
  straight.save_checkpoint(path);
  straight.step(3000);
  Simulation resumed = Simulation::load_checkpoint(s, path);
  resumed.step(3000);
  std::remove(path.c_str());
  return {std::move(straight), std::move(resumed)};
}

// The two runs' states equal to the bit: time, positions, velocities, spins and liquid.
inline bool same_state(const Simulation& a, const Simulation& b) {
  if (a.size() != b.size() || a.time_s() != b.time_s()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a.positions()[i] != b.positions()[i] || a.velocities()[i] != b.velocities()[i] ||
        a.angular_velocities()[i] != b.angular_velocities()[i] ||
        (!a.liquid_kg().empty() && a.liquid_kg()[i] != b.liquid_kg()[i]))
      return false;
  return true;
}

}  // namespace scaleup::dem::testing
