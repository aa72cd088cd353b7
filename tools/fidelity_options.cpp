#include "fidelity_options.hpp"

#include "scaleup/scaling.hpp"

namespace scaleup::cli {

using nlohmann::json;

void add_fidelity_options(CLI::App* cmd, FidelityOptions& o) {
  cmd->add_option("--geometry", o.geometry, "slice (default: periodic, one nozzle) or full");
  cmd->add_option("--slice-width-factor", o.slice_width_factor,
                  "slice width / wetted spot diameter (default 1; at least 2.2 d)");
  cmd->add_option("--particle-diameter", o.particle_diameter,
                  "coarse-grain: the same d at both scales (default: the real size)");
  cmd->add_option("--diameter-ratio", o.diameter_ratio,
                  "coarse-grain: the same D/d at both scales");
  cmd->add_option("--extra-revolutions", o.extra_revolutions,
                  "revolutions after the end of spray (default 10 % of the spray revolutions)");
  cmd->add_option("--settle", o.settle, "longest settling before rotation (default 1 s)");
  cmd->add_option("--rayleigh-fraction", o.rayleigh_fraction,
                  "time step / Rayleigh time (default 0.35, chosen by `bench fidelity`; at most "
                  "0.5; 0.2 is the direct run)");
  cmd->add_option("--shear-modulus-scale", o.shear_modulus_scale,
                  "softer contacts: G of particles and walls times this (0, 1]; dt grows as "
                  "G^-1/2 (default 1)");
  cmd->add_option("--replay", o.replay,
                  "off, or K: record K revolutions of the steady flow and carry the liquid on "
                  "over them (needs mass_follows_liquid false, which it sets; default 1)");
}

Fidelity fidelity_from(const FidelityOptions& o) {
  Fidelity f;
  if (o.geometry == "full") f.geometry = Geometry::full;
  else if (o.geometry != "slice")
    throw InputError("--geometry = \"" + o.geometry + "\": expected slice or full");
  if (o.slice_width_factor) {
    if (!(*o.slice_width_factor > 0))
      throw InputError("--slice-width-factor = " + std::to_string(*o.slice_width_factor) +
                       ": must be above 0");
    f.slice_width_factor = *o.slice_width_factor;
  }
  if (!o.particle_diameter.empty() && o.diameter_ratio)
    throw InputError("--particle-diameter and --diameter-ratio: give one of them");
  if (!o.particle_diameter.empty())
    f.particle_diameter_m =
        parse_quantity(json(o.particle_diameter), Dimension::length, "--particle-diameter");
  if (o.diameter_ratio) {
    if (!(*o.diameter_ratio >= 2))
      throw InputError("--diameter-ratio = " + std::to_string(*o.diameter_ratio) +
                       ": D/d must be at least 2");
    f.diameter_ratio = o.diameter_ratio;
  }
  if (o.extra_revolutions) {
    if (!(*o.extra_revolutions >= 0))
      throw InputError("--extra-revolutions = " + std::to_string(*o.extra_revolutions) +
                       ": must be >= 0");
    f.extra_revolutions = o.extra_revolutions;
  }
  if (o.rayleigh_fraction) {
    if (!(*o.rayleigh_fraction > 0 && *o.rayleigh_fraction <= dem::max_rayleigh_fraction))
      throw InputError("--rayleigh-fraction = " + std::to_string(*o.rayleigh_fraction) +
                       ": must be in (0, " + std::to_string(dem::max_rayleigh_fraction) +
                       "], below the measured stability limits (README)");
    f.rayleigh_fraction = *o.rayleigh_fraction;
  }
  if (o.shear_modulus_scale) {
    if (!(*o.shear_modulus_scale > 0 && *o.shear_modulus_scale <= 1))
      throw InputError("--shear-modulus-scale = " + std::to_string(*o.shear_modulus_scale) +
                       ": must be in (0, 1]");
    f.shear_modulus_scale = *o.shear_modulus_scale;
  }
  if (!o.replay.empty() && o.replay != "off") {
    double k = 0;
    try {
      std::size_t used = 0;
      k = std::stod(o.replay, &used);
      if (used != o.replay.size()) k = 0;
    } catch (const std::exception&) {
      k = 0;
    }
    if (!(k >= 0.5 && k <= 50))
      throw InputError("--replay = \"" + o.replay +
                       "\": expected off or the revolutions to record, 0.5 to 50");
    f.replay_revolutions = k;
  }
  f.settle_max_s = parse_quantity(json(o.settle), Dimension::time, "--settle");
  return f;
}

json to_json(const FidelityOptions& o) {
  const auto opt = [](const std::optional<double>& x) { return x ? json(*x) : json(); };
  return {{"geometry", o.geometry},
          {"particle_diameter", o.particle_diameter},
          {"settle", o.settle},
          {"replay", o.replay},
          {"slice_width_factor", opt(o.slice_width_factor)},
          {"diameter_ratio", opt(o.diameter_ratio)},
          {"extra_revolutions", opt(o.extra_revolutions)},
          {"rayleigh_fraction", opt(o.rayleigh_fraction)},
          {"shear_modulus_scale", opt(o.shear_modulus_scale)}};
}

FidelityOptions fidelity_options_from(const json& j) {
  const auto opt = [&](const char* k) {
    return !j.contains(k) || j[k].is_null() ? std::nullopt
                                            : std::optional<double>(j[k].get<double>());
  };
  FidelityOptions o;
  o.geometry = j.value("geometry", o.geometry);
  o.particle_diameter = j.value("particle_diameter", o.particle_diameter);
  o.settle = j.value("settle", o.settle);
  o.replay = j.value("replay", o.replay);
  o.slice_width_factor = opt("slice_width_factor");
  o.diameter_ratio = opt("diameter_ratio");
  o.extra_revolutions = opt("extra_revolutions");
  o.rayleigh_fraction = opt("rayleigh_fraction");
  o.shear_modulus_scale = opt("shear_modulus_scale");
  return o;
}

}  // namespace scaleup::cli
