// `scaleup bench fidelity` (issue 6): what each fidelity knob costs in accuracy against the direct
// coupled run, so that verify's default can be chosen from measured numbers rather than guessed.
#pragma once

#include "scaleup/dem.hpp"
#include "scaleup/verify.hpp"
#include "svg_plot.hpp"

#include "scaleup/rsd.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace scaleup::cli {

// One knob at one setting, every other field of the dem::Fidelity as in the reference.
struct KnobSetting {
  std::string knob;     // the dem::Fidelity field, or "reference"
  std::string setting;  // as the verify option takes it
  std::string option;   // the verify option that gives it ("" for the reference)
  dem::Fidelity fidelity;
  // Knob runs with seeds of their own, compared by their mean curve. verify's default row runs
  // as many as verify runs fillings, since what verify judges is their mean.
  int seeds = 1;
};

// The direct coupled run spelled out field by field, so that a later change of verify's defaults
// does not move the reference along with it.
dem::Fidelity direct_reference(double settle_max_s);

// What the knob settings are relative to: coarser spheres are a factor of the reference's, and
// the coarse-grained plant keeps the lab's own D/d.
struct KnobScene {
  double particle_diameter_m = 0, drum_diameter_m = 0;  // the lab's
};

// The reference first, then each knob at several settings and verify's default; `quick` keeps a
// few cheap ones.
std::vector<KnobSetting> knob_settings(const dem::Fidelity& reference, const KnobScene& scene,
                                       bool quick);

// A setting's knob as `--knobs` names it: its label with '_' for ' ' ("verify_default").
std::string knob_key(const KnobSetting& setting);

// The names `--knobs` takes, in knob_settings' order: the dem::Fidelity fields the settings
// vary, and verify_default.
const std::vector<std::string>& knob_names();

// The reference and the settings of the knobs named in `wanted` (names of knob_names()).
std::vector<KnobSetting> select_knobs(std::vector<KnobSetting> settings,
                                      const std::vector<std::string>& wanted);

// What one run of one scale gives the bench.
struct ScaleRun {
  rsd::Curve curve;
  std::optional<double> spray_end_revolutions;
  double wall_s = 0;
  double particle_steps = 0;
  long particles = 0;
  std::optional<std::string> stopped_by_guard;  // a knob run a guard stopped: no curve
};

inline constexpr std::array<const char*, 2> scale_names{"lab", "plant"};

// One setting's runs of one scale (other seeds) as one: their mean curve and spray end, and the
// wall time and work of one run (so that a speed-up stays per run, as the reference's is); a
// guard's stop in any of them stops the setting.
ScaleRun mean_of_seeds(std::span<const ScaleRun> runs);

struct BenchInput {
  std::vector<KnobSetting> settings;  // settings[0] is the reference
  // reference[s][k]: replicate k of scale s; knobs[i][s]: settings[i + 1] at scale s.
  std::array<std::vector<ScaleRun>, 2> reference;
  std::vector<std::array<ScaleRun, 2>> knobs;
};

// Errors against the reference's mean curve, the replicate noise floor, the Pareto front of wall
// time against error and the recommended default: the whole of fidelity.json but its inputs.
nlohmann::json analyse_bench(const BenchInput& input);

// The table printed on stdout.
std::string bench_table(const nlohmann::json& bench);

// Wall time (log axis) against the larger of the lab and plant errors, the noise floor as a line,
// the front joined.
report::Plot bench_plot(const nlohmann::json& bench);

}  // namespace scaleup::cli
