// What a scene will cost, known before any of it is allocated (issue 15): a count of 1e9
// particles or a run of 1e300 revolutions is refused with its figure, not met by bad_alloc or a
// wrapped step count.
#include "scaleup/dem.hpp"
#include "scaleup/scaling.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace scaleup::dem {
namespace {

std::string sig(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", x);
  return buffer;
}

double expected_count(const Scene& scene) {
  if (scene.particle_count) return static_cast<double>(*scene.particle_count);
  // Fill level is the bed's share of the drum volume; the bed holds solids at packing_fraction.
  const double drum_volume = std::numbers::pi * 0.25 * scene.drum_diameter_m *
                             scene.drum_diameter_m * scene.drum_length_m;
  return std::max(1.0, std::round(*scene.fill_level * drum_volume * scene.packing_fraction /
                                  scene.particle_size.mean_volume_m3()));
}

double machine_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 8e9;
}

std::string count_key(const Scene& scene) {
  return scene.particle_count ? "particles.count = " + sig(*scene.particle_count)
                              : "particles.fill_level = " + sig(*scene.fill_level);
}

}  // namespace

RunSize run_size(const Scene& scene) {
  RunSize size{};
  const double count = expected_count(scene);
  if (!(count <= static_cast<double>(max_particles)))
    throw InputError(count_key(scene) + ": " + sig(count) + " particles; a scene holds at most " +
                     sig(static_cast<double>(max_particles)));
  size.particles = static_cast<long>(count);
  // The replay's recording: 4.5 MiB per revolution per 1000 particles (bench/bench_replay.cpp).
  const double recorded = scene.replay ? scene.replay->record_revolutions * 4.7e3 : 0.0;
  size.memory_bytes = count * (bytes_per_particle + recorded);
  const double available = 0.8 * machine_memory_bytes();
  if (size.memory_bytes > available)
    throw InputError(count_key(scene) + ": " + sig(count) + " particles need about " +
                     sig(size.memory_bytes / 1e9) + " GB of memory; this machine has " +
                     sig(available / 0.8 / 1e9) + " GB");

  const double dt = plan_time_step(scene).time_step_s;
  const double rotation_s = scene.revolutions > 0.0 && scene.speed_rad_per_s > 0.0
                                ? scene.revolutions * 2.0 * std::numbers::pi / scene.speed_rad_per_s
                                : 0.0;
  size.steps = (scene.settle_max_s + rotation_s) / dt;
  if (!(size.steps <= max_steps))
    throw InputError((rotation_s > scene.settle_max_s ? "run.revolutions = " + sig(scene.revolutions)
                                                      : "run.settle = " + sig(scene.settle_max_s) + " s") +
                     ": " + sig(size.steps) + " steps of " + sig(dt) + " s; a run takes at most " +
                     sig(max_steps) + " steps");
  return size;
}

long particle_count_for(const Scene& scene) { return run_size(scene).particles; }

}  // namespace scaleup::dem
