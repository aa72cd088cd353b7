// The force pass: every listed pair and every wall contact, with the terms a scene does not use
// compiled out (no friction -> no tangential history, mu_r = 0 -> no rolling term, periodic
// slice -> no end walls; Scene::skip turns each back on, doing nothing, to measure it). Pairs are
// computed by blocks of rows (pair_kernel.hpp); what a pair does to its row's particle is summed
// within the block, what it does to the partner is stored with the pair and gathered afterwards,
// so no two threads write one particle and the sums come out in the same order for any thread
// count (bit-identical runs). Pairs and walls share one contact law (contact_law.hpp).
#include "contact_law.hpp"
#include "pair_kernel.hpp"
#include "rolling_models.hpp"
#include "simulation_impl.hpp"
#include "team_split.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <type_traits>

namespace scaleup::dem {
namespace {

struct WallOut {
  Vec3 force = Vec3::Zero();
  Vec3 torque = Vec3::Zero();
  double rolling = 0.0;
  double overlap_fraction = 0.0;
  int contacts = 0;
};

// One particle against one wall point, through the pair pass's law (contact_law.hpp) with the
// wall as an infinite, immovable partner: R* = R_i, m* = m_i. n points from the wall into the
// particle, `wall_velocity` is the velocity of the wall's surface at the contact.
template <bool Friction, Roll Rolling>
[[gnu::always_inline]] inline void wall_contact(const ContactConstants& c, double overlap, const Vec3& n, const Vec3& xi,
                         const Vec3& vi, const Vec3& vi_end, const Vec3& wi, double ri, double mi,
                         double drum_speed, Vec3& shear, Vec3& rolling_spring, double dt, WallOut& out) {
  const double arm = ri - 0.5 * overlap;
  const Vec3 contact = xi - arm * n;
  const Vec3 wall_velocity(-drum_speed * contact.y(), drum_speed * contact.x(), 0.0);
  const Vec3 v_rel = vi - arm * wi.cross(n) - wall_velocity;
  // LIGGGHTS' wall cdt and epsd2 take the particle's own spin, not its spin relative to the
  // turning wall; cdt takes R_i - delta/2 as its radius, epsd2 R* = R_i (rolling_model_epsd2.h
  // uses the particle's radius at a wall).
  const V3 normal = v3(n);
  V3 spring{0.0, 0.0, 0.0}, m_r{0.0, 0.0, 0.0};
  if constexpr (Friction) spring = v3(shear);
  if constexpr (Rolling == Roll::epsd2) m_r = v3(rolling_spring);
  const ContactTerms terms = hertz_mindlin<Friction, Rolling>(c, overlap, ri, mi, normal, v3(v_rel),
                                                              (vi_end - wall_velocity).dot(n), spring, dt, v3(wi), arm,
                                                              m_r);
  if constexpr (Rolling == Roll::epsd2) rolling_spring = vec3(m_r);
  out.force += vec3(terms.force);
  if constexpr (Friction) {
    shear = vec3(spring);
    out.torque -= arm * vec3(cross(normal, terms.tangential));
  }
  if constexpr (Rolling == Roll::type_a) out.rolling += terms.moment * ri;
  if constexpr (rolls_by_torque(Rolling)) out.torque -= vec3(terms.rolling_torque);
  out.overlap_fraction = std::max(out.overlap_fraction, overlap / ri);
  ++out.contacts;
}

template <bool Friction, Roll Rolling, bool Periodic, bool EndWalls, bool Alike>
void force_pass(Simulation::Impl& s, AfterForces after) {
  constexpr bool PairTorque = Friction || rolls_by_torque(Rolling);
  constexpr bool RollingSpring = rolls_by_spring(Rolling);
  constexpr std::size_t block = 256;  // rows per block of the pair pass
  Particles& p = s.p;
  NeighbourList& nl = s.neighbours;
  const ContactConstants pc = s.particle_contact;
  const ContactConstants wc = s.wall_contact;
  const double dt = s.dt;
  const double length = s.domain.length_m;
  const double drum_r = s.domain.drum_radius_m;
  const double omega = s.drum_speed;
  const double end_lo = s.end_wall_lo, end_hi = s.end_wall_hi;
  const std::size_t n = p.size();
  const std::size_t blocks = (n + block - 1) / block;
  double worst = 0.0, moved = 0.0;
  long pairs_touching = 0, walls_touching = 0;
  std::atomic<std::size_t> blocks_taken{0}, partners_taken{0};
  std::atomic<double> team_worst{0.0};
  // The next step's first kick and drift run here only when asked and when no overlap is past the
  // guard's limit: then the step must stop after its second kick for check_guards() to name the
  // culprit.
  const auto runs_ahead = [after](double worst_overlap) {
    return after == AfterForces::kick_and_drift && !(worst_overlap > max_overlap_fraction);
  };

#pragma omp parallel num_threads(s.thread_count) if (n >= parallel_threshold) reduction(max : worst, moved) \
    reduction(+ : pairs_touching, walls_touching)
  {
    // Each thread works through one contiguous run of blocks, so that it gathers mostly particles
    // that it moved itself in the kick and drift (their halves): with the blocks interleaved over
    // the threads, the cache lines crossed between the two cores in every pass, and 2 threads ran
    // no faster than 1. Two threads start at the two ends and meet where the work, not the count
    // of listed pairs, splits evenly: cut at equal pair counts, one core waited 6 % of the run
    // for the other (perf). More threads take runs cut at equal pair counts. Which thread computes
    // a block changes no result, so runs stay the same for any thread count.
    const int team = omp_get_num_threads(), me = omp_get_thread_num();
    const auto first_block = [&](int part) {
      const long target = static_cast<long>(nl.pairs()) * part / team;
      std::size_t b = 0;
      while (b < blocks && nl.row_start[b * block] < target) ++b;
      return part == team ? blocks : b;
    };
    const bool two_ended = team == 2;
    std::size_t next = two_ended ? (me == 0 ? 0 : blocks - 1) : first_block(me);
    const std::size_t my_end = two_ended ? blocks : first_block(me + 1);
    thread_local ContactList contacts;
    for (;;) {
      std::size_t blk = next;
      if (two_ended) {
        if (blocks_taken.fetch_add(1, std::memory_order_relaxed) >= blocks) break;
        next = me == 0 ? next + 1 : next - 1;
      } else {
        if (blk >= my_end) break;
        ++next;
      }
      const std::size_t lo = blk * block, hi = std::min(n, lo + block);
      const PairPassTotals pairs =
          compute_pairs<Friction, Rolling, Periodic, Alike>(pc, p, nl, length, dt, static_cast<int>(lo), static_cast<int>(hi), contacts);
      worst = std::max(worst, pairs.worst_overlap);
      pairs_touching += pairs.touching;

      // Plain pointers: through the thread_local scratch and `s`, each array's address was
      // reloaded after every store.
      const Vec3* row_force = contacts.row_force.data();
      const Vec3* row_torque = contacts.row_torque.data();
      const double* row_rolling = contacts.row_rolling.data();
      Vec3* wall_shear = s.wall_shear.data();
      // Without epsd2 these arrays are empty: the pass hands the wall contact a dummy instead.
      Vec3 no_spring = Vec3::Zero();
      Vec3* wall_rolling = RollingSpring ? s.wall_rolling_spring.data() : &no_spring;
      Vec3* end_rolling = RollingSpring ? s.end_rolling_spring.data() : &no_spring;
      const std::size_t at = RollingSpring ? 1 : 0;  // the dummy's index is always 0
      for (std::size_t i = lo; i < hi; ++i) {
        const Vec3 xi = p.x[i], vi = p.v[i], wi = p.w[i], vi_end = p.v_end[i];
        const double ri = p.radius[i], mi = p.mass[i];
        const Vec3 fi = row_force[i - lo];
        const Vec3 ti = PairTorque ? row_torque[i - lo] : Vec3::Zero();
        const double rolling_i = Rolling == Roll::type_a ? row_rolling[i - lo] : 0.0;
        WallOut wall;
        const double r2 = xi.x() * xi.x() + xi.y() * xi.y();
        const double inner = drum_r - ri;
        if (r2 > inner * inner) {
          const double r = std::sqrt(r2);
          const Vec3 nrm(-xi.x() / r, -xi.y() / r, 0.0);
          wall_contact<Friction, Rolling>(wc, r - inner, nrm, xi, vi, vi_end, wi, ri, mi, omega,
                                          wall_shear[i], wall_rolling[at * i], dt, wall);
        } else {
          // Most particles are off the wall, their springs already zero: a read, not a store
          // into every line of the array each step.
          if constexpr (Friction)
            if (wall_shear[i] != Vec3::Zero()) wall_shear[i].setZero();
          if constexpr (RollingSpring)
            if (wall_rolling[i] != Vec3::Zero()) wall_rolling[i].setZero();
        }
        if constexpr (EndWalls) {
          // end_lo/end_hi are 0 and L, or -+infinity when a periodic slice runs the general path:
          // run-time values, so that the tests are really made there.
          const double low = ri - (xi.z() - end_lo), high = xi.z() + ri - end_hi;
          if (low > 0.0) {
            wall_contact<Friction, Rolling>(wc, low, Vec3::UnitZ(), xi, vi, vi_end, wi, ri, mi, omega,
                                            s.end_shear[i], end_rolling[at * i], dt, wall);
          } else if (high > 0.0) {
            wall_contact<Friction, Rolling>(wc, high, -Vec3::UnitZ(), xi, vi, vi_end, wi, ri, mi, omega,
                                            s.end_shear[i], end_rolling[at * i], dt, wall);
          } else {
            if constexpr (Friction) s.end_shear[i].setZero();
            if constexpr (RollingSpring) end_rolling[i].setZero();
          }
        }
        walls_touching += wall.contacts;
        worst = std::max(worst, wall.overlap_fraction);
        p.f[i] = fi + wall.force;
        p.torque[i] = ti + wall.torque;
        if constexpr (Rolling == Roll::type_a) p.rolling[i] = rolling_i + wall.rolling;
      }
    }

    // The team's largest overlap, known to every thread after the barrier.
    for (double seen = team_worst.load(); worst > seen && !team_worst.compare_exchange_weak(seen, worst);) {
    }
#pragma omp barrier
    const bool ahead = runs_ahead(team_worst.load());
    // Gather what each particle received as a partner, in pair order; then the kicks (and drift)
    // of the chunk, whose forces are now complete.
    split_from_both_ends(partners_taken, n, particle_chunk, [&](std::size_t lo, std::size_t hi) {
      for (std::size_t j = lo; j < hi; ++j) {
        Vec3 fj = Vec3::Zero(), tj = Vec3::Zero();
        double rolling_j = 0.0;
        for (int q = nl.in_start[j]; q < nl.in_start[j + 1]; ++q) {
          const int k = nl.in_pair[q];
          fj += nl.partner_force[k];
          if constexpr (PairTorque) tj += nl.partner_torque[k];
          if constexpr (Rolling == Roll::type_a) rolling_j += nl.partner_rolling[k];
        }
        p.f[j] += fj;
        if constexpr (PairTorque) p.torque[j] += tj;
        if constexpr (Rolling == Roll::type_a) p.rolling[j] += rolling_j;
      }
      if (after == AfterForces::nothing) return;
      s.kick_range(0.5 * dt, lo, hi);
      if (!ahead) return;
      s.kick_range(0.5 * dt, lo, hi);  // the next step's first: the two in one sweep ran 9 % slower
      s.drift_range(dt, lo, hi);
      moved = std::max(moved, nl.largest_move2(p, lo, hi));
    });
  }
  s.drifted_ahead = runs_ahead(worst);
  s.rebuild_due = s.drifted_ahead && nl.moved_past_half_skin(p, moved);
  s.max_overlap_last = worst;
  s.max_overlap_seen = std::max(s.max_overlap_seen, worst);
  s.touching_pairs = pairs_touching;
  s.wall_contacts = walls_touching;
}

// Every particle of particle 0's radius and mass: a dry bed of one size, whose pair pass need not
// gather either (2-5 % faster on the Table 3 slice). Checked in every pass (one vectorised sweep
// of two arrays) so that no change of mass (liquid) or loaded state can leave a stale answer.
bool all_alike(const Particles& p) {
  const std::size_t n = p.size();
  if (n == 0) return true;
  const double* radius = p.radius.data();
  const double* mass = p.mass.data();
  long differ = 0;  // a count, not a bool with an early exit: that loop would not vectorise
  for (std::size_t i = 0; i < n; ++i) differ += (radius[i] != radius[0]) + (mass[i] != mass[0]);
  return differ == 0;
}

// Turns run-time choices into template arguments, one at a time.
template <class F>
void with_bool(bool b, F&& f) {
  b ? f(std::true_type{}) : f(std::false_type{});
}
template <class F>
void with_roll(Roll r, F&& f) {
  switch (r) {
    case Roll::none: return f(std::integral_constant<Roll, Roll::none>{});
    case Roll::type_a: return f(std::integral_constant<Roll, Roll::type_a>{});
    case Roll::cdt: return f(std::integral_constant<Roll, Roll::cdt>{});
    case Roll::epsd2: return f(std::integral_constant<Roll, Roll::epsd2>{});
  }
}

}  // namespace

void Simulation::Impl::compute_forces(AfterForces after) {
  // Friction (and with it the tangential history and the torques) is needed when either pair
  // type has mu_s > 0; rolling friction when either has mu_r > 0.
  const SkipUnused& skip = scene.skip;
  const bool friction = !skip.friction || particle_contact.friction > 0.0 || wall_contact.friction > 0.0;
  Roll roll = Roll::none;
  if (!skip.rolling || particle_contact.rolling > 0.0 || wall_contact.rolling > 0.0)
    roll = rolling_model_row(scene.rolling_model).term;
  const bool periodic = domain.periodic;
  const bool end_walls = !periodic || !skip.end_walls;
  const bool alike = all_alike(p);
  with_bool(friction, [&](auto f) {
    with_roll(roll, [&](auto r) {
      with_bool(periodic, [&](auto per) {
        with_bool(end_walls, [&](auto ends) {
          with_bool(alike, [&](auto same) {
            if constexpr (per || ends) force_pass<f(), r(), per(), ends(), same()>(*this, after);
          });
        });
      });
    });
  });
}

}  // namespace scaleup::dem
