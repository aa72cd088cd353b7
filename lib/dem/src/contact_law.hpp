// Hertz-Mindlin no-slip contact law as EDEM defines it (Shen et al. Eqs. 2-10, errata forms):
//   normal      F_n = 4/3 E* sqrt(R*) delta^3/2 - damping sqrt(S_n m*) v_n,
//               S_n = 2 E* sqrt(R* delta), damping = -2 sqrt(5/6) beta, beta = ln e / sqrt(ln^2 e + pi^2)
//   tangential  F_t = -S_t delta_t - 2 sqrt(5/6) beta sqrt(S_t m*) v_t, S_t = 8 G* sqrt(R* delta),
//               |F_t| <= mu_s |F_n| (the spring is rescaled to the cap while sliding)
//   rolling     tau = -mu_r |F_n| R_i omega_i / |omega_i|                  (EDEM type A)
//               or LIGGGHTS' cdt, mu_r F_n,elastic R* against the relative spin (forces.cpp)
// The normal model (Scene::normal_model) decides what happens as the spheres part. hertz_edem:
// F_n is not clamped at zero, the contact ends when the overlap does, and the restitution is the
// input e exactly for this damping (normal_damping.cpp; tests/dem/test_contact, test_chung_ooi).
// hertz_no_tension: F_n = max(F_n, 0), so the cap mu_s |F_n| acts on compression only, and the
// normal damping is solved for at set-up so that the restitution is still e: with EDEM's damping
// the clamp would raise it (e = 0.1 -> 0.25, 0.5 -> 0.55, 0.9 -> 0.90). The tangential damping
// stays EDEM's (its e is not what the clamp changes). One constant per pair type,
// normal_floor (-infinity or 0), makes both one expression, max(F_n, floor), and leaves the
// EDEM path's results unchanged to the bit.
#pragma once

#include "scaleup/dem.hpp"

#include <algorithm>
#include <cmath>

namespace scaleup::dem {

struct ContactConstants {
  double modulus;        // E* (Pa)
  double shear_modulus;  // G* (Pa)
  double damping;        // normal, >= 0: -2 sqrt(5/6) beta (hertz_edem), or solved for e without tension
  double tangential_damping;  // -2 sqrt(5/6) beta in either model: the clamp changes the normal force only
  double friction;       // mu_s
  double rolling;        // mu_r
  double normal_floor;   // F_n = max(F_n, normal_floor): -infinity (hertz_edem) or 0 (no tension)
};

inline double restitution_beta(double e) {
  const double l = std::log(e);
  return l / std::sqrt(l * l + M_PI * M_PI);
}

// The restitution of one contact under this law with damping constant `damping`, from the
// dimensionless equation of motion (any speed, material or size gives the same), and the damping
// constant that gives restitution e: EDEM's -2 sqrt(5/6) beta, or that equation solved for it
// without tension (normal_damping.cpp).
double hertz_restitution(double damping, NormalModel model);
double normal_damping(double restitution, NormalModel model);

// Restitution and friction of a pair of materials: EDEM takes them per pair; with one particle
// material and one wall material the wall's values describe the particle-wall pair.
ContactConstants contact_constants(const Material& a, const Material& b, NormalModel model);

// One contact's forces, from the geometry and relative velocity at the contact point.
struct ContactForce {
  Vec3 force;         // on particle i (the partner gets -force)
  double normal;      // signed normal force (positive = repulsive)
  double stiffness;   // S_n = 2 E* sqrt(R* delta)
};

// The Hertz part of the normal force alone, 4/3 E* sqrt(R*) delta^3/2 (cdt rolling). Computed in
// another order than inside hertz_mindlin on purpose: sharing that product would change how the
// compiler fuses F_n's multiply-add there, and a pass with cdt compiled in at mu_r = 0 would no
// longer reproduce one without it bit for bit (tests/dem/test_skips.cpp).
inline double elastic_normal_force(const ContactForce& cf, double overlap) {
  return overlap * cf.stiffness * (2.0 / 3.0);
}

// `shear` is the pair's tangential spring (updated in place); `n` points from j to i; `v_rel` is
// the velocity of i's contact point relative to j's. Friction is compiled out when not needed.
// `v_n_end` is the normal relative speed predicted for the end of the step (see drift()).
template <bool Friction>
[[gnu::always_inline]] inline ContactForce hertz_mindlin(const ContactConstants& c, double overlap, double reduced_radius,
                                  double reduced_mass, const Vec3& n, const Vec3& v_rel,
                                  double v_n_end, Vec3& shear, double dt) {
  const double root = std::sqrt(reduced_radius * overlap);
  const double s_n = 2.0 * c.modulus * root;
  const double v_n = v_rel.dot(n);
  const double f_n =
      std::max((2.0 / 3.0) * s_n * overlap - c.damping * std::sqrt(s_n * reduced_mass) * v_n_end, c.normal_floor);
  ContactForce out{f_n * n, f_n, s_n};
  if constexpr (Friction) {
    const Vec3 v_t = v_rel - v_n * n;
    // Keep the spring in the current tangent plane, at its length (the contact frame rotates).
    const double before = shear.squaredNorm();
    if (before > 0.0) {
      shear -= shear.dot(n) * n;
      const double after = shear.squaredNorm();
      if (after > 0.0) shear *= std::sqrt(before / after);
    }
    shear += v_t * dt;  // Eq. 10
    const double s_t = 8.0 * c.shear_modulus * root;
    Vec3 f_t = -s_t * shear - (c.tangential_damping * std::sqrt(s_t * reduced_mass)) * v_t;
    const double cap = c.friction * std::abs(f_n);
    const double f_t2 = f_t.squaredNorm();
    if (f_t2 > cap * cap) {
      f_t *= cap / std::sqrt(f_t2);
      shear = f_t / -s_t;
    }
    out.force += f_t;
  }
  return out;
}

}  // namespace scaleup::dem
