// Initial placement: a jittered cubic lattice inside the drum, filled from the bottom up, so that
// no two particles overlap; gravity then settles it (Simulation::settle).
#include "simulation_impl.hpp"
#include "scaleup/scaling.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace scaleup::dem {

namespace {
std::vector<double> draw_diameters(const Scene& scene, long count, std::mt19937_64& rng) {
  const SizeDistribution& s = scene.particle_size;
  std::vector<double> d(count, s.mean_m);
  if (s.kind == SizeDistribution::Kind::normal) {
    std::normal_distribution<double> normal(s.mean_m, s.std_m);
    for (double& x : d) {
      do x = normal(rng);
      while (x < s.min_m() || x > s.max_m());
    }
  } else if (s.kind == SizeDistribution::Kind::discrete) {
    std::discrete_distribution<int> pick(s.fractions.begin(), s.fractions.end());
    for (double& x : d) x = s.sizes_m[pick(rng)];
  }
  return d;
}
}  // namespace

namespace {
// Lattice sites for spacing `spacing`, lowest rows first, row by row until `wanted` are there
// (the particles take the lowest sites; listing the whole drum of a 100 m scene took gigabytes).
std::vector<Vec3> lattice_sites(const Scene& scene, double spacing, double margin, long wanted) {
  const double d_max = scene.particle_size.max_m();
  const double reach = 0.5 * scene.drum_diameter_m - 0.5 * d_max - margin;
  const double length = scene.drum_length_m;
  const bool periodic = scene.axial_boundary == AxialBoundary::periodic;
  // Along z the lattice must fit between the end walls, or wrap across the periodic boundary
  // without the first and last layers touching.
  const int layers = std::max(1, static_cast<int>(std::floor(
                                     (periodic ? length : length - d_max - 2.0 * margin) / spacing)));
  const double dz = periodic ? length / layers : spacing;
  const double z0 = periodic ? 0.5 * dz : 0.5 * (length - (layers - 1) * dz);
  std::vector<Vec3> sites;
  const int across = static_cast<int>(std::floor(2.0 * reach / spacing)) + 1;
  for (int iy = 0; iy < across && static_cast<long>(sites.size()) < wanted; ++iy) {
    const double y = -reach + iy * spacing;
    for (int ix = 0; ix < across; ++ix) {
      const double x = -reach + ix * spacing;
      if (x * x + y * y > reach * reach) continue;
      for (int iz = 0; iz < layers; ++iz) sites.emplace_back(x, y, z0 + iz * dz);
    }
  }
  return sites;
}
}  // namespace

std::vector<ParticleState> fill_drum(const Scene& scene) {
  const long count = particle_count_for(scene);
  std::mt19937_64 rng(scene.seed);
  const std::vector<double> diameters = draw_diameters(scene, count, rng);
  const double d_max = scene.particle_size.max_m();
  // A loose lattice (spacing up to 1.5 d) with random jitter and random velocities: the
  // particles rain down and pack randomly. A tight cubic lattice, by contrast, stands on its
  // frictional columns at a solid fraction of 0.45, well below a poured bed's 0.6.
  std::vector<Vec3> sites;
  double spacing = 1.5 * d_max;
  for (; spacing >= 1.04 * d_max; spacing -= 0.02 * d_max) {
    sites = lattice_sites(scene, spacing, 0.5 * (spacing - d_max), count);
    if (static_cast<long>(sites.size()) >= count) break;
  }
  if (static_cast<long>(sites.size()) < count)
    throw InputError("particles: " + std::to_string(count) + " particles do not fit the initial " +
                     "lattice (" + std::to_string(sites.size()) + " sites): lower count or fill_level");
  const double jitter = 0.45 * (spacing - d_max);
  std::uniform_real_distribution<double> shake(-jitter, jitter);
  std::uniform_real_distribution<double> speed(-0.05, 0.05);  // m/s, stirs the pour
  std::vector<ParticleState> out(count);
  for (long i = 0; i < count; ++i) {
    out[i].position = sites[i] + Vec3(shake(rng), shake(rng), shake(rng));
    out[i].velocity = Vec3(speed(rng), speed(rng), speed(rng));
    out[i].radius_m = 0.5 * diameters[i];
  }
  return out;
}

}  // namespace scaleup::dem
