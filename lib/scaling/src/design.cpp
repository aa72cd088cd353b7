// The lab -> plant design: the plant settings that keep the five groups of Sec. 2.
//
// With a diameter ratio N_D = D/D_lab and length ratio N_L = L/L_lab (equal when the plant is
// geometrically similar), keeping each group fixes one setting:
//   Pi3 = Omega^2 D / 2g       ->  Omega = Omega_lab N_D^-1/2   (errata: not sqrt(N) as printed)
//   Pi4 = Q / (Omega D^3)      ->  Q     = Q_lab N_D^5/2
//   Pi5 = 4M/(rho phi pi D^2 L) -> M     = M_lab N_D^2 N_L      (same material)
//   Pi2 = A_wetted / L^2       ->  A     = A_lab N_L^2, so d_spot = d_spot,lab N_L (same nozzles)
//   Pi1 = L / D                ->  kept only when N_L = N_D
// and the liquid follows the load (the plant keeps the lab's liquid-to-load ratio).
#include "design_parts.hpp"
#include "format.hpp"

namespace scaleup {
namespace {

void check_request(const PlantRequest& r) {
  auto positive = [](std::optional<double> x, const char* name) {
    if (x && !(std::isfinite(*x) && *x > 0.0))
      throw InputError(std::string(name) + " = " + fmt::sig(*x, 6) + ": must be greater than zero");
  };
  positive(r.scale, "--scale");
  positive(r.diameter_m, "--diameter");
  positive(r.length_m, "--length");
  if (r.scale && r.diameter_m)
    throw InputError("--scale and --diameter: give one of them, not both");
  if (r.length_m && !r.diameter_m)
    throw InputError("--length: needs --diameter (with --scale the length follows from it)");
  if (!r.scale && !r.diameter_m)
    throw InputError("--scale or --diameter: one of them is needed to size the plant");
}

DrumSetting scaled_plant(const DrumSetting& lab, double n_d, double n_l) {
  DrumSetting p = lab;
  p.diameter_m = lab.diameter_m * n_d;
  p.length_m = lab.length_m * n_l;
  const double root = std::sqrt(n_d);
  p.speed_rad_per_s = lab.speed_rad_per_s / root;                    // Pi3
  p.flow_rate_m3_per_s = lab.flow_rate_m3_per_s * n_d * n_d * root;  // Pi4
  p.mass_kg = lab.mass_kg * n_d * n_d * n_l;                         // Pi5
  p.wetted_spot_diameter_m = lab.wetted_spot_diameter_m * n_l;       // Pi2
  p.liquid_volume_m3 = lab.liquid_volume_m3 * n_d * n_d * n_l;       // liquid / load
  p.stated_fill_level.reset();  // the plant's numbers are computed, nothing stated to audit
  return p;
}

std::string pi1_meaning(double ratio) {
  // Axial spreading is not among the five groups; the paper only shows (Sec. 4.2) that it is slow.
  return "Pi1 = L/D is " + fmt::sig(ratio, 3) +
         " times the lab's: the plant is not geometrically similar. Fr, C_Q and FL are kept, and "
         "Pi2 by the wetted area (spot diameter ~ L). The liquid enters at the axial middle and "
         "spreads along the axis by axial dispersion, which the groups do not scale; a "
         "relatively " +
         std::string(ratio > 1 ? "longer drum leaves the ends drier for longer"
                               : "shorter drum spreads the liquid along the axis sooner") +
         ". If axial dispersion is diffusive with a coefficient ~ Omega D^2 (dimensional "
         "reasoning, not from the paper), the revolutions for the same axial uniformity scale "
         "as Pi1^2, here x" +
         fmt::sig(ratio * ratio, 3) + "; verify by DEM";
}

}  // namespace

Design design_plant(const DrumSetting& lab, const PlantRequest& request) {
  check_request(request);
  Design d{};
  d.lab = lab;
  d.groups = groups_of(lab);
  const double n_d = request.scale ? *request.scale : *request.diameter_m / lab.diameter_m;
  const double n_l = request.length_m ? *request.length_m / lab.length_m : n_d;
  d.scale_factor = n_d;
  d.length_scale_factor = n_l;
  d.geometrically_similar = std::abs(n_l / n_d - 1.0) <= 1e-12;
  d.plant = scaled_plant(lab, n_d, n_l);
  if (request.length_m) d.plant.length_m = *request.length_m;
  if (request.diameter_m) d.plant.diameter_m = *request.diameter_m;
  d.plant_groups = groups_of(d.plant);
  d.lab_figures = derived_figures(d.lab);
  d.plant_figures = derived_figures(d.plant);
  d.lab_regime = classify_regime(d.groups.froude);
  d.plant_regime = classify_regime(d.plant_groups.froude);
  d.lab_spray_flux = spray_flux_of(d.lab);
  d.plant_spray_flux = spray_flux_of(d.plant);

  const Audit lab_audit = audit_setting(lab, "lab");
  d.warnings = lab_audit.warnings;
  d.notes = lab_audit.notes;

  if (!d.geometrically_similar) {
    d.warnings.push_back(
        pi1_meaning(d.plant_groups.length_to_diameter / d.groups.length_to_diameter));
    if (d.plant.wetted_area_m2() > d.plant_figures.bed_surface_area_m2)
      d.warnings.push_back("plant: keeping Pi2 needs a wetted area of " +
                           fmt::area(d.plant.wetted_area_m2()) + ", more than the bed surface " +
                           fmt::area(d.plant_figures.bed_surface_area_m2) +
                           ": the spray would land on the wall; Pi2 cannot be kept at this L/D");
  }
  Audit plant_audit;
  detail::audit_geometry(d.plant, "plant", plant_audit);
  d.warnings.insert(d.warnings.end(), plant_audit.warnings.begin(), plant_audit.warnings.end());

  detail::regime_messages(d.groups.froude, "lab and plant", d.warnings, d.notes);

  if (d.lab_spray_flux && d.plant_spray_flux) {
    const double lab_psi = d.lab_spray_flux->dimensionless_spray_flux;
    const double plant_psi = d.plant_spray_flux->dimensionless_spray_flux;
    const std::string both =
        "spray flux Psi_a = 3 Q / (2 Adot d_d) (Litster et al. 2001), Adot = nozzles x d_spot x "
        "bed surface speed, the surface speed estimated as the wall speed Omega D/2: lab " +
        fmt::sig(lab_psi) + ", plant " + fmt::sig(plant_psi) + " (x" +
        fmt::sig(plant_psi / lab_psi) +
        "; at constant C_Q it grows as D/d_d, which the five groups do not "
        "keep)";
    if (plant_psi > drop_controlled_spray_flux_limit)
      d.warnings.push_back(
          both + ": the plant is above 0.1, outside the drop-controlled regime; " +
          (lab_psi > drop_controlled_spray_flux_limit ? "so is the lab" : "the lab is inside it") +
          ". Smaller drops or more nozzles (Psi_a ~ Q / (nozzles d_spot)) "
          "bring it down");
    else
      d.notes.push_back(both + ": both drop-controlled (below 0.1)");
  } else {
    d.notes.push_back(
        "no spray.droplet_diameter given: the spray flux Psi_a (Litster et al. "
        "2001), which grows ~ D at constant C_Q, is not assessed");
  }

  d.notes.push_back(
      "scale rules (Sec. 4, corrected by the errata): M ~ N^3, A_wetted ~ N^2, Omega ~ N^-1/2, "
      "Q ~ N^5/2; the paper prints Omega2/Omega1 = sqrt(N), which would raise Fr by N^2");
  d.notes.push_back("the plant keeps the lab's " + std::to_string(lab.nozzles) +
                    " nozzle(s) and its liquid-to-load ratio (" +
                    fmt::sig(d.lab_figures.liquid_to_load_m3_per_kg * 1e3, 4) +
                    " L/kg); Pi2 fixes the total wetted area, not the number of spots");
  d.notes.push_back(
      "revolutions at the end of spray: lab " +
      fmt::fixed(d.lab_figures.revolutions_at_end_of_spray, 1) + ", plant " +
      fmt::fixed(d.plant_figures.revolutions_at_end_of_spray, 1) +
      (d.geometrically_similar
           ? " (M Omega / Q ~ N^0; the paper compares scales by revolutions, Fig. 9B)"
           : " (M Omega / Q ~ N_L/N_D = " + fmt::sig(n_l / n_d, 3) +
                 " as Pi1 is not kept; the paper compares scales by revolutions, Fig. 9B)"));
  if (auto note = diameter_to_particle_note(d.lab_figures.diameter_to_particle,
                                             d.plant_figures.diameter_to_particle))
    d.notes.push_back(*note);
  d.limit_proposals = detail::limit_proposals(d.plant, request.limits, d.warnings);
  return d;
}

}  // namespace scaleup
