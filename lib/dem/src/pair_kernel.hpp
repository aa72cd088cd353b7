// The particle-particle contacts of a block of rows, in three loops: a vector loop tests every
// listed pair for contact; a second lists the pairs in contact (16 flags compressed at a time
// where the CPU has AVX-512, else one pair at a time without a branch per pair); a flat loop over
// that list, which the compiler vectorises (8 contacts per AVX-512 instruction; 4 with AVX2),
// computes them. A row holds two or three contacts, too few to fill a vector; a block of 256 rows
// holds several hundred. Running every listed pair through the vector loop instead, a select
// keeping only the touching ones, cost 25 % on Table 2's plant slice, where the Verlet skin of
// 0.4 d lists many pairs that do not touch (bench_skin). The law is contact_law.hpp's, the wall
// pass's too: this file only finds the contacts, gives the law each one's geometry and puts what
// it returns on the two particles. The two vector loops read the particles from contiguous copies
// (staged_gather.hpp), not through gathers.
#pragma once

#include "contact_law.hpp"
#include "neighbours.hpp"
#include "staged_gather.hpp"
#include "v3.hpp"

#include <algorithm>
#include <cmath>
#include <immintrin.h>
#include <utility>
#include <vector>

namespace scaleup::dem {

struct PairPassTotals {
  double worst_overlap = 0.0;  // largest delta / R_min among the touching pairs
  long touching = 0;
};

// One thread's scratch for a block, kept between passes so that a pass allocates nothing once it
// has grown: which listed pairs touch and their separations x_i - x_j (by listed pair), the list
// of those that touch with their separations (by place in the list: the force loop reads them
// whole vectors at a time rather than gathering both positions again), what each contact does to
// its row's particle i and to its partner j and its new spring (by place in the list), and the
// contributions to i summed per row.
struct ContactList {
  std::vector<std::uint8_t> touch;
  std::vector<double> dx, dy, dz;
  std::vector<int> pair, pair_i, pair_j;
  std::vector<double> sep_x, sep_y, sep_z;
  std::vector<Vec3> own_force, own_torque, their_force, their_torque, new_shear, new_rolling_spring;
  std::vector<double> own_rolling, their_rolling;
  std::vector<Vec3> row_force, row_torque;
  std::vector<double> row_rolling;
  // Particle data copied out of the particle arrays through an index list (staged_gather.hpp),
  // each component contiguous, staged_fields blocks of three: first the listed pairs' positions
  // (i's, j's) for the distance test, then, over them, the contacts' velocities, spins and
  // end-of-step velocities (i's, j's), tangential springs and EPSD2's rolling springs.
  static constexpr int staged_fields = 8;
  std::vector<double> staged;
  // new_rolling_spring only for a pass that keeps EPSD2's springs (the others leave it empty).
  void grow(int pairs, int rows, bool rolling_spring) {
    if (touch.size() < static_cast<std::size_t>(pairs)) {
      touch.resize(pairs);
      pair.resize(pairs);
      pair_i.resize(pairs);
      pair_j.resize(pairs);
      for (auto* a : {&dx, &dy, &dz, &sep_x, &sep_y, &sep_z}) a->resize(pairs);
      own_force.resize(pairs);
      own_torque.resize(pairs);
      their_force.resize(pairs);
      their_torque.resize(pairs);
      new_shear.resize(pairs);
      own_rolling.resize(pairs);
      their_rolling.resize(pairs);
      staged.resize(3 * staged_fields * static_cast<std::size_t>(pairs));
    }
    if (rolling_spring && new_rolling_spring.size() < static_cast<std::size_t>(pairs))
      new_rolling_spring.resize(pairs);
    if (row_force.size() < static_cast<std::size_t>(rows)) {
      row_force.resize(rows);
      row_torque.resize(rows);
      row_rolling.resize(rows);
    }
  }
};

// The pairs of rows lo .. hi-1: what they do to each row's particle into contacts.row_force,
// row_torque and row_rolling (index i - lo), summed in pair order; what they do to the partner
// into nl.partner_*, zero for pairs not in contact (zeroed when the rebuild makes them, and when
// a contact ends). Updates shear, rolling_spring (epsd2) and touching. Alike: every particle has particle 0's radius
// and mass (a dry bed of one size), so the loops take them from registers, not by gathers.
template <bool Friction, Roll Rolling, bool Periodic, bool Alike>
PairPassTotals compute_pairs(const ContactConstants& c, const Particles& p, NeighbourList& nl, double length,
                             double dt, int lo, int hi, ContactList& contacts) {
  constexpr bool PairTorque = Friction || rolls_by_torque(Rolling);
  constexpr bool RollingSpring = rolls_by_spring(Rolling);
  // The loop's constants as a local copy: through the reference, any of the loop's stores could
  // alias them, and each would be read again after every store.
  const ContactConstants law = c;
  const double* x = flat(p.x);
  const double* v = flat(p.v);
  const double* v_end = flat(p.v_end);
  const double* w = flat(p.w);
  const double* radius = p.radius.data();
  const double* mass = p.mass.data();
  const double radius_0 = radius[0], mass_0 = mass[0];
  // Equal values give the general path's results bit for bit.
  const auto radius_of = [=](int i) { return Alike ? radius_0 : radius[i]; };
  const auto mass_of = [=](int i) { return Alike ? mass_0 : mass[i]; };
  const int* row = nl.row.data();
  const int* partner = nl.partner.data();
  const std::int8_t* image = nl.image.data();
  std::uint8_t* touching = nl.touching.data();
  double* shear = flat(nl.shear);
  double* rolling_spring = flat(nl.rolling_spring);
  double* partner_force = flat(nl.partner_force);
  double* partner_torque = flat(nl.partner_torque);
  double* partner_rolling = nl.partner_rolling.data();
  double worst = 0.0;

  // Which pairs touch, in a vector loop on the staged positions, then the list of those that do,
  // without a branch per pair; a contact that just ended forgets its history and what it gave its
  // partner (rare, so that branch is predicted). Split so, the distance test runs 8 pairs an
  // instruction where a scalar loop waited on each pair's positions in turn.
  const int k_lo = nl.row_start[lo], k_hi = nl.row_start[hi];
  contacts.grow(k_hi - k_lo, hi - lo, RollingSpring);
  std::uint8_t* touch = contacts.touch.data();  // by k - k_lo
  int* list = contacts.pair.data();
  int* list_i = contacts.pair_i.data();  // the pairs' particles, compressed with them
  int* list_j = contacts.pair_j.data();
  // A contact that ended forgets its history and what it gave its partner.
  const auto forget = [&](int k) {
    for (double* a : {shear, partner_force, partner_torque}) store(a, k, V3{0.0, 0.0, 0.0});
    if constexpr (RollingSpring) store(rolling_spring, k, V3{0.0, 0.0, 0.0});
    partner_rolling[k] = 0.0;
  };
  double *dx = contacts.dx.data(), *dy = contacts.dy.data(), *dz = contacts.dz.data();
  double *sep_x = contacts.sep_x.data(), *sep_y = contacts.sep_y.data(), *sep_z = contacts.sep_z.data();
  // Particle data read through an index list once, into whole vectors (staged_gather.hpp): the
  // listed pairs' positions for the distance test, then the contacts' data for the force loop.
  struct Staged {
    const double *x, *y, *z;
    V3 operator[](int q) const { return {x[q], y[q], z[q]}; }
  };
  const int room = k_hi - k_lo;
  const auto stage = [&](int field, const double* from, const int* at, int how_many) {
    double* to = contacts.staged.data() + 3 * static_cast<std::size_t>(field) * room;
    gather_three(from, at, how_many, to, to + room, to + 2 * room);
    return Staged{to, to + room, to + 2 * room};
  };
  const Staged x_i = stage(0, x, row + k_lo, k_hi - k_lo), x_j = stage(1, x, partner + k_lo, k_hi - k_lo);
#pragma omp simd
  for (int k = k_lo; k < k_hi; ++k) {
    const int i = row[k], j = partner[k];
    V3 d = x_i[k - k_lo] - x_j[k - k_lo];
    if constexpr (Periodic) d.z -= image[k] * length;
    // Where the law acts, which it declares (contact_law.hpp); the sum is exact while that is 0.
    const double reach = radius_of(i) + radius_of(j) + reach_beyond_contact_m;
    touch[k - k_lo] = dot(d, d) < reach * reach;
    dx[k - k_lo] = d.x, dy[k - k_lo] = d.y, dz[k - k_lo] = d.z;
  }
  int count = 0;
  int k = k_lo;
#if defined(__AVX512F__) && defined(__AVX512BW__) && defined(__AVX512VL__)
  // 16 pairs an iteration: the touching ones' indices and separations are compressed out of
  // vectors into the list, where the scalar loop below spent 10 % of a slice's run on one pair at
  // a time. Its result is the scalar loop's, bit for bit.
  const __m512i lane = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  for (; k + 16 <= k_hi; k += 16) {
    const __m128i now = _mm_loadu_si128(reinterpret_cast<const __m128i*>(touch + (k - k_lo)));
    const __m128i was = _mm_loadu_si128(reinterpret_cast<const __m128i*>(touching + k));
    const __mmask16 in = _mm_test_epi8_mask(now, now), had = _mm_test_epi8_mask(was, was);
    const __mmask16 began = in & ~had;
    _mm_storeu_si128(reinterpret_cast<__m128i*>(touching + k),
                     _mm_mask_blend_epi8(began, now, _mm_set1_epi8(3)));
    _mm512_mask_compressstoreu_epi32(list + count, in, _mm512_add_epi32(_mm512_set1_epi32(k), lane));
    _mm512_mask_compressstoreu_epi32(list_i + count, in, _mm512_loadu_si512(row + k));
    _mm512_mask_compressstoreu_epi32(list_j + count, in, _mm512_loadu_si512(partner + k));
    const __mmask8 in_lo = static_cast<__mmask8>(in), in_hi = static_cast<__mmask8>(in >> 8);
    const int mid = count + __builtin_popcount(in_lo);
    for (auto [from, to] : {std::pair{dx, sep_x}, std::pair{dy, sep_y}, std::pair{dz, sep_z}}) {
      _mm512_mask_compressstoreu_pd(to + count, in_lo, _mm512_loadu_pd(from + (k - k_lo)));
      _mm512_mask_compressstoreu_pd(to + mid, in_hi, _mm512_loadu_pd(from + (k - k_lo) + 8));
    }
    count += __builtin_popcount(in);
    for (unsigned ended = had & ~in; ended; ended &= ended - 1) forget(k + __builtin_ctz(ended));
  }
#endif
  for (; k < k_hi; ++k) {
    const std::uint8_t now = touch[k - k_lo], was = touching[k];
    list[count] = k;
    list_i[count] = row[k], list_j[count] = partner[k];
    sep_x[count] = dx[k - k_lo], sep_y[count] = dy[k - k_lo], sep_z[count] = dz[k - k_lo];
    count += now;
    if (!now && was) forget(k);
    // bit 0: in contact; bit 1: the contact began in this pass.
    touching[k] = static_cast<std::uint8_t>(now | ((now & !was) << 1));
  }
  const Staged v_i = stage(0, v, list_i, count), v_j = stage(1, v, list_j, count);
  const Staged w_i = stage(2, w, list_i, count), w_j = stage(3, w, list_j, count);
  const Staged end_i = stage(4, v_end, list_i, count), end_j = stage(5, v_end, list_j, count);
  const Staged spring = Friction ? stage(6, shear, list, count) : Staged{nullptr, nullptr, nullptr};
  const Staged roll = RollingSpring ? stage(7, rolling_spring, list, count) : Staged{nullptr, nullptr, nullptr};
  double* own_force = flat(contacts.own_force);
  double* own_torque = flat(contacts.own_torque);
  double* their_force = flat(contacts.their_force);
  double* their_torque = flat(contacts.their_torque);
  double* new_shear = flat(contacts.new_shear);
  double* new_rolling_spring = flat(contacts.new_rolling_spring);
  double* own_rolling = contacts.own_rolling.data();
  double* their_rolling = contacts.their_rolling.data();

#pragma omp simd reduction(max : worst)
  for (int q = 0; q < count; ++q) {
    const int i = list_i[q], j = list_j[q];
    const V3 d{sep_x[q], sep_y[q], sep_z[q]};
    const double ri = radius_of(i), rj = radius_of(j);
    const double reach = ri + rj;
    const double dist = std::sqrt(dot(d, d));
    const V3 nrm = (1.0 / dist) * d;
    const double overlap = reach - dist;
    const double mi = mass_of(i), mj = mass_of(j);
    const double r_red = ri * rj / reach;
    const double m_red = mi * mj / (mi + mj);
    const double a_i = ri - 0.5 * overlap, a_j = rj - 0.5 * overlap;
    const V3 wi = w_i[q], wj = w_j[q];
    const V3 v_rel = v_i[q] - v_j[q] - cross(a_i * wi + a_j * wj, nrm);
    const double v_n_end = dot(end_i[q] - end_j[q], nrm);
    V3 s{0.0, 0.0, 0.0};
    if constexpr (Friction) s = spring[q];
    V3 m_r{0.0, 0.0, 0.0};
    if constexpr (RollingSpring) m_r = roll[q];
    // LIGGGHTS' pair cdt and epsd2: the relative spin and R*.
    const ContactTerms terms = hertz_mindlin<Friction, Rolling>(law, overlap, r_red, m_red, nrm, v_rel, v_n_end, s,
                                                                dt, wi - wj, r_red, m_r);
    if constexpr (RollingSpring) store(new_rolling_spring, q, m_r);
    V3 t_i{0.0, 0.0, 0.0}, t_j{0.0, 0.0, 0.0};
    if constexpr (Friction) {
      store(new_shear, q, s);
      const V3 lever = cross(nrm, terms.tangential);
      t_i = (-a_i) * lever;
      t_j = (-a_j) * lever;
    }
    if constexpr (rolls_by_torque(Rolling)) {
      t_i = t_i - terms.rolling_torque;
      t_j = t_j + terms.rolling_torque;
    }
    store(own_force, q, terms.force);
    store(their_force, q, (-1.0) * terms.force);
    if constexpr (PairTorque) {
      store(own_torque, q, t_i);
      store(their_torque, q, t_j);
    }
    if constexpr (Rolling == Roll::type_a) {
      own_rolling[q] = terms.moment * ri;
      their_rolling[q] = terms.moment * rj;
    }
    worst = std::max(worst, overlap / std::min(ri, rj));
  }

  // Per row, in pair order (the list's order), so that the sums are the same for any thread count.
  // The same loop puts the partner's share and the spring where the pair keeps them: scalar
  // stores here ran 1-5 % faster than AVX-512 scatters in the vector loop.
  std::fill_n(contacts.row_force.begin(), hi - lo, Vec3::Zero());
  if constexpr (PairTorque) std::fill_n(contacts.row_torque.begin(), hi - lo, Vec3::Zero());
  if constexpr (Rolling == Roll::type_a) std::fill_n(contacts.row_rolling.begin(), hi - lo, 0.0);
  for (int q = 0; q < count; ++q) {
    const int k = list[q];
    const int r = list_i[q] - lo;
    nl.partner_force[k] = contacts.their_force[q];
    if constexpr (PairTorque) nl.partner_torque[k] = contacts.their_torque[q];
    if constexpr (Friction) nl.shear[k] = contacts.new_shear[q];
    if constexpr (RollingSpring) nl.rolling_spring[k] = contacts.new_rolling_spring[q];
    contacts.row_force[r] += contacts.own_force[q];
    if constexpr (PairTorque) contacts.row_torque[r] += contacts.own_torque[q];
    if constexpr (Rolling == Roll::type_a) {
      nl.partner_rolling[k] = contacts.their_rolling[q];
      contacts.row_rolling[r] += contacts.own_rolling[q];
    }
  }
  return {worst, count};
}

}  // namespace scaleup::dem
