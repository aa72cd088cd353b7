// Fuzz target: one quantity with its unit ("20 cm", "3 L/h"), a JSON string as a reader gets it.
// The first byte picks the Dimension, the rest is the string (any bytes, not only UTF-8: a file's
// string can hold anything the JSON parser lets through, and error messages show it). InputError
// is the refusal bad input must get; any other exception escapes and is a finding.
#include "scaleup/scaling.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  // pressure is the last enumerator of scaleup::Dimension.
  constexpr int dimensions = static_cast<int>(scaleup::Dimension::pressure) + 1;
  const auto dimension = static_cast<scaleup::Dimension>(data[0] % dimensions);
  const nlohmann::json value(std::string(reinterpret_cast<const char*>(data) + 1, size - 1));
  try {
    scaleup::parse_quantity(value, dimension, "fuzz");
  } catch (const scaleup::InputError&) {
  }
  return 0;
}
