// judge_regime (lib/dem/src/observers.cpp) on samples built by hand: the criteria as the README
// states them, and a swing or a bend that the surface fits make by themselves not taken for the
// bed's. The fit errors come from observe(): the standard errors of the line and quadratic fits.
#include "scaleup/dem.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using namespace scaleup::dem;

namespace {

// A rolling bed's samples: angle 35 degrees plus a swing alternating +-swing_deg, flat to within
// bend_deg, each fit scattering by angle_error_deg and bend_error_deg.
std::vector<Observables> samples(double swing_deg, double bend_deg, double angle_error_deg,
                                 double bend_error_deg) {
  std::vector<Observables> out;
  for (int k = 0; k < 40; ++k) {
    Observables o{};
    o.surface_fitted = true;
    o.angle_of_repose_deg = 35.0 + (k % 2 ? swing_deg : -swing_deg);
    o.surface_bend_deg = bend_deg;
    o.angle_error_deg = angle_error_deg;
    o.bend_error_deg = bend_error_deg;
    o.mean_speed_m_per_s = 0.05;
    o.wall_slip_ratio = 0.1;
    out.push_back(o);
  }
  return out;
}

}  // namespace

TEST_CASE("regime: a swing or a bend beyond its threshold and the fits' own scatter", "[dem][regime]") {
  const double fr = 0.01;
  CHECK(judge_regime(samples(1.0, 3.0, 0.5, 1.0), fr) == "rolling");
  // A 4-degree swing (std about 4.05) with fits good to 0.5 degrees: the bed avalanches.
  CHECK(judge_regime(samples(4.0, 3.0, 0.5, 1.0), fr) == "slumping");
  // The same swing where each fit scatters by 5.2 degrees (measured at D/d 16, observers.cpp):
  // within twice that, so not the bed's.
  CHECK(judge_regime(samples(4.0, 3.0, 5.2, 1.0), fr) == "rolling");
  CHECK(judge_regime(samples(1.0, 14.0, 0.5, 2.0), fr) == "cascading");
  // The bend is the mean surface's: 40 fits that each scatter by 8 degrees hold a mean of 14 to
  // within 2 x 8 / sqrt(40) = 2.5 degrees, where one fit could not tell it from flat...
  CHECK(judge_regime(samples(1.0, 14.0, 0.5, 8.0), fr) == "cascading");
  std::vector<Observables> two = samples(1.0, 14.0, 0.5, 12.0);
  two.resize(2);
  CHECK(judge_regime(two, fr) == "rolling");  // 2 x 12 / sqrt(2) = 17 > 14
  // ... and a flat surface whose rough top bends each fit by +-14 degrees in turn is flat: the
  // signed bends average out (their mean |bend| would read cascading).
  std::vector<Observables> rough = samples(1.0, 14.0, 0.5, 2.0);
  for (std::size_t k = 0; k < rough.size(); ++k) rough[k].surface_bend_deg = k % 2 ? 14.0 : -14.0;
  CHECK(judge_regime(rough, fr) == "rolling");
  // A hump (negative bend) counts as a hollow does.
  std::vector<Observables> hump = samples(1.0, -14.0, 0.5, 2.0);
  CHECK(judge_regime(hump, fr) == "cascading");
  // Samples that follow each other closely count as fewer: a mean bend of 14 that drifts slowly
  // from -6 to 34 (std 12, lag-1 autocorrelation near 1: one effective sample) is not resolved by
  // 40 such samples, where 40 independent ones would resolve it (2 x 12 / sqrt(40) = 3.7).
  std::vector<Observables> drifting = samples(1.0, 14.0, 0.5, 2.0);
  for (std::size_t k = 0; k < drifting.size(); ++k) drifting[k].surface_bend_deg = -6.0 + 40.0 * k / 39.0;
  CHECK(judge_regime(drifting, fr) == "rolling");
  // The other criteria come first, unchanged.
  std::vector<Observables> slipping = samples(1.0, 3.0, 0.5, 1.0);
  for (Observables& o : slipping) o.wall_slip_ratio = 0.7;
  CHECK(judge_regime(slipping, fr) == "slipping");
  // A bed held at rest while the wall turns under it slips; the same bed in a drum at rest is static.
  for (Observables& o : slipping) o.wall_slip_ratio = 1.0, o.mean_speed_m_per_s = 0.0;
  CHECK(judge_regime(slipping, fr) == "slipping");
  CHECK(judge_regime(slipping, 0.0) == "static");
  // Stick-slip: carried up with the wall, then sliding back as a whole in a third of the samples
  // (measured at 1 rpm, mu_w 0.45, in Fig. 13's slice: mean lag 0.34); a tenth is not enough.
  std::vector<Observables> stick_slip = samples(1.0, 3.0, 0.5, 1.0);
  for (std::size_t k = 0; k < stick_slip.size(); ++k) stick_slip[k].wall_slip_ratio = k % 3 == 0 ? 1.0 : 0.05;
  CHECK(judge_regime(stick_slip, fr) == "slipping");
  for (std::size_t k = 0; k < stick_slip.size(); ++k) stick_slip[k].wall_slip_ratio = k % 10 == 0 ? 1.0 : 0.05;
  CHECK(judge_regime(stick_slip, fr) == "rolling");
  CHECK(judge_regime(samples(1.0, 3.0, 0.5, 1.0), 0.0) == "static");
}
