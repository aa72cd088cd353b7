// Readable tables for `scaleup design` (lab | plant | rule) and `scaleup check`.
#include "design_text.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace scaleup::cli {

namespace {

std::string num(const char* format, double x) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, x);
  return buffer;
}

// Columns padded to the widest cell; the last column is left ragged.
class Table {
 public:
  void row(std::vector<std::string> cells) { rows_.push_back(std::move(cells)); }
  std::string str(const std::string& indent = "  ") const {
    std::vector<size_t> width;
    for (const auto& r : rows_)
      for (size_t i = 0; i < r.size(); ++i) {
        if (width.size() <= i) width.push_back(0);
        width[i] = std::max(width[i], r[i].size());
      }
    std::string out;
    for (const auto& r : rows_) {
      std::string line = indent;
      for (size_t i = 0; i < r.size(); ++i) {
        line += r[i];
        if (i + 1 < r.size()) line += std::string(width[i] - r[i].size() + 3, ' ');
      }
      while (!line.empty() && line.back() == ' ') line.pop_back();
      out += line + "\n";
    }
    return out;
  }

 private:
  std::vector<std::vector<std::string>> rows_;
};

std::string list(const char* title, const std::vector<std::string>& items) {
  if (items.empty()) return "";
  std::string out = std::string("\n") + title + "\n";
  for (const std::string& item : items) out += "  - " + item + "\n";
  return out;
}

std::string cm(double m) { return num("%.2f cm", 100.0 * m); }
std::string flux(const std::optional<SprayFlux>& f) {
  return f ? num("%.3g", f->dimensionless_spray_flux) : "-";
}

struct Rules {  // the rule column: how each plant setting follows from the lab's
  std::string diameter, length, speed, flow, spot, mass, liquid, time, revolutions, tip, critical,
      particle;
};

Rules rules_for(const Design& d) {
  if (d.geometrically_similar)
    return {"D ~ N",
            "L ~ N",
            "Fr kept: Omega ~ N^-1/2",
            "C_Q kept: Q ~ N^5/2",
            "Pi2 kept: A ~ N^2, d_spot ~ N",
            "FL kept: M ~ N^3",
            "liquid/load kept: V ~ M",
            "V/Q ~ N^1/2",
            "M Omega/Q ~ N^0: equal",
            "Omega D/2 ~ N^1/2",
            "~ N^-1/2",
            "same particles: ~ N"};
  return {"given (N_D = D/D_lab)",
          "given (N_L = L/L_lab)",
          "Fr kept: Omega ~ N_D^-1/2",
          "C_Q kept: Q ~ N_D^5/2",
          "Pi2 kept: A ~ N_L^2, d_spot ~ N_L",
          "FL kept: M ~ N_D^2 N_L",
          "liquid/load kept: V ~ M",
          "V/Q ~ N_L N_D^-1/2",
          "~ N_L/N_D",
          "Omega D/2 ~ N_D^1/2",
          "~ N_D^-1/2",
          "same particles: ~ N_D"};
}

// `rules` null: a check, where both columns are stated and no rule derives one from the other.
void setting_rows(Table& t, const DrumSetting& a, const DerivedFigures& fa, const DrumSetting& b,
                  const DerivedFigures& fb, const Rules* rules) {
  const Rules none{};
  const Rules& r = rules ? *rules : none;
  t.row({"diameter", cm(a.diameter_m), cm(b.diameter_m), r.diameter});
  t.row({"length", cm(a.length_m), cm(b.length_m), r.length});
  t.row({"speed", num("%.2f rpm", a.speed_rpm()), num("%.2f rpm", b.speed_rpm()), r.speed});
  t.row({"", num("%.4f rad/s", a.speed_rad_per_s), num("%.4f rad/s", b.speed_rad_per_s), ""});
  t.row({"spray flow rate", num("%.2f L/h", a.flow_rate_L_per_h()),
         num("%.2f L/h", b.flow_rate_L_per_h()), r.flow});
  t.row(
      {"nozzles", std::to_string(a.nozzles), std::to_string(b.nozzles), rules ? "the lab's" : ""});
  t.row({"wetted spot diameter, each", cm(a.wetted_spot_diameter_m), cm(b.wetted_spot_diameter_m),
         r.spot});
  t.row({"load mass", num("%.3f kg", a.mass_kg), num("%.3f kg", b.mass_kg), r.mass});
  t.row({"liquid volume", num("%.3f L", a.liquid_volume_m3 * 1e3),
         num("%.3f L", b.liquid_volume_m3 * 1e3), r.liquid});
  t.row({"spray time", num("%.1f min", fa.spray_time_s / 60.0),
         num("%.1f min", fb.spray_time_s / 60.0), r.time});
  t.row({"revolutions at end of spray", num("%.1f", fa.revolutions_at_end_of_spray),
         num("%.1f", fb.revolutions_at_end_of_spray), r.revolutions});
  t.row({"wall tip speed", num("%.3f m/s", fa.wall_tip_speed_m_per_s),
         num("%.3f m/s", fb.wall_tip_speed_m_per_s), r.tip});
  t.row({"fraction of critical speed", num("%.3f", fa.fraction_of_critical_speed),
         num("%.3f", fb.fraction_of_critical_speed), rules ? "sqrt(Fr): kept" : ""});
  t.row({"critical speed (Fr = 1)", num("%.1f rpm", fa.critical_speed_rpm),
         num("%.1f rpm", fb.critical_speed_rpm), r.critical});
  t.row({"regime (Mellmann 2001, by Fr)",
         std::string(regime_name(classify_regime(groups_of(a).froude))),
         std::string(regime_name(classify_regime(groups_of(b).froude))), rules ? "by Fr" : ""});
  t.row({"spray flux Psi_a (Litster 2001)", flux(spray_flux_of(a)), flux(spray_flux_of(b)),
         !rules                 ? ""
         : a.droplet_diameter_m ? "not a kept group: ~ C_Q D/d_d"
                                : "needs spray.droplet_diameter"});
  t.row({"D/d (particle)", num("%.1f", fa.diameter_to_particle),
         num("%.1f", fb.diameter_to_particle), r.particle});
}

std::string group_value(double x) { return num("%.4g", x); }

}  // namespace

std::string design_text(const Design& d, const std::string& lab_file) {
  std::string out =
      "scaleup design: " + lab_file + " -> plant at N = " + num("%.4g", d.scale_factor) +
      (d.geometrically_similar ? " (geometrically similar)\n"
                               : num(" in diameter, %.4g in length (not geometrically similar)\n",
                                     d.length_scale_factor));

  Table groups;
  groups.row({"group (Shen et al., Sec. 2)", "formula", "lab", "plant"});
  for (const GroupInfo& g : group_table())
    groups.row({g.symbol, g.formula, group_value(d.groups.*g.member),
                group_value(d.plant_groups.*g.member)});
  out += "\n";
  out += groups.str();

  Table settings;
  settings.row({"setting", "lab", "plant", "rule (N = scale factor)"});
  const Rules rules = rules_for(d);
  settings.row(
      {"scale factor N = D/D_lab", "1", num("%.4g", d.scale_factor),
       d.geometrically_similar ? "L/L_lab = N" : num("L/L_lab = %.4g", d.length_scale_factor)});
  setting_rows(settings, d.lab, d.lab_figures, d.plant, d.plant_figures, &rules);
  out += "\n";
  out += settings.str();

  for (size_t i = 0; i < d.limit_proposals.size(); ++i) {
    const LimitProposal& p = d.limit_proposals[i];
    std::string gives_up;
    for (const GroupInfo& g : group_table())
      for (const std::string& key : p.broken_groups)
        if (key == g.key) gives_up += (gives_up.empty() ? "" : " and ") + std::string(g.symbol);
    out += "\nProposal " + std::to_string(i + 1) + " within the equipment limits: gives up " +
           gives_up + "\n  (" + p.reason + ")\n";
    Table t;
    t.row({"setting", "required", "proposal"});
    t.row({"speed", num("%.2f rpm", d.plant.speed_rpm()), num("%.2f rpm", p.setting.speed_rpm())});
    t.row({"spray flow rate", num("%.2f L/h", d.plant.flow_rate_L_per_h()),
           num("%.2f L/h", p.setting.flow_rate_L_per_h())});
    for (const GroupInfo& g : group_table())
      t.row({g.symbol, group_value(d.plant_groups.*g.member), group_value(p.groups.*g.member)});
    out += t.str() + "  consequence: " + p.consequence + "\n";
  }
  out += list("Warnings", d.warnings);
  out += list("Notes", d.notes);
  return out;
}

std::string check_text(const CheckReport& r, const std::string& proposal_file) {
  std::string out =
      "scaleup check: " + proposal_file + " (tolerance " + num("%.3g %%", 100.0 * r.tolerance) +
      "): " + (r.all_groups_kept ? "all five groups kept\n" : "NOT all groups kept\n");
  auto comparison_table = [](const char* title, const std::vector<Comparison>& list) {
    Table t;
    t.row({title, "lab", "plant", "plant/lab", "kept"});
    for (const Comparison& c : list)
      t.row({c.label, group_value(c.lab), group_value(c.plant), num("%.4f", c.ratio),
             c.kept ? "yes" : "NO"});
    return t.str();
  };
  out += "\n";
  out += comparison_table("group (Shen et al., Sec. 2)", r.groups);
  out += "\n";
  out += comparison_table("figure the rules also keep", r.similarity);

  Table s;
  s.row({"plant setting", "stated", "rules give", "deviation", "within"});
  for (const StatedVersusRequired& v : r.settings) {
    const bool metres = v.unit == "m";
    const double scale = metres ? 100.0 : 1.0;
    const std::string unit = metres ? " cm" : " " + v.unit;
    s.row({v.label, num("%.3f", v.stated * scale) + unit, num("%.3f", v.required * scale) + unit,
           num("%+.2f %%", 100.0 * v.deviation), v.within_tolerance ? "yes" : "NO"});
  }
  out += "\n";
  out += s.str();

  Table sides;
  sides.row({"setting", "lab", "plant"});
  setting_rows(sides, r.lab, derived_figures(r.lab), r.plant, derived_figures(r.plant), nullptr);
  out += "\n";
  out += sides.str();
  out += list("Warnings", r.warnings);
  out += list("Notes", r.notes);
  return out;
}

}  // namespace scaleup::cli
