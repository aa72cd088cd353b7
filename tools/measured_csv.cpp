#include "measured_csv.hpp"

#include "scaleup/scaling.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>
#include <set>

namespace scaleup::cli {

namespace {

std::string trimmed(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return "";
  const auto last = s.find_last_not_of(" \t");
  return std::string(s.substr(first, last - first + 1));
}

std::vector<std::string> fields_of(std::string_view line) {
  std::vector<std::string> out;
  std::size_t at = 0;
  for (;;) {
    const std::size_t comma = line.find(',', at);
    out.push_back(trimmed(line.substr(at, comma == std::string_view::npos ? comma : comma - at)));
    if (comma == std::string_view::npos) return out;
    at = comma + 1;
  }
}

// Decimal digits, point, exponent and signs only: strtod would also read hex, "inf" and "nan".
bool is_decimal(const std::string& text) {
  return !text.empty() && text.find_first_not_of("0123456789.eE+-") == std::string::npos;
}

// Seconds per unit of each accepted time column.
const std::map<std::string, double> time_columns = {
    {"time_s", 1.0}, {"time_min", 60.0}, {"time_h", 3600.0}};
const std::set<std::string> sample_columns = {"position", "water_content_dry_basis",
                                              "water_content_wet_basis", "experiment"};
const std::set<std::string> rsd_columns = {"rsd", "rsd_std", "experiments"};
// Fig. 3's five sampling points, left to right.
const std::set<std::string> position_names = {"LL", "L", "C", "R", "RR"};

struct Reader {
  std::string file;
  long line = 0;
  std::map<std::string, std::size_t> column;

  [[noreturn]] void fail(const std::string& why) const {
    throw InputError(file + ": line " + std::to_string(line) + ": " + why);
  }
  [[noreturn]] void fail_at(const std::string& col, const std::string& value,
                            const std::string& why) const {
    fail("column " + col + " = \"" + input_excerpt(value, 40) + "\": " + why);
  }
  bool has(const std::string& col) const { return column.count(col) > 0; }
  double number(const std::vector<std::string>& f, const std::string& col) const {
    const std::string& text = f[column.at(col)];
    char* end = nullptr;
    errno = 0;
    const bool decimal = is_decimal(text);
    const double x = decimal ? std::strtod(text.c_str(), &end) : NAN;
    if (!decimal || *end != '\0' || errno == ERANGE || !std::isfinite(x))
      fail_at(col, text, "expected a finite number");
    if (x < 0.0) fail_at(col, text, "must not be negative");
    return x;
  }
};

struct Sample {
  double time_s;
  std::string experiment;
  double content;
};

std::string seconds_text(double s) {
  char b[48];
  std::snprintf(b, sizeof b, "%.6g s", s);
  return b;
}

// Per time: the RSD of each experiment's samples, then their mean and its uncertainty.
void points_from_samples(const std::vector<Sample>& rows, const std::string& file,
                         Measurements& m) {
  std::map<double, std::map<std::string, std::vector<double>>> by_time;
  for (const Sample& s : rows) by_time[s.time_s][s.experiment].push_back(s.content);
  for (const auto& [time, experiments] : by_time) {
    std::vector<double> rsds;
    int samples = 0;
    for (const auto& [name, contents] : experiments) {
      const std::string where =
          file + ": time " + seconds_text(time) +
          (name.empty() ? "" : ", experiment \"" + input_excerpt(name, 40) + "\"");
      if (contents.size() < 2) throw InputError(where + ": 1 sample; an RSD needs at least 2");
      double sum = 0;
      for (double c : contents) sum += c;
      if (!(sum > 0.0)) throw InputError(where + ": every content is 0; an RSD needs a mean > 0");
      rsds.push_back(rsd::relative_standard_deviation(contents));
      samples += static_cast<int>(contents.size());
    }
    rsd::RsdPoint p;
    p.time_s = time;
    if (rsds.size() == 1) {
      p.rsd = rsds[0];
      p.sigma = rsd::rsd_standard_error(rsds[0], static_cast<std::size_t>(samples));
    } else {
      const rsd::Moments mo = rsd::moments(rsds);
      p.rsd = mo.mean;
      p.sigma = mo.standard_deviation / std::sqrt(static_cast<double>(rsds.size()));
    }
    if (!(p.sigma > 0.0))
      throw InputError(
          file + ": time " + seconds_text(time) +
          ": the samples are all equal, so their RSD has no uncertainty to weigh it by");
    m.points.push_back(p);
    m.samples.push_back(samples);
    m.experiments.push_back(static_cast<int>(rsds.size()));
  }
}

// The header line: which columns, which layout. Sets r.column, m.layout, the column names.
void read_header(const std::vector<std::string>& f, Reader& r, Measurements& m) {
  std::string time_col;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const std::string& name = f[i];
    if (!time_columns.count(name) && !sample_columns.count(name) && !rsd_columns.count(name))
      r.fail("unknown column \"" + input_excerpt(name, 40) +
             "\" (expected time_s, time_min or "
             "time_h with position and water_content_dry_basis or water_content_wet_basis "
             "[, experiment], or with rsd and rsd_std [, experiments])");
    if (!r.column.emplace(name, i).second) r.fail("column " + name + " appears twice");
    if (time_columns.count(name)) {
      if (!time_col.empty()) r.fail("two time columns, " + time_col + " and " + name);
      time_col = name;
    }
  }
  if (time_col.empty()) r.fail("no time column (time_s, time_min or time_h)");
  const bool rsd_layout = r.has("rsd") || r.has("rsd_std") || r.has("experiments");
  const bool sample_layout = r.has("position") || r.has("water_content_dry_basis") ||
                             r.has("water_content_wet_basis") || r.has("experiment");
  if (rsd_layout && sample_layout)
    r.fail("columns of both layouts (samples: position, water_content_*; RSD: rsd, rsd_std)");
  if (rsd_layout && !(r.has("rsd") && r.has("rsd_std")))
    r.fail("an RSD table needs the columns rsd and rsd_std");
  if (!rsd_layout) {
    if (!r.has("position")) r.fail("a sample table needs the column position");
    const bool dry = r.has("water_content_dry_basis"), wet = r.has("water_content_wet_basis");
    if (dry == wet)
      r.fail("a sample table needs one of water_content_dry_basis and water_content_wet_basis");
    m.content_column = dry ? "water_content_dry_basis" : "water_content_wet_basis";
  }
  m.layout = rsd_layout ? Measurements::Layout::rsd : Measurements::Layout::samples;
  m.time_column = time_col;
}

// One row of an RSD table: its point, uncertainty rsd_std / sqrt(experiments).
void read_rsd_row(const std::vector<std::string>& f, double time_s, const Reader& r,
                  std::set<double>& times, Measurements& m) {
  if (!times.insert(time_s).second) r.fail("time " + seconds_text(time_s) + " appears twice");
  rsd::RsdPoint p;
  p.time_s = time_s;
  p.rsd = r.number(f, "rsd");
  const double sd = r.number(f, "rsd_std");
  if (!(sd > 0.0)) r.fail_at("rsd_std", f[r.column.at("rsd_std")], "must be > 0");
  double n = 1;
  if (r.has("experiments")) {
    n = r.number(f, "experiments");
    if (n < 1 || n > 1000 || n != std::floor(n))
      r.fail_at("experiments", f[r.column.at("experiments")], "expected a whole number 1-1000");
  }
  p.sigma = sd / std::sqrt(n);
  m.points.push_back(p);
  m.samples.push_back(0);
  m.experiments.push_back(static_cast<int>(n));
}

// One row of a sample table: its sample, the content in dry basis.
Sample read_sample_row(const std::vector<std::string>& f, double time_s, const Reader& r,
                       const Measurements& m) {
  const std::string& position = f[r.column.at("position")];
  if (!position_names.count(position)) {
    char* end_pos = nullptr;
    const double x = is_decimal(position) ? std::strtod(position.c_str(), &end_pos) : NAN;
    if (!is_decimal(position) || *end_pos != '\0' || !(x >= 0.0 && x <= 1.0))
      r.fail_at("position", position, "expected LL, L, C, R, RR or an axial fraction 0-1");
  }
  double c = r.number(f, m.content_column);
  if (m.content_column == "water_content_wet_basis") {
    if (!(c < 1.0))
      r.fail_at(m.content_column, f[r.column.at(m.content_column)], "must be below 1");
    c = c / (1.0 - c);
  }
  return {time_s, r.has("experiment") ? f[r.column.at("experiment")] : "", c};
}

void sort_by_time(Measurements& m) {
  std::vector<std::size_t> order(m.points.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return m.points[a].time_s < m.points[b].time_s; });
  const Measurements given = m;
  for (std::size_t i = 0; i < order.size(); ++i) {
    m.points[i] = given.points[order[i]];
    m.samples[i] = given.samples[order[i]];
    m.experiments[i] = given.experiments[order[i]];
  }
}

}  // namespace

Measurements parse_measurements(const std::string& text, const std::string& file) {
  Measurements m;
  Reader r;
  r.file = file;
  std::vector<Sample> samples;
  std::set<double> rsd_times;
  bool header = true;
  for (std::size_t at = 0; at <= text.size();) {
    std::size_t end = text.find('\n', at);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + at, end - at);
    at = end + 1;
    ++r.line;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::string content = trimmed(line);
    if (content.empty() || content[0] == '#') continue;
    const std::vector<std::string> f = fields_of(content);
    if (header) {
      read_header(f, r, m);
      header = false;
      continue;
    }
    if (f.size() != r.column.size())
      r.fail(std::to_string(f.size()) + " fields; the header has " +
             std::to_string(r.column.size()));
    if (++m.rows > max_measurement_rows)
      r.fail("more than " + std::to_string(max_measurement_rows) + " rows");
    const double time_s = r.number(f, m.time_column) * time_columns.at(m.time_column);
    if (m.layout == Measurements::Layout::rsd)
      read_rsd_row(f, time_s, r, rsd_times, m);
    else
      samples.push_back(read_sample_row(f, time_s, r, m));
  }
  if (header) throw InputError(file + ": no header line (the file holds no table)");
  if (m.layout == Measurements::Layout::samples) points_from_samples(samples, file, m);
  sort_by_time(m);
  if (m.points.size() < 2)
    throw InputError(file + ": " + std::to_string(m.points.size()) +
                     " time(s) measured; a fit needs at least 2");
  return m;
}

Measurements read_measurements(const std::string& path) {
  return parse_measurements(read_input_file(path), input_excerpt(path, 200));
}

}  // namespace scaleup::cli
