// Checkpoints of a run: the Simulation's own file plus the loop state and samples as JSON.
// nlohmann writes doubles with 17 significant digits, so every number reads back exactly.
// <prefix>.state.json is {"format":2,"checksum":"<FNV-1a 64 of the state text>","state":{...}}:
// the format and checksum are checked on the raw text before anything is parsed, so a damaged or
// foreign file is refused with InputError naming it and never reaches the JSON parser; the state
// is then read field by field with its type checked (issue 15).
#include "run_state.hpp"

#include "scaleup/scaling.hpp"

#include <cinttypes>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <type_traits>

namespace scaleup::verify {

namespace {

using nlohmann::json;

constexpr int state_format = 3;  // 1: the bare state object, before issue 15; 2: no fit errors

// Every field of dem::Observables, in declaration order. The structured binding stops the build
// when Observables gains a field that is not listed here, so that a checkpoint cannot drop one
// (restored samples once lost surface_fitted and judged another regime).
template <class O, class F>
void each_observable(O& o, F&& f) {
  auto& [angle, bend, angle_error, bend_error, speed, coordination, fill, slip, airborne, upper,
         energy, fitted, measured] = o;
  f(angle), f(bend), f(angle_error), f(bend_error), f(speed), f(coordination), f(fill), f(slip),
      f(airborne), f(upper), f(energy), f(fitted), f(measured);
}

// JSON has no NaN; an unmeasured number (NaN) becomes null and comes back as NaN.
json number_or_null(double x) { return std::isfinite(x) ? json(x) : json(); }
json optional_to(const std::optional<double>& x) { return x ? json(*x) : json(); }

json observables_to(const dem::Observables& o) {
  json a = json::array();
  each_observable(o, [&](const auto& x) {
    if constexpr (std::is_same_v<std::decay_t<decltype(x)>, bool>) a.push_back(x);
    else a.push_back(number_or_null(x));
  });
  return a;
}

json curve_to(const rsd::Curve& c) {
  const auto numbers = [](const std::vector<double>& v) {
    json a = json::array();
    for (double x : v) a.push_back(number_or_null(x));
    return a;
  };
  return {{"revolutions", numbers(c.revolutions)}, {"time_s", numbers(c.time_s)},
          {"rsd", numbers(c.rsd)}};
}

// Reads the state with every value's type checked; a failure names the file and the field.
struct StateReader {
  std::string file;

  [[noreturn]] void fail(const std::string& where, const char* why) const {
    throw InputError(file + ": damaged: " + (where.empty() ? "the state" : where) + " " + why);
  }
  const json& member(const json& j, const char* key, const std::string& where) const {
    if (!j.is_object()) fail(where, "is not an object");
    const auto it = j.find(key);
    if (it == j.end()) fail(where.empty() ? key : where + "." + key, "is missing");
    return *it;
  }
  const json& items(const json& j, std::size_t n, const std::string& where) const {
    if (!j.is_array() || (n > 0 && j.size() != n)) fail(where, "is not an array of its size");
    return j;
  }
  double number(const json& j, const std::string& where) const {
    if (j.is_null()) return std::numeric_limits<double>::quiet_NaN();
    if (!j.is_number()) fail(where, "is not a number");
    return j.get<double>();
  }
  long integer(const json& j, const std::string& where) const {
    if (!j.is_number_integer() || (j.is_number_unsigned() && j.get<std::uint64_t>() > LONG_MAX))
      fail(where, "is not an integer");
    return j.get<long>();
  }
  bool boolean(const json& j, const std::string& where) const {
    if (!j.is_boolean()) fail(where, "is not true or false");
    return j.get<bool>();
  }
  std::string text(const json& j, const std::string& where) const {
    if (!j.is_string()) fail(where, "is not a string");
    return j.get<std::string>();
  }
  std::optional<double> optional(const json& j, const std::string& where) const {
    return j.is_null() ? std::nullopt : std::optional<double>(number(j, where));
  }
  // Shortcuts for a member of an object.
  double number_at(const json& j, const char* key) const { return number(member(j, key, ""), key); }
  long integer_at(const json& j, const char* key) const { return integer(member(j, key, ""), key); }
  bool boolean_at(const json& j, const char* key) const { return boolean(member(j, key, ""), key); }

  dem::Observables observables(const json& j, const std::string& where) const {
    dem::Observables o{};
    std::size_t k = 0;
    std::size_t fields = 0;
    each_observable(o, [&](const auto&) { ++fields; });
    items(j, fields, where);
    each_observable(o, [&](auto& x) {
      const std::string at = where + "[" + std::to_string(k) + "]";
      if constexpr (std::is_same_v<std::decay_t<decltype(x)>, bool>) x = boolean(j[k], at);
      else x = number(j[k], at);
      ++k;
    });
    return o;
  }
  std::vector<double> numbers(const json& j, const std::string& where) const {
    items(j, 0, where);
    std::vector<double> v;
    for (std::size_t k = 0; k < j.size(); ++k)
      v.push_back(number(j[k], where + "[" + std::to_string(k) + "]"));
    return v;
  }
  rsd::Curve curve(const json& j, const std::string& where) const {
    rsd::Curve c;
    c.revolutions = numbers(member(j, "revolutions", where), where + ".revolutions");
    c.time_s = numbers(member(j, "time_s", where), where + ".time_s");
    c.rsd = numbers(member(j, "rsd", where), where + ".rsd");
    if (c.time_s.size() != c.rsd.size() || c.revolutions.size() != c.rsd.size())
      fail(where, "has arrays of different lengths");
    return c;
  }
};

std::string state_file(const std::string& prefix) { return prefix + ".state.json"; }

std::string checksum_hex(const std::string& text) {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016" PRIx64, dem::fnv1a64(text));
  return hex;
}

std::string wrap_state(const std::string& state_text) {
  return "{\"format\":" + std::to_string(state_format) + ",\"checksum\":\"" +
         checksum_hex(state_text) + "\",\"state\":" + state_text + "}\n";
}

// The state's own text, after its format and checksum are checked; InputError names the file.
std::string unwrap_state(const std::string& file, const std::string& bytes) {
  const std::string head = "{\"format\":";
  if (bytes.rfind(head, 0) != 0) {
    if (!bytes.empty() && bytes[0] == '{')
      throw InputError(file + ": run state format 1 (no format or checksum), this build reads " +
                       std::to_string(state_format) + " (written by an older scaleup)");
    throw InputError(file + ": not a scaleup run state (it does not begin with " + head + ")");
  }
  std::size_t at = head.size(), digits = 0;
  long format = 0;
  while (at < bytes.size() && digits < 9 && bytes[at] >= '0' && bytes[at] <= '9')
    format = format * 10 + (bytes[at++] - '0'), ++digits;
  if (digits == 0) throw InputError(file + ": not a scaleup run state (no format number)");
  if (format != state_format)
    throw InputError(file + ": run state format " + std::to_string(format) +
                     ", this build reads " + std::to_string(state_format));
  const std::string mid = ",\"checksum\":\"", tail = "\",\"state\":";
  const std::size_t body = at + mid.size() + 16 + tail.size();
  if (bytes.size() < body + 2 || bytes.compare(at, mid.size(), mid) != 0 ||
      bytes.compare(at + mid.size() + 16, tail.size(), tail) != 0)
    throw InputError(file + ": truncated or damaged header (" + std::to_string(bytes.size()) +
                     " bytes)");
  const std::string stored = bytes.substr(at + mid.size(), 16);
  std::size_t end = bytes.size();
  if (bytes[end - 1] == '\n') --end;
  if (end <= body || bytes[end - 1] != '}')
    throw InputError(file + ": truncated at byte " + std::to_string(bytes.size()) +
                     " (the state does not end with \"}\")");
  std::string text = bytes.substr(body, end - 1 - body);
  if (checksum_hex(text) != stored) throw InputError(file + ": checksum mismatch (file damaged)");
  return text;
}

std::string read_text(const std::string& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw InputError(file + ": missing or not a regular file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file + ": cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return std::move(text).str();
}

// The state's JSON, after its format and checksum, and the .sim file it names.
json parse_state(const StateReader& r) {
  const json j = json::parse(unwrap_state(r.file, read_text(r.file)), nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw InputError(r.file + ": damaged: not a JSON object");
  return j;
}

std::filesystem::path simulation_path(const StateReader& r, const json& j,
                                      const std::string& prefix) {
  const std::string name = r.text(r.member(j, "simulation", ""), "simulation");
  if (name.empty() || name.find('/') != std::string::npos)
    r.fail("simulation", "is not a file name");
  return std::filesystem::path(prefix).parent_path() / name;
}

// The .sim file an existing state names, or "" when there is none or it is unreadable (a
// damaged state is reported on resume, not here).
std::string previous_simulation(const std::string& prefix) {
  try {
    const StateReader r{state_file(prefix)};
    return simulation_path(r, parse_state(r), prefix).filename().string();
  } catch (const std::exception&) {
    return "";
  }
}

json state_json(const std::string& sim_file, const dem::Simulation& sim, const LoopState& st) {
  json j;
  j["simulation"] = sim_file;
  j["steps"] = sim.steps();
  j["settled"] = st.settled;
  j["settle_steps"] = st.settle_steps;
  j["settle_time_s"] = st.settle_time_s;
  j["loop"] = {st.done, st.sample_k, st.next_sample, st.dump_k, st.next_dump, st.chunk};
  j["spray_was_finished"] = st.spray_was_finished;
  j["step_wall_s"] = st.step_wall_s;
  j["earlier_wall_s"] = st.earlier_wall_s;
  j["settled_bed"] = observables_to(st.settled_bed);
  json rows = json::array();
  for (const TimeseriesRow& r : st.result.rows)
    rows.push_back({r.time_s, r.revolutions, observables_to(r.observed)});
  j["rows"] = rows;
  j["snapshots"] = st.result.snapshots;
  const LiquidSeries& l = st.result.liquid;
  json lrows = json::array();
  for (const LiquidRow& r : l.rows)
    lrows.push_back({r.time_s, r.revolutions, optional_to(r.rsd_all),
                     optional_to(r.rsd_experiment), optional_to(r.rsd_axial_bins),
                     number_or_null(r.mean_content), number_or_null(r.mean_pore_filling)});
  j["liquid"] = {{"rows", lrows},
                 {"all", curve_to(l.all)},
                 {"experiment", curve_to(l.experiment)},
                 {"axial_bins", curve_to(l.axial_bins)},
                 {"experiment_every_s", l.experiment_every_s},
                 {"next_experiment_s", l.next_experiment_s}};
  return j;
}

void read_samples(const StateReader& r, const json& j, LoopState& st) {
  st.settled_bed = r.observables(r.member(j, "settled_bed", ""), "settled_bed");
  const json& rows = r.items(r.member(j, "rows", ""), 0, "rows");
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const std::string at = "rows[" + std::to_string(k) + "]";
    const json& row = r.items(rows[k], 3, at);
    st.result.rows.push_back({r.number(row[0], at + "[0]"), r.number(row[1], at + "[1]"),
                              r.observables(row[2], at + "[2]")});
  }
  const json& snapshots = r.items(r.member(j, "snapshots", ""), 0, "snapshots");
  for (std::size_t k = 0; k < snapshots.size(); ++k)
    st.result.snapshots.push_back(r.text(snapshots[k], "snapshots[" + std::to_string(k) + "]"));
  const json& l = r.member(j, "liquid", "");
  LiquidSeries& series = st.result.liquid;
  const json& lrows = r.items(r.member(l, "rows", "liquid"), 0, "liquid.rows");
  for (std::size_t k = 0; k < lrows.size(); ++k) {
    const std::string at = "liquid.rows[" + std::to_string(k) + "]";
    const json& row = r.items(lrows[k], 7, at);
    const auto name = [&](std::size_t i) { return at + "[" + std::to_string(i) + "]"; };
    const auto n = [&](std::size_t i) { return r.number(row[i], name(i)); };
    const auto opt = [&](std::size_t i) { return r.optional(row[i], name(i)); };
    series.rows.push_back({n(0), n(1), opt(2), opt(3), opt(4), n(5), n(6)});
  }
  series.all = r.curve(r.member(l, "all", "liquid"), "liquid.all");
  series.experiment = r.curve(r.member(l, "experiment", "liquid"), "liquid.experiment");
  series.axial_bins = r.curve(r.member(l, "axial_bins", "liquid"), "liquid.axial_bins");
  const std::string every = "liquid.experiment_every_s", next = "liquid.next_experiment_s";
  series.experiment_every_s = r.number(r.member(l, "experiment_every_s", "liquid"), every);
  series.next_experiment_s = r.number(r.member(l, "next_experiment_s", "liquid"), next);
}

}  // namespace

void check_run_state(const std::string& prefix) {
  const StateReader r{state_file(prefix)};
  const std::string sim = simulation_path(r, parse_state(r), prefix).string();
  dem::read_checkpoint_header(read_text(sim), sim);
}

void save_run_state(const std::string& prefix, const dem::Simulation& sim, const LoopState& st) {
  const std::string sim_file = prefix + "." + std::to_string(sim.steps()) + ".sim";
  const std::string previous = previous_simulation(prefix);
  sim.save_checkpoint(sim_file);
  const std::string name = std::filesystem::path(sim_file).filename().string();
  write_file_atomically(state_file(prefix), wrap_state(state_json(name, sim, st).dump()));
  if (!previous.empty() && previous != name) {
    std::error_code ec;
    std::filesystem::remove(std::filesystem::path(prefix).parent_path() / previous, ec);
  }
}

bool run_state_exists(const std::string& prefix) {
  return std::filesystem::exists(state_file(prefix));
}

dem::Simulation load_run_state(const std::string& prefix, const dem::Scene& scene,
                               LoopState& st) {
  const StateReader r{state_file(prefix)};
  const json j = parse_state(r);
  const std::filesystem::path sim_path = simulation_path(r, j, prefix);
  dem::Simulation sim = dem::Simulation::load_checkpoint(scene, sim_path.string());
  if (sim.steps() != r.integer_at(j, "steps"))
    throw InputError(r.file + ": names step " + std::to_string(r.integer_at(j, "steps")) + " but " +
                     sim_path.string() + " holds step " + std::to_string(sim.steps()) +
                     " (mismatched pair)");
  st.settled = r.boolean_at(j, "settled");
  st.settle_steps = r.integer_at(j, "settle_steps");
  st.settle_time_s = r.number_at(j, "settle_time_s");
  const json& loop = r.items(r.member(j, "loop", ""), 6, "loop");
  long* const fields[] = {&st.done, &st.sample_k, &st.next_sample, &st.dump_k, &st.next_dump,
                          &st.chunk};
  for (std::size_t k = 0; k < 6; ++k)
    *fields[k] = r.integer(loop[k], "loop[" + std::to_string(k) + "]");
  if (st.chunk < 1) r.fail("loop[5]", "is not a positive chunk");
  st.spray_was_finished = r.boolean_at(j, "spray_was_finished");
  st.step_wall_s = r.number_at(j, "step_wall_s");
  st.earlier_wall_s = r.number_at(j, "earlier_wall_s");
  read_samples(r, j, st);
  if (st.result.rows.empty()) r.fail("rows", "is empty (the settled bed is always sampled)");
  return sim;
}

}  // namespace scaleup::verify
