#include "output_files.hpp"

#include "scaleup/scaling.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace scaleup::cli {

void make_directory(const std::string& dir, std::string_view option) {
  namespace fs = std::filesystem;
  const std::string named = std::string(option) + " = " + dir + ": ";
  std::error_code ec;
  const fs::file_status status = fs::status(dir, ec);
  if (fs::exists(status)) {
    if (!fs::is_directory(status)) throw InputError(named + "exists and is not a directory");
  } else {
    // The nearest part of the path that exists says why it cannot be made, if it cannot.
    for (fs::path up = fs::path(dir).parent_path(); !up.empty(); up = up.parent_path()) {
      const fs::file_status s = fs::status(up, ec);
      if (!fs::exists(s)) {
        if (up == up.parent_path()) break;
        continue;
      }
      if (!fs::is_directory(s))
        throw InputError(named + up.string() + " is a file, not a directory");
      break;
    }
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir))
      throw InputError(named + "cannot create it (" +
                       (ec ? ec.message() : std::string("not a directory")) + ")");
  }
  // Refused now rather than after a run of hours, when its first output would be written.
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw InputError(named + "cannot write in it (" + std::strerror(errno) + ")");
}

}  // namespace scaleup::cli
