// Reading one drum setting in the lab-case format of issue #2; every rejection names its key.
#include "design_parts.hpp"
#include "format.hpp"

#include <cmath>
#include <numbers>

namespace scaleup {

double DrumSetting::speed_rpm() const { return speed_rad_per_s * 60.0 / (2.0 * std::numbers::pi); }

double DrumSetting::flow_rate_L_per_h() const { return flow_rate_m3_per_s * 3.6e6; }

double DrumSetting::wetted_area_m2() const {
  // Pi2's A_wetted: the paper's spots are circles, one per nozzle, side by side (Sec. 2, Sec. 4).
  return nozzles * std::numbers::pi * wetted_spot_diameter_m * wetted_spot_diameter_m / 4.0;
}

namespace detail {

// "source" documents where the numbers come from; "notes" may be one string or a list of them.
void accept_documentation(const InputObject& in) {
  if (in.has("source")) (void)in.text("source");
  if (!in.has("notes")) return;
  const nlohmann::json& notes = in.raw("notes");
  if (notes.is_string()) return;
  if (!notes.is_array()) in.fail("notes", "expected a string or a list of strings");
  for (const nlohmann::json& n : notes)
    if (!n.is_string()) in.fail("notes", "expected a string or a list of strings");
}

}  // namespace detail

namespace {

double number_in_range(const InputObject& in, std::string_view key, double low, double high,
                       bool high_included, std::string_view why) {
  const double x = in.number(key, Bound::any);
  if (!(x > low) || !(high_included ? x <= high : x < high)) in.fail(key, why);
  return x;
}

Material read_material(const InputObject& in) {
  Material m;
  m.particle_density_kg_per_m3 = in.quantity("particle_density", Dimension::density);
  // 0.74 = pi/(3 sqrt 2), the densest packing of equal spheres: no bed of spheres packs closer.
  m.packing_fraction = number_in_range(in, "packing_fraction", 0.0, 0.74, true,
                                       "must be in (0, 0.74] (0.74 is the densest packing of "
                                       "equal spheres)");
  m.pore_volume_m3_per_kg = in.quantity("pore_volume", Dimension::specific_volume);
  m.particle_diameter_m = in.quantity("particle_diameter", Dimension::length);
  in.reject_unknown();
  return m;
}

}  // namespace

DrumSetting read_drum_setting(const nlohmann::json& value, std::string path) {
  const InputObject in(value, std::move(path));
  detail::accept_documentation(in);
  DrumSetting s;

  const InputObject drum = in.object("drum");
  s.diameter_m = drum.quantity("diameter", Dimension::length);
  s.length_m = drum.quantity("length", Dimension::length);
  drum.reject_unknown();

  s.speed_rad_per_s = in.quantity("speed", Dimension::angular_speed);

  const InputObject material = in.object("material");
  s.material = read_material(material);
  if (!(s.material.particle_diameter_m < 0.5 * s.diameter_m))
    material.fail("particle_diameter", "must be below half the drum diameter (" +
                                           fmt::length(s.diameter_m) + ")");

  const InputObject spray = in.object("spray");
  s.flow_rate_m3_per_s = spray.quantity("flow_rate", Dimension::flow_rate);
  s.nozzles = static_cast<int>(spray.integer("nozzles", 1, 1000));
  s.wetted_spot_diameter_m = spray.quantity("wetted_spot_diameter", Dimension::length);
  s.droplet_diameter_m = spray.optional_quantity("droplet_diameter", Dimension::length);
  spray.reject_unknown();

  const InputObject load = in.object("load");
  const std::optional<double> stated_fill =
      load.has("fill_level")
          ? std::optional(number_in_range(load, "fill_level", 0.0, 1.0, false, "must be in (0, 1)"))
          : std::nullopt;
  if (load.has("mass")) {
    // Both given: the mass is what was weighed, the fill level is what was said; the audit
    // compares them (Table 2's 1.7 kg is 17.4 %, not the 30 % of Sec. 4.1).
    s.mass_kg = load.quantity("mass", Dimension::mass);
    s.stated_fill_level = stated_fill;
    const double fill = fill_level(s.mass_kg, s.material, s.diameter_m, s.length_m);
    if (!(fill < 1.0))
      load.fail("mass", "needs " + fmt::fixed(fill, 2) +
                            " drum volumes at this density and packing; the fill level must be "
                            "below 1");
  } else if (stated_fill) {
    // Pi5 solved for the mass: M = FL rho_p phi pi D^2 L / 4 (Sec. 2).
    s.mass_kg = *stated_fill * s.material.particle_density_kg_per_m3 * s.material.packing_fraction *
                std::numbers::pi * s.diameter_m * s.diameter_m * s.length_m / 4.0;
  } else {
    throw InputError(load.path_of("mass") + ": missing (give load.mass or load.fill_level)");
  }
  load.reject_unknown();

  if (const auto liquid = in.optional_object("liquid")) {
    s.liquid_volume_m3 = liquid->quantity("volume", Dimension::volume);
    s.liquid_volume_stated = true;
    liquid->reject_unknown();
  } else {
    // Dry impregnation fills the pores exactly: liquid = pore volume x mass (Sec. 3, Sec. 4.1).
    s.liquid_volume_m3 = s.material.pore_volume_m3_per_kg * s.mass_kg;
  }

  const double fill = fill_level(s.mass_kg, s.material, s.diameter_m, s.length_m);
  const double bed_surface_m2 = bed_chord_m(fill, s.diameter_m) * s.length_m;
  if (s.wetted_area_m2() > bed_surface_m2)
    spray.fail("wetted_spot_diameter",
               "the wetted area " + fmt::area(s.wetted_area_m2()) + " (" +
                   std::to_string(s.nozzles) + " spots) is larger than the bed surface " +
                   fmt::area(bed_surface_m2) + " (chord " +
                   fmt::length(bed_chord_m(fill, s.diameter_m)) + " x length " +
                   fmt::length(s.length_m) + " at fill level " + fmt::fixed(fill, 3) + ")");
  in.reject_unknown();
  return s;
}

}  // namespace scaleup
