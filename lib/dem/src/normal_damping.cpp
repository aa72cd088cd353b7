// The normal damping constant for a requested restitution, per normal model (contact_law.hpp).
//
// The law's normal force is F_n = K delta^3/2 + C delta^1/4 d(delta)/dt with K = 4/3 E* sqrt(R*)
// and C = damping sqrt(2 E* sqrt(R*) m*) (sqrt(S_n m*) of Shen et al. Eq. 3, S_n = 2 E*
// sqrt(R* delta)). Scaled by delta_0 = (m* v0^2 / K)^(2/5) and t_0 = delta_0 / v0 it becomes
//   x'' = -x^3/2 - gamma x^1/4 x',  x(0) = 0, x'(0) = 1,  gamma = C / sqrt(m* K) = damping sqrt(3/2),
// which holds neither v0 nor the material: the restitution depends on the damping constant
// alone (why the delta^1/4 form is used; Tsuji, Tanaka & Ishida 1992, Powder Technol. 71:239).
// Unclamped, the contact ends when x returns to 0, and EDEM's damping -2 sqrt(5/6) beta gives
// exactly e (integrated here: within 1e-9, tests/dem/test_chung_ooi.cpp). Without tension it ends
// when the force x^3/2 + gamma x^1/4 x' falls to zero on the way out: from there the clamped
// force stays zero (x^3/2 falls faster than gamma x^1/4 |x'| at constant x') and the spheres
// part at that speed, so the same damping returns more (e = 0.5 -> 0.55, 0.1 -> 0.25). That
// restitution is solved for once per value, at set-up.
#include "contact_law.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <utility>
#include <vector>

namespace scaleup::dem {
namespace {

struct Phase {
  double x, v;  // dimensionless overlap and its rate
};

Phase slope(const Phase& s, double gamma) {
  const double x = std::max(s.x, 0.0);
  return {s.v, -x * std::sqrt(x) - gamma * std::sqrt(std::sqrt(x)) * s.v};
}

// One Dormand-Prince 5(4) step (Hairer, Norsett & Wanner, Solving ODEs I, Table 5.2); `error`
// is the embedded estimate of its local error.
Phase dormand_prince(const Phase& y, double h, double gamma, double& error) {
  const auto at = [&](std::initializer_list<std::pair<double, Phase>> terms) {
    Phase r = y;
    for (const auto& [a, k] : terms) r.x += h * a * k.x, r.v += h * a * k.v;
    return r;
  };
  const Phase k1 = slope(y, gamma);
  const Phase k2 = slope(at({{1.0 / 5, k1}}), gamma);
  const Phase k3 = slope(at({{3.0 / 40, k1}, {9.0 / 40, k2}}), gamma);
  const Phase k4 = slope(at({{44.0 / 45, k1}, {-56.0 / 15, k2}, {32.0 / 9, k3}}), gamma);
  const Phase k5 = slope(at({{19372.0 / 6561, k1}, {-25360.0 / 2187, k2}, {64448.0 / 6561, k3}, {-212.0 / 729, k4}}), gamma);
  const Phase k6 = slope(
      at({{9017.0 / 3168, k1}, {-355.0 / 33, k2}, {46732.0 / 5247, k3}, {49.0 / 176, k4}, {-5103.0 / 18656, k5}}), gamma);
  const Phase y5 = at({{35.0 / 384, k1}, {500.0 / 1113, k3}, {125.0 / 192, k4}, {-2187.0 / 6784, k5}, {11.0 / 84, k6}});
  const Phase k7 = slope(y5, gamma);
  const double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200, e6 = 22.0 / 525,
               e7 = -1.0 / 40;
  const double ex = h * (e1 * k1.x + e3 * k3.x + e4 * k4.x + e5 * k5.x + e6 * k6.x + e7 * k7.x);
  const double ev = h * (e1 * k1.v + e3 * k3.v + e4 * k4.v + e5 * k5.v + e6 * k6.v + e7 * k7.v);
  error = std::max(std::abs(ex), std::abs(ev));
  return y5;
}

// Whether the contact is over: on the way out, the overlap closed (or, without tension, the
// force reached zero).
bool ended(const Phase& s, double gamma, bool no_tension) {
  if (!(s.v < 0.0)) return false;
  if (!(s.x > 0.0)) return true;
  return no_tension && s.x * std::sqrt(s.x) + gamma * std::sqrt(std::sqrt(s.x)) * s.v <= 0.0;
}

}  // namespace

double hertz_restitution(double damping, NormalModel model) {
  const double gamma = damping * std::sqrt(1.5);
  const bool no_tension = model == NormalModel::hertz_no_tension;
  // A local error of 1e-12 per step gives e to about 1e-10 (halving it moves e by less).
  constexpr double tolerance = 1e-12;
  Phase y{0.0, 1.0};
  double h = 1e-3;
  // An overdamped contact without the clamp creeps back towards zero overlap and never gets
  // there: the step count bounds the search, and e is then 0.
  for (int steps = 0; steps < 200000; ++steps) {
    double error = 0.0;
    const Phase next = dormand_prince(y, h, gamma, error);
    if (error > tolerance) {
      h *= std::max(0.2, 0.9 * std::pow(tolerance / error, 0.2));
      continue;
    }
    if (ended(next, gamma, no_tension)) {
      // The end lies within this step: bisect its length (each try one step from y).
      double lo = 0.0, hi = h;
      for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (lo + hi);
        (ended(dormand_prince(y, mid, gamma, error), gamma, no_tension) ? hi : lo) = mid;
      }
      return -dormand_prince(y, hi, gamma, error).v;
    }
    y = next;
    h *= std::min(5.0, 0.9 * std::pow(tolerance / std::max(error, 1e-300), 0.2));
  }
  return 0.0;
}

// EDEM's normal damping per unit beta (paper Eq. 3): d_n = -2 sqrt(5/6) beta.
const double edem_damping_per_beta = -2.0 * std::sqrt(5.0 / 6.0);

double normal_damping(double restitution, NormalModel model) {
  const double e = std::min(restitution, 1.0);
  if (model == NormalModel::hertz_edem) return edem_damping_per_beta * restitution_beta(e);
  if (!(e < 1.0)) return 0.0;
  // A scene asks for one or two restitutions, each three times at set-up (both pair types and the
  // time-step bound), and a solve takes 2-5 ms: solved once per value.
  static std::mutex lock;
  static std::vector<std::pair<double, double>> solved;
  const std::lock_guard<std::mutex> hold(lock);
  for (const auto& [known, damping] : solved)
    if (known == e) return damping;
  // The restitution falls monotonically with the damping, from 1 at 0 towards 0: bracket, then
  // regula falsi with the Illinois rule (Dahlquist & Bjorck, Numerical Methods, 1974, Sec. 6.2.2),
  // which keeps the bracket and converges superlinearly, to rounding of the restitution.
  const auto miss = [&](double damping) { return hertz_restitution(damping, model) - e; };
  double lo = 0.0, hi = 1.0, f_lo = 1.0 - e, f_hi = miss(hi);
  while (f_hi > 0.0 && hi < 1e6) lo = hi, f_lo = f_hi, hi *= 2.0, f_hi = miss(hi);
  int side = 0;
  for (int k = 0; k < 100 && hi - lo > 1e-13 * hi; ++k) {
    const double mid = hi - f_hi * (hi - lo) / (f_hi - f_lo);
    const double f = miss(mid);
    if (f == 0.0) {
      lo = hi = mid;
      break;
    }
    if (f > 0.0) {
      lo = mid, f_lo = f;
      if (side == -1) f_hi *= 0.5;
      side = -1;
    } else {
      hi = mid, f_hi = f;
      if (side == 1) f_lo *= 0.5;
      side = 1;
    }
  }
  const double damping = 0.5 * (lo + hi);
  solved.emplace_back(e, damping);
  return damping;
}

double edem_equivalent_restitution(double restitution, NormalModel model) {
  if (model == NormalModel::hertz_edem) return restitution;
  // ln e = pi beta / sqrt(1 - beta^2) inverts beta(e).
  const double beta = normal_damping(restitution, model) / edem_damping_per_beta;
  // beta -> -1 is e' -> 0: past it no e' gives this damping (0 says so).
  if (!(beta > -1.0)) return 0.0;
  return beta < 0.0 ? std::exp(M_PI * beta / std::sqrt(1.0 - beta * beta)) : restitution;
}

ContactConstants contact_constants(const Material& a, const Material& b, NormalModel model) {
  ContactConstants c{};
  c.modulus = effective_modulus_pa(a, b);
  c.shear_modulus = effective_shear_modulus_pa(a, b);
  c.damping = normal_damping(b.restitution, model);
  c.tangential_damping = normal_damping(b.restitution, NormalModel::hertz_edem);
  // The normal damping is zero only at e = 1, where the tangential one is zero too.
  c.shear_damping_ratio = std::sqrt(4.0 * c.shear_modulus / c.modulus) *
                          (c.damping > 0.0 ? c.tangential_damping / c.damping : 1.0);
  c.friction = b.static_friction;
  c.rolling = b.rolling_friction;
  c.normal_floor = model == NormalModel::hertz_no_tension ? 0.0 : -HUGE_VAL;
  return c;
}

}  // namespace scaleup::dem
