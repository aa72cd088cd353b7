#include "calibrate_fit.hpp"
#include "scaleup/verify.hpp"

#include "scaleup/scaling.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <numbers>
#include <numeric>
#include <thread>

namespace scaleup::cli {

using verify::sampled_rsd;

void run_on_cores(std::size_t count, int cores, const std::function<void(std::size_t)>& job) {
  std::atomic<std::size_t> next{0};
  std::vector<std::exception_ptr> errors(count);
  auto worker = [&] {
    for (std::size_t i = next++; i < count; i = next++) {
      try {
        job(i);
      } catch (...) {
        errors[i] = std::current_exception();
        next = count;  // the others stop after their current job
      }
    }
  };
  std::vector<std::thread> threads;
  const int workers = static_cast<int>(std::min<std::size_t>(count, std::max(1, cores)));
  for (int w = 1; w < workers; ++w) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}


namespace {

// Sampling instants around each measured time: times[k * instants + i], symmetric about it so
// that a curve's slope does not bias their mean, and narrowed near the spray's start and the
// run's end instead of piling up there.
std::vector<double> instants_around(const Measurements& m, const FitSettings& s,
                                    const Recording& rec) {
  const double rev_s = 2.0 * std::numbers::pi / rec.scene.speed_rad_per_s;
  const double end = rec.run_end_rotation_s - rec.spray_start_rotation_s;
  std::vector<double> out;
  for (const rsd::RsdPoint& p : m.points) {
    const double wanted = 0.5 * (s.instants - 1) * s.instant_spacing_rev * rev_s;
    const double half = std::max(0.0, std::min({wanted, 0.5 * p.time_s, end - p.time_s}));
    for (int i = 0; i < s.instants; ++i)
      out.push_back(s.instants == 1 ? p.time_s
                                    : p.time_s + half * (2.0 * i / (s.instants - 1) - 1.0));
  }
  return out;
}

std::vector<double> sorted_unique(std::vector<double> t) {
  std::sort(t.begin(), t.end());
  t.erase(std::unique(t.begin(), t.end()), t.end());
  return t;
}

std::vector<std::optional<double>> replay_rsd(const Recording& rec, double kappa,
                                              std::uint64_t seed,
                                              const std::vector<double>& times) {
  const std::vector<double> order = sorted_unique(times);
  const std::vector<std::vector<double>> contents = replay_samples(rec, kappa, seed, order);
  std::vector<std::optional<double>> out;
  for (double t : times) {
    const auto at = std::lower_bound(order.begin(), order.end(), t) - order.begin();
    out.push_back(sampled_rsd(contents[static_cast<std::size_t>(at)]));
  }
  return out;
}

// rsd[run][k * instants + i], run = filling * seeds + seed: the mean over its instants of each
// of filling f's seeds at measured time k (a seed with no reading there is left out); `all`, when
// given, gets every reading.
std::vector<double> seed_means_at(const std::vector<std::vector<std::optional<double>>>& rsd_by_run,
                                  std::size_t f, std::size_t seeds, std::size_t k, int instants,
                                  std::vector<double>* all = nullptr) {
  std::vector<double> means;
  for (std::size_t d = 0; d < seeds; ++d) {
    std::vector<double> run;
    for (int i = 0; i < instants; ++i)
      if (const auto& r = rsd_by_run[f * seeds + d][k * static_cast<std::size_t>(instants) + i])
        run.push_back(*r);
    if (run.empty()) continue;
    means.push_back(std::accumulate(run.begin(), run.end(), 0.0) / run.size());
    if (all) all->insert(all->end(), run.begin(), run.end());
  }
  return means;
}

double mean_of(const std::vector<double>& x) {
  return std::accumulate(x.begin(), x.end(), 0.0) / x.size();
}

// The model point at measured time k: each filling's mean over its droplet seeds and instants,
// then the mean over fillings with their spread over sqrt(fillings) as its uncertainty (with one
// filling, that of its seeds, or of its instants with one seed).
rsd::RsdPoint model_point(const Measurements& m, std::size_t k, const FitSettings& s,
                          std::size_t fillings,
                          const std::vector<std::vector<std::optional<double>>>& rsd_by_run) {
  const std::size_t seeds = rsd_by_run.size() / fillings;
  std::vector<double> filling_means, seed_means, all;
  for (std::size_t f = 0; f < fillings; ++f) {
    const std::vector<double> mine = seed_means_at(rsd_by_run, f, seeds, k, s.instants, &all);
    if (mine.empty()) continue;
    seed_means.insert(seed_means.end(), mine.begin(), mine.end());
    filling_means.push_back(mean_of(mine));
  }
  const double t = m.points[k].time_s;
  if (filling_means.empty())
    throw InputError("--measured: time " + std::to_string(t) +
                     " s after the spray starts is too "
                     "early: no liquid has reached the sampled surface in the simulation yet");
  rsd::RsdPoint p;
  p.time_s = t;
  p.rsd = mean_of(filling_means);
  const std::vector<double>& spread = filling_means.size() >= 2 ? filling_means
                                      : seed_means.size() >= 2  ? seed_means
                                                                : all;
  p.sigma = spread.size() >= 2 ? rsd::moments(spread).standard_deviation /
                                     std::sqrt(static_cast<double>(spread.size()))
                               : 0.0;
  return p;
}

// Each filling's mean at every measured time, as model_point takes it: the curves whose
// correlation between times the misfit needs. Empty when a filling misses a time.
std::vector<std::vector<double>> filling_curves(
    const Measurements& m, const FitSettings& s, std::size_t fillings,
    const std::vector<std::vector<std::optional<double>>>& rsd_by_run) {
  const std::size_t seeds = rsd_by_run.size() / fillings;
  std::vector<std::vector<double>> out(fillings);
  for (std::size_t f = 0; f < fillings; ++f)
    for (std::size_t k = 0; k < m.points.size(); ++k) {
      const std::vector<double> mine = seed_means_at(rsd_by_run, f, seeds, k, s.instants);
      if (mine.empty()) return {};
      out[f].push_back(mean_of(mine));
    }
  return out;
}

// Every (kappa, filling, seed) replayed over the cores at `times`: rsd[kappa][run].
struct Replayed {
  std::vector<std::vector<std::vector<std::optional<double>>>> rsd;
  std::vector<double> wall_s;  // per kappa, summed over its runs
  std::vector<bool> diverged;  // per kappa: a replay's transfer grew without bound
};

Replayed replay_all(const std::vector<Recording>& recs, const std::vector<double>& kappas,
                    const FitSettings& s, const std::vector<double>& times) {
  const std::size_t seeds = s.droplet_seeds.size(), runs = recs.size() * seeds;
  std::vector<std::vector<std::optional<double>>> flat(kappas.size() * runs);
  std::vector<double> wall(flat.size(), 0.0);
  std::vector<char> diverged(flat.size(), 0);
  run_on_cores(flat.size(), s.cores, [&](std::size_t job) {
    const auto start = std::chrono::steady_clock::now();
    const std::size_t run = job % runs;
    try {
      flat[job] =
          replay_rsd(recs[run / seeds], kappas[job / runs], s.droplet_seeds[run % seeds], times);
    } catch (const dem::GuardTripped&) {
      diverged[job] = 1;
    }
    wall[job] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  });
  Replayed out;
  for (std::size_t c = 0; c < kappas.size(); ++c) {
    out.diverged.push_back(std::any_of(diverged.begin() + c * runs,
                                       diverged.begin() + (c + 1) * runs,
                                       [](char d) { return d != 0; }));
    out.rsd.emplace_back(flat.begin() + c * runs, flat.begin() + (c + 1) * runs);
    out.wall_s.push_back(
        std::accumulate(wall.begin() + c * runs, wall.begin() + (c + 1) * runs, 0.0));
  }
  return out;
}

}  // namespace

std::vector<Candidate> evaluate_candidates(const std::vector<Recording>& recs,
                                           const Measurements& m, const FitSettings& s) {
  const Replayed r = replay_all(recs, s.kappas, s, instants_around(m, s, recs.front()));
  std::vector<Candidate> out;
  for (std::size_t c = 0; c < s.kappas.size(); ++c) {
    Candidate cand;
    cand.kappa = s.kappas[c];
    if (r.diverged[c]) {
      cand.diverged = true;
      out.push_back(std::move(cand));
      continue;
    }
    for (std::size_t k = 0; k < m.points.size(); ++k)
      cand.model.push_back(model_point(m, k, s, recs.size(), r.rsd[c]));
    std::vector<double> correlation;
    if (recs.size() >= 2) {
      const auto curves = filling_curves(m, s, recs.size(), r.rsd[c]);
      if (!curves.empty()) correlation = rsd::shrunk_correlation(curves, s.correlation_shrinkage);
    }
    cand.chi2 = rsd::rsd_misfit(m.points, cand.model, correlation);
    cand.wall_s = r.wall_s[c];
    out.push_back(std::move(cand));
  }
  return out;
}

std::vector<Candidate> profile_candidates(const std::vector<Recording>& recs, const Measurements& m,
                                          const FitSettings& s, int rounds) {
  std::vector<Candidate> all = evaluate_candidates(recs, m, s);
  for (int round = 0; round < rounds; ++round) {
    const auto best = std::min_element(all.begin(), all.end(), [](const auto& a, const auto& b) {
      return !a.diverged && (b.diverged || a.chi2 < b.chi2);
    });
    const std::size_t i = static_cast<std::size_t>(best - all.begin());
    FitSettings more = s;
    more.kappas.clear();
    if (i > 0) more.kappas.push_back(std::sqrt(all[i - 1].kappa * all[i].kappa));
    if (i + 1 < all.size()) more.kappas.push_back(std::sqrt(all[i].kappa * all[i + 1].kappa));
    std::vector<Candidate> added = evaluate_candidates(recs, m, more);
    all.insert(all.end(), added.begin(), added.end());
    std::sort(all.begin(), all.end(),
              [](const auto& a, const auto& b) { return a.kappa < b.kappa; });
  }
  return all;
}

std::vector<CurveAt> curves_at(const std::vector<Recording>& recs, const Measurements& m,
                               const FitSettings& s, const std::vector<double>& kappas,
                               const std::vector<double>& grid_s) {
  // The grid is read as the measured times are, averaged over the same instants.
  Measurements grid;
  for (double t : grid_s) grid.points.push_back({t, 0.0, 0.0});
  std::vector<double> times = instants_around(m, s, recs.front());
  const std::vector<double> grid_times = instants_around(grid, s, recs.front());
  times.insert(times.end(), grid_times.begin(), grid_times.end());
  const Replayed r = replay_all(recs, kappas, s, times);
  const std::size_t measured_instants = m.points.size() * static_cast<std::size_t>(s.instants);
  std::vector<CurveAt> out;
  for (std::size_t c = 0; c < kappas.size(); ++c) {
    CurveAt curve;
    curve.kappa = kappas[c];
    for (std::size_t k = 0; k < m.points.size(); ++k)
      curve.model.push_back(model_point(m, k, s, recs.size(), r.rsd[c]));
    std::vector<std::vector<std::optional<double>>> on_grid;
    for (const auto& run : r.rsd[c])
      on_grid.emplace_back(run.begin() + measured_instants, run.end());
    for (std::size_t g = 0; g < grid_s.size(); ++g) {
      try {
        curve.rsd.push_back(model_point(grid, g, s, recs.size(), on_grid).rsd);
        curve.time_s.push_back(grid_s[g]);
      } catch (const InputError&) {
        // Before liquid reached the samples: no point of the curve there.
      }
    }
    out.push_back(std::move(curve));
  }
  return out;
}

}  // namespace scaleup::cli
