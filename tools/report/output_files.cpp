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

void write_file_atomically(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path + ": cannot write");
    out << content;
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw std::runtime_error(path + ": write failed (disk full?)");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot rename into place: " + ec.message());
  }
}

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
