// Hertz-Mindlin no-slip contact law as EDEM defines it (Shen et al. Eqs. 2-10, errata forms):
//   normal      F_n = 4/3 E* sqrt(R*) delta^3/2 - damping sqrt(S_n m*) v_n,
//               S_n = 2 E* sqrt(R* delta), damping = -2 sqrt(5/6) beta, beta = ln e / sqrt(ln^2 e + pi^2)
//   tangential  F_t = -S_t delta_t - 2 sqrt(5/6) beta sqrt(S_t m*) v_t, S_t = 8 G* sqrt(R* delta),
//               |F_t| <= mu_s |F_n| (the spring is rescaled to the cap while sliding)
//   rolling     tau = -mu_r |F_n| R_i omega_i / |omega_i|                  (EDEM type A)
//               or LIGGGHTS' cdt, mu_r F_n,elastic R against the relative spin
//               or EPSD2, a spring k_r = S_t R*^2 on the relative rotation, |M_r| <= mu_r R* |F_n|
// This file is the law's one place: the pair pass's vector loop (pair_kernel.hpp) and the scalar
// wall pass (forces.cpp) call the same sub-model kernels, stateless functions on plain doubles
// and V3 (v3.hpp) with selects where a branch would stop the vectoriser. hertz_mindlin composes
// them at compile time, so that a pass pays only for the terms its scene uses (Friction, Roll).
// A sub-model is added as one more kernel here, a flag of the pass's template that hertz_mindlin
// tests with `if constexpr`, and what it gives in ContactTerms; the passes decide only where the
// terms go (which particle, which arm).
//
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
#include "v3.hpp"

#include <algorithm>
#include <cmath>

namespace scaleup::dem {

struct ContactConstants {
  double modulus;        // E* (Pa)
  double shear_modulus;  // G* (Pa)
  double damping;        // normal, >= 0: -2 sqrt(5/6) beta (hertz_edem), or solved for e without tension
  double tangential_damping;  // -2 sqrt(5/6) beta in either model: the clamp changes the normal force only
  // The tangential dashpot over the normal one, tangential_damping sqrt(S_t m*) / (damping
  // sqrt(S_n m*)) = sqrt(4 G* / E*) tangential_damping / damping (S_t / S_n = 8 G* / 2 E* at one
  // root, Eqs. 6, 10; the second factor is 1 for hertz_edem): the law takes the tangential
  // dashpot from the normal one without a second square root per contact, in pairs and at walls.
  double shear_damping_ratio;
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

// How far beyond touching the law acts, as a gap between the two surfaces (m): zero for every
// sub-model here, each of which acts only while the spheres overlap. The neighbour list lists
// pairs within contact distance plus this plus the skin, and the pair pass computes the pairs
// within contact distance plus this (neighbours.cpp, pair_kernel.hpp, the periodic slice's skin in
// simulation.cpp): a sub-model that acts across a gap, a liquid bridge up to its rupture distance,
// declares it here and is handed those pairs, as long as it (not Hertz's spring, which needs an
// overlap) is what acts at a negative overlap.
inline constexpr double reach_beyond_contact_m = 0.0;

// Which rolling term a pass compiles in: type A sums a moment per particle that the kick applies
// (it must see the whole step's spin to stop it without reversing it); cdt and epsd2 are torques
// per contact, epsd2's with a history (a spring per pair and wall contact).
enum class Roll { none, type_a, cdt, epsd2 };
// The models whose term is a torque per contact, which the passes put on the particles.
constexpr bool rolls_by_torque(Roll r) { return r == Roll::cdt || r == Roll::epsd2; }
// The models with a rolling spring per contact (ListedPairs::rolling_spring, the wall springs).
constexpr bool rolls_by_spring(Roll r) { return r == Roll::epsd2; }

// ---- The sub-models. -----------------------------------------------------------------------

// Normal, elastic: Hertz's spring at this overlap, S_n = 2 E* sqrt(R* delta); its root also sets
// the tangential spring.
struct HertzSpring {
  double root;       // sqrt(R* delta)
  double stiffness;  // S_n
};
[[gnu::always_inline]] inline HertzSpring hertz_spring(const ContactConstants& c, double overlap,
                                                       double reduced_radius) {
  const double root = std::sqrt(reduced_radius * overlap);
  return {root, 2.0 * c.modulus * root};
}

// Normal, damped and floored (Eq. 3's dashpot): F_n = max(2/3 S_n delta - damping sqrt(S_n m*)
// v_n_end, floor), at the normal relative speed predicted for the end of the step (see drift()).
// The dashpot damping sqrt(S_n m*) is kept for the tangential damping.
struct NormalForce {
  double force;    // signed, positive = repulsive
  double dashpot;  // damping sqrt(S_n m*)
};
[[gnu::always_inline]] inline NormalForce damped_normal(const ContactConstants& c, const HertzSpring& s,
                                                        double overlap, double reduced_mass, double v_n_end) {
  const double dashpot = c.damping * std::sqrt(s.stiffness * reduced_mass);
  return {std::max((2.0 / 3.0) * s.stiffness * overlap - dashpot * v_n_end, c.normal_floor), dashpot};
}

// Tangential: Mindlin's spring S_t = 8 G* sqrt(R* delta) on the whole displacement, with its
// dashpot and Coulomb's cap mu_s |F_n|. `spring` is the pair's history, updated in place: turned
// into the current tangent plane at its length (the contact frame rotates), stretched by v_t dt
// (Eq. 10), and while sliding shortened to what the capped force holds. `n` is the unit normal,
// `v_rel` the contact points' relative velocity. Returns F_t.
[[gnu::always_inline]] inline V3 mindlin_tangential(const ContactConstants& c, const HertzSpring& hs,
                                                    const NormalForce& fn, const V3& n, const V3& v_rel,
                                                    V3& spring, double dt) {
  const V3 v_t = v_rel - dot(v_rel, n) * n;
  const double before = dot(spring, spring);
  V3 s = spring - dot(spring, n) * n;
  const double after = dot(s, s);
  const double keep = (before > 0.0 && after > 0.0) ? std::sqrt(before / after) : 1.0;
  s = keep * s + dt * v_t;
  const double s_t = 8.0 * c.shear_modulus * hs.root;
  V3 f_t = (-s_t) * s - (c.shear_damping_ratio * fn.dashpot) * v_t;
  const double cap = c.friction * std::abs(fn.force);
  const double f_t2 = dot(f_t, f_t);
  const bool sliding = f_t2 > cap * cap;
  f_t = (sliding ? cap / std::sqrt(f_t2) : 1.0) * f_t;
  spring = select(sliding, (-1.0 / s_t) * f_t, s);
  return f_t;
}

// Rolling, EDEM type A: the moment mu_r |F_n| that, times the particle's own radius, this contact
// adds to the particle's rolling resistance (summed per particle; the kick turns it against the
// spin).
[[gnu::always_inline]] inline double type_a_moment(const ContactConstants& c, const NormalForce& fn) {
  return c.rolling * std::abs(fn.force);
}

// Rolling, LIGGGHTS' cdt (rolling_model_cdt.h): the torque mu_r F_el R along `spin`, its normal
// (torsion) part removed after scaling, so that a spin partly about the normal meets less than the
// full moment; the particle meets minus it. LIGGGHTS' radius and spin differ between its pair
// (R*, omega_i - omega_j) and wall (R_i - delta/2, omega_i) models: they are the callers'. No
// spin, no torque, by a select. F_el = 2/3 S_n delta is computed here in another order than inside
// damped_normal on purpose: sharing that product would change how the compiler fuses F_n's
// multiply-add there, and a pass with cdt compiled in at mu_r = 0 would no longer reproduce one
// without it bit for bit (tests/dem/test_skips.cpp).
[[gnu::always_inline]] inline V3 cdt_torque(const ContactConstants& c, const HertzSpring& hs, double overlap,
                                            double radius, const V3& spin, const V3& n) {
  const double elastic = overlap * hs.stiffness * (2.0 / 3.0);
  const double spin2 = dot(spin, spin);
  const double scale = spin2 > 0.0 ? c.rolling * elastic * radius / std::sqrt(spin2) : 0.0;
  const V3 tau = scale * spin;
  return tau - dot(tau, n) * n;
}

// Rolling, EPSD2 (Ai, Chen, Rotter & Ooi 2011, Powder Technol. 206:269, Sec. 2.2.3; LIGGGHTS 3.8
// rolling_model_epsd2.h): an elastic-plastic spring on the relative rotation, no dashpot (EPSD's
// viscous term is what EPSD2 drops). `spring` is the contact's rolling torque M_r, its history:
// incremented by k_r (spin - its normal part) dt, then held at the cap mu_r R* |F_n| while
// fully mobilised, so that the stored torque is the capped one. The stiffness is LIGGGHTS' choice,
// k_r = k_t R*^2 with its Hertz tangential stiffness k_t = 8 G* sqrt(R* delta) (S_t here), not the
// paper's 2.25 k_n mu_r^2 R*^2: a deck exported with `rolling_friction epsd2` runs this same
// spring. Like LIGGGHTS, the stored torque is not turned with the contact frame (only the
// increment loses its normal part), and R* is the same at a wall (R_i there). i meets minus it.
[[gnu::always_inline]] inline V3 epsd2_torque(const ContactConstants& c, const HertzSpring& hs, const NormalForce& fn,
                                              double reduced_radius, const V3& spin, const V3& n, V3& spring,
                                              double dt) {
  const V3 turn = spin - dot(spin, n) * n;
  // k_r = S_t R*^2 in another order than S_t inside mindlin_tangential on purpose: sharing that
  // product gives it a second use, and GCC no longer fuses it into F_t's multiply-add, so that a
  // pass with epsd2 compiled in at mu_r = 0 would not reproduce one without it bit for bit
  // (tests/dem/test_skips.cpp; as cdt_torque's F_el).
  const double k_r = hs.root * (reduced_radius * reduced_radius) * c.shear_modulus * 8.0;
  V3 m = spring + (k_r * dt) * turn;
  const double cap = c.rolling * std::abs(fn.force) * reduced_radius;
  const double m2 = dot(m, m);
  const bool mobilised = m2 > cap * cap;
  m = (mobilised ? cap / std::sqrt(m2) : 1.0) * m;
  spring = m;
  return m;
}

// ---- The law, composed. --------------------------------------------------------------------

// What a contact gives particle i; the terms a pass compiles out stay zero, and the compiler drops
// them. In the pair pass's simd loop, read its vectors member by member or pass them on by
// reference, never copy one whole into a named V3: GCC makes a loop-body variable whose address
// is taken a per-lane array, and a whole-object copy between two such arrays stops the loop
// vectorising (as does building a struct of V3 from named vectors, so the geometry comes as
// parameters). The check: -fopt-info-vec-optimized on forces.cpp reports the force loop's first
// line in pair_kernel.hpp (`const int i = list_i[q], j = list_j[q]`) vectorised once per
// instantiation, 32 times; its `#pragma omp simd` line is reported vectorised even when the
// loop's body is not.
struct ContactTerms {
  V3 force;           // normal + tangential
  V3 tangential;      // F_t, for the friction torque at each particle's arm
  double normal;      // signed F_n
  double moment;      // type A's mu_r |F_n| (times R_i per particle)
  V3 rolling_torque;  // cdt's or epsd2's torque; i meets minus it
};

// One contact: `n` points from the partner (or wall) into particle i, `v_rel` is the velocity of
// i's contact point relative to the partner's, `v_n_end` the normal relative speed predicted for
// the end of the step; `spring` is the pair's tangential history (read and updated only with
// Friction); `spin` is cdt's and epsd2's, `rolling_radius` cdt's (unused else); `rolling_spring`
// is epsd2's history (read and updated only with it).
template <bool Friction, Roll Rolling>
[[gnu::always_inline]] inline ContactTerms hertz_mindlin(const ContactConstants& c, double overlap,
                                                         double reduced_radius, double reduced_mass, const V3& n,
                                                         const V3& v_rel, double v_n_end, V3& spring, double dt,
                                                         const V3& spin, double rolling_radius,
                                                         V3& rolling_spring) {
  const HertzSpring hs = hertz_spring(c, overlap, reduced_radius);
  const NormalForce fn = damped_normal(c, hs, overlap, reduced_mass, v_n_end);
  // Member by member: a braced initialiser of the whole struct is a block copy from a constant,
  // which stops the pair loop vectorising (see ContactTerms).
  ContactTerms out;
  out.normal = fn.force;
  out.force = fn.force * n;
  out.tangential = V3{0.0, 0.0, 0.0};
  out.moment = 0.0;
  out.rolling_torque = V3{0.0, 0.0, 0.0};
  if constexpr (Friction) {
    out.tangential = mindlin_tangential(c, hs, fn, n, v_rel, spring, dt);
    out.force = out.force + out.tangential;
  }
  if constexpr (Rolling == Roll::type_a) out.moment = type_a_moment(c, fn);
  if constexpr (Rolling == Roll::cdt) out.rolling_torque = cdt_torque(c, hs, overlap, rolling_radius, spin, n);
  if constexpr (Rolling == Roll::epsd2)
    out.rolling_torque = epsd2_torque(c, hs, fn, reduced_radius, spin, n, rolling_spring, dt);
  return out;
}

}  // namespace scaleup::dem
