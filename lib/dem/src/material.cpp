// Effective contact properties and the time scales that bound the time step.
#include "contact_law.hpp"
#include "scaleup/dem.hpp"
#include "scaleup/scaling.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace scaleup::dem {

static double youngs_modulus_pa(const Material& m) {
  return 2.0 * m.shear_modulus_pa * (1.0 + m.poisson_ratio);
}

double effective_modulus_pa(const Material& a, const Material& b) {
  // Eq. 4 as corrected by the errata: it is 1/E* that is the sum.
  return 1.0 / ((1.0 - a.poisson_ratio * a.poisson_ratio) / youngs_modulus_pa(a) +
                (1.0 - b.poisson_ratio * b.poisson_ratio) / youngs_modulus_pa(b));
}

double effective_shear_modulus_pa(const Material& a, const Material& b) {
  return 1.0 / ((2.0 - a.poisson_ratio) / a.shear_modulus_pa +
                (2.0 - b.poisson_ratio) / b.shear_modulus_pa);  // Eq. 9
}

double rayleigh_time_s(double radius_m, const Material& m) {
  // Rayleigh-wave transit time over a particle (errata; Li et al. 2005 / EDEM's recommendation).
  return std::numbers::pi * radius_m * std::sqrt(m.density_kg_per_m3 / m.shear_modulus_pa) /
         (0.1631 * m.poisson_ratio + 0.8766);
}

double hertz_contact_time_s(double reduced_mass_kg, double reduced_radius_m,
                            double effective_modulus, double impact_speed_m_per_s) {
  const double ratio = reduced_mass_kg * reduced_mass_kg /
                       (reduced_radius_m * effective_modulus * effective_modulus *
                        impact_speed_m_per_s);
  return 2.868 * std::pow(ratio, 0.2);
}

double max_rayleigh_fraction_for(double restitution) {
  return max_rayleigh_fraction_for(restitution, NormalModel::hertz_edem);
}

double max_rayleigh_fraction_for(double restitution, NormalModel model) {
  // The damping ratio of the law's normal damping (contact_law.hpp): damping sqrt(S_n m*) against
  // the critical 2 sqrt(S_n m*), so z = damping / 2; for EDEM's form sqrt(5/6) |beta|, written
  // out as before so that its bounds stay the same to the bit. The limits were measured with
  // that form (README, Stability); the bound follows z whichever model sets it.
  const auto edem_ratio = [](double e) {
    const double l = std::log(std::min(e, 1.0));
    return std::sqrt(5.0 / 6.0) * std::abs(l) / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
  };
  const auto g = [](double z) { return std::sqrt(1.0 + z * z) - z; };
  const double z_half = edem_ratio(0.5);
  const double z = model == NormalModel::hertz_edem ? edem_ratio(restitution)
                                                    : 0.5 * normal_damping(restitution, model);
  if (!(z > z_half)) return max_rayleigh_fraction;
  return max_rayleigh_fraction * std::pow(g(z) / g(z_half), 2.0);
}

TimeStepPlan plan_time_step(const Scene& scene) {
  TimeStepPlan plan{};
  const double r_min = 0.5 * scene.particle_size.min_m();
  plan.rayleigh_time_s = rayleigh_time_s(r_min, scene.particle);
  plan.time_step_s = scene.time_step_s ? *scene.time_step_s
                                       : scene.rayleigh_fraction * plan.rayleigh_time_s;
  plan.rayleigh_fraction = plan.time_step_s / plan.rayleigh_time_s;
  const double restitution = std::min(scene.particle.restitution, scene.wall.restitution);
  const double bound = max_rayleigh_fraction_for(restitution, scene.normal_model);
  if (scene.enforce_time_step_bound && plan.rayleigh_fraction > bound) {
    std::ostringstream msg;
    msg << (scene.time_step_s ? "time_step.seconds = " : "time_step.rayleigh_fraction: step = ") << plan.time_step_s << " s is " << plan.rayleigh_fraction
        << " x the Rayleigh time " << plan.rayleigh_time_s << " s; the stable bound is "
        << bound << " x";
    if (bound < max_rayleigh_fraction) msg << " at restitution " << restitution << " (strong damping lowers it)";
    msg << " (measured: see README, Stability)";
    throw InputError(msg.str());
  }
  // The hardest impact a drum produces: a particle thrown off at the wall's speed and falling
  // across the whole diameter.
  const double tip = std::abs(scene.speed_rad_per_s) * 0.5 * scene.drum_diameter_m;
  plan.impact_speed_m_per_s =
      std::max(tip + std::sqrt(2.0 * scene.gravity_m_per_s2 * scene.drum_diameter_m), 1e-3);
  const double mass = scene.particle.density_kg_per_m3 * std::numbers::pi / 6.0 *
                      std::pow(scene.particle_size.min_m(), 3);
  plan.hertz_time_s =
      hertz_contact_time_s(0.5 * mass, 0.5 * r_min,
                           effective_modulus_pa(scene.particle, scene.particle),
                           plan.impact_speed_m_per_s);
  return plan;
}

nlohmann::json to_json(const TimeStepPlan& plan) {
  return {{"time_step_s", plan.time_step_s},
          {"rayleigh_time_s", plan.rayleigh_time_s},
          {"rayleigh_fraction", plan.rayleigh_fraction},
          {"hertz_time_s", plan.hertz_time_s},
          {"impact_speed_m_per_s", plan.impact_speed_m_per_s}};
}

}  // namespace scaleup::dem

namespace scaleup::dem {

const char* transfer_name(LiquidModel::Transfer mode) {
  return mode == LiquidModel::Transfer::per_step ? "per_step" : "per_contact";
}

void read_transfer_law(const InputObject& in, LiquidModel& law) {
  if (const auto k = in.optional_number("transfer_coefficient", Bound::non_negative)) {
    if (*k > LiquidModel::max_transfer_coefficient)
      in.fail("transfer_coefficient", "must be at most 0.5 (kappa > 0.5 overshoots equal contents)");
    law.transfer_coefficient = *k;
  }
  if (const auto mode = in.optional_text("transfer")) {
    if (*mode == "per_contact") law.transfer = LiquidModel::Transfer::per_contact;
    else if (*mode == "per_step") law.transfer = LiquidModel::Transfer::per_step;
    else in.fail("transfer", "expected \"per_contact\" or \"per_step\"");
  }
}

}  // namespace scaleup::dem
