// The Verlet skin against the drum: a thin skin keeps the pair list short but, where the bed
// flows fast (a large drum's avalanche), forces a rebuild every few steps. This runs a slice at
// each skin fraction on the same settled bed and prints throughput and steps per rebuild.
//   cmake --build build --target bench && ./build/bench/bench_skin [D_m] [rpm] [particles] [steps] [d_m]
// Defaults: the Table 2 plant slice (D = 40 cm, 12 rpm, 6.2 mm spheres, 15 cm wide).
#include "scaleup/dem.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

using namespace scaleup::dem;

int main(int argc, char** argv) {
  const double diameter = argc > 1 ? std::atof(argv[1]) : 0.40;
  Scene s;
  s.drum_diameter_m = diameter;
  s.drum_length_m = diameter * 0.375;
  s.speed_rad_per_s = (argc > 2 ? std::atof(argv[2]) : 12.0) * 2.0 * M_PI / 60.0;
  s.particle_size.mean_m = argc > 5 ? std::atof(argv[5]) : 6.2e-3;
  s.particle_count = argc > 3 ? std::atol(argv[3]) : 18164;
  s.rayleigh_fraction = 0.35;
  s.settle_max_s = 0.6;
  const long steps = argc > 4 ? std::atol(argv[4]) : 1500;
  Simulation base(s);
  base.settle();
  base.step(static_cast<long>(1.0 / base.time_step().time_step_s));  // let the avalanche start
  const std::string path = "bench_skin.bin";
  base.save_checkpoint(path);
  std::printf("%zu particles, D = %.2f m, %.1f rpm, dt %.3e s\n", base.size(), diameter,
              s.speed_rad_per_s * 60 / (2 * M_PI), base.time_step().time_step_s);
  for (double fraction : {0.0, 0.1, 0.2, 0.3, 0.4}) {
    Scene t = s;
    if (fraction > 0) t.skin_fraction = fraction;  // 0: the default rule
    // The same bed: the checkpoint holds positions and history; the new skin rebuilds the list.
    Simulation sim = Simulation::load_checkpoint(s, path);
    Simulation run(t, [&] {
      std::vector<ParticleState> ps(sim.size());
      for (std::size_t i = 0; i < sim.size(); ++i)
        ps[i] = {sim.positions()[i], sim.velocities()[i], sim.angular_velocities()[i],
                 sim.radii()[i], 0.0};
      return ps;
    }());
    const long rebuilds = run.neighbour_rebuilds();
    const auto a = std::chrono::steady_clock::now();
    run.step(steps);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
    char label[32];
    std::snprintf(label, sizeof label, fraction > 0 ? "skin %.1f d" : "default rule", fraction);
    std::printf("%s: %.2f M particle-steps/s, %.1f steps per rebuild (%d threads)\n", label,
                steps * run.size() / wall / 1e6,
                static_cast<double>(steps) / (run.neighbour_rebuilds() - rebuilds), run.threads());
  }
  std::remove(path.c_str());
  return 0;
}
