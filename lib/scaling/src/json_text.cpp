// Reading JSON input text (issue 15): bounded in size and depth, duplicate keys refused, regular
// files only, so that no input can exhaust the stack or memory, hang on a pipe, or be read as
// something other than what the user wrote.
#include "scaleup/scaling.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

namespace scaleup {
namespace {

// Where the parser is, for messages: one frame per open object or array.
struct Frame {
  bool object;
  std::set<std::string, std::less<>> keys;  // objects: the keys seen so far
  std::string key;                          // objects: the key being read
  std::size_t index = 0;                    // arrays: the element being read
};

std::string path_of(const std::vector<Frame>& frames) {
  std::string path;
  for (const Frame& f : frames) {
    if (path.size() > 60) return path + "... (" + std::to_string(frames.size()) + " levels)";
    if (f.object && !f.key.empty()) path += (path.empty() ? "" : ".") + f.key;
    if (!f.object) path += "[" + std::to_string(f.index) + "]";
  }
  return path.empty() ? "input" : path;
}

std::string excerpt(std::string_view s, std::size_t most = 40) { return input_excerpt(s, most); }

std::string one_line(std::string what) {
  for (char& c : what)
    if (c == '\n' || c == '\r') c = ' ';
  if (what.size() > 200) what = what.substr(0, 197) + "...";
  return what;
}

}  // namespace

nlohmann::json parse_json_text(std::string_view text, const std::string& origin) {
  if (text.size() > max_input_bytes)
    throw InputError(origin + ": " + std::to_string(text.size()) + " bytes; inputs are at most " +
                     std::to_string(max_input_bytes) + " bytes");
  std::vector<Frame> frames;
  // A value is complete: the array holding it moves to its next element.
  const auto completed = [&frames] {
    if (!frames.empty() && !frames.back().object) ++frames.back().index;
  };
  using Event = nlohmann::json::parse_event_t;
  const auto on_event = [&](int, Event event, nlohmann::json& parsed) {
    switch (event) {
      case Event::object_start:
      case Event::array_start:
        if (frames.size() >= max_input_depth)
          throw InputError(origin + ": " + path_of(frames) + ": nested deeper than " +
                           std::to_string(max_input_depth) + " levels");
        frames.push_back(Frame{event == Event::object_start, {}, {}, 0});
        break;
      case Event::key: {
        Frame& f = frames.back();
        const std::string& key = parsed.get_ref<const std::string&>();
        if (!f.keys.insert(key).second) {
          f.key = excerpt(key);
          throw InputError(origin + ": " + path_of(frames) +
                           ": given twice (each key at most once)");
        }
        f.key = key;
        break;
      }
      case Event::object_end:
      case Event::array_end:
        frames.pop_back();
        completed();
        break;
      case Event::value: completed(); break;
    }
    return true;
  };
  try {
    return nlohmann::json::parse(text.begin(), text.end(), on_event);
  } catch (const nlohmann::json::exception& e) {
    // parse_error, and out_of_range for a number like 1e999 that overflows a double.
    throw InputError(origin + ": not valid JSON at " + path_of(frames) + ": " + one_line(e.what()));
  }
}

std::string read_input_file(const std::string& path) {
  const std::string shown = excerpt(path, 200);
  // O_NONBLOCK: opening a FIFO must not wait for a writer; it is refused below.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw InputError(shown + ": cannot open the file (" + std::strerror(errno) + ")");
  struct stat st {};
  std::string text;
  const auto refuse = [&](const std::string& why) {
    ::close(fd);
    throw InputError(shown + ": " + why);
  };
  if (::fstat(fd, &st) != 0) refuse("cannot read the file");
  if (!S_ISREG(st.st_mode))
    refuse(S_ISDIR(st.st_mode) ? "a directory, not a file" : "not a regular file");
  if (static_cast<unsigned long long>(st.st_size) > max_input_bytes)
    refuse(std::to_string(st.st_size) + " bytes; inputs are at most " +
           std::to_string(max_input_bytes) + " bytes");
  text.resize(static_cast<std::size_t>(st.st_size));
  std::size_t got = 0;
  while (got < text.size()) {
    const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    got += static_cast<std::size_t>(n);
  }
  ::close(fd);
  text.resize(got);
  return text;
}

void write_file_atomically(const std::string& path, std::string_view content) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path + ": cannot write");
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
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

nlohmann::json read_json_file(const std::string& path) {
  const std::string shown = excerpt(path, 200);
  nlohmann::json value = parse_json_text(read_input_file(path), shown);
  // Every input file of scaleup is one object; say so with the file's name rather than "input".
  if (!value.is_object())
    throw InputError(shown + ": expected a JSON object at the top, not " + show_value(value));
  return value;
}

std::string input_excerpt(std::string_view text, std::size_t most_chars) {
  // Printable ASCII only: a message is one line, and valid UTF-8 whatever the input held.
  std::string out;
  for (char c : text.substr(0, most_chars)) out += (c >= 0x20 && c < 0x7f) ? c : '?';
  if (text.size() > most_chars) out += "...";
  return out;
}

std::string show_value(const nlohmann::json& value) {
  // Never dump() a container: it recurses over the whole value, however deep.
  if (value.is_object()) return "{... " + std::to_string(value.size()) + " keys}";
  if (value.is_array()) return "[... " + std::to_string(value.size()) + " items]";
  if (value.is_string()) {
    std::string quoted(1, '"');  // built in place: GCC 12 warns on "\"" + string (-Wrestrict)
    quoted += excerpt(value.get_ref<const std::string&>());
    return quoted += '"';
  }
  return value.dump();
}

}  // namespace scaleup
