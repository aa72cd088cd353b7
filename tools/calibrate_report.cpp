#include "calibrate_report.hpp"

#include "output_files.hpp"
#include "scaleup/verify.hpp"
#include "svg_plot.hpp"
#include "run_progress.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace scaleup::cli {

using verify::require_finite;

namespace {

using nlohmann::json;

json points_json(const std::vector<rsd::RsdPoint>& points) {
  json out = json::array();
  for (const rsd::RsdPoint& p : points)
    out.push_back({{"time_s", p.time_s}, {"rsd", p.rsd}, {"sigma", p.sigma}});
  return out;
}

json measured_json(const Measurements& m, const json& context) {
  json points = points_json(m.points);
  for (std::size_t k = 0; k < points.size(); ++k) {
    points[k]["experiments"] = m.experiments[k];
    if (m.layout == Measurements::Layout::samples) points[k]["samples"] = m.samples[k];
  }
  return {{"file", context.value("measured_file", "")},
          {"layout", m.layout == Measurements::Layout::samples ? "samples" : "rsd"},
          {"time_column", m.time_column},
          {"content_column", m.content_column},
          {"rows", m.rows},
          {"points", points}};
}

json residuals_json(const Measurements& m, const CurveAt& best) {
  json out = json::array();
  for (std::size_t k = 0; k < m.points.size(); ++k) {
    const rsd::RsdPoint &a = m.points[k], &b = best.model[k];
    const double sigma = std::sqrt(a.sigma * a.sigma + b.sigma * b.sigma);
    out.push_back({{"time_s", a.time_s},
                   {"measured", a.rsd},
                   {"model", b.rsd},
                   {"sigma_measured", a.sigma},
                   {"sigma_model", b.sigma},
                   {"normalised", (a.rsd - b.rsd) / sigma}});
  }
  return out;
}

json recording_json(const Recording& r) {
  return {{"file", r.path},
          {"particles", r.particles},
          {"wall_time_s", r.wall_s},
          {"reused", r.reused},
          {"spray_start_rotation_s", r.spray_start_rotation_s},
          {"run_end_rotation_s", r.run_end_rotation_s},
          {"steady_flow_detected", r.status.steady_detected},
          {"recorded_steps", r.status.recorded_steps},
          {"recording_mib", r.status.recording_mib},
          {"why",
           "the spray starts after the replay has begun, so the recorded state holds no "
           "liquid and every kappa is replayed from the same flow"}};
}

}  // namespace

json calibration_json(const CalibrationResult& r, const Measurements& m, const FitSettings& fit,
                      const std::vector<Recording>& recs, const json& context) {
  const rsd::ProfileFit& p = r.profile;
  json j;
  j["finding"] = p.finding;
  j["identifiable"] = p.identifiable;
  j["kappa"] = p.identifiable ? json(p.best) : json();
  j["interval_95"] = {p.low, p.high};
  j["interval_open"] = {{"low", p.low_open}, {"high", p.high_open}};
  j["transfer"] = context.at("transfer");
  j["applies"] = p.identifiable
                     ? json{{"transfer_coefficient", p.best}, {"transfer", context.at("transfer")}}
                     : json();
  j["warnings"] = json::array();
  if (p.reduced_chi2 > 2.0) {
    char w[400];
    std::snprintf(
        w, sizeof w,
        "the simulated curve misses the data by more than their errors allow (reduced "
        "chi^2 %.3g > 2): the measured drum's flow differs from the recorded ones by more "
        "than the fillings' spread shows, and the interval is then too narrow (README, "
        "calibrate)",
        p.reduced_chi2);
    j["warnings"].push_back(w);
  }
  j["fit"] = {{"chi2_min", p.chi2_min},
              {"degrees_of_freedom", p.degrees_of_freedom},
              {"reduced_chi2", p.reduced_chi2},
              {"threshold", p.threshold},
              {"method",
               "generalised least squares of the RSD at the measured times, errors "
               "correlated between times as the fillings' curves are (shrunk); 95 % "
               "profile-likelihood interval on a Steffen spline of chi^2 in log10 kappa: "
               "chi^2 <= min + 3.84, or min + F(1, n - 1; 0.95) s^2 when the reduced "
               "chi^2 s^2 exceeds 1"}};
  json profile = json::array();
  for (const Candidate& c : r.candidates)
    profile.push_back({{"kappa", c.kappa},
                       {"chi2", c.diverged ? json() : json(c.chi2)},
                       {"diverged", c.diverged},
                       {"wall_time_s", c.wall_s},
                       {"model", points_json(c.model)}});
  j["profile"] = profile;
  j["measured"] = measured_json(m, context);
  j["residuals"] = residuals_json(m, r.curves.at(0));
  json curves = json::array();
  const char* roles[] = {"best", "interval low", "interval high"};
  for (std::size_t c = 0; c < r.curves.size(); ++c)
    curves.push_back({{"role", roles[std::min<std::size_t>(c, 2)]},
                      {"kappa", r.curves[c].kappa},
                      {"time_s", r.curves[c].time_s},
                      {"rsd", r.curves[c].rsd}});
  j["curves"] = curves;
  j["settings"] = {{"grid_kappas", fit.kappas},
                   {"droplet_seeds", fit.droplet_seeds},
                   {"instants", fit.instants},
                   {"instant_spacing_rev", fit.instant_spacing_rev}};
  j["recordings"] = json::array();
  double recording_s = 0;
  bool reused = true;
  for (const Recording& rec : recs) {
    j["recordings"].push_back(recording_json(rec));
    recording_s += rec.wall_s;
    reused = reused && rec.reused;
  }
  for (const char* key : {"lab_case_file", "lab_case", "fidelity", "scene", "seed"})
    j[key] = context.at(key);
  j["timings"] = {{"recording_s", recording_s},
                  {"recordings_reused", reused},
                  {"particles", recs.front().particles},
                  {"fit_s", r.fit_wall_s},
                  {"evaluations", r.evaluations},
                  {"seconds_per_evaluation", r.fit_wall_s / std::max(1, r.evaluations)},
                  {"wall_time_s", r.wall_s}};
  j["versions"] = {{"scaleup", context.at("version")}};
  require_finite(j, "calibration.json");
  return j;
}

std::string calibration_text(const json& c) {
  char line[400];
  std::string out = "scaleup calibrate: " + c["lab_case_file"].get<std::string>() + " against " +
                    c["measured"]["file"].get<std::string>() + "\n\n  " +
                    c["finding"].get<std::string>() + " (transfer " +
                    c["transfer"].get<std::string>() + ")\n";
  for (const json& w : c["warnings"]) out += "  warning: " + w.get<std::string>() + "\n";
  if (c.contains("transfer_modes") && c["transfer_modes"].size() > 1)
    for (const json& m : c["transfer_modes"]) {
      char mode[400];
      std::snprintf(mode, sizeof mode, "  %s %s: %s (chi^2 min %.3g)\n",
                    m["chosen"].get<bool>() ? "kept   " : "not kept",
                    m["transfer"].get<std::string>().c_str(),
                    m["finding"].get<std::string>().c_str(), m["chi2_min"].get<double>());
      out += mode;
    }
  std::snprintf(line, sizeof line,
                "  fit: chi^2 %.3g for %d degrees of freedom (reduced %.3g)\n\n"
                "  %10s  %10s\n",
                c["fit"]["chi2_min"].get<double>(), c["fit"]["degrees_of_freedom"].get<int>(),
                c["fit"]["reduced_chi2"].get<double>(), "kappa", "chi^2");
  out += line;
  for (const json& p : c["profile"]) {
    if (p["diverged"].get<bool>())
      std::snprintf(line, sizeof line, "  %10.4g  %10s\n", p["kappa"].get<double>(), "diverges");
    else
      std::snprintf(line, sizeof line, "  %10.4g  %10.4g\n", p["kappa"].get<double>(),
                    p["chi2"].get<double>());
    out += line;
  }
  out +=
      "\n  residuals at the best kappa (time, measured, simulated, (measured - simulated) / "
      "sigma):\n";
  for (const json& r : c["residuals"]) {
    std::snprintf(line, sizeof line, "  %8.1f min  %7.4f  %7.4f  %+6.2f\n",
                  r["time_s"].get<double>() / 60.0, r["measured"].get<double>(),
                  r["model"].get<double>(), r["normalised"].get<double>());
    out += line;
  }
  const json& t = c["timings"];
  std::snprintf(line, sizeof line,
                "\n  recordings %s (%ld particles, core time), fit %s: %d replays, %.3g s each\n",
                t["recordings_reused"].get<bool>()
                    ? "reused"
                    : duration_text(t["recording_s"].get<double>()).c_str(),
                t["particles"].get<long>(), duration_text(t["fit_s"].get<double>()).c_str(),
                t["evaluations"].get<int>(), t["seconds_per_evaluation"].get<double>());
  return out + line;
}

namespace {

report::Plot calibration_plot(const CalibrationResult& r, const Measurements& m) {
  report::Plot plot;
  char title[160];
  if (r.profile.identifiable && !r.profile.low_open && !r.profile.high_open)
    std::snprintf(title, sizeof title, "kappa = %.3g (95 %%: %.3g to %.3g)", r.profile.best,
                  r.profile.low, r.profile.high);
  else
    std::snprintf(title, sizeof title, "kappa: %s", r.profile.finding.substr(0, 90).c_str());
  plot.title = title;
  plot.x_label = "Time since the spray started (min)";
  plot.y_label = "RSD of the samples' water content (-)";
  report::Series measured;
  measured.label = "measured, 1 sigma";
  measured.line = false;
  measured.markers = true;
  measured.colour = "#222222";
  double top = 0;
  for (const rsd::RsdPoint& p : m.points) {
    measured.x.push_back(p.time_s / 60.0);
    measured.y.push_back(p.rsd);
    measured.y_error.push_back(p.sigma);
    top = std::max(top, p.rsd + p.sigma);
  }
  const CurveAt& best = r.curves.at(0);
  report::Series fitted;
  char label[96];
  std::snprintf(label, sizeof label, "simulated at %.3g (band: 95 %%)", best.kappa);
  fitted.label = label;
  fitted.colour = "#1f77b4";
  std::vector<double> low, high;
  for (std::size_t g = 0; g < best.time_s.size(); ++g) {
    double lo = best.rsd[g], hi = best.rsd[g];
    for (std::size_t c = 1; c < r.curves.size(); ++c) {
      const auto& other = r.curves[c];
      const auto at = std::find(other.time_s.begin(), other.time_s.end(), best.time_s[g]);
      if (at == other.time_s.end()) continue;
      const double v = other.rsd[static_cast<std::size_t>(at - other.time_s.begin())];
      lo = std::min(lo, v), hi = std::max(hi, v);
    }
    fitted.x.push_back(best.time_s[g] / 60.0);
    fitted.y.push_back(best.rsd[g]);
    low.push_back(lo), high.push_back(hi);
    top = std::max(top, hi);
  }
  fitted.y_low = low;
  fitted.y_high = high;
  plot.series = {fitted, measured};
  plot.y_min = 0.0;
  plot.y_max = std::max(0.05, 1.1 * top);
  return plot;
}

}  // namespace

void write_calibration_outputs(const std::string& dir, const json& c, const CalibrationResult& r,
                               const Measurements& m) {
  report::write_svg(dir + "/calibration.svg", calibration_plot(r, m));
  std::string csv = "kappa,chi2,wall_time_s\n";
  char line[96];
  for (const Candidate& cand : r.candidates) {
    if (cand.diverged)  // no chi^2: the transfer grew without bound at this kappa
      std::snprintf(line, sizeof line, "%.9g,,%.4g\n", cand.kappa, cand.wall_s);
    else
      std::snprintf(line, sizeof line, "%.9g,%.9g,%.4g\n", cand.kappa, cand.chi2, cand.wall_s);
    csv += line;
  }
  write_file_atomically(dir + "/calibration.csv", csv);
  write_file_atomically(dir + "/calibration.txt", calibration_text(c));
  write_file_atomically(dir + "/calibration.json", c.dump(2) + "\n");
}

}  // namespace scaleup::cli
