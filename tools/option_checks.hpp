// Checks of command-line option values (issue 15), attached to the CLI11 options so that a bad
// value is refused while the command line is parsed: before any file is read, any folder made
// or any run planned. Every failure is one InputError "--name = "value": why" naming the stated
// range, the value shown as a short printable excerpt.
#pragma once

#include "scaleup/scaling.hpp"

#include <CLI/CLI.hpp>

#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>

namespace scaleup::cli {

// The values an option accepts; for a quantity in SI, shown in `unit` (1 unit = unit_si SI).
struct Limits {
  double low, high;
  bool low_open = false, high_open = false;
  const char* unit = "";
  double unit_si = 1.0;
  const char* hint = "";  // how to write a good value, when the range alone does not say
};
inline constexpr double unbounded = std::numeric_limits<double>::infinity();

// Ranges shared by several commands, so that one option means the same everywhere. The upper
// bounds are far beyond any drum (a 100 m drum, 1000 rpm) but keep every product finite.
inline constexpr long max_cores = 1024;
inline constexpr long max_replicates = 1000;
inline constexpr long max_seed = 2147483647;  // 2^31 - 1
inline constexpr double rpm_si = std::numbers::pi / 30.0;
inline constexpr Limits scale_limits{1e-3, 1e3};
inline constexpr Limits tolerance_limits{0, 1, true, true, "", 1.0,
                                         "a fraction like 0.02, or a percentage like 2%"};
inline constexpr Limits speed_limits{0, 1000 * rpm_si, true, false, "rpm", rpm_si};
inline constexpr Limits drum_length_limits{0, 100, true, false, "m"};
inline constexpr Limits particle_diameter_limits{0, 1, true, false, "m"};
inline constexpr Limits settle_limits{0, 100, true, false, "s"};
inline constexpr Limits extra_revolutions_limits{0, 1000};
inline constexpr Limits diameter_ratio_limits{2, 1000};

// A plain decimal number ("2", "-0.5", "1e-3"), nothing before or after it; nullopt otherwise
// (hex, "inf", "nan", a unit, spaces).
std::optional<double> plain_number(std::string_view text);

// Throw unless `value` lies within `limits` (NaN never does); `text` is what the user wrote.
// The forms without it are for values read back from a file (a resumed run's options).
double checked(std::string_view option, const std::string& text, double value,
               const Limits& limits);
double checked(std::string_view option, double value, const Limits& limits);
long long checked_whole(std::string_view option, long long value, long long low,
                        long long high);

// A number with a unit, or a plain number in the unit that `bare_to_si` converts to SI,
// within `limits` (in SI).
double option_value(std::string_view option, const std::string& text, Dimension dimension,
                    double bare_to_si, const Limits& limits);

// Each attaches its check to the option and returns it.
CLI::Option* whole_in(CLI::Option* option, long long low, long long high);
CLI::Option* number_in(CLI::Option* option, const Limits& limits);
CLI::Option* quantity_in(CLI::Option* option, Dimension dimension, const Limits& limits,
                         double bare_to_si = 1.0);

// An option whose value is a quantity, checked and converted to SI into `target` while the
// command line is parsed.
CLI::Option* add_quantity(CLI::App* command, const std::string& name,
                          std::optional<double>& target, Dimension dimension, double bare_to_si,
                          const Limits& limits, const std::string& help);

// Every value option of `app` and its subcommands must be valid UTF-8: option values reach
// JSON documents (invocation.json, report.json), which hold nothing else.
void require_utf8(CLI::App& app);

}  // namespace scaleup::cli
