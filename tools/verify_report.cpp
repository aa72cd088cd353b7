#include "verify_report.hpp"

#include "output_files.hpp"
#include "svg_plot.hpp"

#include <cstdio>

namespace scaleup::cli {

namespace {

using nlohmann::json;

std::string fmt(const char* f, double x) {
  char b[64];
  std::snprintf(b, sizeof b, f, x);
  return b;
}
std::string shown(const json& x, const char* f = "%.3g") {
  return x.is_number() ? fmt(f, x.get<double>()) : std::string("-");
}

std::string fmt_row(const std::string& name, const std::string& lab, const std::string& plant,
                    const std::string& difference, const std::string& tolerance,
                    const std::string& outcome) {
  char b[256];
  std::snprintf(b, sizeof b, "  %-26s %10s %10s %11s %10s  %s\n", name.c_str(), lab.c_str(),
                plant.c_str(), difference.c_str(), tolerance.c_str(), outcome.c_str());
  return b;
}


void plot_files(const std::string& dir, const json& report) {
  report::Plot rev, time;
  rev.title = "RSD of particle liquid content against drum revolutions";
  rev.x_label = "Drum revolutions (-)";
  rev.y_label = "RSD of liquid content (-)";
  time.title = "RSD of particle liquid content against rotation time";
  time.x_label = "Rotation time (s)";
  time.y_label = rev.y_label;
  rev.y_min = time.y_min = 0.0;
  for (report::Plot* p : {&rev, &time}) p->hlines.push_back({0.1, "RSD = 0.1 (Sec. 4.1)", ""});
  const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd"};
  int c = 0;
  for (const json& s : report["scales"]) {
    if (!s.contains("band")) continue;
    const json& b = s["band"];
    const std::string colour = colours[c++ % 4];
    const std::string label = s["name"].get<std::string>() + " (D = " +
                              fmt("%.3g", s["scene"]["drum_diameter_m"].get<double>()) + " m, " +
                              std::to_string(b["replicates"].get<int>()) + " run(s))";
    report::Series series;
    series.label = label;
    series.colour = colour;
    series.x = b["revolutions"].get<std::vector<double>>();
    series.y = b["mean"].get<std::vector<double>>();
    if (b["replicates"].get<int>() > 1) {
      series.y_low = b["min"].get<std::vector<double>>();
      series.y_high = b["max"].get<std::vector<double>>();
    }
    rev.series.push_back(series);
    series.x = b["rotation_time_s"].get<std::vector<double>>();
    time.series.push_back(series);
    if (s["summary"]["spray_end_revolutions"].is_number())
      rev.vlines.push_back({s["summary"]["spray_end_revolutions"].get<double>(),
                            "end of spray, " + s["name"].get<std::string>(), colour});
  }
  const json& v = report["verdict"];
  if (v.contains("window"))
    rev.vlines.push_back({v["window"]["from_revolution"].get<double>(),
                          "compared from here (verdict window)", "#7f7f7f"});
  report::write_svg(dir + "/rsd.svg", rev);
  report::write_svg(dir + "/rsd_vs_time.svg", time);
}

void csv_files(const std::string& dir, const json& report, const std::vector<verify::ScaleRuns>& scales) {
  for (const json& s : report["scales"]) {
    if (!s.contains("band")) continue;
    const json& b = s["band"];
    std::string csv = "revolutions,rotation_time_s,rsd_mean,rsd_min,rsd_max\n";
    for (std::size_t g = 0; g < b["revolutions"].size(); ++g) {
      csv += fmt("%.9g", b["revolutions"][g].get<double>());
      for (const char* key : {"rotation_time_s", "mean", "min", "max"}) {
        csv += ',';
        csv += fmt("%.9g", b[key][g].get<double>());
      }
      csv += "\n";
    }
    write_file_atomically(dir + "/rsd_curves_" + s["name"].get<std::string>() + ".csv", csv);
  }
  for (const verify::ScaleRuns& s : scales)
    for (std::size_t k = 0; k < s.runs.size(); ++k)
      write_file_atomically(dir + "/rsd_" + s.name + "_seed" + std::to_string(s.seeds[k]) +
                                (s.droplet_seeds[k] ? "_droplets" + std::to_string(*s.droplet_seeds[k])
                                                    : std::string()) +
                                ".csv",
                            verify::liquid_csv(s.runs[k].liquid));
}

}  // namespace

std::string verify_text(const json& r) {
  std::string t = "scaleup verify: " + r["inputs"]["input_file"].get<std::string>() + " (" +
                  r["inputs"]["mode"].get<std::string>() + ")\n";
  const json& f = r["fidelity"];
  t += "fidelity: geometry " + f["geometry"].get<std::string>() + " (width " +
       shown(f["slice_width_factor"]) + " x spot), particle size " +
       r["particle_size"]["mode"].get<std::string>() + ", time step " +
       shown(f["rayleigh_fraction"]) + " x Rayleigh, shear modulus x " +
       shown(f["shear_modulus_scale"]) + ", replay " +
       (f["replay_revolutions"].is_number() ? shown(f["replay_revolutions"]) + " rev recorded"
                                            : std::string("off")) +
       "\n";
  if (!r["broken_groups"].empty()) t += "broken groups: " + r["broken_groups"].dump() + "\n";
  t += "particle size: " + r["particle_size"]["finding"].get<std::string>() + "\n";
  for (const json& s : r["scales"]) {
    const json& sc = s["scene"];
    const json& sm = s["summary"];
    t += "  " + s["name"].get<std::string>() + ": D = " + shown(sc["drum_diameter_m"]) + " m, " +
         shown(sc["speed_rpm"]) + " rpm, " + std::to_string(sc["particles"].get<long>()) +
         " particles of " + shown(sc["particle_diameter_m"]) + " m, " +
         std::to_string(s["runs"].size()) + " run(s)\n";
    t += "    end of spray at " + shown(sm["spray_end_revolutions"]) + " rev, RSD there " +
         shown(sm["rsd_at_end_of_spray"]) + " (" +
         sm["rsd_at_end_of_spray_against_paper"].get<std::string>() +
         " the paper's 0.09-0.109), RSD 0.1 reached at " + shown(sm["revolutions_to_rsd_0.1"]) +
         " rev\n";
    if (s.contains("spread_sources")) {
      const json& x = s["spread_sources"];
      t += "    run-to-run spread of the RSD from " + shown(x["from_revolution"]) +
           " rev: droplets " + shown(x["droplet_sd"]) + ", mechanics " +
           shown(x["mechanics_sd"]) + " (" + fmt("%.0f", 100 * x["mechanics_share"].get<double>()) +
           " % of the variance from the mechanics)\n";
    }
  }
  const json& v = r["verdict"];
  t += "verdict: " + v["reason"].get<std::string>() + "\n";
  if (v.contains("criteria")) {
    t += "  band: " + v["band_source"].get<std::string>() + "; window " +
         shown(v["window"]["from_revolution"]) + " to " + shown(v["window"]["to_revolution"]) +
         " rev\n";
    t += fmt_row("criterion", "lab", "plant", "difference", "tolerance", "");
    for (const json& c : v["criteria"])
      t += fmt_row(c["name"].get<std::string>(), shown(c["lab"]), shown(c["plant"]),
                   shown(c["difference"]),
                   c["difference"].is_number() ? shown(c["tolerance"]) : std::string("-"),
                   std::string(c["passed"].get<bool>() ? "passed" : "FAILED") + " (" +
                       (c["question"] == "process_scales" ? "does the process scale"
                                                          : "is the product the same") +
                       ")");
  }
  t += "wall time " + shown(r["timings"]["wall_time_s"], "%.1f") + " s (" +
       std::to_string(r["timings"]["workers"].get<int>()) + " run(s) at a time)\n";
  return t;
}

void write_verify_outputs(const std::string& dir, const json& report,
                          const std::vector<verify::ScaleRuns>& scales) {
  verify::require_finite(report, "report.json");
  plot_files(dir, report);
  csv_files(dir, report, scales);
  write_file_atomically(dir + "/report.txt", verify_text(report));
  write_file_atomically(dir + "/report.json", report.dump(2) + "\n");
}

}  // namespace scaleup::cli
