// Fuzz target: a proposal (lab and plant settings, stated groups), as `scaleup check` reads and
// compares it at the default 2 % tolerance. InputError is the refusal bad input must get; any
// other exception escapes and, like a crash or a sanitizer report, is a finding.
#include "scaleup/scaling.hpp"

#include <cstddef>
#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    scaleup::check_proposal(scaleup::parse_json_text(text, "fuzz"), 0.02);
  } catch (const scaleup::InputError&) {
  }
  return 0;
}
