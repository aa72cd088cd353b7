#include "verdict_options.hpp"

#include "option_checks.hpp"
#include "scaleup/scaling.hpp"

namespace scaleup::cli {

namespace {

// One table for the command line, the record and its reading back.
struct VerdictOption {
  const char* flag;
  const char* key;
  double rsd::VerdictOptions::*field;
  Limits limits;
  const char* help;
};

constexpr Limits open_unit{0, 1, true, true};
constexpr Limits rsd_limits{0, 1, true, false, "", 1.0, "an RSD, like 0.02"};
constexpr Limits fraction_limits{0, 10, true, false, "", 1.0, "a fraction, like 0.1"};

const VerdictOption verdict_table[] = {
    {"--target-rsd", "target_rsd", &rsd::VerdictOptions::target_rsd, open_unit,
     "RSD whose revolutions to reach are compared (default 0.1, Sec. 4.1)"},
    {"--rsd-tolerance", "rsd_tolerance", &rsd::VerdictOptions::rsd_tolerance, rsd_limits,
     "stated tolerance on RSD figures and on the curves' pointwise distance (default 0.02)"},
    {"--rms-tolerance", "rms_tolerance", &rsd::VerdictOptions::rms_tolerance, rsd_limits,
     "stated tolerance on the curves' RMS distance over the window (default 0.01)"},
    {"--revolutions-tolerance", "revolutions_tolerance",
     &rsd::VerdictOptions::revolutions_tolerance, fraction_limits,
     "stated tolerance on the revolutions to --target-rsd, relative to the lab's (default 0.1)"},
    {"--window-start", "window_start", &rsd::VerdictOptions::window_start,
     Limits{0, 1, false, true},
     "the curves are compared from this fraction of the lab's spray on (default 0.25)"},
};

}  // namespace

void add_verdict_options(CLI::App* command, rsd::VerdictOptions& options) {
  for (const VerdictOption& v : verdict_table)
    number_in(command->add_option(v.flag, options.*v.field, v.help), v.limits);
}

nlohmann::json to_json(const rsd::VerdictOptions& options) {
  nlohmann::json j;
  for (const VerdictOption& v : verdict_table) j[v.key] = options.*v.field;
  return j;
}

rsd::VerdictOptions verdict_options_from(const nlohmann::json& saved, const std::string& file) {
  rsd::VerdictOptions o;
  if (!saved.is_object()) throw InputError(file + ": options.verdict: expected an object");
  for (const VerdictOption& v : verdict_table) {
    const auto it = saved.find(v.key);
    if (it == saved.end() || !it->is_number())
      throw InputError(file + ": options.verdict." + v.key +
                       ": expected a number (damaged; start the run again without --resume)");
    o.*v.field = checked(v.flag, it->get<double>(), v.limits);
  }
  return o;
}

}  // namespace scaleup::cli
