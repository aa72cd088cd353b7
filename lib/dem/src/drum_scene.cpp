// A drum setting as a DEM scene (scaleup/dem.hpp, "a drum setting as a scene").
#include "scaleup/dem.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace scaleup::dem {

namespace {

using nlohmann::json;

std::string num(double x) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.4g", x);
  return buffer;
}

json material_json(const Material& m) {
  return {{"shear_modulus_pa", m.shear_modulus_pa},   {"poisson_ratio", m.poisson_ratio},
          {"restitution", m.restitution},             {"static_friction", m.static_friction},
          {"rolling_friction", m.rolling_friction}};
}

}  // namespace

json to_json(const Fidelity& f) {
  json j;
  j["geometry"] = f.geometry == Geometry::slice ? "slice" : "full";
  j["slice_width_factor"] = f.slice_width_factor;
  j["particle_diameter_m"] = f.particle_diameter_m ? json(*f.particle_diameter_m) : json();
  j["diameter_ratio"] = f.diameter_ratio ? json(*f.diameter_ratio) : json();
  j["extra_revolutions"] = f.extra_revolutions ? json(*f.extra_revolutions) : json("10 %");
  j["rayleigh_fraction"] = f.rayleigh_fraction;
  j["shear_modulus_scale"] = f.shear_modulus_scale;
  j["replay_revolutions"] = f.replay_revolutions ? json(*f.replay_revolutions) : json("off");
  j["settle_max_s"] = f.settle_max_s;
  j["samples_per_run"] = f.samples_per_run;
  return j;
}

ModelSettings read_model_settings(const json& block) {
  ModelSettings s;
  s.particle.density_kg_per_m3 = 0;  // from the drum setting
  if (block.is_null()) return s;
  InputObject in(block, "dem");
  // The scene reader's bounds (lib/dem read_material); density comes from the drum setting.
  for (auto [key, material] : {std::pair{"particle", &s.particle}, std::pair{"wall", &s.wall}})
    if (const auto m = in.optional_object(key))
      *material = read_material(*m, *material, MaterialKeys::missing_from_defaults, false);
  LiquidModel law;
  law.transfer_coefficient = s.transfer_coefficient;
  law.transfer = s.transfer;
  read_transfer_law(in, law);
  s.transfer_coefficient = law.transfer_coefficient;
  s.transfer = law.transfer;
  if (auto d = in.optional_quantity("droplet_diameter", Dimension::length))
    s.droplet_diameter_m = *d;
  if (auto rho = in.optional_quantity("liquid_density", Dimension::density))
    s.liquid_density_kg_per_m3 = *rho;
  in.reject_unknown();
  return s;
}

json to_json(const ModelSettings& s) {
  return {{"particle", material_json(s.particle)},
          {"wall", material_json(s.wall)},
          {"transfer_coefficient", s.transfer_coefficient},
          {"transfer", transfer_name(s.transfer)},
          {"droplet_diameter_m", s.droplet_diameter_m},
          {"liquid_density_kg_per_m3", s.liquid_density_kg_per_m3},
          {"source", "Shen et al. Table 1 (shear modulus 2e6 Pa, Poisson 0.25, restitution 0.5, "
                     "static friction 0.8, rolling friction 0.1) unless the input's dem block "
                     "overrides them"}};
}

json without_dem_block(const json& input, json& dem_block) {
  json copy = input;
  dem_block = json();
  if (copy.is_object() && copy.contains("dem")) {
    dem_block = copy["dem"];
    copy.erase("dem");
  }
  return copy;
}

DrumScene scene_for_drum(const DrumSetting& drum, const Fidelity& f, const ModelSettings& settings,
                       std::uint64_t seed) {
  DrumScene b;
  const double D = drum.diameter_m;
  if (f.particle_diameter_m) {
    b.particle_diameter_m = *f.particle_diameter_m;
    b.particle_size_mode = "coarse-grained: the same d at every scale";
  } else if (f.diameter_ratio) {
    b.particle_diameter_m = D / *f.diameter_ratio;
    b.particle_size_mode = "coarse-grained: the same D/d at every scale";
  } else {
    b.particle_diameter_m = drum.material.particle_diameter_m;
    b.particle_size_mode = "real";
  }
  const double d = b.particle_diameter_m;
  const double ratio = D / d;
  if (ratio < 2.0)
    throw InputError("--particle-diameter: d = " + num(d) + " m leaves D/d = " + num(ratio) +
                     " at D = " + num(D) + " m; a drum needs D/d of at least 2");
  if (ratio < 10.0)
    b.notes.push_back("D/d = " + num(ratio) + " at D = " + num(D) +
                      " m is below 10, where Sec. 5.2 finds that particle size affects the RSD");

  const bool slice = f.geometry == Geometry::slice;
  const double spot = drum.wetted_spot_diameter_m;
  b.width_m = drum.length_m;
  if (slice) {
    // A width below about two diameters would let a particle touch its own periodic image.
    b.width_m = std::min(drum.length_m, std::max(spot * f.slice_width_factor, 2.2 * d));
    if (spot * f.slice_width_factor > drum.length_m)
      b.notes.push_back("the slice would be wider than the drum: its width is the drum length");
  }
  b.load_fraction = b.width_m / drum.length_m;

  DrumSetting& s = b.simulated;
  s = drum;
  s.length_m = b.width_m;
  s.mass_kg = drum.mass_kg * b.load_fraction;
  s.liquid_volume_m3 = drum.liquid_volume_m3 * b.load_fraction;  // the lab's liquid-to-load ratio
  if (slice) {
    // One nozzle over the slice, delivering the drum's spray per unit of load: the slice then
    // ends its spray at the design's revolutions (M Omega / Q, Sec. 4) and sees the drum's
    // loading rate. One nozzle's full flow on a spot-wide slice would load it nozzles x L / W
    // times faster than the drum, whose axial mixing spreads the spray over the whole length.
    s.nozzles = 1;
    s.flow_rate_m3_per_s = drum.flow_rate_m3_per_s * b.load_fraction;
  }
  s.material.particle_diameter_m = d;
  b.spray_end_revolutions = revolutions_at_end_of_spray(s);

  const double particle_mass =
      drum.material.particle_density_kg_per_m3 * std::numbers::pi * d * d * d / 6.0;
  const double count_wanted = std::round(s.mass_kg / particle_mass);
  if (!(count_wanted <= static_cast<double>(max_particles)))
    throw InputError("load.mass: " + num(s.mass_kg) + " kg in the " + (slice ? "slice" : "drum") +
                     " is " + num(count_wanted) + " particles of " + num(d) +
                     " m; a scene holds at most " + num(static_cast<double>(max_particles)) +
                     " (coarse-grain with --particle-diameter or --diameter-ratio)");
  const long count = static_cast<long>(count_wanted);
  if (count < 20)
    throw InputError("--particle-diameter: d = " + num(d) + " m leaves " +
                     std::to_string(count) + " particles in the " +
                     (slice ? "slice" : "drum") + "; at least 20 are needed for an RSD");

  Scene& sc = b.scene;
  sc.drum_diameter_m = D;
  sc.drum_length_m = b.width_m;
  sc.axial_boundary = slice ? AxialBoundary::periodic : AxialBoundary::walls;
  sc.speed_rad_per_s = drum.speed_rad_per_s;
  sc.particle_size.kind = SizeDistribution::Kind::single;
  sc.particle_size.mean_m = d;
  sc.particle_count = count;
  sc.particle = settings.particle;
  sc.particle.density_kg_per_m3 = drum.material.particle_density_kg_per_m3;
  sc.wall = settings.wall;
  // Softer contacts (issue 6): the Rayleigh time, and with it the step, grows as G^-1/2.
  sc.particle.shear_modulus_pa *= f.shear_modulus_scale;
  sc.wall.shear_modulus_pa *= f.shear_modulus_scale;
  sc.rayleigh_fraction = f.rayleigh_fraction;
  sc.settle_max_s = f.settle_max_s;
  const double extra = f.extra_revolutions ? *f.extra_revolutions : 0.1 * b.spray_end_revolutions;
  sc.revolutions = b.spray_end_revolutions + extra;
  sc.seed = seed;
  SprayModel spray;
  spray.flow_rate_m3_per_s = s.flow_rate_m3_per_s;
  spray.liquid_density_kg_per_m3 = settings.liquid_density_kg_per_m3;
  // Coarse-graining scales the droplets with the particles, so that a particle's pores take as
  // many droplets as a real one's: that count, (d / droplet diameter)^3 x pore filling, sets how
  // unevenly the first droplets load the bed. Unscaled, Table 3's 10 and 30 cm slices at D/d 32
  // (particles of 0.5 and 1.5 times the real 6.2 mm) take 27 times as many droplets per particle
  // at the large scale as at the small one, and the small slice's curve lies up to 0.23 in RSD
  // above the large one's (bench/verdicts.sh at --diameter-ratio 32.258).
  const double real_droplet_m = drum.droplet_diameter_m.value_or(settings.droplet_diameter_m);
  const double real_particle_m = drum.material.particle_diameter_m;
  spray.droplet_diameter_m = real_droplet_m * d / real_particle_m;
  if (d != real_particle_m)
    b.notes.push_back("droplets coarse-grained with the particles: " + num(real_droplet_m * 1e3) +
                      " mm x " + num(d / real_particle_m) + " = " +
                      num(spray.droplet_diameter_m * 1e3) +
                      " mm, the real number of droplets per particle");
  spray.volume_m3 = s.liquid_volume_m3;
  for (int i = 0; i < s.nozzles; ++i) {
    // Side by side at the axial centre, spot next to spot (Sec. 4, Fig. 4).
    const double offset = (i - 0.5 * (s.nozzles - 1)) * spot;
    spray.nozzles.push_back({0.5 * b.width_m + offset, 0.0, spot});
  }
  sc.spray = spray;
  LiquidModel liquid;
  liquid.pore_volume_m3_per_kg = drum.material.pore_volume_m3_per_kg;
  liquid.transfer_coefficient = settings.transfer_coefficient;
  liquid.transfer = settings.transfer;
  if (f.replay_revolutions) {
    // Replay carries liquid over recorded mechanics, so the mechanics must not depend on it.
    liquid.mass_follows_liquid = false;
    ReplaySettings replay;
    replay.record_revolutions = *f.replay_revolutions;
    sc.replay = replay;
    b.notes.push_back("replay: mass_follows_liquid is false, so the flow does not feel the "
                      "liquid's weight (at most pore volume x liquid density = " +
                      num(100 * drum.material.pore_volume_m3_per_kg * 1000) +
                      " % of the dry mass with water)");
  }
  sc.liquid = liquid;
  try {
    run_size(sc);
  } catch (const InputError& e) {
    throw InputError(std::string("the ") + (slice ? "slice" : "drum") + " simulated for D = " +
                     num(D) + " m: " + e.what());
  }

  json& j = b.description;
  j["geometry"] = slice ? "slice" : "full";
  j["axial_boundary"] = slice ? "periodic" : "walls";
  j["drum_diameter_m"] = D;
  j["simulated_length_m"] = b.width_m;
  j["load_fraction"] = b.load_fraction;
  j["particles"] = count;
  j["particle_diameter_m"] = d;
  j["diameter_to_particle"] = ratio;
  j["particle_size_mode"] = b.particle_size_mode;
  j["load_kg"] = s.mass_kg;
  j["speed_rpm"] = drum.speed_rpm();
  j["flow_rate_L_per_h"] = s.flow_rate_L_per_h();
  j["nozzles"] = s.nozzles;
  j["wetted_spot_diameter_m"] = spot;
  j["liquid_volume_m3"] = s.liquid_volume_m3;
  j["droplet_diameter_m"] = spray.droplet_diameter_m;
  j["spray_end_revolutions"] = b.spray_end_revolutions;
  j["run_revolutions"] = sc.revolutions;
  j["time_step_s"] = plan_time_step(sc).time_step_s;
  j["seed"] = seed;
  j["mass_follows_liquid"] = liquid.mass_follows_liquid;
  j["notes"] = b.notes;
  return b;
}

}  // namespace scaleup::dem
