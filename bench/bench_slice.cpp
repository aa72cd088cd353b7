// Throughput of the DEM kernel on the paper's Table 3 small slice (D = 10 cm, W = 4 cm periodic,
// d = 2.5 mm, 8000 particles, 12.7 rpm, Table 1 material, rolling friction on): particle-steps
// per second at 1 and 2 threads, measured in one run on the same settled bed. The third argument
// picks the rolling model: epsd_type_a (default) or cdt (LIGGGHTS', for bench/liggghts_compare.sh).
// A fourth argument names a checkpoint: loaded when it exists, else written after settling, so
// that repeated measurements skip the minute of settling and start from one bed. Every timed run
// starts from that bed.
//   cmake --build build --target bench && ./build/bench/bench_slice [steps] [particles] [model] [state]
#include "table3_slice.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

using namespace scaleup::dem;

int main(int argc, char** argv) {
  const long steps = argc > 1 ? std::atol(argv[1]) : 4000;
  Scene s = table3_small_slice(argc > 2 ? std::atol(argv[2]) : 8000);
  if (argc > 3 && std::strcmp(argv[3], "cdt") == 0) s.rolling_model = RollingModel::cdt;
  const char* state = argc > 4 ? argv[4] : nullptr;
  const auto t0 = std::chrono::steady_clock::now();
  bool settled = true;
  Simulation sim = state && std::ifstream(state) ? Simulation::load_checkpoint(s, state) : Simulation(s);
  if (sim.steps() == 0) {
    settled = sim.settle();
    sim.step(static_cast<long>(0.3 / sim.time_step().time_step_s));  // let the bed start rolling
    if (state) sim.save_checkpoint(state);
  }
  const double settle_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("rolling model %s\n", s.rolling_model == RollingModel::cdt ? "cdt" : "epsd_type_a");
  std::printf("particles %zu  dt %.3e s (%.2f T_R)  settled %s in %.2f s simulated, %.1f s wall\n",
              sim.size(), sim.time_step().time_step_s, sim.time_step().rayleigh_fraction,
              settled ? "yes" : "no", sim.time_s(), settle_s);
  // Best of three alternating rounds: the machine is shared, and the best run is the one least
  // disturbed by others. Every timed run starts from the same bed (the settled state, reloaded
  // from its checkpoint), the state LIGGGHTS' first timed run starts from in
  // bench/liggghts_compare.sh: stepped on from run to run, the bed flows more, and the later runs
  // rebuild the list up to 3x as often.
  const std::string start =
      state ? std::string(state)
            : (std::filesystem::temp_directory_path() / ("bench_slice_start_" + std::to_string(getpid()) + ".ckpt")).string();
  if (!state) sim.save_checkpoint(start);
  double rate[3] = {0, 0, 0};
  for (int round = 0; round < 3; ++round)
    for (int threads : {1, 2}) {
      Simulation run = Simulation::load_checkpoint(s, start);
      run.set_threads(threads);
      const auto a = std::chrono::steady_clock::now();
      run.step(steps);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
      const double r = static_cast<double>(steps) * run.size() / wall;
      rate[threads] = std::max(rate[threads], r);
      std::printf("round %d, threads %d: %.2f M particle-steps/s  (%ld steps in %.2f s, %ld rebuilds, "
                  "%.2f contacts/particle)\n",
                  round, threads, r / 1e6, steps, wall, run.neighbour_rebuilds() - sim.neighbour_rebuilds(),
                  (2.0 * run.touching_pairs() + run.wall_contacts()) / run.size());
    }
  if (!state) std::remove(start.c_str());
  std::printf("best: 1 thread %.2f M, 2 threads %.2f M particle-steps/s\n", rate[1] / 1e6, rate[2] / 1e6);
  std::printf("speed-up 2/1 threads: %.2f\n", rate[2] / rate[1]);
  return 0;
}
