// How a team of threads shares a loop over particles (or blocks of rows), called inside an
// `omp parallel` region by every thread of the team.
//
// A team of two works from the two ends: thread 0 takes chunks 0, 1, 2, ..., thread 1 takes the
// last, the one before, ..., and a shared counter stops both where they meet. This machine's two
// cores do not run at one speed (the slower one shares its core with another tenant's work), and
// a fixed half each left the faster one waiting at every barrier: 11 % of a 2-thread run on the
// Table 3 slice was spent spinning there, 7 % with this split (perf). Each thread still keeps,
// step after step, mostly the particles at its own end, so their cache lines stay on its core.
// Larger teams take contiguous equal runs.
// Which thread does a chunk changes no result: every loop using this writes each item from
// one chunk only.
#pragma once

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cstddef>

namespace scaleup::dem {

// Particles per chunk in the per-particle loops: 256 of them span about 50 kB of state, enough
// to amortise a chunk's atomic increment, and 8000 particles give 32 chunks to balance with.
inline constexpr std::size_t particle_chunk = 256;

// `taken` is shared by the team, zero before the loop; body(lo, hi) runs items lo .. hi-1.
template <class Body>
void split_from_both_ends(std::atomic<std::size_t>& taken, std::size_t n, std::size_t chunk, Body&& body) {
  const std::size_t chunks = (n + chunk - 1) / chunk;
  const int team = omp_get_num_threads(), me = omp_get_thread_num();
  const auto run = [&](std::size_t c) { body(c * chunk, std::min(n, (c + 1) * chunk)); };
  if (team == 2) {
    for (std::size_t c = me == 0 ? 0 : chunks - 1; taken.fetch_add(1, std::memory_order_relaxed) < chunks;
         c = me == 0 ? c + 1 : c - 1)
      run(c);
    return;
  }
  const std::size_t first = chunks * me / team, last = chunks * (me + 1) / team;
  for (std::size_t c = first; c < last; ++c) run(c);
}

}  // namespace scaleup::dem
