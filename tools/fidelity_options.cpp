#include "fidelity_options.hpp"
#include "option_checks.hpp"

#include "scaleup/scaling.hpp"

namespace scaleup::cli {

using nlohmann::json;

namespace {

// The range of each knob, for the command line and again for a resumed run's saved options.
constexpr Limits slice_width_limits{0, 100, true};
constexpr Limits rayleigh_limits{0, dem::max_rayleigh_fraction, true, false, "", 1.0,
                                 "below the measured stability limits (README)"};
constexpr Limits shear_scale_limits{0, 1, true};
constexpr Limits replay_limits{0.5, 50, false, false, "", 1.0,
                               "off, or the revolutions to record"};

// The option's value, if given, within its range.
std::optional<double> within(const char* option, const std::optional<double>& value,
                             const Limits& limits) {
  if (value) checked(option, *value, limits);
  return value;
}

}  // namespace

void add_fidelity_options(CLI::App* cmd, FidelityOptions& o) {
  cmd->add_option("--geometry", o.geometry, "slice (default: periodic, one nozzle) or full");
  number_in(cmd->add_option("--slice-width-factor", o.slice_width_factor,
                            "slice width / wetted spot diameter (default 1; at least 2.2 d)"),
            slice_width_limits);
  quantity_in(cmd->add_option("--particle-diameter", o.particle_diameter,
                              "coarse-grain: the same d at both scales (default: the real size)"),
              Dimension::length, particle_diameter_limits);
  number_in(cmd->add_option("--diameter-ratio", o.diameter_ratio,
                            "coarse-grain: the same D/d at both scales"),
            diameter_ratio_limits);
  number_in(cmd->add_option("--extra-revolutions", o.extra_revolutions,
                            "revolutions after the end of spray (default 10 % of the spray "
                            "revolutions)"),
            extra_revolutions_limits);
  quantity_in(cmd->add_option("--settle", o.settle,
                              "longest settling before rotation (default 1 s)"),
              Dimension::time, settle_limits);
  number_in(cmd->add_option("--rayleigh-fraction", o.rayleigh_fraction,
                            "time step / Rayleigh time (default 0.35, chosen by `bench "
                            "fidelity`; at most 0.5; 0.2 is the direct run)"),
            rayleigh_limits);
  number_in(cmd->add_option("--shear-modulus-scale", o.shear_modulus_scale,
                            "softer contacts: G of particles and walls times this (0, 1]; dt "
                            "grows as G^-1/2 (default 1)"),
            shear_scale_limits);
  cmd->add_option("--replay", o.replay,
                  "off, or K: record K revolutions of the steady flow and carry the liquid on "
                  "over them (needs mass_follows_liquid false, which it sets; default 1)");
}

dem::Fidelity fidelity_from(const FidelityOptions& o) {
  dem::Fidelity f;
  if (o.geometry == "full") f.geometry = dem::Geometry::full;
  else if (o.geometry != "slice")
    throw InputError("--geometry = " + show_value(json(o.geometry)) + ": expected slice or full");
  if (o.slice_width_factor)
    f.slice_width_factor = checked("--slice-width-factor", *o.slice_width_factor,
                                   slice_width_limits);
  if (!o.particle_diameter.empty() && o.diameter_ratio)
    throw InputError("--particle-diameter and --diameter-ratio: give one of them");
  if (!o.particle_diameter.empty())
    f.particle_diameter_m = option_value("--particle-diameter", o.particle_diameter,
                                         Dimension::length, 1.0, particle_diameter_limits);
  f.diameter_ratio = within("--diameter-ratio", o.diameter_ratio, diameter_ratio_limits);
  f.extra_revolutions =
      within("--extra-revolutions", o.extra_revolutions, extra_revolutions_limits);
  if (o.rayleigh_fraction)
    f.rayleigh_fraction = checked("--rayleigh-fraction", *o.rayleigh_fraction, rayleigh_limits);
  if (o.shear_modulus_scale)
    f.shear_modulus_scale =
        checked("--shear-modulus-scale", *o.shear_modulus_scale, shear_scale_limits);
  if (o.replay == "off") {
    f.replay_revolutions.reset();
  } else if (!o.replay.empty()) {
    const std::optional<double> k = plain_number(o.replay);
    if (!k)
      throw InputError("--replay = " + show_value(json(o.replay)) +
                       ": expected off or the revolutions to record, 0.5 to 50");
    f.replay_revolutions = checked("--replay", o.replay, *k, replay_limits);
  }
  if (!o.settle.empty())
    f.settle_max_s = option_value("--settle", o.settle, Dimension::time, 1.0, settle_limits);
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
