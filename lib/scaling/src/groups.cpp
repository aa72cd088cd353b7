// The five dimensionless groups of Shen et al. (Sec. 2) and the figures derived from a setting.
#include "scaleup/scaling.hpp"
#include "format.hpp"

#include <cmath>
#include <numbers>

namespace scaleup {

namespace {
constexpr double pi = std::numbers::pi;
}

const std::array<GroupInfo, 5>& group_table() {
  static const std::array<GroupInfo, 5> table{{
      {"length_to_diameter", "Pi1 = L/D", "L / D", &Groups::length_to_diameter},
      {"wetted_area_ratio", "Pi2 = A_wetted/L^2", "nozzles x pi d_spot^2/4 / L^2",
       &Groups::wetted_area_ratio},
      {"froude", "Pi3 = Fr", "Omega^2 D / (2 g)", &Groups::froude},
      {"flow_rate_number", "Pi4 = C_Q", "Q / (Omega D^3), Omega in rad/s",
       &Groups::flow_rate_number},
      {"fill_level", "Pi5 = FL", "4 M / (rho_p phi pi D^2 L)", &Groups::fill_level},
  }};
  return table;
}

// Pi3 (Sec. 2): centrifugal over gravitational acceleration at the wall, Omega^2 (D/2) / g.
double froude_number(double speed_rad_per_s, double diameter_m) {
  return speed_rad_per_s * speed_rad_per_s * diameter_m / (2.0 * gravity_m_per_s2);
}

// Pi4 (Sec. 2), with Omega in rad/s: the errata recompute Table 2's C_Q = 5.85e-5 this way.
double flow_rate_number(double flow_rate_m3_per_s, double speed_rad_per_s, double diameter_m) {
  return flow_rate_m3_per_s / (speed_rad_per_s * diameter_m * diameter_m * diameter_m);
}

// Pi5 (Sec. 2): bed volume M / (rho_p phi) over the drum volume pi D^2 L / 4.
double fill_level(double mass_kg, const Material& material, double diameter_m, double length_m) {
  return 4.0 * mass_kg /
         (material.particle_density_kg_per_m3 * material.packing_fraction * pi * diameter_m *
          diameter_m * length_m);
}

Groups groups_of(const DrumSetting& s) {
  return Groups{
      s.length_m / s.diameter_m,                                                // Pi1
      s.wetted_area_m2() / (s.length_m * s.length_m),                           // Pi2
      froude_number(s.speed_rad_per_s, s.diameter_m),                           // Pi3
      flow_rate_number(s.flow_rate_m3_per_s, s.speed_rad_per_s, s.diameter_m),  // Pi4
      fill_level(s.mass_kg, s.material, s.diameter_m, s.length_m),              // Pi5
  };
}

double spray_time_s(const DrumSetting& s) { return s.liquid_volume_m3 / s.flow_rate_m3_per_s; }

// The paper compares scales by revolutions (Fig. 9B, 12B); at the end of spray they are
// t_spray Omega / 2 pi, which the rules keep: M Omega / Q ~ N^3 N^-1/2 N^-5/2 = N^0 (errata).
double revolutions_at_end_of_spray(const DrumSetting& s) {
  return spray_time_s(s) * s.speed_rad_per_s / (2.0 * pi);
}

// A bed at rest in a circle fills a circular segment; its flat surface is the segment's chord.
// The segment with central angle theta holds (theta - sin theta) / (2 pi) of the circle, which
// rises monotonically from 0 to 1 over (0, 2 pi), so bisection finds theta for any fill level.
double bed_chord_m(double fill_level, double diameter_m) {
  double low = 0.0, high = 2.0 * pi;
  for (int i = 0; i < 200 && high - low > 1e-15; ++i) {
    const double mid = 0.5 * (low + high);
    ((mid - std::sin(mid)) / (2.0 * pi) < fill_level ? low : high) = mid;
  }
  return diameter_m * std::sin(0.25 * (low + high));  // 2 R sin(theta / 2)
}

DerivedFigures derived_figures(const DrumSetting& s) {
  const Groups g = groups_of(s);
  DerivedFigures f{};
  f.spray_time_s = spray_time_s(s);
  f.revolutions_at_end_of_spray = revolutions_at_end_of_spray(s);
  f.wall_tip_speed_m_per_s = s.speed_rad_per_s * s.diameter_m / 2.0;
  // Fr = 1 is where the wall's centrifugal acceleration equals g: Omega_c = sqrt(2 g / D), so
  // Omega / Omega_c = sqrt(Fr).
  f.fraction_of_critical_speed = std::sqrt(g.froude);
  f.critical_speed_rpm = std::sqrt(2.0 * gravity_m_per_s2 / s.diameter_m) * 60.0 / (2.0 * pi);
  f.bed_surface_area_m2 = bed_chord_m(g.fill_level, s.diameter_m) * s.length_m;
  f.liquid_to_load_m3_per_kg = s.liquid_volume_m3 / s.mass_kg;
  f.pore_filling = s.liquid_volume_m3 / (s.material.pore_volume_m3_per_kg * s.mass_kg);
  f.diameter_to_particle = s.diameter_m / s.material.particle_diameter_m;
  return f;
}

// The paper finds that particle size does not matter above D/d 10 (Sec. 5.2, Fig. 15A); the
// numbers quoted are scaleup's own, measured by halving d alone in Table 2's lab drum.
std::optional<std::string> diameter_to_particle_note(double lab_diameter_to_particle,
                                                     double plant_diameter_to_particle) {
  const double ratio = plant_diameter_to_particle / lab_diameter_to_particle;
  if (std::abs(std::log(ratio)) < std::log(1.1)) return std::nullopt;
  return "D/d: lab " + fmt::sig(lab_diameter_to_particle, 3) + ", plant " +
         fmt::sig(plant_diameter_to_particle, 3) + ": not one of the five groups, and the plant's is " +
         fmt::sig(ratio, 3) +
         " x the lab's. The paper finds that particle size does not matter above D/d 10 (Sec. 5.2); "
         "scaleup's DEM finds that it does: in Table 2's lab drum, halving d alone (D/d 32 to 65) "
         "moves RSD 0.1 from 266 to 311 revolutions (17 % later) and parts the curves by 0.055 at "
         "25 % of the spray, with the same final RSD (README, \"D/d is a sixth group\"). scaleup "
         "verify shows it for a design, and verify --diameter-ratio runs both scales at one D/d to "
         "judge the five groups alone";
}

}  // namespace scaleup
