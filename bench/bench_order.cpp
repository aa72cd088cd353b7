// Does particle order in memory matter? The same bed (the Table 3 small slice, cdt rolling,
// 0.3 s into the rotation) is stepped from identical states: in the filling's order, which is
// sorted in space, and shuffled at random, the worst order a mixed bed can reach, both with the
// kernel's sort in space off; then shuffled with the sort on, which renumbers the bed at its
// first rebuild (README, "Speed").
//   cmake --build build --target bench && ./build/bench/bench_order [steps] [particles]
#include "table3_slice.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>

using namespace scaleup::dem;

int main(int argc, char** argv) {
  const long steps = argc > 1 ? std::atol(argv[1]) : 2000;
  Scene s = table3_small_slice(argc > 2 ? std::atol(argv[2]) : 8000);
  s.rolling_model = RollingModel::cdt;
  Simulation sim(s);
  sim.settle();
  sim.step(static_cast<long>(0.3 / sim.time_step().time_step_s));
  std::vector<ParticleState> sorted(sim.size());
  for (std::size_t i = 0; i < sim.size(); ++i)
    sorted[i] = {sim.positions()[i], sim.velocities()[i], sim.angular_velocities()[i],
                 sim.radii()[i], 0.0};
  std::vector<ParticleState> shuffled = sorted;
  std::mt19937 rng(3);
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  Scene unsorted = s;
  unsorted.sort_in_space = false;
  for (int threads : {1, 2}) {
    double best[3] = {0, 0, 0};
    for (int round = 0; round < 3; ++round)
      for (int k = 0; k < 3; ++k) {
        Simulation run(k < 2 ? unsorted : s, k == 0 ? sorted : shuffled);
        run.set_threads(threads);
        const auto a = std::chrono::steady_clock::now();
        run.step(steps);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
        best[k] = std::max(best[k], static_cast<double>(steps) * run.size() / wall);
      }
    std::printf("%zu particles, %d thread%s, best of 3, M particle-steps/s: filling order %.2f, "
                "shuffled %.2f (ratio %.2f), shuffled then sorted %.2f (ratio %.2f)\n",
                sim.size(), threads, threads > 1 ? "s" : "", best[0] / 1e6, best[1] / 1e6,
                best[0] / best[1], best[2] / 1e6, best[0] / best[2]);
  }
  return 0;
}
