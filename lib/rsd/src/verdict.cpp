// The scale-up verdict in the figures an engineer decides a batch by, each at both scales with its
// replicate band, split into the two questions of rsd.hpp (Question).
//
// Why the defaults (VerdictOptions):
// - rsd_tolerance 0.02: the paper's repeat measurements of the RSD at 100 % pore filling span
//   0.09-0.109 (Sec. 4.1), a band about 0.02 wide; a smaller difference is below what its
//   experiments resolve.
// - rms_tolerance 0.01: the RMS over the window averages the pointwise noise away, so it sees a
//   systematic offset the pointwise test lets through; half the pointwise tolerance held over the
//   whole window is a shift as large as the paper's error bars in Fig. 9B.
// - revolutions_tolerance 10 %: the paper samples every 5 minutes of a 20-minute spray (Sec. 4.1),
//   so it times the approach to RSD 0.1 to 25 % of the spray; 10 % is finer than that and is the
//   margin a production schedule absorbs.
// - window_start 0.25 of the lab's spray: the paper's first sample is taken after 5 of 20 minutes
//   of spray, so its curves, and its collapse criterion, start there. Before it the RSD is set by
//   which particles the first droplets hit (0.78 against 0.96 at 3.8 of 343 revolutions on Table
//   2's slices), a property of counting, not of the process.
// - confidence 95 %: the band of one figure is the two-sided Student t interval of the difference
//   of two means, t s sqrt(1/n_lab + 1/n_plant), s pooled over both scales (seed noise is a
//   property of the method, not of the scale: compare.cpp).
#include "scaleup/rsd.hpp"

#include "checks.hpp"
#include "pooled.hpp"

#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>

namespace scaleup::rsd {

namespace {

using detail::number;

// One figure read from every run of a scale; nullopt where a run does not have it.
struct Figure {
  std::vector<std::optional<double>> runs;
  std::size_t present() const {
    return static_cast<std::size_t>(std::count_if(runs.begin(), runs.end(),
                                                  [](const auto& x) { return x.has_value(); }));
  }
  bool complete() const { return !runs.empty() && present() == runs.size(); }
  double mean() const {
    double sum = 0;
    for (const auto& x : runs) sum += *x;
    return sum / static_cast<double>(runs.size());
  }
  // Sum of squared deviations from the mean (n - 1 times the variance).
  double squares() const {
    const double m = mean();
    double sum = 0;
    for (const auto& x : runs) sum += (*x - m) * (*x - m);
    return sum;
  }
  std::optional<double> spread() const {
    if (runs.size() < 2) return std::nullopt;
    return std::sqrt(squares() / static_cast<double>(runs.size() - 1));
  }
};

// t s_pooled sqrt(1/n_a + 1/n_b); 0 when neither scale has replicates.
double difference_band(const Figure& a, const Figure& b, double confidence) {
  const std::size_t dof = a.runs.size() + b.runs.size() - 2;
  if (dof == 0) return 0.0;
  const double s = std::sqrt((a.squares() + b.squares()) / static_cast<double>(dof));
  const double t = gsl_cdf_tdist_Pinv(0.5 * (1.0 + confidence), static_cast<double>(dof));
  return t * s * std::sqrt(1.0 / static_cast<double>(a.runs.size()) +
                           1.0 / static_cast<double>(b.runs.size()));
}

// A criterion on one figure per run: passed when |plant - lab| <= max(stated, band).
VerdictCriterion figure_criterion(std::string name, Question question, std::string unit,
                                  const Figure& lab, const Figure& plant, double stated,
                                  double confidence, const std::string& what) {
  VerdictCriterion c;
  c.name = std::move(name);
  c.question = question;
  c.unit = std::move(unit);
  c.stated_tolerance = c.tolerance = stated;
  if (!lab.complete() || !plant.complete()) {
    auto count = [](const Figure& f) {
      return std::to_string(f.present()) + " of " + std::to_string(f.runs.size()) + " runs";
    };
    if (lab.complete()) c.lab = lab.mean(), c.lab_spread = lab.spread();
    if (plant.complete()) c.plant = plant.mean(), c.plant_spread = plant.spread();
    // Neither scale has it (say, neither reaches the target within the run): they behave alike.
    c.passed = lab.present() == 0 && plant.present() == 0;
    c.note = what + " in " + count(lab) + " (lab) and " + count(plant) + " (plant)";
    return c;
  }
  c.lab = lab.mean();
  c.plant = plant.mean();
  c.lab_spread = lab.spread();
  c.plant_spread = plant.spread();
  c.difference = *c.plant - *c.lab;
  c.band = difference_band(lab, plant, confidence);
  c.tolerance = std::max(stated, c.band);
  c.passed = std::abs(*c.difference) <= c.tolerance;
  c.note = what;
  return c;
}

void check_options(const VerdictOptions& o) {
  auto in_open_unit = [](double x) { return std::isfinite(x) && x > 0.0 && x < 1.0; };
  if (!in_open_unit(o.target_rsd))
    detail::fail("verdict: target_rsd must lie in (0, 1), got " + number(o.target_rsd));
  for (auto [name, x] : {std::pair{"rsd_tolerance", o.rsd_tolerance},
                         std::pair{"rms_tolerance", o.rms_tolerance},
                         std::pair{"revolutions_tolerance", o.revolutions_tolerance}})
    if (!(std::isfinite(x) && x > 0.0))
      detail::fail(std::string("verdict: ") + name + " must be positive and finite, got " +
                   number(x));
  if (!(o.window_start >= 0.0 && o.window_start < 1.0))
    detail::fail("verdict: window_start must lie in [0, 1), got " + number(o.window_start));
  if (!in_open_unit(o.confidence))
    detail::fail("verdict: confidence must lie in (0, 1), got " + number(o.confidence));
}

void check_scale(const ScaleReplicates& s, const std::string& name) {
  if (s.runs.empty()) detail::fail("verdict: the " + name + " has no runs");
  if (s.spray_end_revolutions.size() != s.runs.size())
    detail::fail("verdict: the " + name + " has " + std::to_string(s.runs.size()) +
                 " runs but " + std::to_string(s.spray_end_revolutions.size()) + " spray ends");
  if (!s.filling.empty() && s.filling.size() != s.runs.size())
    detail::fail("verdict: the " + name + " has " + std::to_string(s.runs.size()) +
                 " runs but " + std::to_string(s.filling.size()) + " filling labels");
  for (std::size_t k = 0; k < s.runs.size(); ++k)
    check_curve(s.runs[k], 2, name + " run " + std::to_string(k));
}

std::vector<std::size_t> distinct_fillings(const ScaleReplicates& s) {
  std::vector<std::size_t> ids = s.filling;
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

// The mean of runs over one flow, on their common range at their own resolution.
Curve mean_curve(const std::vector<Curve>& runs) {
  if (runs.size() == 1) return runs.front();
  std::size_t points = 2;
  for (const Curve& c : runs) points = std::max(points, c.size());
  const std::vector<double> grid = common_revolution_grid(runs, points);
  Curve mean = resample(runs.front(), grid);
  mean.rsd = replicate_band(runs, grid).mean;
  return mean;
}

// The replicates that are independent. Droplet replicates of one filling share its flow, and the
// flow gives 95-99 % of the replicate variance on Table 2's slices (README, verify): counted apart
// they would shrink the band by sqrt(runs per filling) while the dominant source was sampled once
// per filling. So with two or more fillings each counts once, as the mean of its runs (its spray
// end the mean of theirs). With one filling the droplets are the only source sampled, and every
// run counts.
ScaleReplicates independent_replicates(const ScaleReplicates& s) {
  const std::vector<std::size_t> ids = distinct_fillings(s);
  if (ids.size() < 2 || ids.size() == s.runs.size()) return s;
  ScaleReplicates out;
  for (const std::size_t id : ids) {
    std::vector<Curve> runs;
    double end_sum = 0.0;
    bool every_end = true;
    for (std::size_t k = 0; k < s.runs.size(); ++k) {
      if (s.filling[k] != id) continue;
      runs.push_back(s.runs[k]);
      every_end = every_end && s.spray_end_revolutions[k].has_value();
      if (every_end) end_sum += *s.spray_end_revolutions[k];
    }
    out.runs.push_back(mean_curve(runs));
    out.spray_end_revolutions.push_back(
        every_end ? std::optional(end_sum / static_cast<double>(runs.size())) : std::nullopt);
    out.filling.push_back(id);
  }
  return out;
}

// What the bands stand on, in words.
std::string band_source(const ScaleReplicates& lab, const ScaleReplicates& lab_units,
                        const ScaleReplicates& plant_units) {
  const std::string counts = std::to_string(lab_units.runs.size()) + " (lab) and " +
                             std::to_string(plant_units.runs.size()) + " (plant) ";
  if (lab_units.runs.size() + plant_units.runs.size() == 2)
    return "none: one run per scale, so every tolerance is the stated one";
  if (lab_units.runs.size() < lab.runs.size())
    return counts + "fillings (mechanics runs with other seeds), each the mean of its droplet "
                    "replicates over its recorded flow: both sources";
  if (distinct_fillings(lab).size() == 1 && lab.runs.size() > 1)
    return counts + "droplet replicates over one filling: the droplets only, not the mechanics";
  return counts + "replicate runs with other seeds: the mechanics and, with them, the droplets";
}

template <class Read> Figure read_figure(const ScaleReplicates& s, Read&& read) {
  Figure f;
  for (std::size_t k = 0; k < s.runs.size(); ++k) f.runs.push_back(read(s, k));
  return f;
}

std::optional<double> rsd_at_spray_end(const ScaleReplicates& s, std::size_t k) {
  const auto& end = s.spray_end_revolutions[k];
  const Curve& c = s.runs[k];
  if (!end || *end < c.revolutions.front() || *end > c.revolutions.back()) return std::nullopt;
  return rsd_at_revolution(c, *end);
}

// Where the window opens: window_start of the lab's spray (of its run, if its spray never ended).
double window_from(const ScaleReplicates& lab, double fraction) {
  const Figure ends = read_figure(lab, [](const ScaleReplicates& s, std::size_t k) {
    return s.spray_end_revolutions[k];
  });
  double span = 0.0;
  for (const Curve& c : lab.runs) span = std::max(span, c.revolutions.back());
  if (ends.complete()) span = ends.mean();
  return fraction * span;
}

// The two curve criteria over the window: the pointwise distance against max(rsd_tolerance, the
// replicate band there) (compare.cpp), and the RMS distance against max(rms_tolerance, t times
// the RMS of the pointwise standard error of the difference).
void curve_criteria(ScaleUpVerdict& v, const ScaleReplicates& lab, const ScaleReplicates& plant,
                    const VerdictOptions& o) {
  CollapseCriterion cc;
  cc.absolute_floor = o.rsd_tolerance;
  cc.replicate_factor = o.replicate_factor;
  cc.grid_points = o.grid_points;
  cc.from_revolution = window_from(lab, o.window_start);
  const std::vector<std::vector<Curve>> scales{lab.runs, plant.runs};
  v.curves = collapse_verdict(scales, cc);
  const std::vector<double>& grid = v.curves.revolutions;
  v.window_from_revolution = grid.front();
  v.window_to_revolution = grid.back();
  v.lab_band = replicate_band(lab.runs, grid);
  v.plant_band = replicate_band(plant.runs, grid);
  const std::string window = "over " + number(grid.front()) + " to " + number(grid.back()) + " rev";

  VerdictCriterion max;
  max.name = "curve_max_distance";
  max.unit = "RSD";
  const auto worst = static_cast<std::size_t>(
      std::find(grid.begin(), grid.end(), v.curves.worst_revolution) - grid.begin());
  max.lab = v.lab_band.mean[worst];
  max.plant = v.plant_band.mean[worst];
  if (!v.lab_band.standard_deviation.empty()) max.lab_spread = v.lab_band.standard_deviation[worst];
  if (!v.plant_band.standard_deviation.empty())
    max.plant_spread = v.plant_band.standard_deviation[worst];
  max.difference = v.curves.worst_difference;
  max.at_revolution = v.curves.worst_revolution;
  max.stated_tolerance = o.rsd_tolerance;
  max.tolerance = v.curves.worst_tolerance;
  max.band = v.curves.worst_band;
  max.passed = v.curves.collapse;
  max.note = "largest distance of the mean curves against its pointwise tolerance, " + window;
  v.criteria.push_back(max);

  const std::size_t n_lab = lab.runs.size(), n_plant = plant.runs.size();
  const detail::PooledVariance pooled =
      detail::pooled_variance(std::vector{v.lab_band, v.plant_band}, grid.size());
  const double mean_factor = 1.0 / static_cast<double>(n_lab) + 1.0 / static_cast<double>(n_plant);
  double sum_sq = 0.0, sum_var = 0.0;
  for (std::size_t j = 0; j < grid.size(); ++j) {
    const double d = v.plant_band.mean[j] - v.lab_band.mean[j];
    sum_sq += d * d;
    sum_var += pooled.variance[j] * mean_factor;
  }
  const double points = static_cast<double>(grid.size());
  VerdictCriterion rms;
  rms.name = "curve_rms_distance";
  rms.unit = "RSD";
  rms.difference = std::sqrt(sum_sq / points);
  rms.stated_tolerance = o.rms_tolerance;
  rms.band = pooled.dof == 0
                 ? 0.0
                 : gsl_cdf_tdist_Pinv(0.5 * (1.0 + o.confidence), static_cast<double>(pooled.dof)) *
                       std::sqrt(sum_var / points);
  rms.tolerance = std::max(rms.stated_tolerance, rms.band);
  rms.passed = *rms.difference <= rms.tolerance;
  rms.note = "root-mean-square distance of the mean curves " + window;
  v.criteria.push_back(rms);
}

}  // namespace

ScaleUpVerdict scale_up_verdict(const ScaleReplicates& lab_runs, const ScaleReplicates& plant_runs,
                                const VerdictOptions& o) {
  check_options(o);
  check_scale(lab_runs, "lab");
  check_scale(plant_runs, "plant");
  const ScaleReplicates lab = independent_replicates(lab_runs);
  const ScaleReplicates plant = independent_replicates(plant_runs);
  ScaleUpVerdict v;
  v.lab_runs = lab.runs.size();
  v.plant_runs = plant.runs.size();
  curve_criteria(v, lab, plant, o);

  auto crossing = [&o](const ScaleReplicates& s, std::size_t k) -> std::optional<double> {
    const auto c = threshold_crossing(s.runs[k], o.target_rsd);
    return c ? std::optional(c->revolutions) : std::nullopt;
  };
  const Figure lab_crossing = read_figure(lab, crossing);
  const double lab_revolutions = lab_crossing.complete() ? lab_crossing.mean() : 0.0;
  v.criteria.push_back(figure_criterion(
      "revolutions_to_target_rsd", Question::process_scales, "revolutions", lab_crossing,
      read_figure(plant, crossing), o.revolutions_tolerance * lab_revolutions, o.confidence,
      "revolutions after which the RSD stays at or below " + number(o.target_rsd)));

  v.criteria.push_back(figure_criterion(
      "rsd_at_end_of_spray", Question::product_same, "RSD", read_figure(lab, rsd_at_spray_end),
      read_figure(plant, rsd_at_spray_end), o.rsd_tolerance, o.confidence,
      "RSD where each run's spray ended"));
  auto last = [](const ScaleReplicates& s, std::size_t k) -> std::optional<double> {
    return s.runs[k].rsd.back();
  };
  v.criteria.push_back(figure_criterion("rsd_at_end_of_run", Question::product_same, "RSD",
                                        read_figure(lab, last), read_figure(plant, last),
                                        o.rsd_tolerance, o.confidence,
                                        "RSD at each run's last sample"));

  v.process_scales = v.product_same = true;
  for (const VerdictCriterion& c : v.criteria)
    (c.question == Question::process_scales ? v.process_scales : v.product_same) &= c.passed;
  // The deciding criterion: the failed one furthest beyond its tolerance, or, when all pass,
  // the one closest to it.
  auto ratio = [](const VerdictCriterion& c) {
    return c.difference ? std::abs(*c.difference) / c.tolerance : (c.passed ? 0.0 : INFINITY);
  };
  const VerdictCriterion* deciding = &v.criteria.front();
  for (const VerdictCriterion& c : v.criteria) {
    if (c.passed != deciding->passed) {
      if (!c.passed) deciding = &c;
    } else if (ratio(c) > ratio(*deciding)) {
      deciding = &c;
    }
  }
  v.collapse = v.process_scales && v.product_same;
  v.band_source = band_source(lab_runs, lab, plant);
  const std::string scales_text = std::string("process scales: ") +
                                  (v.process_scales ? "yes" : "no") + ", product the same: " +
                                  (v.product_same ? "yes" : "no");
  const std::string figure =
      deciding->difference
          ? deciding->name + " " + number(std::abs(*deciding->difference)) +
                (deciding->passed ? " within " : " above ") + number(deciding->tolerance)
          : deciding->name + ": " + deciding->note;
  v.reason = std::string(v.collapse ? "collapse" : "no collapse") + " (" + scales_text + "); " +
             (v.collapse ? "closest: " : "decided by ") + figure;
  return v;
}

}  // namespace scaleup::rsd
