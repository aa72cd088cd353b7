// The fit of `scaleup calibrate`: each candidate kappa replayed with several droplet seeds, its
// RSD at the measured times set against the measurements, and the profile of the misfit.
#pragma once

#include "calibrate_replay.hpp"
#include "measured_csv.hpp"

#include "scaleup/rsd.hpp"

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

namespace scaleup::cli {

struct FitSettings {
  std::vector<double> kappas;                // ascending, > 0
  std::vector<std::uint64_t> droplet_seeds;  // the same for every kappa: their noise cancels
  // The sampler is read at `instants` rotation times spaced `instant_spacing_rev` apart around
  // each measured time; one, as the lab reads it, by default (README, calibrate).
  int instants = 1;
  double instant_spacing_rev = 0.2;
  int cores = 1;
  // The errors of one run's curve are correlated between times (a filling that mixes fast lies
  // low throughout): the misfit takes the correlation of the fillings' curves, shrunk by this
  // toward none so that a few fillings still give a usable matrix.
  double correlation_shrinkage = 0.25;
};

// The simulated RSD at each measured time: the mean over fillings of each filling's mean over its
// droplet seeds and instants; sigma the spread between fillings over sqrt(fillings) (with one
// filling, between its seeds, or its instants).
struct Candidate {
  double kappa = 0;
  std::vector<rsd::RsdPoint> model;  // at the measured times
  double chi2 = 0;
  double wall_s = 0;      // its replays, summed over seeds
  bool diverged = false;  // the transfer grew without bound: no model, no chi^2
};

struct CurveAt {
  double kappa = 0;
  std::vector<double> time_s, rsd;   // a grid over the run, for the plot (mean over seeds)
  std::vector<rsd::RsdPoint> model;  // at the measured times
};

// Every candidate replayed over the cores: one replay per (kappa, recording, droplet seed), each
// recording a filling of its own (the mechanics give most of a run's spread: README, verify).
std::vector<Candidate> evaluate_candidates(const std::vector<Recording>& recordings,
                                           const Measurements& measured, const FitSettings& s);

// The grid, then `rounds` of refinement: each adds the geometric midpoints between the best
// candidate so far and its neighbours, so that a profile sharper than the grid (precise data)
// still has nodes near its minimum. Ascending in kappa.
std::vector<Candidate> profile_candidates(const std::vector<Recording>& recordings,
                                          const Measurements& measured, const FitSettings& s,
                                          int rounds);

// The simulated curve at each of `kappas` on `grid_s` (times since the spray started) and at the
// measured times, for the plot and the residuals.
std::vector<CurveAt> curves_at(const std::vector<Recording>& recordings,
                               const Measurements& measured, const FitSettings& s,
                               const std::vector<double>& kappas,
                               const std::vector<double>& grid_s);


// Runs jobs 0..count-1 on up to `cores` threads; rethrows the first job's error.
void run_on_cores(std::size_t count, int cores, const std::function<void(std::size_t)>& job);

}  // namespace scaleup::cli
