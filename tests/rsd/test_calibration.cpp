// The statistics of `scaleup calibrate` (lib/rsd/src/calibration.cpp) against closed forms.
#include <catch2/catch.hpp>

#include "scaleup/rsd.hpp"

#include <cmath>
#include <random>
#include <vector>

namespace scaleup_rsd_calibration {

using namespace scaleup::rsd;
using Catch::Matchers::Contains;

TEST_CASE("RSD standard error: McKay's approximation and a Monte Carlo of it",
          "[rsd][calibration]") {
  // cv sqrt((1 + 2 cv^2) / (2 (n - 1))) by hand: cv 0.1, n 5 gives 0.1 sqrt(1.02 / 8).
  CHECK(rsd_standard_error(0.1, 5) == Approx(0.1 * std::sqrt(1.02 / 8.0)).epsilon(1e-12));
  CHECK(rsd_standard_error(0.0, 5) == 0.0);
  // The spread of the RSD of 25 normal draws with cv 0.1: the approximation holds within 5 %
  // (20000 trials give the spread to about 0.5 %).
  std::mt19937_64 rng(7);
  std::normal_distribution<double> draw(1.0, 0.1);
  std::vector<double> rsds;
  for (int trial = 0; trial < 20000; ++trial) {
    std::vector<double> x(25);
    for (double& v : x) v = draw(rng);
    rsds.push_back(relative_standard_deviation(x));
  }
  CHECK(moments(rsds).standard_deviation == Approx(rsd_standard_error(0.1, 25)).epsilon(0.05));
  CHECK_THROWS_AS(rsd_standard_error(0.1, 1), DataError);
  CHECK_THROWS_AS(rsd_standard_error(NAN, 5), DataError);
}

TEST_CASE("RSD misfit: weighted squares, and with correlated errors", "[rsd][calibration]") {
  const std::vector<RsdPoint> measured = {{60, 0.5, 0.03}, {120, 0.3, 0.04}};
  const std::vector<RsdPoint> model = {{60, 0.44, 0.04}, {120, 0.3, 0.03}};
  // (0.06)^2 / (0.03^2 + 0.04^2) + 0 = 0.0036 / 0.0025.
  CHECK(rsd_misfit(measured, model) == Approx(1.44));
  CHECK(rsd_misfit(measured, model, {}) == Approx(1.44));
  // With correlation rho between the two, chi^2 = (a^2 - 2 rho a b + b^2) / (1 - rho^2) for
  // a, b the normalised differences: here a = 1.2, b = 0, rho = 0.6 gives 1.44 / 0.64.
  CHECK(rsd_misfit(measured, model, std::vector<double>{1, 0.6, 0.6, 1}) == Approx(2.25));
  CHECK_THROWS_WITH(rsd_misfit(measured, model, std::vector<double>{1, 1, 1, 1}),
                    Contains("not positive definite"));
  CHECK_THROWS_AS(rsd_misfit(measured, std::vector<RsdPoint>{{60, 0.4, 0.01}}), DataError);
  CHECK_THROWS_WITH(rsd_misfit(measured, std::vector<RsdPoint>{{60, 0.4, 0}, {121, 0.3, 0}}),
                    Contains("121"));
  CHECK_THROWS_WITH(
      rsd_misfit(std::vector<RsdPoint>{{60, 0.4, 0}}, std::vector<RsdPoint>{{60, 0.4, 0}}),
      Contains("no uncertainty"));
}

TEST_CASE("Shrunk correlation of replicate curves", "[rsd][calibration]") {
  // Two curves that differ by a constant are perfectly correlated: (1 - 0.25) off the diagonal.
  const std::vector<std::vector<double>> offset = {{0.5, 0.4, 0.3}, {0.6, 0.5, 0.4}};
  const std::vector<double> c = shrunk_correlation(offset, 0.25);
  REQUIRE(c.size() == 9);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) CHECK(c[i * 3 + j] == Approx(i == j ? 1.0 : 0.75));
  // Opposite deviations: -0.75; a time where the curves agree correlates with none.
  const std::vector<double> opposite = shrunk_correlation({{0.5, 0.4, 0.3}, {0.6, 0.3, 0.3}}, 0.25);
  CHECK(opposite[1] == Approx(-0.75));
  CHECK(opposite[2] == 0.0);
  CHECK(opposite[8] == 1.0);
  CHECK_THROWS_AS(shrunk_correlation({{0.5}}, 0.25), DataError);
  CHECK_THROWS_AS(shrunk_correlation(offset, 0.0), DataError);
  CHECK_THROWS_AS(shrunk_correlation({{0.5, 0.4}, {0.5}}, 0.25), DataError);
}

// chi^2 = ((log10 p - log10 p0) / w)^2 + c sampled on a grid: the profile's minimum is p0 and its
// 95 % interval log10 p0 +- w sqrt(3.841) (the spline interpolates a parabola closely).
std::vector<double> parabola(const std::vector<double>& p, double p0, double w, double c) {
  std::vector<double> chi2;
  for (double x : p) chi2.push_back(std::pow((std::log10(x) - std::log10(p0)) / w, 2) + c);
  return chi2;
}

std::vector<double> log_grid(double lo, double hi, int n) {
  std::vector<double> p;
  for (int i = 0; i < n; ++i) p.push_back(lo * std::pow(hi / lo, i / (n - 1.0)));
  return p;
}

TEST_CASE("Profile fit: minimum and 95 % interval of a parabola in log10 p", "[rsd][calibration]") {
  const std::vector<double> p = log_grid(1e-3, 0.3, 41);
  const ProfileFit f = profile_fit(p, parabola(p, 0.01, 0.2, 5.0), 12, "kappa");
  CHECK(f.identifiable);
  CHECK_FALSE(f.low_open);
  CHECK_FALSE(f.high_open);
  CHECK(f.best == Approx(0.01).epsilon(0.01));
  CHECK(std::log10(f.low) == Approx(-2 - 0.2 * std::sqrt(3.841)).epsilon(0.005));
  CHECK(std::log10(f.high) == Approx(-2 + 0.2 * std::sqrt(3.841)).epsilon(0.005));
  CHECK(f.degrees_of_freedom == 11);
  CHECK_THAT(f.finding, Contains("kappa = 0.01") && Contains("95 % interval"));
}

TEST_CASE("Profile fit: a poor fit widens the interval by its Birge ratio and F quantile",
          "[rsd][calibration]") {
  const std::vector<double> p = log_grid(1e-3, 0.3, 41);
  // chi^2_min 44 for 11 degrees of freedom: s^2 = 4, and the threshold 4 F(1, 11; 0.95) above the
  // minimum, F = 4.844 (tables of the F distribution): half-width 0.1 sqrt(4 x 4.844).
  const ProfileFit f = profile_fit(p, parabola(p, 0.01, 0.1, 44.0), 12, "kappa");
  CHECK(f.reduced_chi2 == Approx(4.0).epsilon(0.01));
  CHECK(f.threshold - f.chi2_min == Approx(4 * 4.844).epsilon(0.01));
  CHECK(std::log10(f.high) - std::log10(f.best) ==
        Approx(0.1 * std::sqrt(4 * 4.844)).epsilon(0.03));
  // Four points, three degrees of freedom: F(1, 3; 0.95) = 10.13.
  const ProfileFit few = profile_fit(p, parabola(p, 0.01, 0.1, 12.0), 4, "kappa");
  CHECK(few.threshold - few.chi2_min == Approx(4 * 10.13).epsilon(0.01));
}

TEST_CASE("Profile fit: a flat profile cannot tell, a one-sided one gives a bound",
          "[rsd][calibration]") {
  const std::vector<double> p = log_grid(1e-3, 0.3, 11);
  const ProfileFit flat = profile_fit(p, std::vector<double>(11, 3.0), 8, "kappa");
  CHECK_FALSE(flat.identifiable);
  CHECK(flat.low == Approx(1e-3));
  CHECK(flat.high == Approx(0.3));
  CHECK_THAT(flat.finding, Contains("cannot tell kappa"));
  // Rising only above 0.03: every smaller kappa fits as well.
  std::vector<double> rising;
  for (double x : p)
    rising.push_back(x < 0.03 ? 1.0 : 1.0 + std::pow(std::log10(x / 0.03) / 0.1, 2));
  const ProfileFit bound = profile_fit(p, rising, 8, "kappa");
  CHECK(bound.identifiable);
  CHECK(bound.low_open);
  CHECK_FALSE(bound.high_open);
  CHECK_THAT(bound.finding, Contains("kappa <= "));
}

TEST_CASE("Profile fit refuses what it cannot use", "[rsd][calibration]") {
  CHECK_THROWS_AS(profile_fit(std::vector<double>{0.01, 0.02}, std::vector<double>{1, 2}, 5, "k"),
                  DataError);
  CHECK_THROWS_AS(
      profile_fit(std::vector<double>{0.01, 0.02, 0.02}, std::vector<double>{1, 2, 3}, 5, "k"),
      DataError);
  CHECK_THROWS_AS(
      profile_fit(std::vector<double>{0.01, 0.02, 0.03}, std::vector<double>{1, NAN, 3}, 5, "k"),
      DataError);
  CHECK_THROWS_AS(
      profile_fit(std::vector<double>{0.01, 0.02, 0.03}, std::vector<double>{1, 2, 3}, 1, "k"),
      DataError);
}

}  // namespace scaleup_rsd_calibration
