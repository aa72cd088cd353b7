// Private to lib/rsd: the replicate variance of several scales pooled at each grid point, the one
// noise estimate both the pointwise collapse test (compare.cpp) and the verdict's RMS band
// (verdict.cpp) stand on.
#pragma once

#include "scaleup/rsd.hpp"

#include <span>
#include <vector>

namespace scaleup::rsd::detail {

// Seed noise is a property of the method, not of the scale, so the replicate variances of all
// scales are pooled with their degrees of freedom: sum (n_g - 1) s_g^2 / sum (n_g - 1) at each
// point. dof == 0 (no scale has replicates): variance is all zeros.
struct PooledVariance {
  std::vector<double> variance;
  std::size_t dof = 0;
};

inline PooledVariance pooled_variance(std::span<const ReplicateBand> bands, std::size_t points) {
  PooledVariance p;
  p.variance.assign(points, 0.0);
  for (const ReplicateBand& band : bands) {
    if (band.standard_deviation.empty()) continue;
    const double dof = static_cast<double>(band.replicates - 1);
    for (std::size_t j = 0; j < points; ++j)
      p.variance[j] += dof * band.standard_deviation[j] * band.standard_deviation[j];
    p.dof += band.replicates - 1;
  }
  if (p.dof > 0)
    for (double& var : p.variance) var /= static_cast<double>(p.dof);
  return p;
}

}  // namespace scaleup::rsd::detail
