// Files a command writes: never half-written (temporary + rename), directories made on demand.
#pragma once

#include "scaleup/scaling.hpp"

#include <string>
#include <string_view>

namespace scaleup::cli {

// Files themselves are written by scaleup::write_file_atomically (scaling.hpp).
using scaleup::write_file_atomically;

// Creates `dir` (and parents) and checks that files can be made in it. A path the user cannot
// use (a regular file, a file on the way, no permission) is an InputError of one line,
// "--out = DIR: why", `option` naming where the path came from.
void make_directory(const std::string& dir, std::string_view option = "--out");

}  // namespace scaleup::cli
