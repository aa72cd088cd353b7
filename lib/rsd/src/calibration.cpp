// The statistics of `scaleup calibrate`: how far a simulated RSD curve lies from a measured one, in
// units of their errors, and what the profile of that misfit over kappa says about kappa.
#include "scaleup/rsd.hpp"

#include "checks.hpp"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_interp.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_vector.h>

#include <algorithm>
#include <cmath>
#include <memory>

namespace scaleup::rsd {

double rsd_standard_error(double rsd, std::size_t n) {
  if (n < 2) detail::fail("RSD standard error: needs at least 2 values, got " + std::to_string(n));
  if (!std::isfinite(rsd) || rsd < 0.0)
    detail::fail("RSD standard error: the RSD must be finite and >= 0, got " + detail::number(rsd));
  return rsd * std::sqrt((1.0 + 2.0 * rsd * rsd) / (2.0 * static_cast<double>(n - 1)));
}

double rsd_misfit(std::span<const RsdPoint> measured, std::span<const RsdPoint> model) {
  if (measured.size() != model.size() || measured.empty())
    detail::fail("RSD misfit: " + std::to_string(measured.size()) + " measured and " +
                 std::to_string(model.size()) + " simulated points (needs equal, non-zero counts)");
  double chi2 = 0.0;
  for (std::size_t k = 0; k < measured.size(); ++k) {
    const RsdPoint &m = measured[k], &s = model[k];
    for (double x : {m.time_s, m.rsd, m.sigma, s.time_s, s.rsd, s.sigma})
      if (!std::isfinite(x))
        detail::fail("RSD misfit: point " + std::to_string(k) + " holds a non-finite number");
    if (std::abs(m.time_s - s.time_s) > 1e-9 * std::max(1.0, std::abs(m.time_s)))
      detail::fail("RSD misfit: point " + std::to_string(k) + " is at " + detail::number(m.time_s) +
                   " s measured but " + detail::number(s.time_s) + " s simulated");
    const double variance = m.sigma * m.sigma + s.sigma * s.sigma;
    if (!(variance > 0.0))
      detail::fail("RSD misfit: point " + std::to_string(k) + " at " + detail::number(m.time_s) +
                   " s has no uncertainty on either side");
    chi2 += (m.rsd - s.rsd) * (m.rsd - s.rsd) / variance;
  }
  return chi2;
}

double rsd_misfit(std::span<const RsdPoint> measured, std::span<const RsdPoint> model,
                  std::span<const double> correlation) {
  const double diagonal = rsd_misfit(measured, model);  // checks the points
  if (correlation.empty()) return diagonal;
  const std::size_t n = measured.size();
  if (correlation.size() != n * n)
    detail::fail("RSD misfit: a correlation of " + std::to_string(correlation.size()) +
                 " entries for " + std::to_string(n) + " points");
  detail::require_finite(correlation, "RSD misfit correlation");
  gsl_matrix* c = gsl_matrix_alloc(n, n);
  gsl_vector* d = gsl_vector_alloc(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double si = std::hypot(measured[i].sigma, model[i].sigma);
    gsl_vector_set(d, i, measured[i].rsd - model[i].rsd);
    for (std::size_t j = 0; j < n; ++j)
      gsl_matrix_set(c, i, j,
                     correlation[i * n + j] * si * std::hypot(measured[j].sigma, model[j].sigma));
  }
  // GSL's handler would abort on a matrix that is not positive definite: report it instead.
  gsl_error_handler_t* previous = gsl_set_error_handler_off();
  const int status = gsl_linalg_cholesky_decomp1(c);
  double chi2 = 0.0;
  if (status == GSL_SUCCESS) {
    gsl_vector* x = gsl_vector_alloc(n);
    gsl_linalg_cholesky_solve(c, d, x);
    gsl_blas_ddot(d, x, &chi2);
    gsl_vector_free(x);
  }
  gsl_set_error_handler(previous);
  gsl_vector_free(d);
  gsl_matrix_free(c);
  if (status != GSL_SUCCESS) detail::fail("RSD misfit: the correlation is not positive definite");
  return chi2;
}

std::vector<double> shrunk_correlation(const std::vector<std::vector<double>>& replicates,
                                       double lambda) {
  if (replicates.size() < 2 || replicates.front().empty())
    detail::fail("shrunk correlation: needs at least 2 replicate curves with at least one point");
  if (!(lambda > 0.0 && lambda <= 1.0))
    detail::fail("shrunk correlation: lambda must lie in (0, 1], got " + detail::number(lambda));
  const std::size_t n = replicates.front().size();
  const double r = static_cast<double>(replicates.size());
  for (const auto& curve : replicates) {
    if (curve.size() != n) detail::fail("shrunk correlation: curves of unequal length");
    detail::require_finite(curve, "shrunk correlation curve");
  }
  std::vector<double> mean(n, 0.0), sd(n, 0.0), out(n * n, 0.0);
  for (const auto& curve : replicates)
    for (std::size_t i = 0; i < n; ++i) mean[i] += curve[i] / r;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      double cov = 0.0;
      for (const auto& curve : replicates) cov += (curve[i] - mean[i]) * (curve[j] - mean[j]);
      out[i * n + j] = cov;
    }
  for (std::size_t i = 0; i < n; ++i) sd[i] = std::sqrt(out[i * n + i]);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      const double rho = i == j                   ? 1.0
                         : sd[i] > 0 && sd[j] > 0 ? out[i * n + j] / (sd[i] * sd[j])
                                                  : 0.0;
      out[i * n + j] = i == j ? 1.0 : (1.0 - lambda) * std::clamp(rho, -1.0, 1.0);
    }
  return out;
}

namespace {

struct InterpDeleter {
  void operator()(gsl_interp* i) const { gsl_interp_free(i); }
  void operator()(gsl_interp_accel* a) const { gsl_interp_accel_free(a); }
};

void check_profile(std::span<const double> p, std::span<const double> chi2, std::size_t n) {
  if (p.size() != chi2.size() || p.size() < 3)
    detail::fail("profile fit: needs at least 3 grid values with one chi^2 each, got " +
                 std::to_string(p.size()) + " and " + std::to_string(chi2.size()));
  if (n < 2)
    detail::fail("profile fit: needs at least 2 measured points, got " + std::to_string(n));
  detail::require_finite(p, "profile fit grid");
  detail::require_finite(chi2, "profile fit chi^2");
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!(p[i] > 0.0) || (i > 0 && !(p[i] > p[i - 1])))
      detail::fail("profile fit: the grid must be positive and strictly increasing (value " +
                   std::to_string(i) + " is " + detail::number(p[i]) + ")");
    if (chi2[i] < 0.0) detail::fail("profile fit: chi^2 " + std::to_string(i) + " is negative");
  }
}

std::string finding_for(const ProfileFit& f, const std::string& name) {
  const std::string lo = detail::number(f.low), hi = detail::number(f.high);
  if (!f.identifiable)
    return "the data cannot tell " + name + ": chi^2 stays within " +
           detail::number(f.threshold - f.chi2_min) + " of its minimum from " + lo + " to " + hi +
           ", the whole range searched";
  if (f.low_open) return name + " <= " + hi + " (95 %); the data cannot tell values below it apart";
  if (f.high_open)
    return name + " >= " + lo + " (95 %); the data cannot tell values above it apart";
  return name + " = " + detail::number(f.best) + ", 95 % interval " + lo + " to " + hi;
}

}  // namespace

ProfileFit profile_fit(std::span<const double> parameter, std::span<const double> chi2,
                       std::size_t measured_points, const std::string& name) {
  check_profile(parameter, chi2, measured_points);
  const std::size_t n = parameter.size();
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = std::log10(parameter[i]);
  // Inputs are checked above (strictly increasing, at least 3), so GSL has nothing to report.
  const std::unique_ptr<gsl_interp, InterpDeleter> spline(gsl_interp_alloc(gsl_interp_steffen, n));
  const std::unique_ptr<gsl_interp_accel, InterpDeleter> accel(gsl_interp_accel_alloc());
  gsl_interp_init(spline.get(), x.data(), chi2.data(), n);
  constexpr int fine = 2000;
  std::vector<double> fx(fine + 1), fy(fine + 1);
  std::size_t at_min = 0;
  for (int k = 0; k <= fine; ++k) {
    // Clamped: a + (b - a) can round past b, where GSL's evaluation would abort.
    fx[k] =
        k == fine ? x.back() : std::min(x.back(), x.front() + (x.back() - x.front()) * k / fine);
    fy[k] = std::max(0.0, gsl_interp_eval(spline.get(), x.data(), chi2.data(), fx[k], accel.get()));
    if (fy[k] < fy[at_min]) at_min = static_cast<std::size_t>(k);
  }
  ProfileFit f;
  f.degrees_of_freedom = measured_points - 1;
  f.chi2_min = fy[at_min];
  f.best = std::pow(10.0, fx[at_min]);
  // The spline has a flat tangent at every node that is a local minimum, so its own minimum sits
  // on a node: the vertex of the parabola through the lowest node and its neighbours places it
  // between them instead.
  const std::size_t node =
      static_cast<std::size_t>(std::min_element(chi2.begin(), chi2.end()) - chi2.begin());
  if (node > 0 && node + 1 < n) {
    const double x0 = x[node - 1], x1 = x[node], x2 = x[node + 1];
    const double y0 = chi2[node - 1], y1 = chi2[node], y2 = chi2[node + 1];
    const double d1 = (y1 - y0) / (x1 - x0), d2 = (y2 - y1) / (x2 - x1);
    const double curvature = (d2 - d1) / (x2 - x0);  // the parabola's second derivative / 2
    if (curvature > 0) {
      const double vertex = std::clamp(0.5 * (x0 + x1) - d1 / (2 * curvature), x0, x2);
      const double at = y1 + (vertex - x1) * (d1 + curvature * (vertex - x0));
      f.best = std::pow(10.0, vertex);
      f.chi2_min = std::max(0.0, std::min(f.chi2_min, at));
    }
  }
  f.reduced_chi2 = f.chi2_min / static_cast<double>(f.degrees_of_freedom);
  // chi^2_1 at 95 % when the errors are as stated; when the fit says they are larger, their scale
  // is estimated from n - 1 residuals and the quantile is F(1, n - 1)'s, which is wider with few.
  f.threshold =
      f.reduced_chi2 > 1.0
          ? f.chi2_min + gsl_cdf_fdist_Pinv(0.95, 1.0, static_cast<double>(f.degrees_of_freedom)) *
                             f.reduced_chi2
          : f.chi2_min + 3.841;
  // Walk out from the minimum to where the spline crosses the threshold, linear between points.
  const auto crossing = [&](std::size_t inside, std::size_t outside) {
    const double t = (f.threshold - fy[inside]) / (fy[outside] - fy[inside]);
    return std::pow(10.0, fx[inside] + t * (fx[outside] - fx[inside]));
  };
  std::size_t k = at_min;
  while (k > 0 && fy[k - 1] <= f.threshold) --k;
  f.low_open = k == 0;
  f.low = f.low_open ? parameter.front() : crossing(k, k - 1);
  k = at_min;
  while (k < fine && fy[k + 1] <= f.threshold) ++k;
  f.high_open = k == fine;
  f.high = f.high_open ? parameter.back() : crossing(k, k + 1);
  f.identifiable = !(f.low_open && f.high_open);
  f.finding = finding_for(f, name);
  return f;
}

}  // namespace scaleup::rsd
