// The paper's Table 3 small slice as the benchmarks time it: D = 10 cm, W = 4 cm periodic,
// d = 2.5 mm, 12.7 rpm, Table 1 material (the Scene defaults), settling for at most 0.6 s.
#pragma once

#include "scaleup/dem.hpp"

#include <cmath>

inline scaleup::dem::Scene table3_small_slice(long particles) {
  scaleup::dem::Scene s;
  s.drum_diameter_m = 0.10;
  s.drum_length_m = 0.04;
  s.axial_boundary = scaleup::dem::AxialBoundary::periodic;
  s.speed_rad_per_s = 12.7 * 2.0 * M_PI / 60.0;
  s.particle_size.mean_m = 2.5e-3;
  s.particle_count = particles;
  s.settle_max_s = 0.6;
  return s;
}
