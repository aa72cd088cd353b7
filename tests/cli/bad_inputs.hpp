// The bad-input corpus of issue 15: each case one hostile input to one subcommand, and the
// contract every case must meet: exit 2, one line on stderr that starts "scaleup: error: " and
// names the key or option, nothing on stdout, and the case's directory exactly as it was (no
// output folder, no partial file, nothing removed).
#pragma once

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cli/cli_run.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace scaleup::testing::bad_inputs {

namespace fs = std::filesystem;
using namespace scaleup::testing::cli;

// The case's input file: a shipped file from data/experiments with the value at `key` replaced
// by `raw`, written verbatim so that the file holds exactly what a user could type (4294967298,
// a duplicate key, bytes that are not UTF-8); without a base, `raw` is the whole file.
struct Input {
  std::string base, key, raw;
};
inline const std::string erase_key = "\x01erase";  // `raw` that removes the key instead

struct Case {
  std::string name;
  // {in}: the written input; {out}: a path that does not exist; {dir}: the case's folder, which
  // is also the working directory; {data}: data/experiments.
  std::vector<std::string> args;
  std::string names;  // what the message must contain: the key path or the option
  Input input{};
  std::function<void(const fs::path& dir)> setup{};  // files the case needs beside its input
};

// Printable and short, for messages about a run that echoed something huge or binary.
inline std::string shown(const std::string& s, std::size_t most = 300) {
  std::string out;
  for (char c : s.substr(0, most)) out += (c >= 0x20 && c < 0x7f) || c == '\n' ? c : '?';
  return s.size() > most ? out + "...(" + std::to_string(s.size()) + " bytes)" : out;
}

// "design --scale 0": a case's name from its command and options.
inline std::string listed(std::string what, const std::vector<std::string>& options) {
  for (const std::string& o : options) {
    what += ' ';  // two steps: GCC 12 warns on " " + string (-Wrestrict)
    what += shown(o, 30);
  }
  return what;
}

// How a case's replaced value reads in its name.
inline std::string value_name(const std::string& raw) {
  return raw == erase_key ? std::string("(removed)") : shown(raw, 30);
}

inline Case with_setup(Case c, std::function<void(const fs::path& dir)> setup) {
  c.setup = std::move(setup);
  return c;
}

inline std::string data_dir() { return SCALEUP_DATA_DIR; }

// "[[[...]]]" or {"a": {"a": ...}}: deep enough to overflow any recursive reader's stack.
inline std::string deep_array(int depth = 60000) {
  return std::string(depth, '[') + std::string(depth, ']');
}
inline std::string deep_object(int depth = 60000) {
  std::string s;
  for (int i = 0; i < depth; ++i) s += "{\"a\":";
  return s + "1" + std::string(depth, '}');
}

// "a.b[2].c" as JSON pointer steps.
inline nlohmann::json& at_path(nlohmann::json& j, const std::string& key, bool parent) {
  std::vector<std::string> steps;
  std::string step;
  for (char c : key) {
    if (c == '.' || c == '[' || c == ']') {
      if (!step.empty()) steps.push_back(step);
      step.clear();
    } else {
      step += c;
    }
  }
  if (!step.empty()) steps.push_back(step);
  nlohmann::json* at = &j;
  for (std::size_t i = 0; i + (parent ? 1 : 0) < steps.size(); ++i) {
    const std::string& s = steps[i];
    at = at->is_array() ? &(*at)[std::stoul(s)] : &(*at)[s];
  }
  return *at;
}
inline std::string last_step(const std::string& key) {
  const std::size_t dot = key.find_last_of('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

inline std::string input_text(const Input& in) {
  if (in.base.empty()) return in.raw;
  std::ifstream file(data_dir() + "/" + in.base);
  nlohmann::json j = nlohmann::json::parse(file);
  if (in.raw == erase_key) {
    at_path(j, in.key, true).erase(last_step(in.key));
    return j.dump(2);
  }
  const std::string marker = "@@bad-input@@";
  at_path(j, in.key, false) = marker;
  std::string text = j.dump(2);
  const std::string quoted_marker = "\"" + marker + "\"";
  text.replace(text.find(quoted_marker), quoted_marker.size(), in.raw);
  return text;
}

inline std::string substituted(std::string arg, const fs::path& dir) {
  const std::map<std::string, std::string> slots = {{"{in}", (dir / "input.json").string()},
                                                    {"{out}", (dir / "out").string()},
                                                    {"{dir}", dir.string()},
                                                    {"{data}", data_dir()}};
  for (const auto& [slot, value] : slots)
    for (std::size_t at; (at = arg.find(slot)) != std::string::npos;)
      arg.replace(at, slot.size(), value);
  return arg;
}

// Every entry under `dir` with its type and size: equal before and after means the run left
// nothing behind and took nothing away.
inline std::map<std::string, std::string> listing(const fs::path& dir) {
  std::map<std::string, std::string> entries;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const fs::file_status st = e.symlink_status();
    std::string what = fs::is_directory(st) ? "dir" : fs::is_regular_file(st) ? "file" : "other";
    if (fs::is_regular_file(st)) (what += ' ') += std::to_string(e.file_size());
    entries[fs::relative(e.path(), dir).string()] = what;
  }
  return entries;
}

// A run that does not stop within this many seconds is a hang (a FIFO read, a simulation that
// should have been refused): bad input is refused before any work starts.
inline constexpr int run_limit_s = 10;

// One line per case in $SCALEUP_CORPUS_REPORT, failures first in each line, so that whoever
// fixes a reader can read every message the corpus produced.
inline void report_case(const Case& c, const Run& r, bool ok, bool files_same) {
  const char* path = std::getenv("SCALEUP_CORPUS_REPORT");
  if (!path) return;
  const auto one_line = [](std::string text) {
    for (std::size_t at; (at = text.find('\n')) != std::string::npos;) text.replace(at, 1, "\\n");
    return text;
  };
  std::ofstream(path, std::ios::app)
      << (ok ? "ok" : "FAIL") << "\t" << c.name << "\t" << c.names << "\texit " << r.exit_code
      << "\t" << (files_same ? "" : "files left/changed\t")
      << "stderr: " << one_line(shown(r.err, 240)) << "\tstdout: " << one_line(shown(r.out, 80))
      << "\n";
}

inline void check_case(const Case& c, const std::string& group) {
  const fs::path dir = fresh("bad_inputs_" + group, "case");
  fs::create_directories(dir);
  if (!c.input.base.empty() || !c.input.raw.empty())
    std::ofstream(dir / "input.json", std::ios::binary) << input_text(c.input);
  if (c.setup) c.setup(dir);
  std::vector<std::string> args;
  std::string line;
  for (const std::string& a : c.args) {
    args.push_back(substituted(a, dir));
    line += shown(args.back(), 80) + " ";
  }
  const auto before = listing(dir);
  const std::string stem = dir.string() + ".log";
  std::string command = "cd " + quoted(dir.string()) + " && OMP_WAIT_POLICY=passive timeout -k 5 " +
                        std::to_string(run_limit_s) + " " + quoted(SCALEUP_EXE);
  for (const std::string& a : args) {
    command += ' ';
    command += quoted(a);
  }
  command += " </dev/null >" + quoted(stem + ".out") + " 2>" + quoted(stem + ".err");
  const int status = std::system(command.c_str());
  const Run r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(stem + ".out"),
              slurp(stem + ".err")};
  const bool files_same = listing(dir) == before;
  const bool ok = r.exit_code == 2 && r.out.empty() && r.err.rfind("scaleup: error: ", 0) == 0 &&
                  std::count(r.err.begin(), r.err.end(), '\n') == 1 && r.err.back() == '\n' &&
                  r.err.find(c.names) != std::string::npos && r.err.size() <= 1000 && files_same;
  report_case(c, r, ok, files_same);
  INFO("scaleup " << line << "\nexit " << r.exit_code << (r.exit_code == 124 ? " (timed out)" : "")
                  << "\nstderr: " << shown(r.err) << "\nstdout: " << shown(r.out));
  CHECK(r.exit_code == 2);
  CHECK(r.out.empty());
  CHECK_THAT(r.err, Catch::StartsWith("scaleup: error: "));
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  CHECK_THAT(r.err, Catch::Contains(c.names));
  CHECK(r.err.size() <= 1000);  // a bounded excerpt of the value, never all of it
  CHECK(files_same);
}

// One section per case: a failing case names itself and the others still run.
inline void run_corpus(const std::vector<Case>& cases, const std::string& group) {
  for (std::size_t i = 0; i < cases.size(); ++i)
    DYNAMIC_SECTION("#" << i << " " << cases[i].name) { check_case(cases[i], group); }
}

// ----------------------------------------------------------------------------- setups

inline void make_fifo(const fs::path& dir) { ::mkfifo((dir / "input.fifo").c_str(), 0600); }
inline void make_file(const fs::path& dir) { std::ofstream(dir / "existing.txt") << "keep\n"; }
inline void make_subdir(const fs::path& dir) { fs::create_directories(dir / "adir"); }
inline void make_empty(const fs::path& dir) { std::ofstream(dir / "empty.json"); }
// Larger than any input may be (16 MiB), and valid JSON apart from that.
inline void make_huge(const fs::path& dir) {
  std::ofstream f(dir / "huge.json");
  f << "{\"source\": \"" << std::string(17u << 20, 'x') << "\"}";
}

}  // namespace scaleup::testing::bad_inputs
