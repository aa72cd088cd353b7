// Neighbour search: a cell grid builds a Verlet list (pairs i < j within contact distance + skin),
// rebuilt when some particle has moved more than half the skin. Each listed pair carries its
// contact history (the tangential spring) across rebuilds.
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

class NeighbourList {
 public:
  NeighbourList(const Domain& domain, double max_diameter_m, double skin_m);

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
  // The particles in cell order (z layer, then y row, then x cell): new index k for old particle
  // order[k]. Renumbered so, particles close in space are close in memory and in one thread's run.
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
  std::vector<int> row;      // i of each pair, so that a pass over pairs needs no row loop
  std::vector<int> partner;
  std::vector<std::int8_t> image;  // z shift of j in units of L (periodic slice), -1, 0 or 1
  std::vector<Vec3> shear;         // tangential spring displacement of the pair (Eq. 10)
  // EPSD2's rolling spring torque M_r of the pair (contact_law.hpp epsd2_torque), i's partner
  // meets +M_r; zero unless the scene rolls by epsd2.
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
  std::vector<int> in_start;
  std::vector<int> in_pair;

  std::size_t pairs() const { return partner.size(); }

  // What a rebuild does to a per-pair array: fills it from the search (the list itself), carries
  // it over from the last build where the pair was listed (the contact history), or zeroes it
  // (what the last pass gave the partner).
  enum class PairRole { list, history, output };
  // Every array with one entry per listed pair, listed once: the rebuild sizes them by it and
  // zeroes the outputs, the checkpoint stores and checks them (checkpoint.cpp). The history's
  // carry-over (rebuild, renumber) names its arrays itself: a spring flips sign with the pair.
  template <class N, class F> static void each_pair_array(N& nl, F&& fn) {
    fn(nl.row, PairRole::list); fn(nl.partner, PairRole::list); fn(nl.image, PairRole::list);
    fn(nl.in_pair, PairRole::list);
    fn(nl.shear, PairRole::history); fn(nl.rolling_spring, PairRole::history);
    fn(nl.touching, PairRole::history);
    fn(nl.partner_force, PairRole::output); fn(nl.partner_torque, PairRole::output);
    fn(nl.partner_rolling, PairRole::output);
  }

 private:
  void bin(const Particles& p);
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
  // Last build's rows, kept to carry the contact history into the new ones.
  std::vector<int> old_start_, old_partner_;
  std::vector<Vec3> old_shear_, old_rolling_spring_;
  std::vector<std::uint8_t> old_touching_;
};

}  // namespace scaleup::dem
