// Fuzz target: the measured CSV of `scaleup calibrate` (tools/measured_csv.cpp), any bytes as the
// file's text. InputError is the refusal bad input must get; any other exception escapes and is a
// finding, and an accepted table must hold at least two points with finite, ordered times and
// uncertainties > 0.
#include "measured_csv.hpp"

#include "scaleup/scaling.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const scaleup::cli::Measurements m = scaleup::cli::parse_measurements(
        std::string(reinterpret_cast<const char*>(data), size), "fuzz.csv");
    if (m.points.size() < 2) std::abort();
    for (std::size_t i = 0; i < m.points.size(); ++i) {
      const auto& p = m.points[i];
      if (!std::isfinite(p.time_s) || !std::isfinite(p.rsd) || !(p.sigma > 0.0) ||
          !std::isfinite(p.sigma) || (i > 0 && !(p.time_s > m.points[i - 1].time_s)))
        std::abort();
    }
  } catch (const scaleup::InputError&) {
  }
  return 0;
}
