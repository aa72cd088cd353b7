// Would parking pay (issue 6)? Particles of the passive region turn with the drum as a rigid
// body; a parked particle and its contacts would be skipped until a neighbour moves. This
// measures the bound on what that could save: the share of particles moving rigidly with the
// drum (|v - Omega x r| below a tolerance: 2 % and 10 % of the wall speed), the share whose every neighbour does too
// (the only ones whose contacts could all be skipped), over a steady revolution, and the largest
// speed-up that share allows given that the pair pass is 65 % of a step (perf, README).
//   cmake --build build --target bench && ./build/bench/bench_parking [rpm] [particles]
#include "scaleup/dem.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

using namespace scaleup::dem;

int main(int argc, char** argv) {
  Scene s;
  s.drum_diameter_m = 0.10;
  s.drum_length_m = 0.03;
  s.speed_rad_per_s = (argc > 1 ? std::atof(argv[1]) : 12.7) * 2.0 * M_PI / 60.0;
  s.particle_size.mean_m = 4e-3;
  s.particle_count = argc > 2 ? std::atol(argv[2]) : 1200;
  s.settle_max_s = 0.4;
  Simulation sim(s);
  sim.settle();
  const double dt = sim.time_step().time_step_s;
  const long per_revolution = std::lround(2.0 * M_PI / s.speed_rad_per_s / dt);
  sim.step(2 * per_revolution);  // steady flow
  const std::size_t n = sim.size();
  const double omega = s.speed_rad_per_s, wall_speed = omega * 0.5 * s.drum_diameter_m;
  const double reach2 = std::pow(1.05 * s.particle_size.mean_m, 2);
  const int samples = 20;
  double rigid_sum[2] = {0, 0}, interior_sum[2] = {0, 0};
  std::vector<int> rigid_all[2] = {std::vector<int>(n, 1), std::vector<int>(n, 1)};
  const double tolerance[2] = {0.02, 0.10};
  for (int k = 0; k < samples; ++k) {
    sim.step(per_revolution / samples);
    for (int t = 0; t < 2; ++t) {
    const auto x = sim.positions();
    const auto v = sim.velocities();
    std::vector<char> rigid(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 drum(-omega * x[i].y(), omega * x[i].x(), 0.0);
      rigid[i] = (v[i] - drum).norm() < tolerance[t] * wall_speed;
      rigid_all[t][i] &= rigid[i];
    }
    long rigid_count = 0, interior = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!rigid[i]) continue;
      ++rigid_count;
      bool all = true;
      for (std::size_t j = 0; j < n && all; ++j) {
        Vec3 d = x[i] - x[j];
        d.z() -= s.drum_length_m * std::nearbyint(d.z() / s.drum_length_m);
        if (j != i && d.squaredNorm() < reach2 && !rigid[j]) all = false;
      }
      interior += all;
    }
    rigid_sum[t] += static_cast<double>(rigid_count) / n;
    interior_sum[t] += static_cast<double>(interior) / n;
    }
  }
  for (int t = 0; t < 2; ++t) {
    long always = 0;
    for (int r : rigid_all[t]) always += r;
    const double interior = interior_sum[t] / samples;
    std::printf("%zu particles, %.1f rpm, tolerance %.0f %% of the wall speed: rigid with the "
                "drum %.1f %% of particles on average, %.1f %% with every neighbour rigid too, "
                "%.1f %% rigid through the whole revolution\n",
                n, s.speed_rad_per_s * 60 / (2 * M_PI), 100 * tolerance[t],
                100 * rigid_sum[t] / samples, 100 * interior, 100.0 * always / n);
    std::printf("  largest speed-up from parking: 1 / (1 - 0.65 x %.3f) = %.2fx (before the cost "
                "of deciding who is parked and of waking)\n",
                interior, 1.0 / (1.0 - 0.65 * interior));
  }
  return 0;
}
