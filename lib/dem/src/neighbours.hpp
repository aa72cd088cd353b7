// Neighbour search: a cell grid builds a Verlet list (pairs i < j within contact distance + skin),
// rebuilt when some particle has moved more than half the skin. Each listed pair carries its
// contact history (its springs) across rebuilds and renumberings.
#pragma once

#include "particles.hpp"

#include <cstdint>
#include <vector>

namespace scaleup::dem {

struct Domain {
  double drum_radius_m;
  double length_m;
  bool periodic;  // along z
};

// The arrays with one entry per listed pair, and the one declaration of what a rebuild, a
// renumbering and the checkpoint do to each (each_pair_array). Apart from the list, so that the
// last build's arrays (where the next rebuild finds the history) and a renumbered list are the
// same struct as the list's own: an array added here is carried by all of them.
struct ListedPairs {
  explicit ListedPairs(bool keeps_rolling_spring = false) : keeps_rolling_spring(keeps_rolling_spring) {}

  std::vector<int> row;      // i of each pair, so that a pass over pairs needs no row loop
  std::vector<int> partner;
  std::vector<std::int8_t> image;  // z shift of j in units of L (periodic slice), -1, 0 or 1
  std::vector<Vec3> shear;         // tangential spring displacement of the pair (Eq. 10)
  // EPSD2's rolling spring torque M_r of the pair (contact_law.hpp epsd2_torque), i's partner
  // meets +M_r; empty unless the scene rolls by epsd2.
  std::vector<Vec3> rolling_spring;
  std::vector<std::uint8_t> touching;
  // What the pair does to its partner j, stored at the pair and gathered after the pair pass
  // (forces.cpp); pairs not in contact hold zeros. Stored at the pair, each thread writes only its
  // own rows: stored where j gathers them, a mixed bed's pairs would interleave the threads'
  // writes on shared cache lines (that cost a flowing 8000-particle slice its second thread's
  // gain). What it does to i is summed per row within the pass (pair_kernel.hpp).
  std::vector<Vec3> partner_force;
  std::vector<Vec3> partner_torque;
  std::vector<double> partner_rolling;
  // Transposed rows: in_start[j] .. in_start[j+1]-1 list, through in_pair, the pairs whose partner
  // is j, in pair order, so that every particle's sum comes out in one order for any thread count.
  std::vector<int> in_pair;
  // Whether the scene rolls by EPSD2. Without it rolling_spring stays empty rather than a zero
  // per pair that every rebuild would size, zero and carry over.
  bool keeps_rolling_spring;

  // What a rebuild does to a per-pair array: fills it from the search (the list itself), carries
  // it over from the last build where the pair was listed (the contact history), or zeroes it
  // (what the last pass gave the partner). Renumbering keeps the touching pairs' history; where
  // a pair's particles trade places (the new i < j is the old j), a history that is i's relative
  // to j flips sign (a spring: the displacement, or the torque, of i against j), a flag is kept.
  enum class PairRole { list, history_flips, history_kept, output };
  static constexpr bool is_history(PairRole r) {
    return r == PairRole::history_flips || r == PairRole::history_kept;
  }
  // Every per-pair array, listed once: fn(role, used, the array of nl, the same array of each of
  // more), `used` false for an array the scene has no use for, which stays empty. The rebuild
  // sizes, zeroes and merges by this list, renumber gathers, flips and sorts by it, and the
  // checkpoint stores and checks by it (checkpoint.cpp): a history array added here is one line.
  template <class F, class L, class... More> static void each_pair_array(F&& fn, L& nl, More&... more) {
    fn(PairRole::list, true, nl.row, more.row...);
    fn(PairRole::list, true, nl.partner, more.partner...);
    fn(PairRole::list, true, nl.image, more.image...);
    fn(PairRole::list, true, nl.in_pair, more.in_pair...);
    fn(PairRole::history_flips, true, nl.shear, more.shear...);
    fn(PairRole::history_flips, nl.keeps_rolling_spring, nl.rolling_spring, more.rolling_spring...);
    fn(PairRole::history_kept, true, nl.touching, more.touching...);
    fn(PairRole::output, true, nl.partner_force, more.partner_force...);
    fn(PairRole::output, true, nl.partner_torque, more.partner_torque...);
    fn(PairRole::output, true, nl.partner_rolling, more.partner_rolling...);
  }
};

class NeighbourList : public ListedPairs {
 public:
  NeighbourList(const Domain& domain, double max_diameter_m, double skin_m, bool keeps_rolling_spring = false);

  // True when a particle moved more than skin/2 since the last build (cheap: one pass).
  bool needs_rebuild(const Particles& p) const;
  // The same test in two halves, for a pass that moves the particles chunk by chunk: the largest
  // squared move of particles lo .. hi-1 (a NaN counts as infinitely far), then the verdict on
  // the largest over all chunks.
  double largest_move2(const Particles& p, std::size_t lo, std::size_t hi) const;
  bool moved_past_half_skin(const Particles& p, double largest_move2) const {
    return x_at_build_.size() != p.size() || largest_move2 > 0.25 * skin_m_ * skin_m_;
  }
  // Rebuilds the list; in a periodic slice it first wraps z into [0, L).
  void rebuild(Particles& p);
  long rebuilds() const { return rebuilds_; }
  // The particles in column order (x, then y, then z along the axis, fastest): new index k for old
  // particle order[k]. Renumbered so, particles close in space are close in memory and in one
  // thread's run, and the threads' runs meet at one plane across x.
  std::vector<int> cell_order(const Particles& p);
  // Re-expresses the contact history in that numbering, so that the next rebuild carries it over;
  // until then the list holds history only (rows of touching pairs), no pass may read it.
  void renumber(const std::vector<int>& order);
  void set_threads(int threads) { threads_ = threads; }
  // Reads or writes every member a later step depends on (checkpoint.cpp).
  template <class IO> void state(IO& io);

  // The particle whose surface a vertical ray going down through (x, z) meets first, or -1;
  // searched through the cell columns below the ray, top down (spray droplets, Sec. 3).
  int first_hit_below(const Particles& p, double x, double z) const;
  // Bins `p` for first_hit_below alone, leaving the pairs as they are: a replay that casts
  // droplets onto recorded positions moves the particles by whole frames, not by a skin.
  void bin_for_droplets(const Particles& p) { bin(p); }

  // Row i holds pairs row_start[i] .. row_start[i+1]-1 with partners j > i, sorted by j.
  std::vector<int> row_start;
  std::vector<int> in_start;  // see ListedPairs::in_pair

  std::size_t pairs() const { return partner.size(); }

 private:
  void bin(const Particles& p);
  // Cells numbered in columns along the axis: x slowest, z fastest (see cell_order for why).
  static int cell_index(int cx, int cy, int cz, int ny, int nz) { return (cx * ny + cy) * nz + cz; }
  Domain domain_;
  double skin_m_;
  double cutoff_m_;
  Vec3 origin_ = Vec3::Zero();
  double cell_m_ = 0.0, cell_z_ = 0.0;
  int nx_ = 1, ny_ = 1, nz_ = 1;
  int most_in_cell_ = 0;  // particles in the fullest cell (bounds a row's length)
  std::vector<int> cell_start_, cell_items_, cell_of_, cell_fill_;
  std::vector<Vec3> x_at_build_;
  long rebuilds_ = 0;
  int threads_ = 1;
  // Last build's rows and arrays, kept to carry the contact history into the new ones.
  std::vector<int> old_start_;
  ListedPairs old_;
};

}  // namespace scaleup::dem
