#include "fidelity_bench.hpp"

#include "fidelity_options.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <span>

namespace scaleup::cli {

namespace {

using nlohmann::json;

KnobSetting vary(const dem::Fidelity& reference, std::string knob, std::string setting,
                 std::string option, void (*apply)(dem::Fidelity&, double), double value) {
  KnobSetting k{std::move(knob), std::move(setting), std::move(option), reference};
  apply(k.fidelity, value);
  return k;
}

std::string number(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", x);
  return b;
}

rsd::Curve mean_curve(std::span<const rsd::Curve> replicates) {
  if (replicates.size() == 1) return replicates[0];
  const std::vector<double> grid = rsd::common_revolution_grid(replicates);
  rsd::Curve c = rsd::resample(replicates[0], grid);
  c.rsd = rsd::replicate_band(replicates, grid).mean;
  return c;
}

// The start of the spray is left out of every comparison, as verify's verdict leaves it out
// (rsd::VerdictOptions::window_start, one place for both): there the RSD says which few particles
// the first droplets hit (it starts near sqrt(N)), not how the bed mixes, and one seed's spike
// would set the floor for the whole curve.
rsd::Curve from_revolution(const rsd::Curve& c, double start) {
  rsd::Curve out;
  for (std::size_t i = 0; i < c.size(); ++i)
    if (c.revolutions[i] >= start) {
      out.revolutions.push_back(c.revolutions[i]);
      out.time_s.push_back(c.time_s.empty() ? 0.0 : c.time_s[i]);
      out.rsd.push_back(c.rsd[i]);
    }
  return out.size() >= 2 ? out : c;
}

double max_abs_difference(const rsd::Curve& a, const rsd::Curve& b) {
  const std::array<rsd::Curve, 2> pair{a, b};
  return rsd::compare_curves(pair).max_absolute;
}

std::optional<double> to_threshold(const rsd::Curve& c) {
  const auto x = rsd::threshold_crossing(c);
  return x ? std::optional<double>(x->revolutions) : std::nullopt;
}

json opt(const std::optional<double>& x) { return x ? json(*x) : json(); }

// |a - b| where both crossed; where only one did the difference is unbounded, which is no
// number but is not within any floor either.
struct RevolutionDifference {
  std::optional<double> value;
  bool comparable = true;
};
RevolutionDifference revolution_difference(const std::optional<double>& a,
                                           const std::optional<double>& b) {
  if (a && b) return {std::abs(*a - *b), true};
  return {std::nullopt, !a && !b};
}

json curve_json(const rsd::Curve& c) {
  return {{"revolutions", c.revolutions}, {"time_s", c.time_s}, {"rsd", c.rsd}};
}

// The floor is measured as one replicate against the mean of the n - 1 others: at each point a
// difference of variance sigma^2 (1 + 1/(n - 1)) for independent runs of equal variance. A row of
// k runs against the mean of all n differs by noise of variance sigma^2 (1/k + 1/n), and the
// reference's mean is itself off by sigma^2 / n (k without bound). Such noise scales the whole
// difference curve, and so its largest value, by the square root of the ratio of variances.
double floor_scale(std::size_t replicates, double runs) {
  const double n = static_cast<double>(replicates);
  return std::sqrt((1.0 / runs + 1.0 / n) / (1.0 + 1.0 / (n - 1.0)));
}

// A setting a guard stopped at either scale: unstable on this scene, which is a result (the
// edge of the knob's range), with no curve to compare and so no error and no place on the front.
json guard_row(json row, const std::array<ScaleRun, 2>& runs) {
  for (int s = 0; s < 2; ++s) {
    const auto& why = runs[s].stopped_by_guard;
    row["stopped_by_guard"][scale_names[s]] = why ? json(*why) : json();
  }
  row["error"] = nullptr;
  row["within_noise_floor"] = false;
  row["pareto_front"] = false;
  return row;
}

}  // namespace

dem::Fidelity direct_reference(double settle_max_s) {
  dem::Fidelity f;
  f.geometry = dem::Geometry::slice;
  f.slice_width_factor = 1.0;
  f.particle_diameter_m.reset();
  f.diameter_ratio.reset();
  f.extra_revolutions.reset();
  f.rayleigh_fraction = 0.2;
  f.shear_modulus_scale = 1.0;
  f.replay_revolutions.reset();
  f.settle_max_s = settle_max_s;
  f.samples_per_run = 100;
  return f;
}

// verify's own default, all its knobs together: the row the README's choice rests on.
KnobSetting verify_default(const dem::Fidelity& ref) {
  dem::Fidelity f = fidelity_from(FidelityOptions{});
  f.settle_max_s = ref.settle_max_s;
  const std::string replay = f.replay_revolutions ? number(*f.replay_revolutions) : "off";
  const int fillings = verify::VerifyRequest{}.fillings;
  return {"verify default",
          "replay " + replay + ", dt " + number(f.rayleigh_fraction) + " T_R, mean of " +
              std::to_string(fillings) + " fillings",
          "", f, fillings};
}

std::vector<KnobSetting> knob_settings(const dem::Fidelity& ref, const KnobScene& scene, bool quick) {
  std::vector<KnobSetting> out{{"reference", "direct", "", ref}};
  const auto shear = [](dem::Fidelity& f, double x) { f.shear_modulus_scale = x; };
  const auto rayleigh = [](dem::Fidelity& f, double x) { f.rayleigh_fraction = x; };
  const auto diameter = [](dem::Fidelity& f, double x) { f.particle_diameter_m = x; };
  const auto ratio = [](dem::Fidelity& f, double x) { f.diameter_ratio = x; };
  const auto width = [](dem::Fidelity& f, double x) { f.slice_width_factor = x; };
  const auto replay = [](dem::Fidelity& f, double x) { f.replay_revolutions = x; };
  const auto add = [&](const char* knob, const char* option, void (*apply)(dem::Fidelity&, double),
                       std::initializer_list<double> values, double unit, const char* suffix) {
    for (double v : values)
      out.push_back(vary(ref, knob, number(v) + suffix, option, apply, v * unit));
  };
  // Coarser spheres as a factor of the reference's own, shown (and applied) in mm to 3 figures.
  const auto coarser = [&](std::initializer_list<double> factors) {
    for (double f : factors) {
      const double mm = std::stod(number(std::round(f * scene.particle_diameter_m * 1e5) / 100));
      out.push_back(vary(ref, "particle_diameter", number(mm) + " mm", "--particle-diameter",
                         diameter, mm * 1e-3));
    }
  };
  if (quick) {
    // 6.9 mm for the quick scene's 6 mm: 7 mm leaves its lab slice at the 20 spheres an RSD needs.
    add("shear_modulus_scale", "--shear-modulus-scale", shear, {0.25}, 1, "");
    add("rayleigh_fraction", "--rayleigh-fraction", rayleigh, {0.5}, 1, "");
    coarser({1.15});
  } else {
    // 0.1 is not offered: on the 10 mm scene its impacts overlap by more than the guard allows
    // (25 % of a radius; overlap grows as G^-2/5), which stopped a run at 0.25 of a radius.
    add("shear_modulus_scale", "--shear-modulus-scale", shear, {0.5, 0.25}, 1, "");
    add("rayleigh_fraction", "--rayleigh-fraction", rayleigh, {0.35, 0.5}, 1, "");
    // Same d at both scales, 1.1 and 1.2 times the reference's; and the lab's own D/d kept at the
    // plant (the lab stays real, the plant is coarse-grained 2x). 1.4 d would leave the 10 mm
    // reference's lab slice below the 20 spheres an RSD needs.
    coarser({1.1, 1.2});
    const double lab_ratio = std::stod(number(scene.drum_diameter_m / scene.particle_diameter_m));
    add("diameter_ratio", "--diameter-ratio", ratio, {lab_ratio}, 1, "");
    add("slice_width_factor", "--slice-width-factor", width, {0.5, 2}, 1, "");
    add("replay_revolutions", "--replay", replay, {1, 2, 4}, 1, "");
  }
  out.push_back(verify_default(ref));
  return out;
}

ScaleRun mean_of_seeds(std::span<const ScaleRun> runs) {
  ScaleRun out = runs.front();
  if (runs.size() == 1) return out;
  std::vector<rsd::Curve> curves;
  double spray_end = 0, wall = 0, steps = 0;
  bool every_spray_ended = true;
  for (const ScaleRun& r : runs) {
    if (r.stopped_by_guard) return r;
    curves.push_back(r.curve);
    every_spray_ended = every_spray_ended && r.spray_end_revolutions.has_value();
    spray_end += r.spray_end_revolutions.value_or(0.0);
    wall += r.wall_s, steps += r.particle_steps;
  }
  const double n = static_cast<double>(runs.size());
  out.curve = mean_curve(curves);
  out.spray_end_revolutions =
      every_spray_ended ? std::optional<double>(spray_end / n) : std::nullopt;
  out.wall_s = wall / n;
  out.particle_steps = steps / n;
  return out;
}

std::string knob_key(const KnobSetting& setting) {
  std::string name = setting.knob;
  std::replace(name.begin(), name.end(), ' ', '_');
  return name;
}

const std::vector<std::string>& knob_names() {
  // Derived from the full list of settings, so that a knob added there is a name --knobs takes.
  // The scene only scales the settings' values, not which knobs there are.
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    const std::vector<KnobSetting> all = knob_settings(direct_reference(1.0), {1e-2, 0.3}, false);
    for (std::size_t i = 1; i < all.size(); ++i)
      if (std::find(out.begin(), out.end(), knob_key(all[i])) == out.end())
        out.push_back(knob_key(all[i]));
    return out;
  }();
  return names;
}

std::vector<KnobSetting> select_knobs(std::vector<KnobSetting> settings,
                                      const std::vector<std::string>& wanted) {
  std::vector<KnobSetting> out{settings.front()};
  for (std::size_t i = 1; i < settings.size(); ++i)
    if (std::find(wanted.begin(), wanted.end(), knob_key(settings[i])) != wanted.end())
      out.push_back(std::move(settings[i]));
  return out;
}

json analyse_bench(const BenchInput& in) {
  // verify's own stated tolerances: a setting within them and within the noise changes no figure
  // verify judges by more than verify allows.
  const rsd::VerdictOptions stated;
  const std::size_t replicates = in.reference[0].size();
  std::array<rsd::Curve, 2> ref_mean;
  std::array<std::optional<double>, 2> ref_cross;
  json floor = {{"replicates", replicates},
                {"rule",
                 "max_abs_drsd and d_revolutions_to_rsd_0.1: the largest max |dRSD| (and "
                 "|d revolutions to RSD 0.1|) of one reference replicate from the mean of "
                 "the others, what an independent run differs by. Knob runs use seeds no "
                 "replicate uses. A row of k runs is judged by this floor times "
                 "sqrt((1/k + 1/n) / (1 + 1/(n - 1))) for n replicates (its own noise and "
                 "the reference mean's, each run independent and of equal variance); "
                 "reference_mean_*: the same for the reference's mean alone, "
                 "sqrt((n - 1)) / n, how far it may lie from the mean of endless runs."}};
  std::array<double, 2> start{0, 0};
  for (int s = 0; s < 2; ++s) {
    double spray_end = 0;
    for (const ScaleRun& r : in.reference[s])
      spray_end += r.spray_end_revolutions.value_or(r.curve.revolutions.back());
    const double runs = static_cast<double>(in.reference[s].size());
    start[s] = rsd::VerdictOptions{}.window_start * spray_end / runs;
    floor["compared_from_revolution"][scale_names[s]] = start[s];
    std::vector<rsd::Curve> curves;
    for (const ScaleRun& r : in.reference[s]) curves.push_back(from_revolution(r.curve, start[s]));
    ref_mean[s] = mean_curve(curves);
    ref_cross[s] = to_threshold(ref_mean[s]);
    double worst = 0;
    std::optional<double> worst_rev;
    for (std::size_t k = 0; k < curves.size(); ++k) {
      std::vector<rsd::Curve> others;
      for (std::size_t m = 0; m < curves.size(); ++m)
        if (m != k) others.push_back(curves[m]);
      const rsd::Curve rest = mean_curve(others);
      worst = std::max(worst, max_abs_difference(curves[k], rest));
      const RevolutionDifference d = revolution_difference(to_threshold(curves[k]),
                                                           to_threshold(rest));
      if (d.value) worst_rev = std::max(worst_rev.value_or(0.0), *d.value);
    }
    floor["max_abs_drsd"][scale_names[s]] = worst;
    floor["d_revolutions_to_rsd_0.1"][scale_names[s]] = opt(worst_rev);
    const double alone = floor_scale(replicates, std::numeric_limits<double>::infinity());
    floor["reference_mean_max_abs_drsd"][scale_names[s]] = worst * alone;
    floor["reference_mean_d_revolutions_to_rsd_0.1"][scale_names[s]] =
        opt(worst_rev ? std::optional<double>(*worst_rev * alone) : std::nullopt);
  }

  double ref_wall = 0, ref_steps = 0;
  for (std::size_t k = 0; k < replicates; ++k)
    for (int s = 0; s < 2; ++s)
      ref_wall += in.reference[s][k].wall_s, ref_steps += in.reference[s][k].particle_steps;
  ref_wall /= static_cast<double>(replicates);
  ref_steps /= static_cast<double>(replicates);

  json rows = json::array();
  for (std::size_t i = 0; i < in.settings.size(); ++i) {
    const KnobSetting& k = in.settings[i];
    json row = {{"knob", k.knob}, {"setting", k.setting}, {"option", k.option},
                {"seeds", i == 0 ? static_cast<int>(replicates) : k.seeds},
                {"fidelity", to_json(k.fidelity)}};
    if (i > 0 && (in.knobs[i - 1][0].stopped_by_guard || in.knobs[i - 1][1].stopped_by_guard)) {
      rows.push_back(guard_row(std::move(row), in.knobs[i - 1]));
      continue;
    }
    double wall = ref_wall, steps = ref_steps, error = 0;
    bool within = true;
    const double scale = floor_scale(replicates, row["seeds"].get<double>());
    for (int s = 0; s < 2; ++s) {
      const char* name = scale_names[s];
      const rsd::Curve c =
          i == 0 ? ref_mean[s] : from_revolution(in.knobs[i - 1][s].curve, start[s]);
      const double e = i == 0 ? 0.0 : max_abs_difference(c, ref_mean[s]);
      const std::optional<double> cross = to_threshold(c);
      const RevolutionDifference d = revolution_difference(cross, ref_cross[s]);
      const json& rev_floor = floor["d_revolutions_to_rsd_0.1"][name];
      const double drsd_floor = scale * floor["max_abs_drsd"][name].get<double>();
      const bool rev_measured = rev_floor.is_number();
      const double rev_noise = rev_measured ? scale * rev_floor.get<double>() : 0.0;
      row["noise_floor"]["max_abs_drsd"][name] = drsd_floor;
      row["noise_floor"]["d_revolutions_to_rsd_0.1"][name] =
          rev_measured ? json(rev_noise) : json();
      // Issue 6: at most 0.02 in RSD, or within the replicate noise where that is larger; in
      // revolutions to RSD 0.1, verify's 10 % of the reference's, or the noise where larger.
      const double tolerance = std::max(stated.rsd_tolerance, drsd_floor);
      const double rev_tolerance =
          std::max(stated.revolutions_tolerance * ref_cross[s].value_or(0.0), rev_noise);
      row["tolerance"][name] = tolerance;
      row["revolution_tolerance"][name] = ref_cross[s] ? json(rev_tolerance) : json();
      within = within && e <= tolerance && d.comparable && (!d.value || *d.value <= rev_tolerance);
      error = std::max(error, e);
      row["max_abs_drsd"][name] = e;
      row["revolutions_to_rsd_0.1"][name] = opt(cross);
      row["d_revolutions_to_rsd_0.1"][name] = opt(d.value);
      row["curves"][name] = curve_json(c);
      row["particles"][name] = i == 0 ? in.reference[s][0].particles : in.knobs[i - 1][s].particles;
      if (i > 0) {
        row["wall_time_s_by_scale"][name] = in.knobs[i - 1][s].wall_s;
        row["particle_steps_by_scale"][name] = in.knobs[i - 1][s].particle_steps;
      }
    }
    if (i > 0) {
      wall = steps = 0;
      for (int s = 0; s < 2; ++s)
        wall += in.knobs[i - 1][s].wall_s, steps += in.knobs[i - 1][s].particle_steps;
    }
    row["wall_time_s"] = wall;
    row["speed_up"] = wall > 0 ? ref_wall / wall : 0.0;
    row["particle_steps"] = steps;
    row["work_speed_up"] = steps > 0 ? ref_steps / steps : 0.0;
    row["error"] = error;
    row["within_noise_floor"] = within;
    rows.push_back(row);
  }

  // Non-dominated in (wall time, error): nothing else is both as fast and as accurate.
  json front = json::array();
  std::optional<std::size_t> pick;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].contains("stopped_by_guard")) continue;  // no curve, no error: not on the front
    const double wi = rows[i]["wall_time_s"], ei = rows[i]["error"];
    bool dominated = false;
    for (std::size_t j = 0; j < rows.size() && !dominated; ++j) {
      if (rows[j].contains("stopped_by_guard")) continue;
      const double wj = rows[j]["wall_time_s"], ej = rows[j]["error"];
      dominated = j != i && wj <= wi && ej <= ei && (wj < wi || ej < ei);
    }
    rows[i]["pareto_front"] = !dominated;
    if (dominated) continue;
    front.push_back(i);
    if (rows[i]["within_noise_floor"].get<bool>() &&
        (!pick || wi < rows[*pick]["wall_time_s"].get<double>()))
      pick = i;
  }
  std::sort(front.begin(), front.end(), [&](const json& a, const json& b) {
    return rows[a.get<std::size_t>()]["wall_time_s"].get<double>() <
           rows[b.get<std::size_t>()]["wall_time_s"].get<double>();
  });
  const json& chosen = rows[*pick];  // the reference is always within its own floor
  json recommended = {
      {"row", *pick},
      {"knob", chosen["knob"]},
      {"setting", chosen["setting"]},
      {"verify_options", chosen["option"].get<std::string>().empty()
                             ? json("")
                             : json(chosen["option"].get<std::string>() + " " +
                                    chosen["setting"].get<std::string>())},
      {"speed_up", chosen["speed_up"]},
      {"rule", "the fastest point of the Pareto front whose errors at both scales are within max(" +
                   number(stated.rsd_tolerance) + ", its noise floor) in RSD and max(" +
                   number(100 * stated.revolutions_tolerance) +
                   " % of the reference's, its noise floor) in revolutions to RSD 0.1 (verify's "
                   "stated tolerances, rsd::VerdictOptions)"}};
  return {{"noise_floor", floor}, {"rows", rows}, {"pareto_front", front},
          {"recommended", recommended}};
}

std::string bench_table(const json& b) {
  std::string out;
  char line[512];
  // The setting column as wide as its longest entry, so that verify's default lines up.
  int width = 9;
  for (const json& r : b["rows"])
    width = std::max(width, static_cast<int>(r["setting"].get<std::string>().size()));
  std::snprintf(line, sizeof line, "%-20s %-*s %5s %9s %8s %7s %10s %10s %12s %7s %5s\n", "knob",
                width, "setting", "runs", "wall s", "speed-up", "work x", "|dRSD| lab", "plant",
                "d rev to 0.1", "floor?", "front");
  out += line;
  for (const json& r : b["rows"]) {
    if (r.contains("stopped_by_guard")) {
      const json& g = r["stopped_by_guard"];
      std::snprintf(line, sizeof line, "%-20s %-*s a guard stopped the run at %s (unstable here)\n",
                    r["knob"].get<std::string>().c_str(), width, r["setting"].get<std::string>().c_str(),
                    g["lab"].is_null() ? "the plant" : g["plant"].is_null() ? "the lab" : "both scales");
      out += line;
      continue;
    }
    const json& dr = r["d_revolutions_to_rsd_0.1"];
    std::string rev = "n/a";
    if (dr["lab"].is_number() || dr["plant"].is_number()) {
      double worst = 0;
      for (const char* s : scale_names)
        if (dr[s].is_number()) worst = std::max(worst, dr[s].get<double>());
      rev = number(std::round(worst * 10) / 10);
      if (dr["lab"].is_null() != dr["plant"].is_null()) rev += "*";
    }
    std::snprintf(
        line, sizeof line, "%-20s %-*s %5d %9.1f %8.2f %7.2f %10.4f %10.4f %12s %7s %5s\n",
        r["knob"].get<std::string>().c_str(), width, r["setting"].get<std::string>().c_str(),
        r.value("seeds", 1), r["wall_time_s"].get<double>(), r["speed_up"].get<double>(),
        r["work_speed_up"].get<double>(), r["max_abs_drsd"]["lab"].get<double>(),
        r["max_abs_drsd"]["plant"].get<double>(), rev.c_str(),
        r["within_noise_floor"].get<bool>() ? "within" : "above",
        r["pareto_front"].get<bool>() ? "*" : "");
    out += line;
  }
  const json& f = b["noise_floor"];
  const auto rev_floor = [&](const char* s) {
    return f["d_revolutions_to_rsd_0.1"][s].is_number()
               ? number(f["d_revolutions_to_rsd_0.1"][s].get<double>()) : std::string("n/a");
  };
  std::snprintf(line, sizeof line,
                "noise floor (%zu replicates): |dRSD| lab %.4f, plant %.4f; d rev to 0.1 lab "
                "%s, plant %s\n",
                f["replicates"].get<std::size_t>(), f["max_abs_drsd"]["lab"].get<double>(),
                f["max_abs_drsd"]["plant"].get<double>(), rev_floor("lab").c_str(),
                rev_floor("plant").c_str());
  out += line;
  std::snprintf(line, sizeof line,
                "the reference's mean is known to |dRSD| lab %.4f, plant %.4f; a row of k runs is "
                "judged by the floor x sqrt((1/k + 1/n) / (1 + 1/(n - 1))) (n replicates), at "
                "least verify's %g in RSD and %g %% in revolutions\n",
                f["reference_mean_max_abs_drsd"]["lab"].get<double>(),
                f["reference_mean_max_abs_drsd"]["plant"].get<double>(),
                rsd::VerdictOptions{}.rsd_tolerance,
                100 * rsd::VerdictOptions{}.revolutions_tolerance);
  out += line;
  out += "(d rev: the larger of lab and plant; * where only one scale's curve and the "
         "reference's both reach 0.1)\n";
  const json& rec = b["recommended"];
  out += "recommended default for verify: " + rec["knob"].get<std::string>() + " " +
         rec["setting"].get<std::string>() +
         (rec["verify_options"].get<std::string>().empty()
              ? std::string(" (no option)")
              : " (" + rec["verify_options"].get<std::string>() + ")") +
         "\n";
  return out;
}

report::Plot bench_plot(const json& b) {
  report::Plot p;
  p.title = "Fidelity knobs: wall time against error from the direct run";
  p.x_label = "Wall time, lab + plant run (s)";
  p.y_label = "max |dRSD| from the reference, worse scale (-)";
  p.log_x = true;
  std::vector<std::string> knobs;
  for (const json& r : b["rows"])
    if (std::find(knobs.begin(), knobs.end(), r["knob"]) == knobs.end()) knobs.push_back(r["knob"]);
  for (const std::string& k : knobs) {
    report::Series s;
    s.label = k == "reference" ? "reference (direct)" : k;
    s.markers = true;
    s.line = false;
    for (const json& r : b["rows"])
      if (r["knob"] == k && !r.contains("stopped_by_guard")) {
        s.x.push_back(r["wall_time_s"]), s.y.push_back(r["error"]);
        s.point_labels.push_back(k == "reference" ? "" : r["setting"].get<std::string>());
      }
    if (!s.x.empty()) p.series.push_back(s);
  }
  report::Series front;
  front.label = "Pareto front";
  front.colour = "#666666";
  front.dashed = true;
  for (const json& i : b["pareto_front"]) {
    const json& r = b["rows"][i.get<std::size_t>()];
    front.x.push_back(r["wall_time_s"]), front.y.push_back(r["error"]);
  }
  p.series.push_back(front);
  // A point is within the floor when each scale's error is within that scale's floor.
  const json& f = b["noise_floor"]["max_abs_drsd"];
  p.hlines.push_back({f["lab"].get<double>(), "lab replicate noise floor", "#CC0000"});
  p.hlines.push_back({f["plant"].get<double>(), "plant replicate noise floor", "#7B3294"});
  return p;
}

}  // namespace scaleup::cli
