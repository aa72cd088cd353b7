// RSD curves: one RSD per sampling instant, against time and against drum revolutions (Figures 9, 12).
#include "scaleup/rsd.hpp"

#include "checks.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace scaleup::rsd {

namespace {

void require_increasing(std::span<const double> values, const std::string& what) {
  for (std::size_t i = 1; i < values.size(); ++i)
    if (!(values[i] > values[i - 1]))
      detail::fail(what + " must increase strictly: sample " + std::to_string(i) + " is " +
                   detail::number(values[i]) + " after " + detail::number(values[i - 1]));
}

}  // namespace

void Curve::add_sample(double at_time_s, double at_revolutions, std::span<const double> contents) {
  if (!std::isfinite(at_time_s) || !std::isfinite(at_revolutions))
    detail::fail("curve sample: time " + detail::number(at_time_s) + " s / revolutions " +
                 detail::number(at_revolutions) + " is not finite");
  if (!rsd.empty() && !(at_time_s > time_s.back() && at_revolutions > revolutions.back()))
    detail::fail("curve sample at " + detail::number(at_time_s) + " s, " +
                 detail::number(at_revolutions) + " rev does not come after the previous one (" +
                 detail::number(time_s.back()) + " s, " + detail::number(revolutions.back()) +
                 " rev)");
  // Computed before anything is appended, so a bad sample leaves the curve as it was.
  const double value = relative_standard_deviation(contents);
  time_s.push_back(at_time_s);
  revolutions.push_back(at_revolutions);
  rsd.push_back(value);
}

void check_curve(const Curve& curve, std::size_t min_samples, const std::string& what) {
  if (curve.revolutions.size() != curve.rsd.size() || curve.time_s.size() != curve.rsd.size())
    detail::fail(what + ": mismatched lengths (revolutions " +
                 std::to_string(curve.revolutions.size()) + ", time " +
                 std::to_string(curve.time_s.size()) + ", rsd " + std::to_string(curve.rsd.size()) +
                 ")");
  if (curve.rsd.size() < min_samples)
    detail::fail(what + ": " + std::to_string(curve.rsd.size()) + " samples, needs at least " +
                 std::to_string(min_samples));
  detail::require_finite(curve.revolutions, what + " revolutions");
  detail::require_finite(curve.time_s, what + " time");
  detail::require_finite(curve.rsd, what + " RSD");
  require_increasing(curve.revolutions, what + " revolutions");
  require_increasing(curve.time_s, what + " time");
  for (std::size_t i = 0; i < curve.rsd.size(); ++i)
    if (curve.rsd[i] < 0.0)
      detail::fail(what + ": RSD " + std::to_string(i) + " is negative (" +
                   detail::number(curve.rsd[i]) + ")");
}

namespace {

void require_within(const Curve& curve, double revolution) {
  check_curve(curve, 2);
  if (!(revolution >= curve.revolutions.front() && revolution <= curve.revolutions.back()))
    detail::fail("revolution " + detail::number(revolution) + " is outside the curve's range " +
                 detail::number(curve.revolutions.front()) + " to " +
                 detail::number(curve.revolutions.back()));
}

}  // namespace

double rsd_at_revolution(const Curve& curve, double revolution) {
  require_within(curve, revolution);
  return detail::interpolate(curve.revolutions, curve.rsd, revolution);
}

double time_at_revolution(const Curve& curve, double revolution) {
  require_within(curve, revolution);
  return detail::interpolate(curve.revolutions, curve.time_s, revolution);
}

std::vector<double> common_revolution_grid(std::span<const Curve> curves, std::size_t points) {
  if (curves.empty()) detail::fail("revolution grid: no curves given");
  if (points < 2) detail::fail("revolution grid: needs at least 2 points, got " + std::to_string(points));
  double from = -std::numeric_limits<double>::infinity();
  double to = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < curves.size(); ++i) {
    check_curve(curves[i], 2, "curve " + std::to_string(i));
    from = std::max(from, curves[i].revolutions.front());
    to = std::min(to, curves[i].revolutions.back());
  }
  if (!(to > from))
    detail::fail("revolution grid: the curves share no range of revolutions (latest start " +
                 detail::number(from) + ", earliest end " + detail::number(to) + ")");
  std::vector<double> grid(points);
  for (std::size_t i = 0; i < points; ++i)
    grid[i] = from + (to - from) * static_cast<double>(i) / static_cast<double>(points - 1);
  grid.back() = to;  // exactly, so that the last point is not outside a curve by rounding
  return grid;
}

std::vector<double> common_revolution_grid_from(std::span<const Curve> curves,
                                                double from_revolution, std::size_t points,
                                                const std::string& what) {
  std::vector<double> grid = common_revolution_grid(curves, points);
  if (!std::isfinite(from_revolution))
    detail::fail(what + ": the window's start must be finite, got " + detail::number(from_revolution));
  const double from = std::max(from_revolution, grid.front()), to = grid.back();
  if (!(from < to))
    detail::fail(what + ": the window starts at " + detail::number(from) +
                 " rev, after the curves' common range ends at " + detail::number(to) + " rev");
  for (std::size_t j = 0; j < points; ++j)
    grid[j] = from + (to - from) * static_cast<double>(j) / static_cast<double>(points - 1);
  grid.back() = to;
  return grid;
}

Curve resample(const Curve& curve, std::span<const double> revolution_grid) {
  check_curve(curve, 2);
  if (revolution_grid.empty()) detail::fail("resample: empty revolution grid");
  Curve out;
  for (const double r : revolution_grid) {
    if (!(r >= curve.revolutions.front() && r <= curve.revolutions.back()))
      require_within(curve, r);  // throws with the message
    out.revolutions.push_back(r);
    out.rsd.push_back(detail::interpolate(curve.revolutions, curve.rsd, r));
    out.time_s.push_back(detail::interpolate(curve.revolutions, curve.time_s, r));
  }
  return out;
}

ReplicateBand replicate_band(std::span<const Curve> replicates,
                             std::span<const double> revolution_grid) {
  if (replicates.empty()) detail::fail("replicate band: no replicate curves given");
  if (revolution_grid.empty()) detail::fail("replicate band: empty revolution grid");
  std::vector<Curve> on_grid;
  for (const Curve& c : replicates) on_grid.push_back(resample(c, revolution_grid));

  ReplicateBand band;
  band.replicates = replicates.size();
  band.revolutions.assign(revolution_grid.begin(), revolution_grid.end());
  std::vector<double> at_point(replicates.size());
  for (std::size_t j = 0; j < revolution_grid.size(); ++j) {
    for (std::size_t i = 0; i < on_grid.size(); ++i) at_point[i] = on_grid[i].rsd[j];
    band.min.push_back(*std::min_element(at_point.begin(), at_point.end()));
    band.max.push_back(*std::max_element(at_point.begin(), at_point.end()));
    if (at_point.size() >= 2) {
      const Moments m = moments(at_point);
      band.mean.push_back(m.mean);
      band.standard_deviation.push_back(m.standard_deviation);
    } else {
      band.mean.push_back(at_point.front());
    }
  }
  return band;
}

}  // namespace scaleup::rsd
