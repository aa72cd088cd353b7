// Re-identification at a replay boundary: each particle continues as the recorded particle
// nearest to where it is. A one-to-one matching (not a plain nearest-neighbour map, which would
// let two particles merge and another vanish) keeps every particle's liquid, so the total is
// conserved exactly; greedy matching by increasing distance keeps almost every particle within
// a diameter of where it was.
#include "replay.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

namespace scaleup::dem {

namespace {

struct Grid {
  float origin_x = 0, origin_y = 0, cell = 1;
  int nx = 1, ny = 1, nz = 1;
  std::vector<int> start, items;
  int index(int ix, int iy, int iz) const { return (iz * ny + iy) * nx + ix; }
};

}  // namespace

double match_nearest(const std::vector<Eigen::Vector3f>& from,
                     const std::vector<Eigen::Vector3f>& to, const std::vector<int>& size_class,
                     double cell_m, double periodic_length_m, std::vector<int>& target) {
  const std::size_t n = to.size();
  target.assign(n, -1);
  if (n == 0) return 0.0;
  const bool periodic = periodic_length_m > 0.0;
  const float length = static_cast<float>(periodic_length_m);
  auto wrap_z = [&](float z) { return periodic ? z - length * std::floor(z / length) : z; };
  auto distance2 = [&](const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
    Eigen::Vector3f d = a - b;
    if (periodic) d.z() -= length * std::nearbyint(d.z() / length);
    return d.squaredNorm();
  };

  // Cell grid over the targets.
  Grid g;
  g.cell = static_cast<float>(cell_m);
  float min_x = to[0].x(), max_x = min_x, min_y = to[0].y(), max_y = min_y;
  float min_z = wrap_z(to[0].z()), max_z = min_z;
  for (const auto& q : to) {
    min_x = std::min(min_x, q.x()), max_x = std::max(max_x, q.x());
    min_y = std::min(min_y, q.y()), max_y = std::max(max_y, q.y());
    min_z = std::min(min_z, wrap_z(q.z())), max_z = std::max(max_z, wrap_z(q.z()));
  }
  if (periodic) min_z = 0.0f, max_z = length;
  g.origin_x = min_x, g.origin_y = min_y;
  g.nx = std::max(1, static_cast<int>((max_x - min_x) / g.cell) + 1);
  g.ny = std::max(1, static_cast<int>((max_y - min_y) / g.cell) + 1);
  g.nz = std::max(1, static_cast<int>((max_z - min_z) / g.cell) + 1);
  const float origin_z = min_z;
  auto cell_of = [&](const Eigen::Vector3f& x, int& ix, int& iy, int& iz) {
    ix = std::clamp(static_cast<int>((x.x() - g.origin_x) / g.cell), 0, g.nx - 1);
    iy = std::clamp(static_cast<int>((x.y() - g.origin_y) / g.cell), 0, g.ny - 1);
    iz = std::clamp(static_cast<int>((wrap_z(x.z()) - origin_z) / g.cell), 0, g.nz - 1);
  };
  const std::size_t cells = static_cast<std::size_t>(g.nx) * g.ny * g.nz;
  g.start.assign(cells + 1, 0);
  std::vector<int> cell(n);
  for (std::size_t q = 0; q < n; ++q) {
    int ix, iy, iz;
    cell_of(to[q], ix, iy, iz);
    cell[q] = g.index(ix, iy, iz);
    ++g.start[cell[q] + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) g.start[c + 1] += g.start[c];
  g.items.resize(n);
  std::vector<int> fill(g.start.begin(), g.start.end() - 1);
  for (std::size_t q = 0; q < n; ++q) g.items[fill[cell[q]]++] = static_cast<int>(q);

  // Candidate pairs within the 27 cells around each particle.
  std::vector<std::tuple<float, int, int>> candidates;
  candidates.reserve(n * 16);
  for (std::size_t p = 0; p < n; ++p) {
    int ix, iy, iz;
    cell_of(from[p], ix, iy, iz);
    for (int dz = -1; dz <= 1; ++dz) {
      int jz = iz + dz;
      if (periodic) jz = (jz + g.nz) % g.nz;
      else if (jz < 0 || jz >= g.nz) continue;
      for (int jy = std::max(0, iy - 1); jy <= std::min(g.ny - 1, iy + 1); ++jy)
        for (int jx = std::max(0, ix - 1); jx <= std::min(g.nx - 1, ix + 1); ++jx) {
          const int c = g.index(jx, jy, jz);
          for (int k = g.start[c]; k < g.start[c + 1]; ++k) {
            const int q = g.items[k];
            if (size_class[p] == size_class[q])
              candidates.emplace_back(distance2(from[p], to[q]), static_cast<int>(p), q);
          }
        }
    }
  }
  // A slice fewer than three cells long visits a cell twice: drop the repeats.
  std::sort(candidates.begin(), candidates.end());
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  std::vector<char> taken(n, 0);
  double total = 0.0;
  std::size_t assigned = 0;
  for (const auto& [d2, p, q] : candidates)
    if (target[p] < 0 && !taken[q]) {
      target[p] = q, taken[q] = 1, ++assigned;
      total += std::sqrt(static_cast<double>(d2));
    }

  // The few left over (crowded cells): nearest free target of the same class, by search.
  if (assigned < n) {
    std::vector<int> free;
    for (std::size_t q = 0; q < n; ++q)
      if (!taken[q]) free.push_back(static_cast<int>(q));
    for (std::size_t p = 0; p < n; ++p) {
      if (target[p] >= 0) continue;
      float best = std::numeric_limits<float>::max();
      std::size_t best_k = free.size();
      for (std::size_t k = 0; k < free.size(); ++k) {
        const int q = free[k];
        if (size_class[q] != size_class[p]) continue;
        const float d2 = distance2(from[p], to[q]);
        if (d2 < best) best = d2, best_k = k;
      }
      // Classes have the same counts on both sides, so a free target of the class exists.
      target[p] = free[best_k];
      total += std::sqrt(static_cast<double>(best));
      free.erase(free.begin() + static_cast<std::ptrdiff_t>(best_k));
    }
  }
  return total / static_cast<double>(n);
}

}  // namespace scaleup::dem
