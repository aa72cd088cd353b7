// Which source the replicate spread of one scale comes from: the droplets (runs over one recorded
// flow) or the mechanics (runs from other fillings). rsd.hpp, SpreadSources, has the model.
#include "scaleup/rsd.hpp"

#include "checks.hpp"

#include <algorithm>
#include <cmath>

namespace scaleup::rsd {

SpreadSources spread_sources(std::span<const std::vector<Curve>> groups, double from_revolution,
                             std::size_t grid_points) {
  if (groups.size() < 2)
    detail::fail("spread sources: needs at least 2 groups (mechanics runs), got " +
                 std::to_string(groups.size()));
  const std::size_t k = groups.front().size();
  if (k < 2) detail::fail("spread sources: needs at least 2 runs per group, got " + std::to_string(k));
  std::vector<Curve> all;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    if (groups[g].size() != k)
      detail::fail("spread sources: group " + std::to_string(g) + " has " +
                   std::to_string(groups[g].size()) + " runs, group 0 has " + std::to_string(k));
    all.insert(all.end(), groups[g].begin(), groups[g].end());
  }
  const std::vector<double> grid =
      common_revolution_grid_from(all, from_revolution, grid_points, "spread sources");

  std::vector<ReplicateBand> bands;
  for (const auto& runs : groups) bands.push_back(replicate_band(runs, grid));
  const double n_groups = static_cast<double>(groups.size()), runs = static_cast<double>(k);
  double within_sum = 0.0, between_sum = 0.0;
  for (std::size_t j = 0; j < grid.size(); ++j) {
    double within = 0.0, mean = 0.0;
    for (const ReplicateBand& b : bands) {
      within += b.standard_deviation[j] * b.standard_deviation[j];
      mean += b.mean[j];
    }
    within /= n_groups;
    mean /= n_groups;
    double means_variance = 0.0;
    for (const ReplicateBand& b : bands) means_variance += (b.mean[j] - mean) * (b.mean[j] - mean);
    means_variance /= n_groups - 1.0;
    // E[var(group means)] = sigma_between^2 + sigma_within^2 / k.
    within_sum += within;
    between_sum += std::max(0.0, means_variance - within / runs);
  }
  const double points = static_cast<double>(grid.size());
  SpreadSources s;
  s.groups = groups.size();
  s.runs_per_group = k;
  s.from_revolution = grid.front();
  s.to_revolution = grid.back();
  s.droplet_sd = std::sqrt(within_sum / points);
  s.mechanics_sd = std::sqrt(between_sum / points);
  const double total = within_sum + between_sum;
  s.mechanics_share = total > 0.0 ? between_sum / total : 0.0;
  return s;
}

}  // namespace scaleup::rsd
