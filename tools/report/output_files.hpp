// Files a command writes: never half-written (temporary + rename), directories made on demand.
#pragma once

#include <string>
#include <string_view>

namespace scaleup::cli {

// Writes `content` to `path` through `path.tmp.<pid>` and an atomic rename.
void write_file_atomically(const std::string& path, const std::string& content);

// Creates `dir` (and parents) and checks that files can be made in it. A path the user cannot
// use (a regular file, a file on the way, no permission) is an InputError of one line,
// "--out = DIR: why", `option` naming where the path came from.
void make_directory(const std::string& dir, std::string_view option = "--out");

}  // namespace scaleup::cli
