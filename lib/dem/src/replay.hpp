// Replay of the steady flow (issue 6; settings and contract in scaleup/dem.hpp, ReplaySettings).
//
// The liquid model needs three things from the mechanics: which particle each droplet lands on,
// which contacts begin (per_contact transfer) or are open (per_step), and, for the samplers and
// observers, where the particles are. A recording keeps exactly these for K revolutions, indexed
// by the step within the recording; replaying it costs a few memory reads per droplet and per
// contact event, where the mechanics cost a force pass over every pair in every step.
#pragma once

#include "particles.hpp"
#include "scaleup/dem.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <random>
#include <unordered_map>
#include <vector>

namespace scaleup::dem {

// A contact between particles i < j. Ends (per_step transfer only) are stored as i = -1 - i.
struct ContactEvent {
  int i, j;
};
// One number per pair, ordered as the pair list is (i, then j): the key of the open-contact index.
inline std::uint64_t pair_key(int i, int j) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(i)) << 32) |
         static_cast<std::uint32_t>(j);
}

struct FlowRecording {
  long steps = 0;                          // recorded steps (a whole number of frames)
  long frame_steps = 1;                    // steps between frames
  std::vector<std::int64_t> hit_start{0};  // step s: hits[hit_start[s] .. hit_start[s+1])
  std::vector<int> hits;                   // droplet recipients, in casting order
  std::vector<std::int64_t> event_start{0};
  std::vector<ContactEvent> events;        // per step in pair order (the live pass's order)
  std::vector<ContactEvent> open_at_start; // per_step: contacts already open at step 0
  // Frame f: the state before step f * frame_steps, particle-major (f * n + i), one vector per
  // array Particles::each_array marks InFrame, in its order (positions first). Floats: they feed
  // samplers and observers, never the liquid balance.
  std::vector<std::vector<Eigen::Vector3f>> frames =
      std::vector<std::vector<Eigen::Vector3f>>(Particles::frame_arrays());
  const std::vector<Eigen::Vector3f>& positions() const { return frames.front(); }
  std::vector<std::uint8_t> contacts;      // contacts per particle (observers, samplers)
  std::vector<Eigen::Vector3f> x_end;      // after the last recorded step
  std::size_t bytes() const;
  std::size_t frame_values() const {
    std::size_t total = x_end.size();
    for (const auto& f : frames) total += f.size();
    return total;
  }
};

struct Replay {
  ReplaySettings settings;
  Simulation::ReplayStatus status;
  long steps_per_revolution = 0;
  // Steady-flow detection: the frames of the revolution under way (angle NaN where no surface
  // was found) and the means of the finished ones.
  long revolution_index = -1;
  std::vector<double> frame_energy, frame_angle;
  long waited_steps = 0;
  std::vector<Simulation::RevolutionMeans> log;  // every finished revolution of the wait
  FlowRecording rec;
  // Replay position.
  long cursor = 0;                          // step within the recording
  std::int64_t hit_cursor = 0;
  long frame = -1;                          // frame loaded into the particle arrays
  std::vector<ContactEvent> open;           // per_step: contacts open now
  std::unordered_map<std::uint64_t, std::size_t> open_index;  // replay: pair -> place in open
  std::vector<double> out, in;              // per-particle scratch of one transfer pass
  std::vector<int> touched;
  // Droplets cast anew onto the recorded positions (Simulation::recast_replay_droplets).
  bool recast = false;
  std::mt19937_64 recast_rng;
};

// A one-to-one assignment target[p] = q of particles at `from` to particles at `to`, nearest
// first (greedy over candidate pairs sorted by distance), only between particles of the same
// size class; in a periodic slice z distances are taken to the nearest image. Returns the mean
// distance of the assignment.
double match_nearest(const std::vector<Eigen::Vector3f>& from,
                     const std::vector<Eigen::Vector3f>& to, const std::vector<int>& size_class,
                     double cell_m, double periodic_length_m, std::vector<int>& target);

}  // namespace scaleup::dem
