// scaleup/rsd.hpp — what lib/rsd offers: the relative standard deviation (RSD) of particle liquid
// contents (Shen et al., Eqs. 11-12), RSD curves against time and drum revolutions, their comparison
// and the collapse verdict of a scale-up (Sections 4.3 and 5.1, Figures 9 and 12), the revolutions
// to the RSD = 0.1 criterion (Section 4.1), and the parabola in log10(Fr) whose minimum is the
// optimal Froude number (Section 5.2, Figure 14).
// It is handed numbers and knows nothing of DEM; the standard library is its only public dependency.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace scaleup::rsd {

// Numbers a statistic cannot be computed from (empty, too few, non-finite, zero mean, mismatched
// lengths, ...). The message is one line that says what is wrong with which input.
class DataError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Section 4.1: RSD <= 0.1 is the paper's criterion of a uniform batch (its 95 % band at 100 % pore
// filling is 0.09-0.109).
inline constexpr double uniformity_threshold = 0.1;

// ---------------------------------------------------------------------------------------------
// One sampling instant
// ---------------------------------------------------------------------------------------------

struct Moments {
  std::size_t count = 0;
  double mean = 0.0;
  double standard_deviation = 0.0;  // Eq. 12: n - 1 in the denominator
};

// Mean and Eq. 12's sigma, by Welford's update (Eq. 12 as printed cancels catastrophically when the
// contents are large and close together). Needs at least 2 values, all finite.
Moments moments(std::span<const double> contents);

// Eq. 11: sigma / mean. Needs at least 2 finite values with a positive mean (a bed with no liquid
// yet has no RSD: callers skip those instants).
double relative_standard_deviation(std::span<const double> contents);

// ---------------------------------------------------------------------------------------------
// RSD curves
// ---------------------------------------------------------------------------------------------

// RSD at successive sampling instants of one run; plot rsd against time_s or against revolutions.
// Valid curve: equal lengths, both abscissae finite and strictly increasing, rsd finite and >= 0.
struct Curve {
  std::vector<double> revolutions;  // drum revolutions since the run started
  std::vector<double> time_s;       // s since the run started
  std::vector<double> rsd;

  // Appends the RSD of `contents` (Eq. 11) sampled at that instant.
  void add_sample(double at_time_s, double at_revolutions, std::span<const double> contents);
  std::size_t size() const { return rsd.size(); }
};

// Throws DataError naming `what` unless `curve` is valid and has at least `min_samples` samples.
void check_curve(const Curve& curve, std::size_t min_samples = 2, const std::string& what = "curve");

// Linear interpolation between samples; DataError outside [first, last] revolution.
double rsd_at_revolution(const Curve& curve, double revolution);
double time_at_revolution(const Curve& curve, double revolution);

// `points` equally spaced revolutions over the range all curves cover (latest start to earliest
// end). DataError when they share no range or points < 2.
std::vector<double> common_revolution_grid(std::span<const Curve> curves, std::size_t points = 201);
// The same grid from `from_revolution` on, when that lies inside the common range (the start of a
// compared window); DataError naming `what` when it lies at or after the range's end.
std::vector<double> common_revolution_grid_from(std::span<const Curve> curves,
                                                double from_revolution, std::size_t points,
                                                const std::string& what);

// The curve interpolated onto `revolution_grid` (time interpolated alike).
Curve resample(const Curve& curve, std::span<const double> revolution_grid);

// Replicate runs (different seeds) of one case on one grid: the noise band of a plot and of the
// collapse verdict.
struct ReplicateBand {
  std::vector<double> revolutions;
  std::vector<double> mean, min, max;
  std::vector<double> standard_deviation;  // across replicates, n - 1; EMPTY with one replicate
  std::size_t replicates = 0;
};
ReplicateBand replicate_band(std::span<const Curve> replicates,
                             std::span<const double> revolution_grid);

// ---------------------------------------------------------------------------------------------
// Comparing curves (do the scales collapse onto one curve, Figures 9B and 12B?)
// ---------------------------------------------------------------------------------------------

// Differences of two or more curves on `grid_points` equally spaced revolutions of their common
// range. At each point the difference is the spread (highest - lowest RSD of the curves); the
// relative one divides it by the curves' mean RSD there (0 where all are 0). RMS is over the grid.
struct CurveDifference {
  double from_revolution = 0.0, to_revolution = 0.0;
  std::size_t grid_points = 0;
  double max_absolute = 0.0, rms_absolute = 0.0;
  double max_relative = 0.0, rms_relative = 0.0;
  double revolution_of_max_absolute = 0.0;
};
CurveDifference compare_curves(std::span<const Curve> curves, std::size_t grid_points = 201);

// The tolerance of the verdict (see compare.cpp for why these values):
//   tolerance(r) = max(absolute_floor, replicate_factor * s(r) * sqrt(2 / n_min)),
// s(r) the replicate standard deviation of the RSD pooled over all scales, its largest value within
// +-window_fraction of the common range around r; n_min the fewest replicates of any scale. Without
// replicates (every scale one run) the tolerance is absolute_floor. The curves collapse when the
// spread of the scales' mean curves is within the tolerance at every grid point.
// from_revolution: the comparison starts there (or where the common range starts, if later).
struct CollapseCriterion {
  double absolute_floor = 0.02;
  double replicate_factor = 3.0;
  double window_fraction = 0.05;
  std::size_t grid_points = 201;
  double from_revolution = 0.0;
};

struct CollapseVerdict {
  bool collapse = false;
  std::string reason;            // one line: the worst point, its difference and tolerance
  CurveDifference difference;    // of the scales' mean curves
  bool tolerance_from_replicates = false;
  double worst_revolution = 0.0;   // where difference / tolerance is largest
  double worst_difference = 0.0;
  double worst_tolerance = 0.0;
  double worst_band = 0.0;         // the replicate part of it (0 without replicates)
  std::vector<double> revolutions;  // the common grid, and the tolerance on it (for plots)
  std::vector<double> tolerance;
};

// scales[i] holds the replicate runs of scale i (one or more each); at least two scales.
CollapseVerdict collapse_verdict(std::span<const std::vector<Curve>> scales,
                                 const CollapseCriterion& criterion = {});
// One run per scale: the tolerance is the floor.
CollapseVerdict collapse_verdict(std::span<const Curve> scales,
                                 const CollapseCriterion& criterion = {});

// ---------------------------------------------------------------------------------------------
// The scale-up verdict in the figures an engineer decides by (verdict.cpp says why each default)
// ---------------------------------------------------------------------------------------------

// The replicate runs of one scale (other seeds): each run's curve and where its spray ended
// (nullopt: it was still spraying at its last sample).
struct ScaleReplicates {
  std::vector<Curve> runs;
  std::vector<std::optional<double>> spray_end_revolutions;  // one per run
  // The mechanics run (filling) each run shares its flow with, one label per run, when some runs
  // are droplet replicates over another's recorded flow; empty: every run is its own filling.
  // With two or more fillings the verdict counts each filling once, as the mean of its runs.
  std::vector<std::size_t> filling;
};

struct VerdictOptions {
  double target_rsd = uniformity_threshold;  // revolutions (and time) to this RSD
  double rsd_tolerance = 0.02;         // on RSD figures and on the curves' pointwise distance
  double rms_tolerance = 0.01;         // on the curves' RMS distance over the window
  double revolutions_tolerance = 0.1;  // relative to the lab's revolutions to target_rsd
  double window_start = 0.25;          // the compared window opens at this fraction of the lab's spray
  double confidence = 0.95;            // of the replicate band of each single-figure criterion
  double replicate_factor = 3.0;       // of the pointwise band (CollapseCriterion)
  std::size_t grid_points = 201;
};

// The two questions a scale-up answers, kept apart: does the process scale (the RSD curves collapse
// in revolutions, the paper's criterion, Fig. 9B), and is the product the same (the uniformity the
// batch ends with)? A proposal can fail the first and pass the second.
enum class Question { process_scales, product_same };

struct VerdictCriterion {
  std::string name;   // curve_max_distance, curve_rms_distance, revolutions_to_target_rsd, ...
  Question question = Question::process_scales;
  std::string unit;   // "RSD" or "revolutions"
  std::optional<double> lab, plant;                 // mean over each scale's runs
  std::optional<double> lab_spread, plant_spread;   // standard deviation over runs (n - 1)
  std::optional<double> difference;  // plant - lab; for the curve distances, the distance
  double stated_tolerance = 0.0;
  double band = 0.0;       // replicate band of the difference; 0 without replicates
  double tolerance = 0.0;  // max(stated_tolerance, band)
  bool passed = false;
  std::optional<double> at_revolution;  // where the figure is read, when it is one point
  std::string note;                     // one line: how it is read, or why it is missing
};

struct ScaleUpVerdict {
  bool collapse = false;        // every criterion passed
  bool process_scales = false;  // every process_scales criterion passed
  bool product_same = false;    // every product_same criterion passed
  std::vector<VerdictCriterion> criteria;
  double window_from_revolution = 0.0, window_to_revolution = 0.0;
  std::size_t lab_runs = 0, plant_runs = 0;  // independent replicates the bands stand on
  std::string band_source;  // what the bands cover
  std::string reason;       // one line: the verdict and the criterion that decides it
  CollapseVerdict curves;   // the pointwise comparison over the window (grid and tolerance)
  ReplicateBand lab_band, plant_band;  // each scale's runs on that grid
};

// How much of the replicate spread of one scale each source gives: `groups` holds runs that share
// a mechanics run (its droplet replicates over one recorded flow), one group per mechanics run,
// equally many runs in each. A one-way random-effects analysis at each point of the grid over
// [from_revolution, the common end]: within = the mean variance inside a group (the droplets),
// between = max(0, (k var(group means) - within) / k) (the mechanics), each averaged over the
// grid and reported as a standard deviation. Needs at least 2 groups of at least 2 runs.
struct SpreadSources {
  std::size_t groups = 0, runs_per_group = 0;
  double from_revolution = 0.0, to_revolution = 0.0;
  double droplet_sd = 0.0;    // within groups
  double mechanics_sd = 0.0;  // between groups
  double mechanics_share = 0.0;  // of the total variance
};
SpreadSources spread_sources(std::span<const std::vector<Curve>> groups, double from_revolution,
                             std::size_t grid_points = 201);

// DataError on invalid options, scales without runs, mismatched spray-end lists or bad curves.
ScaleUpVerdict scale_up_verdict(const ScaleReplicates& lab, const ScaleReplicates& plant,
                                const VerdictOptions& options = {});

// ---------------------------------------------------------------------------------------------
// Revolutions to uniformity
// ---------------------------------------------------------------------------------------------

struct Crossing {
  double revolutions = 0.0;
  double time_s = 0.0;
};

// The first instant after which RSD <= threshold for the rest of the curve, interpolated linearly
// between the last sample above and the next one; a curve that dips below and rises above again
// has not crossed at the dip. A curve at or below it from the start gives its first sample; nullopt
// when the last sample is still above. At least one sample.
std::optional<Crossing> threshold_crossing(const Curve& curve,
                                           double threshold = uniformity_threshold);

// ---------------------------------------------------------------------------------------------
// Optimal Froude number (Section 5.2, Figure 14)
// ---------------------------------------------------------------------------------------------

// The minimum x* = -b / (2c) of the parabola below, Fr* = 10^x*. Its interval is the delta method
// on x* with the fit covariance of (b, c) (already scaled by the residual variance) and the two-sided
// Student t quantile for n - 3 degrees of freedom: x* +- t sqrt(g^T Cov g), g = (-1/(2c), b/(2c^2)),
// symmetric in log10(Fr). First order in the error of c: trust it only when curvature_significant.
struct FroudeOptimum {
  double log10_froude = 0.0, froude = 0.0;
  double rsd = 0.0;                 // of the fitted parabola at its minimum
  double log10_froude_low = 0.0, log10_froude_high = 0.0;  // confidence interval
  double froude_low = 0.0, froude_high = 0.0;
  bool inside_data = false;         // minimum within [lowest, highest] Fr fitted
};

// RSD = a + b x + c x^2 with x = log10(Fr), least squares (unweighted).
struct FroudeFit {
  std::array<double, 3> coefficients{};                 // a, b, c
  std::array<std::array<double, 3>, 3> covariance{};    // scaled by the residual variance
  double residual_standard_deviation = 0.0;             // sqrt(chi^2 / (n - 3))
  std::size_t degrees_of_freedom = 0;                   // n - 3
  double confidence_level = 0.95;
  bool curvature_significant = false;  // c > 0 and its interval excludes 0
  std::optional<FroudeOptimum> optimum;  // nullopt when the parabola opens downward (c <= 0)
  std::string note;                    // empty, or what makes the optimum doubtful

  double rsd_at(double froude) const;  // the fitted parabola
};

// Needs at least 4 points (3 coefficients and one degree of freedom for the residual variance that
// the interval rests on) at 3 or more distinct Fr > 0, all finite, equal lengths.
FroudeFit fit_rsd_against_log_froude(std::span<const double> froude, std::span<const double> rsd,
                                     double confidence_level = 0.95);

// ---------------------------------------------------------------------------------------------
// Fitting the liquid-transfer law to measurements (`scaleup calibrate`)
// ---------------------------------------------------------------------------------------------

// An RSD at one time of the process, measured or simulated, with its standard uncertainty.
struct RsdPoint {
  double time_s = 0.0;  // since the spray started
  double rsd = 0.0;
  double sigma = 0.0;   // one standard uncertainty of rsd, >= 0
};

// The standard error of an RSD estimated from n values of a normal population,
// cv sqrt((1 + 2 cv^2) / (2 (n - 1))): McKay's approximation (J. R. Stat. Soc. 95:695, 1932), in
// the large-sample form of Vangel (Am. Stat. 50:21, 1996). Needs n >= 2 and a finite rsd >= 0.
double rsd_standard_error(double rsd, std::size_t n);

// chi^2 = sum_k (measured_k - model_k)^2 / (sigma_measured_k^2 + sigma_model_k^2), the two paired
// by index (equal lengths, equal times). A point whose two sigmas are both 0 is refused.
double rsd_misfit(std::span<const RsdPoint> measured, std::span<const RsdPoint> model);

// The same with errors correlated between times, as the points of one run's curve are (a filling
// that mixes fast lies low at every time): chi^2 = d^T C^-1 d, C_ij = rho_ij s_i s_j with s_i^2
// the two sigmas' squares summed. `correlation` is row-major n x n, symmetric with a unit
// diagonal and positive definite (shrunk_correlation gives one); empty, it is the identity.
double rsd_misfit(std::span<const RsdPoint> measured, std::span<const RsdPoint> model,
                  std::span<const double> correlation);

// The correlation between times of replicate curves (replicates[r][t], at least 2 replicates of
// equal length), shrunk toward the identity as (1 - lambda) R + lambda I (the target of Ledoit &
// Wolf, J. Multivar. Anal. 88:365, 2004, at a fixed weight 0 < lambda <= 1), so that even two
// replicates give a positive-definite matrix. A time at which the replicates agree exactly
// correlates with no other.
std::vector<double> shrunk_correlation(const std::vector<std::vector<double>>& replicates,
                                       double lambda);

// chi^2 of one parameter p profiled on a grid, and what the data say about p. The grid's chi^2 is
// joined by a Steffen spline in log10 p (monotone between nodes, so it shows no minimum the nodes
// do not), and the interval is where chi^2 <= chi^2_min + 3.84: the 95 % profile-likelihood
// interval of one parameter (Wilks). When the model misses the data by more than their errors,
// s^2 = chi^2_min / (n - 1) > 1 (Birge ratio; n measured points), the threshold is
// chi^2_min + F(1, n - 1; 0.95) s^2, the errors' scale being estimated from the residuals.
struct ProfileFit {
  bool identifiable = false;  // chi^2 leaves the threshold on at least one side within the grid
  double best = 0.0;          // the spline's minimum
  double low = 0.0, high = 0.0;            // the interval (an open side: the grid's end)
  bool low_open = false, high_open = false;  // chi^2 stays within the threshold to that end
  double chi2_min = 0.0, threshold = 0.0;    // chi^2 at the interval's ends
  double reduced_chi2 = 0.0;                 // chi2_min / (n - 1)
  std::size_t degrees_of_freedom = 0;        // n - 1
  std::string finding;                       // one sentence: the value, a bound, or "cannot tell"
};

// Needs at least 3 grid values, positive, strictly increasing, with finite chi^2 >= 0, and
// measured_points >= 2. `name` is the parameter's name in the finding ("kappa").
ProfileFit profile_fit(std::span<const double> parameter, std::span<const double> chi2,
                       std::size_t measured_points, const std::string& name);

}  // namespace scaleup::rsd
