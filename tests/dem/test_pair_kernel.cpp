// The vectorised pair pass (lib/dem/src/pair_kernel.hpp, compute_pairs, through the law's kernels
// in contact_law.hpp, which the wall pass calls too) against the law written again here from the
// paper's equations, scalar, on Eigen vectors, with branches, on random contacts: per-particle
// forces, torques and rolling moments, the springs left in the list, the touching bits, the
// history forgotten when a contact ends; every compiled-in variant the force pass dispatches to
// (EPSD2's with its rolling springs), both normal models. Built with the library's flags (tests/CMakeLists.txt), so that this is the
// code the engine runs: on a CPU with AVX-512 that includes the compress-store listing of the
// touching pairs, elsewhere the scalar listing.
#include "../../lib/dem/src/pair_kernel.hpp"  // lib/dem internals

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

using namespace scaleup::dem;

namespace {

constexpr double length = 0.012;  // periodic slice along z
constexpr double dt = 1e-5;

// Random contacts: chains of spheres (r = 1 mm, +- spread), each placed from the last at an
// overlap between -2 % (listed, not touching) and 5 % of a radius, no other pair closer than
// that; random velocities (0.5 m/s), spins (50 rad/s), end-of-step velocities, springs on 70 %
// of the contacts (the rest begin in this pass) and stale partner shares on some listed pairs
// that no longer touch (the pass must forget them); with rolling springs (epsd2), a rolling
// torque on the same contacts, up to about twice the cap, so that some are held at it.
struct Setup {
  Particles p;
  NeighbourList nl{Domain{0.05, length, true}, 2.8e-3, 0.4e-3};
};

Setup random_contacts(double spread, bool periodic, std::uint64_t seed, bool rolling_springs = false) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  const auto direction = [&] { return Vec3(g(rng), g(rng), g(rng)).normalized(); };
  Setup s;
  s.nl = NeighbourList(Domain{0.05, length, periodic}, 2.8e-3, 0.4e-3, rolling_springs);
  const std::size_t n = 600;
  std::vector<Vec3> x;
  std::vector<double> radius;
  while (x.size() < n) {
    const double r = 1e-3 * (1.0 + spread * (2.0 * u(rng) - 1.0));
    Vec3 at;
    if (x.empty() || u(rng) < 0.05) {
      at = Vec3(0.02 * u(rng) - 0.01, 0.02 * u(rng) - 0.03, length * u(rng));  // a new chain
    } else {
      const double overlap = (-0.02 + 0.07 * u(rng)) * r;
      at = x.back() + (radius.back() + r - overlap) * direction();
      if (periodic) at.z() -= length * std::floor(at.z() / length);
    }
    bool clear = true;
    for (std::size_t k = 0; k + 1 < x.size() && clear; ++k) {
      Vec3 d = at - x[k];
      if (periodic) d.z() -= length * std::round(d.z() / length);
      clear = d.norm() > (r + radius[k]) * 0.95;
    }
    if (!clear || (!periodic && (at.z() < 0.0 || at.z() > length))) continue;
    x.push_back(at);
    radius.push_back(r);
  }
  Particles& p = s.p;
  p.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    p.x[i] = x[i];
    p.radius[i] = radius[i];
    p.set_mass(i, 1500.0 * 4.0 / 3.0 * M_PI * std::pow(radius[i], 3));
    p.v[i] = 0.5 * Vec3(g(rng), g(rng), g(rng));
    p.v_end[i] = p.v[i] + 0.05 * Vec3(g(rng), g(rng), g(rng));
    p.w[i] = 50.0 * Vec3(g(rng), g(rng), g(rng));
  }
  s.nl.rebuild(p);
  NeighbourList& nl = s.nl;
  for (std::size_t k = 0; k < nl.pairs(); ++k) {
    Vec3 d = p.x[nl.row[k]] - p.x[nl.partner[k]];
    d.z() -= nl.image[k] * length;
    const bool now = d.norm() < p.radius[nl.row[k]] + p.radius[nl.partner[k]];
    const bool was = now ? u(rng) < 0.7 : u(rng) < 0.3;
    nl.touching[k] = was;
    if (was) {
      // Up to 6e-5 m: the spring holds mu_s F_n at about 3e-5 m here, so some slide, some stick.
      nl.shear[k] = 6e-5 * u(rng) * direction();
      nl.partner_force[k] = Vec3(g(rng), g(rng), g(rng));
      nl.partner_torque[k] = Vec3(g(rng), g(rng), g(rng));
      nl.partner_rolling[k] = u(rng);
      // The cap mu_r R* |F_n| is about 1e-6 N m at the deepest overlaps here.
      if (rolling_springs) nl.rolling_spring[k] = 2e-6 * u(rng) * direction();
    }
  }
  return s;
}

// The law from Shen et al. Eqs. 2-10 as contact_law.hpp's header states it, written apart from
// its kernels and in the equations' own forms: F_el = 4/3 E* sqrt(R*) delta^3/2, and the
// tangential dashpot from its own root, sqrt(S_t m*), where the kernels take it from the normal
// one. `shear` is the pair's spring, updated in place.
struct Reference {
  Vec3 force, tangential;
  double normal, elastic, undamped;  // undamped: F_n before the floor (is the contact pulling?)
};

Reference reference_law(bool friction, const ContactConstants& c, double overlap, double r_red, double m_red,
                        const Vec3& n, const Vec3& v_rel, double v_n_end, Vec3& shear) {
  Reference out{};
  const double s_n = 2.0 * c.modulus * std::sqrt(r_red * overlap);
  out.elastic = 4.0 / 3.0 * c.modulus * std::sqrt(r_red) * std::pow(overlap, 1.5);
  out.undamped = out.elastic - c.damping * std::sqrt(s_n * m_red) * v_n_end;
  out.normal = std::max(out.undamped, c.normal_floor);
  out.force = out.normal * n;
  out.tangential = Vec3::Zero();
  if (!friction) return out;
  const Vec3 v_t = v_rel - v_rel.dot(n) * n;
  // The spring turned into the tangent plane, its length kept, then stretched (Eq. 10).
  if (shear.squaredNorm() > 0.0) {
    const double length = shear.norm();
    shear -= shear.dot(n) * n;
    if (shear.squaredNorm() > 0.0) shear *= length / shear.norm();
  }
  shear += v_t * dt;
  const double s_t = 8.0 * c.shear_modulus * std::sqrt(r_red * overlap);
  Vec3 f_t = -s_t * shear - c.tangential_damping * std::sqrt(s_t * m_red) * v_t;
  const double cap = c.friction * std::abs(out.normal);
  if (f_t.norm() > cap) {
    f_t *= cap / f_t.norm();
    shear = -f_t / s_t;
  }
  out.tangential = f_t;
  out.force += f_t;
  return out;
}

// LIGGGHTS' cdt torque on i (rolling_model_cdt.h): mu_r F_el R along the spin, less its part
// along the normal.
Vec3 cdt(double mu_r, double elastic, double radius, const Vec3& spin, const Vec3& n) {
  if (!(spin.squaredNorm() > 0.0)) return Vec3::Zero();
  const Vec3 t = (mu_r * elastic * radius / spin.norm()) * spin;
  return t - t.dot(n) * n;
}

double largest(const std::vector<Vec3>& a) {
  double m = 0.0;
  for (const Vec3& v : a) m = std::max(m, v.norm());
  return m;
}

struct Coverage {
  long contacts = 0, began = 0, ended = 0, clamped = 0, sliding = 0, mobilised = 0;
};

// EPSD2's rolling spring (Ai et al. 2011 Sec. 2.2.3 as LIGGGHTS 3.8 rolling_model_epsd2.h runs
// it): M_r += k_r (spin less its part along n) dt with k_r = S_t R*^2, then held at mu_r R* |F_n|.
// Returns whether it was held (fully mobilised).
bool epsd2(const ContactConstants& c, double overlap, double r_red, double normal, const Vec3& spin,
           const Vec3& n, Vec3& spring) {
  const double k_r = 8.0 * c.shear_modulus * std::sqrt(r_red * overlap) * r_red * r_red;
  spring += k_r * dt * (spin - spin.dot(n) * n);
  const double cap = c.rolling * r_red * std::abs(normal);
  if (spring.norm() <= cap) return false;
  spring *= cap / spring.norm();
  return true;
}

template <bool Friction, Roll Rolling, bool Periodic, bool Alike>
Coverage compare(const ContactConstants& c, const Setup& setup) {
  constexpr bool PairTorque = Friction || Rolling == Roll::cdt || Rolling == Roll::epsd2;
  constexpr bool Springs = Rolling == Roll::epsd2;
  const Particles& p = setup.p;
  const std::size_t n = p.size();
  // The scalar reference, pair by pair.
  const NeighbourList& before = setup.nl;
  std::vector<Vec3> force(n, Vec3::Zero()), torque(n, Vec3::Zero()), shear = before.shear;
  std::vector<Vec3> rolling_spring = before.rolling_spring;
  std::vector<double> rolling(n, 0.0);
  std::vector<std::uint8_t> touching(before.pairs());
  Coverage cover;
  double worst = 0.0;
  for (std::size_t k = 0; k < before.pairs(); ++k) {
    const int i = before.row[k], j = before.partner[k];
    Vec3 d = p.x[i] - p.x[j];
    if (Periodic) d.z() -= before.image[k] * length;
    const double ri = p.radius[i], rj = p.radius[j], dist = d.norm();
    const bool was = before.touching[k], now = dist < ri + rj;
    touching[k] = static_cast<std::uint8_t>(now | ((now && !was) << 1));
    if (!now) {
      cover.ended += was;
      if (was) shear[k].setZero();
      if (was && Springs) rolling_spring[k].setZero();
      continue;
    }
    ++cover.contacts;
    cover.began += !was;
    const Vec3 nrm = d / dist;
    const double overlap = ri + rj - dist;
    const double a_i = ri - 0.5 * overlap, a_j = rj - 0.5 * overlap;
    const double m_red = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
    const Vec3 v_rel = p.v[i] - p.v[j] - (a_i * p.w[i] + a_j * p.w[j]).cross(nrm);
    const double v_n_end = (p.v_end[i] - p.v_end[j]).dot(nrm);
    const double r_red = ri * rj / (ri + rj);
    const Reference law = reference_law(Friction, c, overlap, r_red, m_red, nrm, v_rel, v_n_end, shear[k]);
    cover.clamped += law.undamped < 0.0;
    force[i] += law.force;
    force[j] -= law.force;
    if (Friction) {
      const Vec3& f_t = law.tangential;
      cover.sliding += f_t.norm() > (1.0 - 1e-9) * c.friction * std::abs(law.normal) && f_t.norm() > 0.0;
      torque[i] -= a_i * nrm.cross(f_t);
      torque[j] -= a_j * nrm.cross(f_t);
    }
    if (Rolling == Roll::cdt) {
      const Vec3 tau = cdt(c.rolling, law.elastic, r_red, p.w[i] - p.w[j], nrm);
      torque[i] -= tau;
      torque[j] += tau;
    }
    if (Springs) {
      // LIGGGHTS' pair epsd2: the relative spin and R*; i meets -M_r.
      cover.mobilised += epsd2(c, overlap, r_red, law.normal, p.w[i] - p.w[j], nrm, rolling_spring[k]);
      torque[i] -= rolling_spring[k];
      torque[j] += rolling_spring[k];
    }
    if (Rolling == Roll::type_a) {
      rolling[i] += c.rolling * std::abs(law.normal) * ri;
      rolling[j] += c.rolling * std::abs(law.normal) * rj;
    }
    worst = std::max(worst, overlap / std::min(ri, rj));
  }

  // The pass, by blocks of 64 rows (the engine's are 256: smaller ones cross more block edges).
  NeighbourList nl = before;
  ContactList contacts;
  std::vector<Vec3> got_force(n, Vec3::Zero()), got_torque(n, Vec3::Zero());
  std::vector<double> got_rolling(n, 0.0);
  double got_worst = 0.0;
  long got_touching = 0;
  for (std::size_t lo = 0; lo < n; lo += 64) {
    const std::size_t hi = std::min(n, lo + 64);
    const PairPassTotals t = compute_pairs<Friction, Rolling, Periodic, Alike>(
        c, p, nl, length, dt, static_cast<int>(lo), static_cast<int>(hi), contacts);
    got_worst = std::max(got_worst, t.worst_overlap);
    got_touching += t.touching;
    for (std::size_t i = lo; i < hi; ++i) {
      got_force[i] += contacts.row_force[i - lo];
      if (PairTorque) got_torque[i] += contacts.row_torque[i - lo];
      if (Rolling == Roll::type_a) got_rolling[i] += contacts.row_rolling[i - lo];
    }
  }
  bool forgotten = true;
  for (std::size_t k = 0; k < nl.pairs(); ++k) {
    const int j = nl.partner[k];
    got_force[j] += nl.partner_force[k];
    if (PairTorque) got_torque[j] += nl.partner_torque[k];
    if (Rolling == Roll::type_a) got_rolling[j] += nl.partner_rolling[k];
    if (!(touching[k] & 1))
      forgotten = forgotten && nl.shear[k] == Vec3::Zero() && nl.partner_force[k] == Vec3::Zero() &&
                  nl.partner_torque[k] == Vec3::Zero() && nl.partner_rolling[k] == 0.0 &&
                  (!Springs || nl.rolling_spring[k] == Vec3::Zero());
  }

  // Equal to rounding: the two compute the same law in other forms and orders (and with other
  // fused multiply-adds), so each sum may differ in its last bits, 1e-12 of the largest term here.
  const double f_tol = 1e-12 * largest(force), t_tol = 1e-12 * std::max(largest(torque), 1e-30);
  const double s_tol = 1e-12 * largest(shear);
  const double m_tol = Springs ? 1e-12 * largest(rolling_spring) : 0.0;
  long bad_force = 0, bad_torque = 0, bad_rolling = 0, bad_shear = 0, bad_springs = 0, bad_bits = 0;
  double r_max = 0.0;
  for (double r : rolling) r_max = std::max(r_max, r);
  for (std::size_t i = 0; i < n; ++i) {
    bad_force += (got_force[i] - force[i]).norm() > f_tol;
    bad_torque += (got_torque[i] - torque[i]).norm() > t_tol;
    bad_rolling += std::abs(got_rolling[i] - rolling[i]) > 1e-12 * r_max;
  }
  for (std::size_t k = 0; k < nl.pairs(); ++k) {
    bad_bits += nl.touching[k] != touching[k];
    if (Friction) bad_shear += (nl.shear[k] - shear[k]).norm() > s_tol;
    if (Springs) bad_springs += (nl.rolling_spring[k] - rolling_spring[k]).norm() > m_tol;
  }
  INFO("contacts " << cover.contacts << ", began " << cover.began << ", ended " << cover.ended << ", clamped "
                   << cover.clamped << ", sliding " << cover.sliding << ", mobilised " << cover.mobilised);
  CHECK(got_touching == cover.contacts);
  CHECK(got_worst == Approx(worst).epsilon(1e-12));
  CHECK(bad_force == 0);
  CHECK(bad_torque == 0);
  CHECK(bad_rolling == 0);
  CHECK(bad_shear == 0);
  CHECK(bad_springs == 0);
  CHECK(bad_bits == 0);
  CHECK(forgotten);
  return cover;
}

ContactConstants constants(NormalModel model) {
  Material m;  // Table 1: G = 2 MPa, nu = 0.25, e = 0.5, mu_s = 0.8, mu_r = 0.1
  return contact_constants(m, m, model);
}

}  // namespace

TEST_CASE("the vectorised pair pass equals the scalar contact law on random contacts", "[dem][pair_kernel]") {
  for (NormalModel model : {NormalModel::hertz_edem, NormalModel::hertz_no_tension}) {
    INFO("normal model " << (model == NormalModel::hertz_edem ? "hertz_edem" : "hertz_no_tension"));
    const ContactConstants c = constants(model);
    const Setup mixed = random_contacts(0.3, true, 3);
    const Coverage cover = compare<true, Roll::type_a, true, false>(c, mixed);
    compare<true, Roll::cdt, true, false>(c, mixed);
    compare<true, Roll::none, true, false>(c, mixed);
    compare<false, Roll::none, true, false>(c, mixed);
    compare<false, Roll::type_a, true, false>(c, mixed);
    compare<false, Roll::cdt, true, false>(c, mixed);
    // The random contacts reach every branch: contacts that begin, end, slide and stick, and
    // (both models) whose damped force would pull.
    CHECK(cover.contacts > 300);
    CHECK(cover.began > 50);
    CHECK(cover.ended > 10);
    CHECK(cover.sliding > 30);
    CHECK(cover.sliding < cover.contacts - 30);
    CHECK(cover.clamped > 10);
    // One size (the pass takes radius and mass from registers), and end walls instead of images.
    const Setup alike = random_contacts(0.0, true, 5);
    compare<true, Roll::cdt, true, true>(c, alike);
    compare<true, Roll::type_a, true, true>(c, alike);
    const Setup walled = random_contacts(0.3, false, 9);
    compare<true, Roll::type_a, false, false>(c, walled);
    compare<true, Roll::cdt, false, true>(c, random_contacts(0.0, false, 13));
    // EPSD2, its springs on the same contacts: some held at the cap, some not.
    const Setup springs = random_contacts(0.3, true, 3, true);
    const Coverage rolled = compare<true, Roll::epsd2, true, false>(c, springs);
    compare<false, Roll::epsd2, true, false>(c, springs);
    CHECK(rolled.mobilised > 30);
    CHECK(rolled.mobilised < rolled.contacts - 30);
    compare<true, Roll::epsd2, true, true>(c, random_contacts(0.0, true, 5, true));
    compare<true, Roll::epsd2, false, false>(c, random_contacts(0.3, false, 9, true));
  }
}

// staged_gather.hpp's copy, the force loop's and the distance test's only way to the particles:
// on a CPU with AVX-512 eight vectors at a time by three-double loads and a transpose, the rest
// one by one. Every count from 0 to 41 (whole groups of eight and every remainder), indices
// repeated as rows repeat, and the array's last vector among them, which the masked load must end
// at (AddressSanitizer's builds would see a read past it).
TEST_CASE("the staged gather copies each indexed vector exactly", "[dem][pair_kernel]") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  const int n = 37;
  std::vector<double> a(3 * n);
  for (double& x : a) x = value(rng);
  for (int count = 0; count <= 41; ++count) {
    std::vector<int> at(count);
    for (int q = 0; q < count; ++q) at[q] = q % 5 == 0 ? n - 1 : static_cast<int>(rng() % n);
    std::vector<double> x(count + 1, 9.0), y(count + 1, 9.0), z(count + 1, 9.0);
    gather_three(a.data(), at.data(), count, x.data(), y.data(), z.data());
    INFO("count " << count);
    for (int q = 0; q < count; ++q) {
      CHECK(x[q] == a[3 * at[q]]);
      CHECK(y[q] == a[3 * at[q] + 1]);
      CHECK(z[q] == a[3 * at[q] + 2]);
    }
    CHECK(x[count] == 9.0);  // nothing written past the count
    CHECK(y[count] == 9.0);
    CHECK(z[count] == 9.0);
  }
}
