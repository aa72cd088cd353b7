// Unit parsing: every quantity in an input file is a bare SI number or "<number> <unit>".
#include "scaleup/scaling.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <numbers>

namespace scaleup {
namespace {

struct Unit {
  std::string_view name;
  Dimension dimension;
  double to_si;
};

constexpr double pi = std::numbers::pi;

// The table is the specification: one row per accepted spelling.
constexpr std::array units{
    Unit{"m", Dimension::length, 1.0},
    Unit{"cm", Dimension::length, 1e-2},
    Unit{"mm", Dimension::length, 1e-3},
    Unit{"um", Dimension::length, 1e-6},
    Unit{"s", Dimension::time, 1.0},
    Unit{"ms", Dimension::time, 1e-3},
    Unit{"min", Dimension::time, 60.0},
    Unit{"h", Dimension::time, 3600.0},
    Unit{"kg", Dimension::mass, 1.0},
    Unit{"g", Dimension::mass, 1e-3},
    Unit{"rad/s", Dimension::angular_speed, 1.0},
    Unit{"rpm", Dimension::angular_speed, 2.0 * pi / 60.0},
    Unit{"rev/s", Dimension::angular_speed, 2.0 * pi},
    Unit{"m^3/s", Dimension::flow_rate, 1.0},
    Unit{"L/h", Dimension::flow_rate, 1e-3 / 3600.0},
    Unit{"L/min", Dimension::flow_rate, 1e-3 / 60.0},
    Unit{"mL/min", Dimension::flow_rate, 1e-6 / 60.0},
    Unit{"mL/s", Dimension::flow_rate, 1e-6},
    Unit{"kg/m^3", Dimension::density, 1.0},
    Unit{"g/cm^3", Dimension::density, 1e3},
    Unit{"g/mL", Dimension::density, 1e3},
    Unit{"m^3/kg", Dimension::specific_volume, 1.0},
    Unit{"mL/g", Dimension::specific_volume, 1e-3},
    Unit{"cm^3/g", Dimension::specific_volume, 1e-3},
    Unit{"m^3", Dimension::volume, 1.0},
    Unit{"L", Dimension::volume, 1e-3},
    Unit{"mL", Dimension::volume, 1e-6},
    Unit{"Pa", Dimension::pressure, 1.0},
    Unit{"N/m^2", Dimension::pressure, 1.0},
    Unit{"kPa", Dimension::pressure, 1e3},
    Unit{"MPa", Dimension::pressure, 1e6},
    Unit{"GPa", Dimension::pressure, 1e9},
    Unit{"%", Dimension::dimensionless, 1e-2},
};

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

[[noreturn]] void bad(std::string_view key, const nlohmann::json& value, std::string_view why) {
  throw InputError(std::string(key) + " = " + show_value(value) + ": " + std::string(why));
}

}  // namespace

std::string_view dimension_name(Dimension d) {
  switch (d) {
    case Dimension::dimensionless: return "dimensionless number";
    case Dimension::length: return "length";
    case Dimension::time: return "time";
    case Dimension::mass: return "mass";
    case Dimension::angular_speed: return "rotational speed";
    case Dimension::flow_rate: return "flow rate";
    case Dimension::density: return "density";
    case Dimension::specific_volume: return "specific (pore) volume";
    case Dimension::volume: return "volume";
    case Dimension::pressure: return "modulus (pressure)";
  }
  return "quantity";
}

std::string_view accepted_units(Dimension d) {
  switch (d) {
    case Dimension::dimensionless: return "a plain number or %";
    case Dimension::length: return "m, cm, mm, um";
    case Dimension::time: return "s, ms, min, h";
    case Dimension::mass: return "kg, g";
    case Dimension::angular_speed: return "rpm, rad/s, rev/s";
    case Dimension::flow_rate: return "L/h, L/min, mL/min, mL/s, m^3/s";
    case Dimension::density: return "kg/m^3, g/cm^3, g/mL";
    case Dimension::specific_volume: return "mL/g, cm^3/g, m^3/kg";
    case Dimension::volume: return "L, mL, m^3";
    case Dimension::pressure: return "Pa, kPa, MPa, GPa, N/m^2";
  }
  return "";
}

PhysicalRange physical_range(Dimension d) {
  // Wide enough for any drum, lab or plant, and its material; narrow enough that every product
  // of a few of them stays finite in a double. In SI units.
  switch (d) {
    case Dimension::dimensionless: return {1e-12, 1e9, ""};
    case Dimension::length: return {1e-9, 1e3, "m"};
    case Dimension::time: return {1e-12, 1e9, "s"};
    case Dimension::mass: return {1e-15, 1e7, "kg"};
    case Dimension::angular_speed: return {1e-9, 1e5, "rad/s"};
    case Dimension::flow_rate: return {1e-15, 1e2, "m^3/s"};
    case Dimension::density: return {1e-3, 1e5, "kg/m^3"};
    case Dimension::specific_volume: return {1e-9, 10.0, "m^3/kg"};
    case Dimension::volume: return {1e-18, 1e6, "m^3"};
    case Dimension::pressure: return {1e-3, 1e13, "Pa"};
  }
  return {0.0, 0.0, ""};
}

namespace {

// A decimal number as people write one: sign, digits, point, exponent. strtod would also take
// "0x14", "inf", "nan" and leading blanks, none of which is a quantity anyone means.
std::optional<double> leading_number(std::string_view text, std::size_t& used) {
  std::size_t i = 0;
  const auto digits = [&] {
    const std::size_t from = i;
    while (i < text.size() && text[i] >= '0' && text[i] <= '9') ++i;
    return i - from;
  };
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
  std::size_t mantissa = digits();
  if (i < text.size() && text[i] == '.') {
    ++i;
    mantissa += digits();
  }
  if (mantissa == 0) return std::nullopt;
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    std::size_t j = i + 1;
    if (j < text.size() && (text[j] == '+' || text[j] == '-')) ++j;
    const std::size_t before = i;
    i = j;
    if (digits() == 0) i = before;  // "5 e" is 5 and a unit "e", not a broken exponent
  }
  used = i;
  const std::string number(text.substr(0, i));
  return std::strtod(number.c_str(), nullptr);
}

void check_range(std::string_view key, const nlohmann::json& value, Dimension d, double si) {
  if (!std::isfinite(si)) bad(key, value, "not a finite number");
  const PhysicalRange r = physical_range(d);
  const double size = std::fabs(si);
  if (size != 0.0 && (size < r.smallest || size > r.largest)) {
    char range[96];
    std::snprintf(range, sizeof range, "%g to %g%s%s", r.smallest, r.largest,
                  *r.si_unit ? " " : "", r.si_unit);
    bad(key, value, "outside the range accepted for a " + std::string(dimension_name(d)) + ", " +
                        range + " (or 0)");
  }
}

}  // namespace

std::optional<Dimension> unit_dimension(std::string_view unit) {
  for (const Unit& u : units)
    if (u.name == unit) return u.dimension;
  return std::nullopt;
}

std::optional<NumberAndUnit> split_number_and_unit(std::string_view text) {
  text = trim(text);
  std::size_t used = 0;
  const std::optional<double> number = leading_number(text, used);
  if (!number) return std::nullopt;
  return NumberAndUnit{*number, std::string(trim(text.substr(used)))};
}

double parse_quantity(const nlohmann::json& value, Dimension d, std::string_view key) {
  const std::string expect = "expected a " + std::string(dimension_name(d)) + " (" +
                             std::string(accepted_units(d)) + ")";
  if (value.is_number()) {
    const double x = value.get<double>();
    check_range(key, value, d, x);
    return x;
  }
  if (!value.is_string()) bad(key, value, expect);
  const std::optional<NumberAndUnit> parts = split_number_and_unit(value.get_ref<const std::string&>());
  if (!parts) bad(key, value, "no finite decimal number at its start; " + expect);
  const double number = parts->number;
  const std::string_view unit = parts->unit;
  if (unit.empty()) {
    if (d != Dimension::dimensionless) bad(key, value, "no unit; " + expect);
    check_range(key, value, d, number);
    return number;
  }
  for (const Unit& u : units) {
    if (u.name != unit) continue;
    if (u.dimension != d)
      bad(key, value,
          "\"" + std::string(unit) + "\" is a " + std::string(dimension_name(u.dimension)) +
              " unit; " + expect);
    check_range(key, value, d, number * u.to_si);
    return number * u.to_si;
  }
  bad(key, value, "unknown unit \"" + input_excerpt(unit) + "\"; " + expect);
}

}  // namespace scaleup
