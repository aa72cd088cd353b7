#include "neighbours.hpp"
#include "contact_law.hpp"
#include "team_split.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace scaleup::dem {
namespace {

// Sorts partner[b, e) ascending by insertion (a row holds a dozen pairs, mostly in order already);
// swap_rest(c) swaps entries c - 1 and c of the arrays that go with the partners.
template <class SwapRest>
void sort_row(int* partner, std::size_t b, std::size_t e, SwapRest&& swap_rest) {
  for (std::size_t a = b + 1; a < e; ++a)
    for (std::size_t c = a; c > b && partner[c - 1] > partner[c]; --c) {
      std::swap(partner[c - 1], partner[c]);
      swap_rest(c);
    }
}

// A history entry seen from the pair's other particle (PairRole::history_flips).
template <class T> T opposite(const T& x) { return T(-x); }

}  // namespace

NeighbourList::NeighbourList(const Domain& domain, double max_diameter_m, double skin_m, bool keeps_rolling_spring)
    : ListedPairs(keeps_rolling_spring),
      domain_(domain),
      skin_m_(skin_m),
      cutoff_m_(max_diameter_m + reach_beyond_contact_m + skin_m),
      old_(keeps_rolling_spring) {
  if (domain.periodic && domain.length_m < 2.0 * cutoff_m_)
    throw std::invalid_argument("periodic slice shorter than two contact distances");
}

bool NeighbourList::needs_rebuild(const Particles& p) const {
  if (x_at_build_.size() != p.size()) return true;
  const std::size_t n = p.size();
  double worst = 0.0;
  std::atomic<std::size_t> taken{0};
#pragma omp parallel num_threads(threads_) if (n >= parallel_threshold) reduction(max : worst)
  split_from_both_ends(taken, n, particle_chunk,
                       [&](std::size_t lo, std::size_t hi) { worst = std::max(worst, largest_move2(p, lo, hi)); });
  return moved_past_half_skin(p, worst);
}

double NeighbourList::largest_move2(const Particles& p, std::size_t lo, std::size_t hi) const {
  if (x_at_build_.size() != p.size()) return HUGE_VAL;
  const Vec3* x = p.x.data();
  const Vec3* x0 = x_at_build_.data();
  double worst = 0.0;
  for (std::size_t i = lo; i < hi; ++i) {
    const double moved = (x[i] - x0[i]).squaredNorm();
    // A NaN would slip through max(): made infinite, it triggers the rebuild, whose guards name it.
    worst = std::max(worst, moved < 1e300 ? moved : HUGE_VAL);
  }
  return worst;
}

void NeighbourList::bin(const Particles& p) {
  const std::size_t n = p.size();
  // The grid spans the particles' bounding box (a settled bed fills a fraction of the drum), with
  // cells no smaller than the contact distance and no more of them than a few per particle.
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (std::size_t i = 0; i < n; ++i) {
    lo = lo.cwiseMin(p.x[i]);
    hi = hi.cwiseMax(p.x[i]);
  }
  if (n == 0) lo = hi = Vec3::Zero();
  const double budget = 4.0 * static_cast<double>(n) + 27.0;
  if (domain_.periodic) {
    lo.z() = 0.0;
    hi.z() = domain_.length_m;
    nz_ = std::max(1, static_cast<int>(domain_.length_m / cutoff_m_));
    if (nz_ < 3) nz_ = 1;  // see visit_row: one layer, every image tried
    cell_z_ = domain_.length_m / nz_;
  }
  const Vec3 extent = (hi - lo).cwiseMax(Vec3::Constant(1e-9 * cutoff_m_));
  double c = cutoff_m_;
  if (domain_.periodic) {
    const double per_layer = budget / nz_;
    if (extent.x() * extent.y() / (c * c) > per_layer) c = std::sqrt(extent.x() * extent.y() / per_layer);
  } else {
    if (extent.prod() / (c * c * c) > budget) c = std::cbrt(extent.prod() / budget);
    nz_ = std::max(1, static_cast<int>(extent.z() / c) + 1);
    cell_z_ = c;
  }
  cell_m_ = c;
  nx_ = std::max(1, static_cast<int>(extent.x() / c) + 1);
  ny_ = std::max(1, static_cast<int>(extent.y() / c) + 1);
  origin_ = lo;
  const int ncells = nx_ * ny_ * nz_;
  cell_of_.resize(n);
  cell_start_.assign(ncells + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 r = p.x[i] - origin_;
    const int cx = std::clamp(static_cast<int>(r.x() / cell_m_), 0, nx_ - 1);
    const int cy = std::clamp(static_cast<int>(r.y() / cell_m_), 0, ny_ - 1);
    const int cz = std::clamp(static_cast<int>(r.z() / cell_z_), 0, nz_ - 1);
    cell_of_[i] = cell_index(cx, cy, cz, ny_, nz_);
    ++cell_start_[cell_of_[i] + 1];
  }
  most_in_cell_ = 0;
  for (int k = 0; k < ncells; ++k) {
    most_in_cell_ = std::max(most_in_cell_, cell_start_[k + 1]);
    cell_start_[k + 1] += cell_start_[k];
  }
  cell_items_.resize(n);
  cell_fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) cell_items_[cell_fill_[cell_of_[i]]++] = static_cast<int>(i);
}

void NeighbourList::rebuild(Particles& p) {
  const std::size_t n = p.size();
  if (domain_.periodic) {
    const double L = domain_.length_m;
    for (std::size_t i = 0; i < n; ++i) p.x[i].z() -= L * std::floor(p.x[i].z() / L);
  }
  bin(p);
  // The last build's rows and history, for the merge below (partner is its key); the list's
  // other arrays go along since they are rewritten whole, the outputs stay (they are zeroed).
  old_start_.swap(row_start);
  each_pair_array([](PairRole role, bool, auto& now, auto& before) {
    if (role != PairRole::output) now.swap(before);
  }, *this, old_);

  // Listed beyond contact distance: as far as the law acts there (contact_law.hpp), plus the skin.
  const double margin = reach_beyond_contact_m + skin_m_;
  const double L = domain_.length_m;
  const bool periodic = domain_.periodic;
  const int nx = nx_, ny = ny_, nz = nz_;
  // A periodic slice shorter than three cells is binned as one z layer, and every pair then
  // tries the three images of j; L >= 2 cutoffs makes at most one of them close enough.
  const bool all_images = periodic && nz == 1;
  // Plain pointers held by value: through the vectors and references of a capture the compiler
  // reloaded them after every pair written (the writes might alias them).
  const int* cell_start = cell_start_.data();
  const int* items = cell_items_.data();
  const int* cell_of = cell_of_.data();
  const Vec3* x = p.x.data();
  const double* radius = p.radius.data();
  // Row i's partners j > i and their images into out (room for most_in_row), sorted by j so that
  // the old history can be merged in one pass; returns how many.
  const int most_in_row = 27 * most_in_cell_ * (all_images ? 3 : 1);
  auto visit_row = [=](int i, int* out, std::int8_t* out_image) {
    const int c = cell_of[i];
    const int cz = c % nz, cy = (c / nz) % ny, cx = c / (nz * ny);
    const Vec3 xi = x[i];
    const double ri = radius[i];
    const int dz_lo = nz == 1 ? 0 : -1, dz_hi = nz == 1 ? 0 : 1;
    int count = 0;
    for (int dz = dz_lo; dz <= dz_hi; ++dz) {
      int zc = cz + dz;
      int shift = 0;
      if (zc < 0 || zc >= nz) {
        if (!periodic) continue;
        shift = zc < 0 ? -1 : 1;
        zc -= shift * nz;
      }
      const int s_lo = all_images ? -1 : shift, s_hi = all_images ? 1 : shift;
      for (int dy = -1; dy <= 1; ++dy) {
        const int yc = cy + dy;
        if (yc < 0 || yc >= ny) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          const int xc = cx + dx;
          if (xc < 0 || xc >= nx) continue;
          const int cell = cell_index(xc, yc, zc, ny, nz);
          const int k_end = cell_start[cell + 1];
          // A cell lists its particles in ascending order (bin()), so the partners j > i are its
          // last ones: the cells behind i in the renumbered order are skipped whole.
          int k = k_end;
          while (k > cell_start[cell] && items[k - 1] > i) --k;
          // Without a branch per candidate: written in any case, kept by the count. Many lie out
          // of reach; with branches per candidate the rebuild took 11.5 % of a 1-thread run of
          // the Table 3 slice, without them 9.8 % (perf).
          for (; k < k_end; ++k) {
            const int j = items[k];
            const double reach = ri + radius[j] + margin;
            for (int s = s_lo; s <= s_hi; ++s) {
              Vec3 d = xi - x[j];
              d.z() -= s * L;  // image of j shifted by s L: x_j + s L
              out[count] = j;
              out_image[count] = static_cast<std::int8_t>(s);
              count += d.squaredNorm() < reach * reach;
            }
          }
        }
      }
    }
    sort_row(out, 0, count, [&](std::size_t c) { std::swap(out_image[c - 1], out_image[c]); });
    return count;
  };

  // One visit per row: each thread lists its contiguous share of the rows into its own buffer,
  // and once every row's length is known copies them into the list at their offsets. Visiting
  // every row twice instead (count, then fill) made the rebuild 23 % of a flowing slice's time.
  row_start.resize(n + 1);
  row_start[0] = 0;
  const bool have_old = old_start_.size() == n + 1;
#pragma omp parallel num_threads(threads_) if (n >= parallel_threshold)
  {
    const int team = omp_get_num_threads(), me = omp_get_thread_num();
    const std::size_t lo = n * me / team, hi = n * (me + 1) / team;
    thread_local std::vector<int> found;
    thread_local std::vector<std::int8_t> found_image;
    std::size_t used = 0;
    for (std::size_t i = lo; i < hi; ++i) {
      if (found.size() < used + most_in_row) {
        found.resize(2 * (used + most_in_row));
        found_image.resize(found.size());
      }
      const int count = visit_row(static_cast<int>(i), found.data() + used, found_image.data() + used);
      used += count;
      row_start[i + 1] = count;
    }
#pragma omp barrier
#pragma omp single
    {
      for (std::size_t i = 0; i < n; ++i) row_start[i + 1] += row_start[i];
      const std::size_t npairs = row_start[n];
      each_pair_array([npairs](PairRole, bool used, auto& a) { a.resize(used ? npairs : 0); }, *this);
    }
    const int k0 = row_start[lo], k1 = row_start[hi];
    std::copy_n(found.begin(), used, partner.begin() + k0);
    std::copy_n(found_image.begin(), used, image.begin() + k0);
    // History starts at zero and is carried over below where the pair was listed before.
    each_pair_array([k0, k1](PairRole role, bool used, auto& a) {
      if (role != PairRole::list && used)
        std::fill(a.begin() + k0, a.begin() + k1,
                  zero_of<typename std::remove_reference_t<decltype(a)>::value_type>());
    }, *this);
    const auto carry_over = [this](int a, int o) {
      each_pair_array([a, o](PairRole role, bool used, auto& now, auto& before) {
        if (is_history(role) && used) now[a] = before[o];
      }, *this, old_);
    };
    for (std::size_t i = lo; i < hi; ++i) {
      const int b = row_start[i], e = row_start[i + 1];
      std::fill(row.begin() + b, row.begin() + e, static_cast<int>(i));
      if (!have_old) continue;
      int o = old_start_[i];
      const int oe = old_start_[i + 1];
      for (int a = b; a < e && o < oe; ++a) {
        while (o < oe && old_.partner[o] < partner[a]) ++o;
        if (o < oe && old_.partner[o] == partner[a]) carry_over(a, o);
      }
    }
  }
  const std::size_t npairs = row_start[n];

  // Transposed rows for the gather of partner contributions, in pair order (deterministic).
  in_start.assign(n + 1, 0);
  for (std::size_t k = 0; k < npairs; ++k) ++in_start[partner[k] + 1];
  for (std::size_t i = 0; i < n; ++i) in_start[i + 1] += in_start[i];
  cell_fill_.assign(in_start.begin(), in_start.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = row_start[i]; k < row_start[i + 1]; ++k) in_pair[cell_fill_[partner[k]]++] = k;

  x_at_build_ = p.x;
  ++rebuilds_;
}

std::vector<int> NeighbourList::cell_order(const Particles& p) {
  bin(p);  // z outside [0, L) in a periodic slice is clamped to an end layer: order only
  // The bins' own order: columns along the axis, x slowest. The threads take contiguous runs of
  // particles; in z-layers the periodic wrap made the first and the last layer neighbours, so
  // every step the two threads shared the pairs across both their meeting plane and the wrap. In
  // x-columns they meet at one plane across x only: 2 threads ran 21.0 M particle-steps/s in
  // layers, 25.0 M in columns, on the Table 3 slice (bench_slice, alternated; y-columns 24.8 M);
  // 1 thread is unchanged.
  return cell_items_;
}

void NeighbourList::renumber(const std::vector<int>& order) {
  const std::size_t n = order.size();
  std::vector<int> new_index(n);
  for (std::size_t k = 0; k < n; ++k) new_index[order[k]] = static_cast<int>(k);
  // Only pairs in contact carry history: a contact that ends zeroes its spring (pair_kernel.hpp).
  std::vector<int> start(n + 1, 0);
  auto renamed = [&](std::size_t k) {
    const int i = new_index[row[k]], j = new_index[partner[k]];
    return std::pair{std::min(i, j), std::max(i, j)};
  };
  const std::size_t npairs = partner.size();
  for (std::size_t k = 0; k < npairs; ++k)
    if (touching[k]) ++start[renamed(k).first + 1];
  for (std::size_t i = 0; i < n; ++i) start[i + 1] += start[i];
  // The touching pairs' history in the new numbering, each row sorted by partner as the rebuild's
  // merge expects.
  ListedPairs kept(keeps_rolling_spring);
  kept.partner.resize(start[n]);
  each_pair_array([m = start[n]](PairRole role, bool used, auto& a) {
    if (is_history(role) && used) a.resize(m);
  }, kept);
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (std::size_t k = 0; k < npairs; ++k) {
    if (!touching[k]) continue;
    const auto [i, j] = renamed(k);
    const int a = fill[i]++;
    kept.partner[a] = j;
    const bool same_side = i == new_index[row[k]];
    each_pair_array([a, k, same_side](PairRole role, bool used, auto& now, auto& out) {
      if (is_history(role) && used)
        out[a] = role == PairRole::history_flips && !same_side ? opposite(now[k]) : now[k];
    }, *this, kept);
  }
  for (std::size_t i = 0; i < n; ++i)
    sort_row(kept.partner.data(), start[i], start[i + 1], [&kept](std::size_t c) {
      each_pair_array([c](PairRole role, bool used, auto& a) {
        if (is_history(role) && used) std::swap(a[c - 1], a[c]);
      }, kept);
    });
  row_start.swap(start);
  partner.swap(kept.partner);
  each_pair_array([](PairRole role, bool, auto& now, auto& out) {
    if (is_history(role)) now.swap(out);
  }, *this, kept);
}

int NeighbourList::first_hit_below(const Particles& p, double x, double z) const {
  if (p.size() == 0 || cell_start_.empty()) return -1;
  const double r_max = 0.5 * (cutoff_m_ - skin_m_ - reach_beyond_contact_m);
  const double reach = r_max + 0.5 * skin_m_;  // particles moved up to skin/2 since binning
  const double L = domain_.length_m;
  if (domain_.periodic) z -= L * std::floor(z / L);
  const int cx_lo = std::max(0, static_cast<int>(std::floor((x - reach - origin_.x()) / cell_m_)));
  const int cx_hi = std::min(nx_ - 1, static_cast<int>(std::floor((x + reach - origin_.x()) / cell_m_)));
  int cz_lo = static_cast<int>(std::floor((z - reach - origin_.z()) / cell_z_));
  int cz_hi = static_cast<int>(std::floor((z + reach - origin_.z()) / cell_z_));
  if (!domain_.periodic) {
    cz_lo = std::max(0, cz_lo);
    cz_hi = std::min(nz_ - 1, cz_hi);
  } else if (cz_hi - cz_lo + 1 >= nz_) {
    cz_lo = 0;
    cz_hi = nz_ - 1;
  }
  int best = -1;
  double best_y = -1e300;
  for (int cy = ny_ - 1; cy >= 0; --cy) {
    for (int czr = cz_lo; czr <= cz_hi; ++czr) {
      const int cz = domain_.periodic ? ((czr % nz_) + nz_) % nz_ : czr;
      for (int cx = cx_lo; cx <= cx_hi; ++cx) {
        const int cell = cell_index(cx, cy, cz, ny_, nz_);
        for (int k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
          const int i = cell_items_[k];
          const double dx = p.x[i].x() - x;
          double dz = p.x[i].z() - z;
          if (domain_.periodic) dz -= L * std::nearbyint(dz / L);
          const double r = p.radius[i];
          const double off = dx * dx + dz * dz;
          if (off >= r * r) continue;
          const double y = p.x[i].y() + std::sqrt(r * r - off);
          if (y > best_y) {
            best_y = y;
            best = i;
          }
        }
      }
    }
    // Everything in the rows below lies lower than this hit.
    if (best >= 0 && best_y > origin_.y() + cy * cell_m_ + reach) break;
  }
  return best;
}

}  // namespace scaleup::dem
