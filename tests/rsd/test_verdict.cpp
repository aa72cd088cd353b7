// The scale-up verdict (lib/rsd/src/verdict.cpp) on synthetic RSD curves whose differences are
// known by construction: an exponential approach to a plateau, as the RSD of a sprayed bed
// approaches its pore-filling cap (Figs. 8-9), plus seeded noise for replicates.
#include "helpers.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>

using namespace scaleup::rsd;
using Catch::Matchers::Contains;

namespace {

// RSD = plateau + (1 - plateau) exp(-r / decay_rev), sampled every revolution over 0..400, with
// independent normal noise of `noise` per sample.
Curve decaying(double decay_rev, double plateau, double noise, rsd_test::Noise& rng) {
  Curve c;
  for (int r = 0; r <= 400; ++r) {
    const double clean = plateau + (1.0 - plateau) * std::exp(-r / decay_rev);
    c.revolutions.push_back(r);
    c.time_s.push_back(2.0 * r);
    c.rsd.push_back(std::max(0.0, clean + noise * rng.normal()));
  }
  return c;
}

ScaleReplicates scale(int runs, double decay_rev, double plateau, double noise, std::uint32_t seed,
                      double spray_end_rev = 340.0) {
  rsd_test::Noise rng(seed);
  ScaleReplicates s;
  for (int k = 0; k < runs; ++k) {
    s.runs.push_back(decaying(decay_rev, plateau, noise, rng));
    s.spray_end_revolutions.push_back(spray_end_rev);
  }
  return s;
}

const VerdictCriterion& criterion(const ScaleUpVerdict& v, const std::string& name) {
  for (const VerdictCriterion& c : v.criteria)
    if (c.name == name) return c;
  FAIL("no criterion " << name);
  return v.criteria.front();
}

}  // namespace

TEST_CASE("rsd: Replicates of one process collapse, every criterion within its band",
          "[rsd][verdict]") {
  // Same decay at both scales, noise 0.01 per sample, three runs each.
  const ScaleUpVerdict v = scale_up_verdict(scale(3, 100, 0.05, 0.01, 1), scale(3, 100, 0.05, 0.01, 2));
  CHECK(v.collapse);
  CHECK(v.process_scales);
  CHECK(v.product_same);
  REQUIRE(v.criteria.size() == 5);
  for (const char* name : {"curve_max_distance", "curve_rms_distance", "revolutions_to_target_rsd",
                           "rsd_at_end_of_spray", "rsd_at_end_of_run"}) {
    const VerdictCriterion& c = criterion(v, name);
    CHECK(c.passed);
    CHECK(c.band > 0.0);
    CHECK(c.tolerance == std::max(c.stated_tolerance, c.band));
    if (c.name != "curve_rms_distance") CHECK(c.lab_spread.has_value());
  }
  CHECK_THAT(v.band_source, Contains("3 (lab) and 3 (plant)"));
  CHECK_THAT(v.reason, Contains("collapse (process scales: yes, product the same: yes)"));
  // The window opens at a quarter of the lab's spray, 340 rev.
  CHECK(v.window_from_revolution == Approx(85.0));
  CHECK(v.window_to_revolution == Approx(400.0));
}

TEST_CASE("rsd: A process twice as fast in revolutions does not scale, yet ends as the same product",
          "[rsd][verdict]") {
  // The wrong rule of issue 17 (tip speed and spray time kept): the plant reaches RSD 0.1 in
  // about half the revolutions, but both end capped at the same plateau.
  const ScaleUpVerdict v = scale_up_verdict(scale(2, 60, 0.04, 0.002, 3), scale(2, 30, 0.04, 0.002, 4));
  CHECK_FALSE(v.collapse);
  CHECK_FALSE(v.process_scales);
  CHECK(v.product_same);
  const VerdictCriterion& crossing = criterion(v, "revolutions_to_target_rsd");
  // Closed form: r(0.1) = tau ln((1 - p) / (0.1 - p)) = 60 ln(0.96 / 0.06) = 166.4 and 83.2; the
  // last noisy sample above 0.1 comes a few revolutions later.
  CHECK(*crossing.lab == Approx(166.4).epsilon(0.06));
  CHECK(*crossing.plant == Approx(83.2).epsilon(0.06));
  CHECK_FALSE(crossing.passed);
  CHECK(crossing.stated_tolerance == Approx(0.1 * *crossing.lab));
  CHECK_FALSE(criterion(v, "curve_max_distance").passed);
  CHECK(criterion(v, "rsd_at_end_of_run").passed);
  CHECK_THAT(v.reason, Contains("no collapse (process scales: no, product the same: yes)"));
}

TEST_CASE("rsd: The first droplets before the window do not decide the verdict", "[rsd][verdict]") {
  ScaleReplicates lab = scale(1, 100, 0.05, 0.0, 5), plant = scale(1, 100, 0.05, 0.0, 6);
  // The plant's curve lies 0.2 above the lab's over the first 20 revolutions only.
  for (std::size_t i = 0; i <= 20; ++i) plant.runs[0].rsd[i] += 0.2;
  const ScaleUpVerdict windowed = scale_up_verdict(lab, plant);
  CHECK(windowed.collapse);
  CHECK(*criterion(windowed, "curve_max_distance").difference == Approx(0.0).margin(1e-12));
  VerdictOptions whole;
  whole.window_start = 0.0;
  const ScaleUpVerdict unwindowed = scale_up_verdict(lab, plant, whole);
  CHECK_FALSE(unwindowed.collapse);
  CHECK(*criterion(unwindowed, "curve_max_distance").difference == Approx(0.2).margin(1e-9));
}

TEST_CASE("rsd: Without replicates the stated tolerances decide", "[rsd][verdict]") {
  ScaleReplicates lab = scale(1, 100, 0.05, 0.0, 7), plant = scale(1, 100, 0.05, 0.0, 8);
  for (double& r : plant.runs[0].rsd) r += 0.015;  // within 0.02 pointwise, beyond 0.01 RMS
  const ScaleUpVerdict v = scale_up_verdict(lab, plant);
  CHECK_THAT(v.band_source, Contains("one run per scale"));
  for (const VerdictCriterion& c : v.criteria) CHECK(c.band == 0.0);
  CHECK(criterion(v, "curve_max_distance").passed);
  const VerdictCriterion& rms = criterion(v, "curve_rms_distance");
  CHECK_FALSE(rms.passed);
  CHECK(*rms.difference == Approx(0.015));
  CHECK_THAT(v.reason, Contains("decided by curve_rms_distance 0.015 above 0.01"));
}

TEST_CASE("rsd: The band of one figure is the Student t interval of a difference of means",
          "[rsd][verdict]") {
  ScaleReplicates lab = scale(3, 100, 0.05, 0.0, 9), plant = scale(3, 100, 0.05, 0.0, 10);
  const double lab_end[] = {0.10, 0.12, 0.14}, plant_end[] = {0.11, 0.13, 0.15};
  for (int k = 0; k < 3; ++k) lab.runs[k].rsd.back() = lab_end[k], plant.runs[k].rsd.back() = plant_end[k];
  const ScaleUpVerdict v = scale_up_verdict(lab, plant);
  const VerdictCriterion& c = criterion(v, "rsd_at_end_of_run");
  // s = 0.02 in both, pooled over 4 degrees of freedom; t(0.975, 4) = 2.7764 (any t table).
  CHECK(*c.lab_spread == Approx(0.02));
  CHECK(*c.difference == Approx(0.01));
  CHECK(c.band == Approx(2.7764 * 0.02 * std::sqrt(2.0 / 3.0)).epsilon(1e-4));
  CHECK(c.passed);
}

TEST_CASE("rsd: A target one scale never reaches fails; one neither reaches does not",
          "[rsd][verdict]") {
  VerdictOptions low;
  low.target_rsd = 0.06;  // below the lab's plateau 0.07, above the plant's 0.02
  const ScaleUpVerdict v_one =
      scale_up_verdict(scale(1, 100, 0.07, 0.0, 11), scale(1, 100, 0.02, 0.0, 12), low);
  const VerdictCriterion& one = criterion(v_one, "revolutions_to_target_rsd");
  CHECK_FALSE(one.passed);
  CHECK_FALSE(one.lab.has_value());
  CHECK(one.plant.has_value());
  CHECK_THAT(one.note, Contains("0 of 1 runs (lab) and 1 of 1 runs (plant)"));
  const ScaleUpVerdict v_neither =
      scale_up_verdict(scale(1, 100, 0.07, 0.0, 13), scale(1, 100, 0.07, 0.0, 14), low);
  const VerdictCriterion& neither = criterion(v_neither, "revolutions_to_target_rsd");
  CHECK(neither.passed);
  CHECK_FALSE(neither.difference.has_value());
}

TEST_CASE("rsd: The verdict refuses bad options and scales", "[rsd][verdict][errors]") {
  using rsd_test::data_error;
  const ScaleReplicates good = scale(1, 100, 0.05, 0.0, 15);
  auto with = [&](auto change) {
    VerdictOptions o;
    change(o);
    return data_error([&] { scale_up_verdict(good, good, o); });
  };
  CHECK_THAT(with([](VerdictOptions& o) { o.target_rsd = 1.0; }), Contains("target_rsd"));
  CHECK_THAT(with([](VerdictOptions& o) { o.rsd_tolerance = -0.01; }), Contains("rsd_tolerance"));
  CHECK_THAT(with([](VerdictOptions& o) { o.rms_tolerance = NAN; }), Contains("rms_tolerance"));
  CHECK_THAT(with([](VerdictOptions& o) { o.window_start = 1.0; }), Contains("window_start"));
  CHECK_THAT(with([](VerdictOptions& o) { o.confidence = 0.0; }), Contains("confidence"));
  CHECK_THAT(data_error([&] { scale_up_verdict(ScaleReplicates{}, good); }), Contains("no runs"));
  ScaleReplicates short_list = good;
  short_list.spray_end_revolutions.clear();
  CHECK_THAT(data_error([&] { scale_up_verdict(good, short_list); }), Contains("spray ends"));
}

TEST_CASE("rsd: The spread of grouped replicates is split into its two sources", "[rsd][verdict]") {
  // Four mechanics runs, each offset by its own normal shift of sd 0.03 over the whole curve,
  // each with five droplet replicates of independent noise sd 0.01 per sample: the analysis
  // must give back about 0.03 between and 0.01 within (tolerances: the sampling error of 4
  // groups and of 5 x 4 x ~300 samples).
  rsd_test::Noise rng(21);
  std::vector<std::vector<Curve>> groups;
  for (int g = 0; g < 4; ++g) {
    const double shift = 0.03 * rng.normal();
    groups.emplace_back();
    for (int k = 0; k < 5; ++k) {
      Curve c = decaying(100, 0.3, 0.01, rng);
      for (double& r : c.rsd) r += shift;
      groups.back().push_back(c);
    }
  }
  const SpreadSources s = spread_sources(groups, 100.0);
  CHECK(s.groups == 4);
  CHECK(s.runs_per_group == 5);
  CHECK(s.from_revolution == 100.0);
  // The grid (201 points over 300 rev) falls alternately on a sample and half-way between two,
  // where linear interpolation halves the variance of independent noise: 0.01 sqrt(3/4).
  CHECK(s.droplet_sd == Approx(0.01 * std::sqrt(0.75)).epsilon(0.05));
  CHECK(s.mechanics_sd == Approx(0.03).epsilon(0.6));
  CHECK(s.mechanics_share > 0.5);
  // Without the shifts the mechanics part is near zero.
  for (auto& g : groups)
    for (Curve& c : g) c = decaying(100, 0.3, 0.01, rng);
  const SpreadSources quiet = spread_sources(groups, 100.0);
  CHECK(quiet.mechanics_sd < 0.003);
  CHECK(quiet.mechanics_share < 0.1);
  using rsd_test::data_error;
  CHECK_THAT(data_error([&] { spread_sources(std::span(groups).first(1), 0.0); }), Contains("2 groups"));
  groups[1].pop_back();
  CHECK_THAT(data_error([&] { spread_sources(groups, 0.0); }), Contains("group 1 has 4 runs"));
}

// Each scale: `fillings` mechanics runs, each shifted over its whole curve by its own normal
// shift of sd 0.02, each with `droplets` replicates of independent noise sd 0.001 per sample:
// the spread of Table 2's slices, where the mechanics give 95-99 % of the variance.
namespace {
ScaleReplicates grouped_scale(int fillings, int droplets, std::uint32_t seed) {
  rsd_test::Noise rng(seed);
  ScaleReplicates s;
  for (int g = 0; g < fillings; ++g) {
    const double shift = 0.02 * rng.normal();
    for (int k = 0; k < droplets; ++k) {
      Curve c = decaying(100, 0.3, 0.001, rng);
      for (double& r : c.rsd) r += shift;
      s.runs.push_back(c);
      s.spray_end_revolutions.push_back(340.0 + g);
      s.filling.push_back(static_cast<std::size_t>(g));
    }
  }
  return s;
}
}  // namespace

TEST_CASE("rsd: Droplet replicates of one filling count once, as their mean", "[rsd][verdict]") {
  const ScaleReplicates lab = grouped_scale(3, 4, 31), plant = grouped_scale(3, 4, 32);
  const ScaleUpVerdict v = scale_up_verdict(lab, plant);
  // Three independent replicates per scale, not twelve.
  CHECK(v.lab_runs == 3);
  CHECK(v.plant_runs == 3);
  CHECK_THAT(v.band_source, Contains("3 (lab) and 3 (plant) fillings"));
  CHECK_THAT(v.band_source, Contains("both sources"));
  // The band of a figure is the one of the fillings' means: for 3 + 3 replicates of a figure
  // with the mechanics' sd 0.02, t(0.975, 4) 0.02 sqrt(2/3) = 0.045 on average. Counted as
  // twelve per scale, the band would shrink by about sqrt(dof-corrected 4): below 0.025.
  ScaleReplicates lab_flat = lab, plant_flat = plant;
  lab_flat.filling.clear();
  plant_flat.filling.clear();
  const ScaleUpVerdict flat = scale_up_verdict(lab_flat, plant_flat);
  CHECK(flat.lab_runs == 12);
  for (const char* name : {"rsd_at_end_of_run", "curve_rms_distance"}) {
    INFO(name);
    CHECK(criterion(v, name).band > 1.8 * criterion(flat, name).band);
  }
  // Each filling's spray end is the mean of its runs': the lab's mean is still 341.
  CHECK(v.window_from_revolution == Approx(0.25 * 341.0));
  // One filling per scale: the droplets are the only source, and every run counts.
  const ScaleUpVerdict one = scale_up_verdict(grouped_scale(1, 4, 33), grouped_scale(1, 4, 34));
  CHECK(one.lab_runs == 4);
  CHECK_THAT(one.band_source, Contains("the droplets only"));
  ScaleReplicates bad = lab;
  bad.filling.pop_back();
  CHECK_THAT(rsd_test::data_error([&] { scale_up_verdict(bad, plant); }), Contains("filling labels"));
}
