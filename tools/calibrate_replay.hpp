// The simulations behind `scaleup calibrate`: the lab slice's mechanics recorded once, and the
// liquid replayed over that recording for each candidate kappa, sampled as the lab samples.
#pragma once

#include "scaleup/dem.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace scaleup::cli {

// The recorded state holds no liquid: the spray is held back until the replay has begun (see
// calibration_scene), so every kappa starts from the same state and its own first droplet.
struct Recording {
  dem::Scene scene;                   // as recorded (calibration_scene of the lab's)
  std::string path;                   // checkpoint at the start of the replay
  double spray_start_rotation_s = 0;  // drum rotation time when the spray starts
  double run_end_rotation_s = 0;      // the run's last instant (spray and the rotation after it)
  long particles = 0;
  double wall_s = 0;    // the recording's own time (0 when reused)
  bool reused = false;  // an earlier calibrate's recording for the same scene
  dem::Simulation::ReplayStatus status;
};

// The lab scene with its spray started after the replay can have begun (max_wait + record
// revolutions, plus a tenth of one) and its rotation lengthened by as much, so that the process
// after the spray starts is the lab's. Needs scene.replay, spray and liquid.
dem::Scene calibration_scene(dem::Scene scene);

// Settles and turns the drum until the replay begins and saves that state at `path`, or, when
// `path` already holds the state of this very scene, reuses it.
Recording record_replay(const dem::Scene& scene, const std::string& path, int threads);

// The experiment sampler's contents (Sec. 4.1: five samples on the bed's surface, liquid over dry
// mass) at each of `times_since_spray_s` (ascending, within the run), replayed from the recording
// with `kappa` and droplets drawn from `droplet_seed`. One vector of sample contents per time.
// Throws dem::GuardTripped when the transfer gives a particle more than it holds (per_step at a
// kappa times a particle's contacts above 1: the engine's guard).
std::vector<std::vector<double>> replay_samples(const Recording& recording, double kappa,
                                                std::uint64_t droplet_seed,
                                                const std::vector<double>& times_since_spray_s);

}  // namespace scaleup::cli
