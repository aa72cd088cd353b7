// Do the RSD curves of two scales collapse onto one (Sections 4.3 and 5.1: "the two RSD curves
// collapse into one ... within the error bars")? Curves are compared on a common revolution grid.
#include "scaleup/rsd.hpp"

#include "checks.hpp"
#include "pooled.hpp"

#include <algorithm>
#include <cmath>

namespace scaleup::rsd {

namespace {

// values[i][j]: curve i at grid point j. The spread at j is max_i - min_i, which is |a - b| for two.
std::vector<double> spread_on_grid(const std::vector<std::vector<double>>& values) {
  std::vector<double> spread(values.front().size());
  for (std::size_t j = 0; j < spread.size(); ++j) {
    double lo = values.front()[j], hi = lo;
    for (const auto& v : values) {
      lo = std::min(lo, v[j]);
      hi = std::max(hi, v[j]);
    }
    spread[j] = hi - lo;
  }
  return spread;
}

CurveDifference difference_on_grid(const std::vector<double>& grid,
                                   const std::vector<std::vector<double>>& values) {
  const std::vector<double> spread = spread_on_grid(values);
  CurveDifference d;
  d.from_revolution = grid.front();
  d.to_revolution = grid.back();
  d.grid_points = grid.size();
  double sum_sq_abs = 0.0, sum_sq_rel = 0.0;
  for (std::size_t j = 0; j < grid.size(); ++j) {
    double level = 0.0;
    for (const auto& v : values) level += v[j];
    level /= static_cast<double>(values.size());
    // RSDs are >= 0, so a zero mean means every curve is 0 there and they agree exactly.
    const double relative = level > 0.0 ? spread[j] / level : 0.0;
    if (spread[j] > d.max_absolute) {
      d.max_absolute = spread[j];
      d.revolution_of_max_absolute = grid[j];
    }
    d.max_relative = std::max(d.max_relative, relative);
    sum_sq_abs += spread[j] * spread[j];
    sum_sq_rel += relative * relative;
  }
  // The grid is equally spaced, so the plain RMS over its points is the RMS over revolutions.
  d.rms_absolute = std::sqrt(sum_sq_abs / static_cast<double>(grid.size()));
  d.rms_relative = std::sqrt(sum_sq_rel / static_cast<double>(grid.size()));
  if (d.max_absolute == 0.0) d.revolution_of_max_absolute = grid.front();
  return d;
}

void check_criterion(const CollapseCriterion& c) {
  if (!(std::isfinite(c.absolute_floor) && c.absolute_floor > 0.0))
    detail::fail("collapse criterion: absolute_floor must be positive and finite, got " +
                 detail::number(c.absolute_floor));
  if (!(std::isfinite(c.replicate_factor) && c.replicate_factor >= 0.0))
    detail::fail("collapse criterion: replicate_factor must be >= 0, got " +
                 detail::number(c.replicate_factor));
  if (!(c.window_fraction >= 0.0 && c.window_fraction <= 0.5))
    detail::fail("collapse criterion: window_fraction must lie in [0, 0.5], got " +
                 detail::number(c.window_fraction));
  if (!std::isfinite(c.from_revolution))
    detail::fail("collapse criterion: from_revolution must be finite, got " +
                 detail::number(c.from_revolution));
  if (c.grid_points < 2)
    detail::fail("collapse criterion: grid_points must be at least 2, got " +
                 std::to_string(c.grid_points));
}

}  // namespace

CurveDifference compare_curves(std::span<const Curve> curves, std::size_t grid_points) {
  if (curves.size() < 2)
    detail::fail("curve comparison: needs at least 2 curves, got " + std::to_string(curves.size()));
  const std::vector<double> grid = common_revolution_grid(curves, grid_points);
  std::vector<std::vector<double>> values;
  for (const Curve& c : curves) values.push_back(resample(c, grid).rsd);
  return difference_on_grid(grid, values);
}

// Why the tolerance is what it is (CollapseCriterion in rsd.hpp has the formula):
// - absolute_floor 0.02: the paper's repeat measurements of the RSD at 100 % pore filling span
//   0.09-0.109 (Section 4.1), a band about 0.02 wide, so smaller differences are below what the
//   paper could resolve; it is also the fidelity target of 0.02 in RSD the project holds its fast
//   modes to (issue 6). Without replicate runs it is the whole tolerance.
// - sqrt(2 / n_min): the verdict compares the scales' MEAN curves; a mean of n replicates scatters
//   by s / sqrt(n), a difference of two such means by s sqrt(1/n_a + 1/n_b), which is s sqrt(2/n)
//   for equal counts and widest for the scale with the fewest replicates.
// - pooled s: the replicate variances of all scales pooled with their degrees of freedom
//   (pooled.hpp says why).
// - window: with 2-3 replicates per scale a pointwise s has 2-4 degrees of freedom and is near 0 by
//   chance at some points (below 0.3 of the true value 9 % of the time with 2), which would make the
//   verdict fail on noise. So s at r is the LARGEST pooled s within +-window_fraction of the range
//   around r. The largest, not the mean: between two sampling instants the interpolated curves
//   scatter less than at the instants, and a window mean mixes those quieter points in, setting the
//   tolerance too low exactly at the instants (tested: the mean gave ~50 % false "no collapse" on
//   pure noise). The window is local on purpose: RSD noise is large early in the spray and small at
//   its end, and one tolerance for the whole grid (its maximum) would let the early transient excuse
//   any difference at the end, where uniformity is judged.
// - replicate_factor 3: the verdict takes the worst of all grid points, and a curve holds tens of
//   effectively independent samples; at 2 sigma (5 % per point) two runs of identical physics would
//   be called "no collapse" most of the time, at 3 sigma (0.27 % per point) a few per cent. With
//   more than two scales the spread of the means grows a little beyond a pair's (1.7 against 1.1
//   sigma expected for three); the factor 3 absorbs that for the few scales a scale-up compares.
CollapseVerdict collapse_verdict(std::span<const std::vector<Curve>> scales,
                                 const CollapseCriterion& criterion) {
  check_criterion(criterion);
  if (scales.size() < 2)
    detail::fail("collapse verdict: needs at least 2 scales, got " + std::to_string(scales.size()));
  std::vector<Curve> all;
  for (std::size_t i = 0; i < scales.size(); ++i) {
    if (scales[i].empty())
      detail::fail("collapse verdict: scale " + std::to_string(i) + " has no curves");
    all.insert(all.end(), scales[i].begin(), scales[i].end());
  }
  const std::vector<double> grid = common_revolution_grid_from(
      all, criterion.from_revolution, criterion.grid_points, "collapse verdict");
  const std::size_t points = grid.size();

  std::vector<std::vector<double>> means;
  std::vector<ReplicateBand> bands;
  std::size_t fewest_replicates = scales.front().size();
  for (const auto& replicates : scales) {
    bands.push_back(replicate_band(replicates, grid));
    means.push_back(bands.back().mean);
    fewest_replicates = std::min(fewest_replicates, replicates.size());
  }
  const detail::PooledVariance pooled = detail::pooled_variance(bands, points);

  CollapseVerdict v;
  v.difference = difference_on_grid(grid, means);
  v.revolutions = grid;
  v.tolerance.assign(points, criterion.absolute_floor);
  v.tolerance_from_replicates = pooled.dof > 0;
  std::vector<double> noise(points, 0.0);  // replicate_factor * s * sqrt(2 / n_min) at each point
  if (v.tolerance_from_replicates) {
    const auto half = static_cast<std::size_t>(
        std::lround(criterion.window_fraction * static_cast<double>(points - 1)));
    const double mean_factor = std::sqrt(2.0 / static_cast<double>(fewest_replicates));
    for (std::size_t j = 0; j < points; ++j) {
      const std::size_t lo = j >= half ? j - half : 0, hi = std::min(points - 1, j + half);
      double var = 0.0;
      for (std::size_t k = lo; k <= hi; ++k) var = std::max(var, pooled.variance[k]);
      noise[j] = criterion.replicate_factor * std::sqrt(var) * mean_factor;
      v.tolerance[j] = std::max(criterion.absolute_floor, noise[j]);
    }
  }

  const std::vector<double> spread = spread_on_grid(means);
  std::size_t worst = 0;
  for (std::size_t j = 1; j < points; ++j)
    if (spread[j] / v.tolerance[j] > spread[worst] / v.tolerance[worst]) worst = j;
  v.worst_revolution = grid[worst];
  v.worst_difference = spread[worst];
  v.worst_tolerance = v.tolerance[worst];
  v.worst_band = noise[worst];
  v.collapse = spread[worst] <= v.tolerance[worst];

  using detail::number;
  std::string source;
  if (!v.tolerance_from_replicates)
    source = "the absolute floor; no replicate runs";
  else if (noise[worst] > criterion.absolute_floor)
    source = number(criterion.replicate_factor) + " x pooled replicate std " +
             number(noise[worst] / criterion.replicate_factor /
                    std::sqrt(2.0 / static_cast<double>(fewest_replicates))) +
             " x sqrt(2/" + std::to_string(fewest_replicates) + ")";
  else
    source = "the absolute floor, above " + number(noise[worst]) + " from the replicate spread";
  const std::string range = number(grid.front()) + " to " + number(grid.back()) + " rev";
  if (v.collapse)
    v.reason = "collapse: over " + range + " the curves differ by no more than the tolerance; " +
               "closest at " + number(v.worst_revolution) + " rev, " + number(v.worst_difference) +
               " against " + number(v.worst_tolerance) + " (" + source + ")";
  else
    v.reason = "no collapse: at " + number(v.worst_revolution) + " rev the curves differ by " +
               number(v.worst_difference) + " in RSD, above the tolerance " +
               number(v.worst_tolerance) + " (" + source + "; compared over " + range + ")";
  return v;
}

CollapseVerdict collapse_verdict(std::span<const Curve> scales, const CollapseCriterion& criterion) {
  std::vector<std::vector<Curve>> single;
  for (const Curve& c : scales) single.push_back({c});
  return collapse_verdict(std::span<const std::vector<Curve>>(single), criterion);
}

}  // namespace scaleup::rsd
