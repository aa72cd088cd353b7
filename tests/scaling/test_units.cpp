// Unit conversions: each accepted unit against its SI value (issue #2, Inputs).
#include "scaleup/scaling.hpp"

#include <catch2/catch.hpp>

#include <numbers>

using scaleup::Dimension;
using scaleup::parse_quantity;

namespace {
double q(const char* text, Dimension d) { return parse_quantity(nlohmann::json(text), d, "k"); }
}  // namespace

TEST_CASE("every accepted unit converts to SI", "[units]") {
  const double pi = std::numbers::pi;
  struct Row { const char* text; Dimension d; double si; };
  const Row rows[] = {
      {"2 m", Dimension::length, 2.0},         {"20 cm", Dimension::length, 0.2},
      {"6.2 mm", Dimension::length, 6.2e-3},   {"50um", Dimension::length, 5e-5},
      {"1 s", Dimension::time, 1.0},           {"5 min", Dimension::time, 300.0},
      {"2 h", Dimension::time, 7200.0},        {"20 ms", Dimension::time, 0.02},
      {"1.7 kg", Dimension::mass, 1.7},        {"500 g", Dimension::mass, 0.5},
      {"17 rpm", Dimension::angular_speed, 17.0 * 2.0 * pi / 60.0},
      {"2 rad/s", Dimension::angular_speed, 2.0},
      {"0.5 rev/s", Dimension::angular_speed, pi},
      {"3 L/h", Dimension::flow_rate, 3e-3 / 3600.0},
      {"50 mL/min", Dimension::flow_rate, 50e-6 / 60.0},
      {"1e-6 m^3/s", Dimension::flow_rate, 1e-6},
      {"1500 kg/m^3", Dimension::density, 1500.0},
      {"1.5 g/cm^3", Dimension::density, 1500.0},
      {"0.6 mL/g", Dimension::specific_volume, 6e-4},
      {"0.6 cm^3/g", Dimension::specific_volume, 6e-4},
      {"6e-4 m^3/kg", Dimension::specific_volume, 6e-4},
      {"1.01 L", Dimension::volume, 1.01e-3},  {"250 mL", Dimension::volume, 2.5e-4},
      {"0.002 m^3", Dimension::volume, 0.002}, {"2e6 Pa", Dimension::pressure, 2e6},
      {"70 GPa", Dimension::pressure, 7e10},   {"30 %", Dimension::dimensionless, 0.3},
  };
  for (const Row& r : rows) {
    INFO(r.text);
    CHECK(q(r.text, r.d) == Approx(r.si).epsilon(1e-14));
  }
  CHECK(parse_quantity(nlohmann::json(0.2), Dimension::length, "k") == 0.2);
}

TEST_CASE("rejected quantities name the key and the value", "[units]") {
  auto message = [](const nlohmann::json& v, Dimension d) -> std::string {
    try {
      parse_quantity(v, d, "drum.diameter");
    } catch (const scaleup::InputError& e) {
      return e.what();
    }
    return "";
  };
  CHECK_THAT(message("20 qq", Dimension::length), Catch::Contains("drum.diameter") &&
                                                       Catch::Contains("unknown unit"));
  CHECK_THAT(message("20 rpm", Dimension::length), Catch::Contains("rotational speed unit"));
  CHECK_THAT(message("cm", Dimension::length), Catch::Contains("no finite decimal number"));
  CHECK_THAT(message("20", Dimension::length), Catch::Contains("no unit"));
  CHECK_THAT(message("inf m", Dimension::length), Catch::Contains("finite"));
  CHECK_THAT(message(nlohmann::json::array(), Dimension::length), Catch::Contains("expected a"));
}
