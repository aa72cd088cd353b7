// Observables of the bed, computed from the current state only when asked (no cost per step).
#include "simulation_impl.hpp"

#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace scaleup::dem {
namespace {

// Least-squares polynomial y = c0 + c1 x (+ c2 x^2) through the surface points, with the
// covariance of its coefficients, s^2 (A^T A)^-1 with s^2 the residual variance (needs more
// points than coefficients).
struct PolynomialFit {
  Eigen::Vector3d coefficients = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};
PolynomialFit fit_polynomial(const std::vector<double>& x, const std::vector<double>& y,
                             int degree) {
  const int m = degree + 1;
  Eigen::MatrixXd a(x.size(), m);
  Eigen::VectorXd b(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) {
    for (int c = 0; c < m; ++c) a(k, c) = std::pow(x[k], c);
    b(k) = y[k];
  }
  PolynomialFit fit;
  const Eigen::VectorXd c = a.colPivHouseholderQr().solve(b);
  fit.coefficients.head(m) = c;
  const double dof = static_cast<double>(x.size()) - m;
  const double s2 = (a * c - b).squaredNorm() / dof;
  fit.covariance.topLeftCorner(m, m) = s2 * (a.transpose() * a).inverse();
  return fit;
}

// Area of the drum's cross-section (circle of radius r about 0) below the line y = a + b x.
double area_below_line(double a, double b, double r) {
  const double p = std::clamp(a / std::sqrt(1.0 + b * b), -r, r);  // signed distance to centre
  const double above = r * r * std::acos(p / r) - p * std::sqrt(r * r - p * p);
  return M_PI * r * r - above;
}

// Fill level = bulk bed volume / drum volume, the bulk volume being the solids' volume over the
// solid fraction of the bed's core: the region more than two diameters inside the wall and below
// the fitted surface (whose exact area area_below_line gives). Reading the level off the surface
// height instead depends on how high the topmost particles stick out, by half a diameter or more.
double fill_level_below(const Simulation::Impl& s, double a, double b, double mean_d) {
  const Particles& p = s.p;
  const double drum_r = s.domain.drum_radius_m, inner = drum_r - 2.0 * mean_d;
  const double shift = 2.0 * mean_d * std::sqrt(1.0 + b * b);  // the line moved 2 d down
  double core_solid = 0.0, solid = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double v = 4.0 / 3.0 * M_PI * p.radius[i] * p.radius[i] * p.radius[i];
    solid += v;
    const Vec3& x = p.x[i];
    if (std::hypot(x.x(), x.y()) < inner && x.y() < a - shift + b * x.x()) core_solid += v;
  }
  const double core_area = area_below_line(a - shift, b, inner);
  if (core_area < 4.0 * mean_d * mean_d || core_solid <= 0.0) return 0.0;  // too shallow to tell
  const double packing = core_solid / (core_area * s.domain.length_m);
  return solid / packing / (M_PI * drum_r * drum_r * s.domain.length_m);
}

}  // namespace

std::vector<int> contacts_per_particle(const Simulation::Impl& s) {
  if (s.replaying() && s.replay->frame >= 0) {  // the neighbour list is the end of the recording's: use the frame's
    const auto& c = s.replay->rec.contacts;
    const auto base = c.begin() + static_cast<std::ptrdiff_t>(s.replay->frame * s.p.size());
    return std::vector<int>(base, base + static_cast<std::ptrdiff_t>(s.p.size()));
  }
  const Particles& p = s.p;
  const NeighbourList& nl = s.neighbours;
  const std::size_t n = p.size();
  const double drum_r = s.domain.drum_radius_m;
  std::vector<int> contacts(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k)
      if (nl.touching[k]) {
        ++contacts[i];
        ++contacts[nl.partner[k]];
      }
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& x = p.x[i];
    if (std::hypot(x.x(), x.y()) + p.radius[i] > drum_r) ++contacts[i];
    if (!s.domain.periodic && (x.z() < p.radius[i] || x.z() > s.domain.length_m - p.radius[i]))
      ++contacts[i];
  }
  return contacts;
}

FreeSurface fit_free_surface(const Simulation::Impl& s, const std::vector<int>& contacts) {
  // The top of the highest touching particle in columns one mean diameter wide; columns near the
  // wall (where the surface meets it) are left out, and the central 70 % of the chord is fitted.
  const Particles& p = s.p;
  const std::size_t n = p.size();
  const double drum_r = s.domain.drum_radius_m;
  FreeSurface f{};
  double mean_d = 0.0;
  for (std::size_t i = 0; i < n; ++i) mean_d += 2.0 * p.radius[i];
  f.mean_diameter_m = n ? mean_d / n : 0.0;
  if (n == 0) return f;
  const int bins = std::max(4, static_cast<int>(2.0 * drum_r / f.mean_diameter_m));
  std::vector<double> top(bins, -2.0 * drum_r);
  for (std::size_t i = 0; i < n; ++i) {
    if (contacts[i] == 0) continue;
    const int b = std::clamp(static_cast<int>((p.x[i].x() + drum_r) / (2.0 * drum_r) * bins), 0, bins - 1);
    top[b] = std::max(top[b], p.x[i].y() + p.radius[i]);
  }
  std::vector<double> xs, ys;
  for (int b = 0; b < bins; ++b) {
    const double x = -drum_r + (b + 0.5) * 2.0 * drum_r / bins;
    if (top[b] < -drum_r || std::hypot(x, top[b]) > drum_r - 1.5 * f.mean_diameter_m) continue;
    xs.push_back(x);
    ys.push_back(top[b]);
  }
  if (xs.size() < 5) return f;
  const double lo = xs.front(), hi = xs.back(), cut = 0.15 * (hi - lo);
  std::vector<double> cx, cy;
  for (std::size_t k = 0; k < xs.size(); ++k)
    if (xs[k] >= lo + cut && xs[k] <= hi - cut) {
      cx.push_back(xs[k]);
      cy.push_back(ys[k]);
    }
  if (cx.size() < 4) return f;
  const PolynomialFit line = fit_polynomial(cx, cy, 1);
  const PolynomialFit quad = fit_polynomial(cx, cy, 2);
  f.valid = true;
  f.intercept_m = line.coefficients[0];
  f.slope = line.coefficients[1];
  f.slope_error = std::sqrt(line.covariance(1, 1));
  // bend = atan(u1) - atan(u0), u = c1 + 2 c2 x at the ends; its error from the covariance of
  // (c1, c2) through the gradient of that difference. Signed, with the sign of c2 (a mirror image
  // of the drum keeps it), so that the rough top's scatter averages out over samples where the
  // mean of |bend| would keep it: 8 degrees for a flat surface whose fits scatter by 10.
  const double c1 = quad.coefficients[1], c2 = quad.coefficients[2];
  const double x0 = cx.front(), x1 = cx.back(), u0 = c1 + 2.0 * c2 * x0, u1 = c1 + 2.0 * c2 * x1;
  f.bend_rad = std::atan(u1) - std::atan(u0);
  const Eigen::Vector2d g(1.0 / (1.0 + u1 * u1) - 1.0 / (1.0 + u0 * u0),
                          2.0 * x1 / (1.0 + u1 * u1) - 2.0 * x0 / (1.0 + u0 * u0));
  f.bend_error_rad = std::sqrt(std::max(0.0, g.dot(quad.covariance.block<2, 2>(1, 1) * g)));
  return f;
}

Observables observe(const Simulation& sim) {
  const Simulation::Impl& s = *sim.impl_;
  const Particles& p = s.p;
  const std::size_t n = p.size();
  const double drum_r = s.domain.drum_radius_m;
  Observables o{};
  if (n == 0) return o;
  const std::vector<int> contacts = contacts_per_particle(s);
  double wall_speed_sum = 0.0, speed = 0.0;
  int wall_count = 0, airborne = 0, upper = 0, total_contacts = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& x = p.x[i];
    const double r = std::hypot(x.x(), x.y());
    if (r + p.radius[i] > drum_r) {
      ++wall_count;
      wall_speed_sum += (-x.y() * p.v[i].x() + x.x() * p.v[i].y()) / std::max(r, 1e-12);
    }
    speed += p.v[i].norm();
    airborne += contacts[i] == 0;
    upper += x.y() > 0.0;
    total_contacts += contacts[i];
  }
  o.mean_speed_m_per_s = speed / n;
  o.coordination_number = static_cast<double>(total_contacts) / n;
  o.airborne_fraction = static_cast<double>(airborne) / n;
  o.upper_half_fraction = static_cast<double>(upper) / n;
  o.kinetic_energy_j = sim.kinetic_energy_j();
  const double wall_speed = std::abs(s.drum_speed) * drum_r;
  o.wall_slip_ratio = (wall_count > 0 && wall_speed > 0.0)
                          ? 1.0 - wall_speed_sum / wall_count / (s.drum_speed * drum_r)
                          : 0.0;
  const FreeSurface f = fit_free_surface(s, contacts);
  if (f.valid) {
    o.surface_fitted = true;
    o.angle_of_repose_deg = std::atan(std::abs(f.slope)) * 180.0 / M_PI;
    o.fill_level = fill_level_below(s, f.intercept_m, f.slope, f.mean_diameter_m);
    o.fill_measured = o.fill_level > 0.0;
    o.surface_bend_deg = f.bend_rad * 180.0 / M_PI;
    o.angle_error_deg = f.slope_error / (1.0 + f.slope * f.slope) * 180.0 / M_PI;
    o.bend_error_deg = f.bend_error_rad * 180.0 / M_PI;
    // Airborne means thrown clear of the bed: a surface particle between two contacts is not.
    int thrown = 0;
    for (std::size_t i = 0; i < n; ++i)
      thrown += contacts[i] == 0 &&
                p.x[i].y() - p.radius[i] > f.intercept_m + f.slope * p.x[i].x() + f.mean_diameter_m;
    o.airborne_fraction = static_cast<double>(thrown) / n;
  }
  return o;
}

namespace {

// The standard error of the samples' mean bend `mean`: one sample's scatter, the larger of the
// fits' RMS error `fit_error` and the samples' standard deviation, over sqrt(N_eff), N_eff = N (1 -
// r1) / (1 + r1) for a positive lag-1 autocorrelation r1 of consecutive samples.
double mean_bend_error(const std::vector<Observables>& samples, double mean, double fit_error) {
  std::vector<double> b;
  for (const Observables& o : samples)
    if (o.surface_fitted) b.push_back(o.surface_bend_deg);
  if (b.empty()) return 0.0;
  double var = 0.0, lag = 0.0;
  for (std::size_t k = 0; k < b.size(); ++k) {
    var += (b[k] - mean) * (b[k] - mean);
    if (k > 0) lag += (b[k] - mean) * (b[k - 1] - mean);
  }
  const double n = static_cast<double>(b.size());
  const double r1 = var > 0.0 ? std::clamp(lag / var, 0.0, 0.99) : 0.0;
  const double n_eff = std::max(1.0, n * (1.0 - r1) / (1.0 + r1));
  const double spread = n > 1 ? std::sqrt(var / (n - 1)) : 0.0;
  return std::max(fit_error, spread) / std::sqrt(n_eff);
}

}  // namespace

std::string judge_regime(const std::vector<Observables>& samples, double froude) {
  // Criteria (this project's, stated in the README): centrifuging when more than 30 % of the bed
  // rides above the axis; cataracting when more than 5 % is airborne; slipping when
  // wall-touching particles lag the wall by more than half its speed, on average (a bed at rest
  // in a turning drum among them) or in more than a quarter of the samples (stick-slip); static
  // when nothing moves (or the drum stands); slumping when
  // the surface angle swings by more than 3 degrees (standard deviation) between samples;
  // cascading when the surface's mean bend is more than 10 degrees; rolling otherwise. A swing
  // must also exceed twice what one fit scatters by itself (the samples' RMS standard error): the
  // top of a bed of a few hundred spheres is rough. Measured at 10 rpm in a 20 cm slice
  // (`scaleup simulate`, summary angle_fit_error_deg and bend_fit_error_deg): at D/d 16 the fits
  // scatter by 5.2 degrees in angle and 41 in bend (the samples' angle std 5.7, which the
  // 3-degree test alone called slumping); at D/d 32 by 1.1 and 8.0 (std 1.5). The bend is a
  // property of the mean surface, not of one sample's, so the mean must exceed twice its own
  // standard error (mean_bend_error; N_eff after Bayley & Hammersley 1946).
  if (samples.empty()) return "unknown";
  auto mean = [&](auto field) {
    double sum = 0.0;
    for (const Observables& o : samples) sum += field(o);
    return sum / samples.size();
  };
  // The surface statistics use only the samples where a surface was found.
  double angle = 0.0, bend = 0.0, angle_noise = 0.0, bend_noise = 0.0;
  int fitted = 0;
  for (const Observables& o : samples)
    if (o.surface_fitted) {
      angle += o.angle_of_repose_deg;
      bend += o.surface_bend_deg;
      angle_noise += o.angle_error_deg * o.angle_error_deg;
      bend_noise += o.bend_error_deg * o.bend_error_deg;
      ++fitted;
    }
  angle = fitted ? angle / fitted : 0.0;
  bend = fitted ? bend / fitted : 0.0;
  angle_noise = fitted ? std::sqrt(angle_noise / fitted) : 0.0;
  bend_noise = fitted ? std::sqrt(bend_noise / fitted) : 0.0;
  double var = 0.0;
  for (const Observables& o : samples)
    if (o.surface_fitted) var += std::pow(o.angle_of_repose_deg - angle, 2);
  const double angle_std = fitted > 1 ? std::sqrt(var / (fitted - 1)) : 0.0;
  if (mean([](const Observables& o) { return o.upper_half_fraction; }) > 0.3) return "centrifuging";
  if (mean([](const Observables& o) { return o.airborne_fraction; }) > 0.05) return "cataracting";
  // A bed at rest in a turning drum is the wall sliding under it: slipping, not static.
  if (froude <= 0.0) return "static";
  // The paper's slipping at 1 rpm (Sec. 5.2): the bed "moved with the rotating wall up to a
  // certain angle and then slid back as a whole", a stick-slip whose mean lag can stay below half.
  const double slipping_samples =
      mean([](const Observables& o) { return o.wall_slip_ratio > 0.5 ? 1.0 : 0.0; });
  if (mean([](const Observables& o) { return o.wall_slip_ratio; }) > 0.5 || slipping_samples > 0.25)
    return "slipping";
  if (mean([](const Observables& o) { return o.mean_speed_m_per_s; }) < 1e-4) return "static";
  if (angle_std > std::max(3.0, 2.0 * angle_noise)) return "slumping";
  if (std::abs(bend) > std::max(10.0, 2.0 * mean_bend_error(samples, bend, bend_noise))) return "cascading";
  return "rolling";
}

}  // namespace scaleup::dem
