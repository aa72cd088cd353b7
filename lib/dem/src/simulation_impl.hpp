// The state behind dem::Simulation, shared by the files that step and observe it, in parts that
// each hold their own state: the wall contacts' history, the liquid and spray, the guards' figures.
#pragma once

#include "contact_law.hpp"
#include "neighbours.hpp"
#include "particles.hpp"
#include "replay.hpp"

#include <cmath>
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

namespace scaleup::dem {

// What the force pass does to each chunk of particles once their forces are complete, while the
// chunk is still in the core's cache: nothing more, the step's second kick, or that kick and the
// next step's first kick and drift (a run of steps with nothing to do between them).
enum class AfterForces { nothing, kick, kick_and_drift };

// Wall contact history, one spring per particle and wall (a particle touches at most one end).
struct WallHistory {
  std::vector<Vec3> wall_shear;
  std::vector<Vec3> end_shear;  // empty without end walls
  // EPSD2's rolling spring torque at the drum wall and at an end wall (empty unless epsd2).
  std::vector<Vec3> wall_rolling_spring;
  std::vector<Vec3> end_rolling_spring;

  template <class W, class F> static void each_array(W& w, F&& fn) {
    fn(w.wall_shear, Sized::always, NotInFrame{}); fn(w.end_shear, Sized::when_used, NotInFrame{});
    fn(w.wall_rolling_spring, Sized::when_used, NotInFrame{});
    fn(w.end_rolling_spring, Sized::when_used, NotInFrame{});
  }
};

// Liquid and spray (liquid.cpp, spray.cpp); the arrays all empty without a liquid model.
struct LiquidState {
  std::vector<double> liquid;        // kg held by each particle
  std::vector<double> dry_mass;
  std::vector<double> capacity;      // kg each can hold in its pores
  // Scratch of one transfer pass, written whole before it is read: not state, so neither
  // renumbered nor checkpointed.
  std::vector<double> pair_flow;     // kg moved i -> j in a pair this step
  std::vector<double> liquid_delta;  // kg each particle gives (-) or gets in its own row
  double sprayed = 0.0;              // kg
  double spray_target = 0.0;         // kg
  double droplet_mass = 0.0;         // kg
  double droplets_due = 0.0;         // fractional droplets carried between steps
  long droplets = 0;
  long supersaturated = 0;
  std::optional<double> spray_end;
  std::mt19937_64 spray_rng;
  std::size_t next_nozzle = 0;
  std::vector<int>* hit_log = nullptr;  // while recording a replay: droplet recipients

  // The per-particle arrays (the scratch is not state).
  template <class L, class F> static void each_array(L& l, F&& fn) {
    const Sized u = Sized::when_used;
    fn(l.liquid, u, NotInFrame{}); fn(l.dry_mass, u, NotInFrame{}); fn(l.capacity, u, NotInFrame{});
  }
};

// Guards' and observers' figures of the last force pass (no per-particle arrays).
struct Guards {
  double max_overlap_last = 0.0;   // delta / R_min, this pass
  double max_overlap_seen = 0.0;
  long touching_pairs = 0;
  long wall_contacts = 0;
};

// The run's state: the particles, the list, the clock and the parts above, each with what it
// declares of its arrays (each_particle_array composes them).
struct Simulation::Impl : WallHistory, LiquidState, Guards {
  Scene scene;
  TimeStepPlan plan;
  Particles p;
  NeighbourList neighbours;
  ContactConstants particle_contact;
  ContactConstants wall_contact;
  Domain domain;
  double dt;
  double drum_speed;        // rad/s now (zero while settling)
  double end_wall_lo, end_wall_hi;  // z of the end walls; -+infinity in a periodic slice
  long step_count = 0;
  double time = 0.0;
  double rotation_start = 0.0;
  int thread_count = 1;

  // Every per-particle array of the run, listed once: the particles' own and those of the parts
  // above. Renumbering in space and the checkpoint with its size checks derive from this list.
  template <class S, class F> static void each_particle_array(S& s, F&& fn) {
    Particles::each_array(s.p, fn);
    WallHistory::each_array(s, fn);
    LiquidState::each_array(s, fn);
  }
  bool settling = false;

  std::optional<Replay> replay;         // scene.replay (replay.cpp)
  double kinetic_energy() const;       // translational + rotational (J)
  double rotated_revolutions() const {  // turns of the drum since it started, either way round
    return std::abs(scene.speed_rad_per_s) * (time - rotation_start) / (2.0 * M_PI);
  }
  bool replaying() const {
    return replay && replay->status.phase == ReplayStatus::Phase::replaying;
  }

  // Set by a force pass that ran the next step's first kick and drift: the next step starts
  // from its rebuild test, whose verdict the pass left in rebuild_due.
  bool drifted_ahead = false;
  bool rebuild_due = false;

  Impl(const Scene& s, std::vector<ParticleState> initial);
  void compute_forces(AfterForces after = AfterForces::nothing);
  void rebuild_neighbours();  // renumbers the particles in space first, when that is due
  void sort_in_space();
  void kick(double h);
  void drift(double h);
  void kick_range(double h, std::size_t lo, std::size_t hi);
  void drift_range(double h, std::size_t lo, std::size_t hi);
  void run(long steps);
  void step(bool run_ahead = false);
  bool spray_due(double step_end_s) const;
  bool transfer_due() const;
  bool nothing_after_step() const;
  void check_guards();
  void setup_liquid();
  void spray_step();
  void transfer_step();
  [[noreturn]] void throw_transfer_overshoot() const;  // GuardTripped: kappa gives more than held
  void absorb(std::size_t i, double kg);  // adds liquid and, if asked, its mass
  void deliver_droplet(std::size_t hit);   // one droplet (or the last remainder) to `hit`
  // The particle the next nozzle's droplet lands on, drawn with `rng` (liquid.cpp).
  std::size_t cast_droplet(std::mt19937_64& rng);
  // Replay (replay.cpp).
  using ReplayStatus = Simulation::ReplayStatus;
  void setup_replay();
  void replay_after_live_step();
  void replay_step();
  bool flow_is_steady();
  void begin_recording(bool steady);
  void record_contact_events();
  void store_frame(bool full);
  void load_frame(long frame);
  void reidentify();
  void replay_transfer(long recorded_step);
  [[noreturn]] void trip(std::size_t particle, const std::string& quantity, const std::string& why) const;
};

// The bed's free surface in the cross-section, y = intercept + slope x (observers.cpp).
struct FreeSurface {
  bool valid = false;
  double intercept_m = 0.0, slope = 0.0;
  double bend_rad = 0.0;          // slope change across it (quadratic fit)
  double slope_error = 0.0, bend_error_rad = 0.0;  // standard errors of the two fits
  double mean_diameter_m = 0.0;
};
std::vector<int> contacts_per_particle(const Simulation::Impl& s);
FreeSurface fit_free_surface(const Simulation::Impl& s, const std::vector<int>& contacts);

// Lattice placement of the scene's particles (filling.cpp).
std::vector<ParticleState> fill_drum(const Scene& scene);

}  // namespace scaleup::dem
