// Readable output of `scaleup design` and `scaleup check`.
#pragma once

#include "scaleup/scaling.hpp"

#include <string>
#include <string_view>

namespace scaleup::cli {

std::string design_text(const Design& design, const std::string& lab_file);
std::string check_text(const CheckReport& report, const std::string& proposal_file);

}  // namespace scaleup::cli
