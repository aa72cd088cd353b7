// Fuzz target: a lab case (issue #2's format), as `scaleup design` reads it. InputError is the
// refusal bad input must get; any other exception escapes and, like a crash or a sanitizer
// report, is a finding.
#include "scaleup/scaling.hpp"

#include <cstddef>
#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    scaleup::read_drum_setting(scaleup::parse_json_text(text, "fuzz"));
  } catch (const scaleup::InputError&) {
  }
  return 0;
}
