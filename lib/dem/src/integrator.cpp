// Time integration: velocity Verlet (kick-drift-kick) and the run loop that steps it.
//
// One step of length dt, for each particle:
//   kick    v += dt/2 F/m - dt/2 g, w += dt/2 T/I (type A's rolling moment may stop the spin here,
//           never reverse it)
//   drift   x += dt v, and the end-of-step velocity predicted from the last force,
//           v_end = v + dt/2 F/m - dt/2 g, which the normal damping sees
//   forces  at the new positions (forces.cpp), after a neighbour rebuild if one is due
//   kick    the same half kick with the new forces.
// Velocity Verlet is second order and symplectic for the conservative part of the contact force,
// so an elastic collision returns its energy to O(dt^2) (tests/dem), and it needs one force pass
// per step. The damping and the tangential spring see the half-step velocity, as in LIGGGHTS,
// which keeps the scheme explicit.
//
// Fused passes. The force pass completes the particles' forces chunk by chunk, and what it then
// does with a chunk, still in the core's cache, is its AfterForces (simulation_impl.hpp): nothing
// (the set-up's pass), the step's second kick, or that kick and the next step's first kick and
// drift, with the largest move for the next rebuild test (kick_and_drift: a run of steps with
// nothing between two of them that reads the state, no spray, transfer or replay). The next step
// then finds drifted_ahead set and starts from the pass's rebuild verdict (rebuild_due) instead
// of its own kick and drift. The arithmetic is the same, in the same order, so a fused run is
// bit-identical to single steps; and none of it depends on the thread count.
#include "rolling_models.hpp"
#include "simulation_impl.hpp"
#include "team_split.hpp"

#include <omp.h>

#include <atomic>
#include <cmath>

namespace scaleup::dem {

void Simulation::Impl::kick(double h) {
  const std::size_t n = p.size();
  std::atomic<std::size_t> taken{0};
#pragma omp parallel num_threads(thread_count) if (n >= parallel_threshold)
  split_from_both_ends(taken, n, particle_chunk, [&](std::size_t lo, std::size_t hi) { kick_range(h, lo, hi); });
}

void Simulation::Impl::drift(double h) {
  const std::size_t n = p.size();
  std::atomic<std::size_t> taken{0};
#pragma omp parallel num_threads(thread_count) if (n >= parallel_threshold)
  split_from_both_ends(taken, n, particle_chunk, [&](std::size_t lo, std::size_t hi) { drift_range(h, lo, hi); });
}

void Simulation::Impl::kick_range(double h, std::size_t lo, std::size_t hi) {
  const double g = scene.gravity_m_per_s2;
  // Only type A leaves its moment to the kick; cdt is a torque already in p.torque.
  const bool rolling = rolling_model_row(scene.rolling_model).term == Roll::type_a &&
                       (particle_contact.rolling > 0.0 || wall_contact.rolling > 0.0 || !scene.skip.rolling);
  // Plain pointers, held by value: through `p` the compiler must reload each array's address
  // after every store, and the loop would not vectorise.
  Vec3* v = p.v.data();
  Vec3* w = p.w.data();
  const Vec3* f = p.f.data();
  const Vec3* torque = p.torque.data();
  const double* inv_mass = p.inv_mass.data();
  const double* inv_inertia = p.inv_inertia.data();
  const double* moment = p.rolling.data();
  for (std::size_t i = lo; i < hi; ++i) {
    v[i] += h * inv_mass[i] * f[i];
    v[i].y() -= h * g;
    Vec3 spin_now = w[i] + (h * inv_inertia[i]) * torque[i];
    if (rolling && moment[i] > 0.0) {
      // Type A rolling resistance opposes the spin; it may stop it within a step, not reverse it.
      const double spin = spin_now.norm();
      const double loss = h * inv_inertia[i] * moment[i];
      spin_now *= spin > loss ? (spin - loss) / spin : 0.0;
    }
    w[i] = spin_now;
  }
}

void Simulation::Impl::drift_range(double h, std::size_t lo, std::size_t hi) {
  const double half = 0.5 * h, g = scene.gravity_m_per_s2;
  Vec3* x = p.x.data();
  Vec3* v_end = p.v_end.data();
  const Vec3* v = p.v.data();
  const Vec3* f = p.f.data();
  const double* inv_mass = p.inv_mass.data();
  for (std::size_t i = lo; i < hi; ++i) {
    x[i] += h * v[i];
    // The normal damping is evaluated at the end-of-step velocity predicted from the last force;
    // at the half-step velocity it would lag by dt/2 and lose 1.3 % of e = 0.1 at T_R/50.
    v_end[i] = v[i] + half * inv_mass[i] * f[i];
    v_end[i].y() -= half * g;
  }
}

// A run of steps. Between two steps of a run nothing reads the state, so when the step leaves
// nothing to do after its second kick (no spray, no transfer, no replay), the force pass runs
// the next step's first kick and drift on each chunk right after its second kick: one pass over
// the particles instead of four, each in cache (README, Speed). The arithmetic is the same, in the
// same order, so the run is bit-identical to single steps.
void Simulation::Impl::run(long steps) {
  for (long k = 0; k < steps; ++k) step(k + 1 < steps);
}

// What step() does after its second kick, asked at the time the step ends: before the step by
// nothing_after_step(), after it by step() itself.
bool Simulation::Impl::spray_due(double step_end_s) const {
  return scene.spray && !spray_end && !settling && step_end_s - rotation_start >= scene.spray->start_delay_s;
}
bool Simulation::Impl::transfer_due() const {
  return supersaturated > 0 || (!scene.skip.liquid && !liquid.empty());
}
bool Simulation::Impl::nothing_after_step() const {
  return !spray_due(time + dt) && !transfer_due() && !(replay && !settling);
}

void Simulation::Impl::step(bool run_ahead) {
  if (replaying()) {
    replay_step();
    return;
  }
  bool rebuild;
  if (drifted_ahead) {
    rebuild = rebuild_due;
    drifted_ahead = false;
  } else {
    kick(0.5 * dt);
    drift(dt);
    rebuild = neighbours.needs_rebuild(p);
  }
  if (rebuild) {
    check_guards();  // before wrapping, so that a runaway particle is named where it is
    rebuild_neighbours();
  }
  compute_forces(run_ahead && nothing_after_step() ? AfterForces::kick_and_drift : AfterForces::kick);
  ++step_count;
  time += dt;
  if (max_overlap_last > max_overlap_fraction) check_guards();
  // Liquid changes masses, so it comes after the step's second kick; none of it runs before the
  // spray starts (no liquid) or while no particle is supersaturated (no transfer).
  if (spray_due(time)) spray_step();
  if (transfer_due()) transfer_step();
  if (replay && !settling) replay_after_live_step();
}

}  // namespace scaleup::dem
