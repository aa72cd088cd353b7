// Reading a scene file (issue #3, Scene): every quantity with its unit, every bad key named.
#include "rolling_models.hpp"
#include "scaleup/dem.hpp"
#include "scaleup/scaling.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <cstdio>
#include <limits>
#include <numeric>

namespace scaleup::dem {

RollingModelNames rolling_model_names(RollingModel model) { return rolling_model_row(model).names; }

Material read_material(const InputObject& in, const Material& defaults, MaterialKeys keys,
                       bool with_density) {
  const bool required = keys == MaterialKeys::all_required;
  auto quantity = [&](const char* key, Dimension d, double fallback) {
    return required ? in.quantity(key, d) : in.optional_quantity(key, d).value_or(fallback);
  };
  auto number = [&](const char* key, Bound b, double fallback) {
    return required ? in.number(key, b) : in.optional_number(key, b).value_or(fallback);
  };
  Material m = defaults;
  if (with_density) m.density_kg_per_m3 = quantity("density", Dimension::density, m.density_kg_per_m3);
  m.shear_modulus_pa = quantity("shear_modulus", Dimension::pressure, m.shear_modulus_pa);
  // Thermodynamic bounds of an isotropic solid.
  m.poisson_ratio = number("poisson_ratio", Bound::any, m.poisson_ratio);
  if (!(m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5))
    in.fail("poisson_ratio", "must lie in (-1, 0.5)");
  m.restitution = number("restitution", Bound::any, m.restitution);
  if (!(m.restitution > 0.0 && m.restitution <= 1.0)) in.fail("restitution", "must lie in (0, 1]");
  m.static_friction = number("static_friction", Bound::non_negative, m.static_friction);
  m.rolling_friction = in.optional_number("rolling_friction", Bound::non_negative)
                           .value_or(required ? 0.0 : m.rolling_friction);
  in.reject_unknown();
  return m;
}

namespace {
// The scene key's value, by the table's names; a value not there is refused naming them all.
RollingModel rolling_model_named(const InputObject& in, const std::string& name) {
  std::string choices;
  for (std::size_t k = 0; k < std::size(rolling_models); ++k) {
    const RollingModelRow& row = rolling_models[k];
    if (row.names.scene_key == name) return row.model;
    choices += std::string(k == 0 ? "" : k + 1 < std::size(rolling_models) ? ", " : " or ") + "\"" +
               std::string(row.names.scene_key) + "\"";
  }
  in.fail("rolling_model", "expected " + choices);
}
}  // namespace

double SizeDistribution::min_m() const {
  switch (kind) {
    case Kind::single: return mean_m;
    case Kind::normal: return std::max(mean_m - 3.0 * std_m, 0.1 * mean_m);
    case Kind::discrete: return *std::min_element(sizes_m.begin(), sizes_m.end());
  }
  return mean_m;
}

double SizeDistribution::max_m() const {
  switch (kind) {
    case Kind::single: return mean_m;
    case Kind::normal: return mean_m + 3.0 * std_m;
    case Kind::discrete: return *std::max_element(sizes_m.begin(), sizes_m.end());
  }
  return mean_m;
}

double SizeDistribution::mean_volume_m3() const {
  const double k = std::numbers::pi / 6.0;
  switch (kind) {
    case Kind::single: return k * std::pow(mean_m, 3);
    case Kind::normal:  // E[d^3] of a normal: mu^3 + 3 mu sigma^2 (truncation ignored, < 1 %)
      return k * (std::pow(mean_m, 3) + 3.0 * mean_m * std_m * std_m);
    case Kind::discrete: {
      double sum = 0.0;
      for (std::size_t i = 0; i < sizes_m.size(); ++i) sum += fractions[i] * std::pow(sizes_m[i], 3);
      return k * sum;
    }
  }
  return 0.0;
}

namespace {

SizeDistribution read_size(const InputObject& particles) {
  SizeDistribution s;
  const nlohmann::json& d = particles.raw("diameter");
  const std::string key = particles.path_of("diameter");
  if (d.is_string() || d.is_number()) {
    s.mean_m = parse_quantity(d, Dimension::length, key);
    if (!(s.mean_m > 0.0)) particles.fail("diameter", "must be greater than zero");
    return s;
  }
  if (d.is_object()) {
    const InputObject dist(d, key);
    if (dist.text("distribution") != "normal")
      dist.fail("distribution", "only \"normal\" is known (or give a list of sizes)");
    s.kind = SizeDistribution::Kind::normal;
    s.mean_m = dist.quantity("mean", Dimension::length);
    s.std_m = dist.quantity("std", Dimension::length, Bound::non_negative);
    if (s.std_m > 0.3 * s.mean_m) dist.fail("std", "must be at most 0.3 x mean (truncated at 3 std)");
    dist.reject_unknown();
    return s;
  }
  if (!d.is_array() || d.empty())
    particles.fail("diameter", "expected a length, {\"distribution\": ...} or a list of sizes");
  s.kind = SizeDistribution::Kind::discrete;
  for (std::size_t i = 0; i < d.size(); ++i) {
    const InputObject entry(d[i], key + "[" + std::to_string(i) + "]");
    s.sizes_m.push_back(entry.quantity("size", Dimension::length));
    s.fractions.push_back(entry.number("fraction"));
    entry.reject_unknown();
  }
  const double total = std::accumulate(s.fractions.begin(), s.fractions.end(), 0.0);
  if (std::abs(total - 1.0) > 1e-6) particles.fail("diameter", "number fractions must sum to 1");
  return s;
}

SprayModel read_spray(const InputObject& in) {
  SprayModel sp;
  sp.flow_rate_m3_per_s = in.quantity("flow_rate", Dimension::flow_rate);
  sp.liquid_density_kg_per_m3 =
      in.optional_quantity("liquid_density", Dimension::density).value_or(1000.0);
  sp.droplet_diameter_m = in.optional_quantity("droplet_diameter", Dimension::length).value_or(1e-3);
  sp.volume_m3 = in.optional_quantity("volume", Dimension::volume);
  if (in.has("start")) {
    const nlohmann::json& start = in.raw("start");
    if (start == "after_settle") sp.start_delay_s = 0.0;
    else sp.start_delay_s = parse_quantity(start, Dimension::time, in.path_of("start"));
    if (!(sp.start_delay_s >= 0.0)) in.fail("start", "must be \"after_settle\" or a time >= 0");
  }
  const nlohmann::json& list = in.raw("nozzles");
  if (!list.is_array() || list.empty()) in.fail("nozzles", "expected a non-empty list of nozzles");
  for (std::size_t k = 0; k < list.size(); ++k) {
    const InputObject nz(list[k], in.path_of("nozzles") + "[" + std::to_string(k) + "]");
    Nozzle n;
    n.axial_position_m = nz.quantity("axial_position", Dimension::length, Bound::any);
    n.lateral_position_m =
        nz.optional_quantity("lateral_position", Dimension::length, Bound::any).value_or(0.0);
    n.wetted_spot_diameter_m = nz.quantity("wetted_spot_diameter", Dimension::length);
    nz.reject_unknown();
    sp.nozzles.push_back(n);
  }
  in.reject_unknown();
  return sp;
}

ReplaySettings read_replay(const InputObject& in) {
  ReplaySettings r;
  r.record_revolutions = in.optional_number("record_revolutions").value_or(r.record_revolutions);
  if (!(r.record_revolutions >= 0.1)) in.fail("record_revolutions", "must be at least 0.1");
  r.frames_per_revolution = static_cast<int>(
      in.optional_integer("frames_per_revolution", 1, 10000).value_or(r.frames_per_revolution));
  r.steady_energy_tolerance =
      in.optional_number("steady_energy_tolerance").value_or(r.steady_energy_tolerance);
  r.steady_angle_tolerance_deg =
      in.optional_number("steady_angle_tolerance_deg").value_or(r.steady_angle_tolerance_deg);
  r.max_wait_revolutions =
      in.optional_number("max_wait_revolutions", Bound::non_negative).value_or(r.max_wait_revolutions);
  in.reject_unknown();
  return r;
}

LiquidModel read_liquid(const InputObject& in) {
  LiquidModel lq;
  lq.pore_volume_m3_per_kg = in.quantity("pore_volume", Dimension::specific_volume);
  read_transfer_law(in, lq);
  lq.mass_follows_liquid = in.flag("mass_follows_liquid", true);
  in.reject_unknown();
  return lq;
}

Sampling read_sampling(const InputObject& in) {
  Sampling sm;
  if (in.has("every")) {
    const nlohmann::json& every = in.raw("every");
    const std::string key = in.path_of("every");
    const std::optional<NumberAndUnit> rev =
        every.is_string() ? split_number_and_unit(every.get_ref<const std::string&>()) : std::nullopt;
    if (rev && (rev->unit == "rev" || rev->unit == "revolutions")) {
      const double n = parse_quantity(nlohmann::json(rev->number), Dimension::dimensionless, key);
      if (!(n > 0.0)) in.fail("every", "must be greater than zero");
      sm.every_revolutions = n;
    } else {
      sm.every_s = parse_quantity(every, Dimension::time, key);
      if (!(*sm.every_s > 0.0)) in.fail("every", "must be greater than zero (e.g. \"0.5 rev\" or \"5 min\")");
    }
  }
  if (auto ex = in.optional_object("experiment")) {
    if (ex->has("axial_fractions")) {
      const nlohmann::json& f = ex->raw("axial_fractions");
      if (!f.is_array() || f.size() < 2) ex->fail("axial_fractions", "expected a list of at least 2 numbers in [0, 1]");
      sm.axial_fractions.clear();
      for (const auto& v : f) {
        if (!v.is_number() || v.get<double>() < 0.0 || v.get<double>() > 1.0)
          ex->fail("axial_fractions", "expected numbers in [0, 1]");
        sm.axial_fractions.push_back(v.get<double>());
      }
    }
    if (auto k = ex->optional_integer("particles_per_sample", 2, 100000)) sm.particles_per_sample = static_cast<int>(*k);
    ex->reject_unknown();
  }
  if (auto b = in.optional_integer("axial_bins", 2, 10000)) sm.axial_bins = static_cast<int>(*b);
  in.reject_unknown();
  return sm;
}

// Liquid beyond what the pores hold is runnable (it stays on supersaturated particles and keeps
// moving) but rarely meant: more than 5 % over the pore volume is said.
void warn_about_spray(Scene& s, const RunSize& size) {
  if (!s.spray || !s.spray->volume_m3) return;
  const double bed_mass_kg = static_cast<double>(size.particles) *
                             s.particle_size.mean_volume_m3() * s.particle.density_kg_per_m3;
  const double pores_m3 = s.liquid->pore_volume_m3_per_kg * bed_mass_kg;
  const double ratio = *s.spray->volume_m3 / pores_m3;
  if (!(ratio > 1.05)) return;
  char shown[32];
  std::snprintf(shown, sizeof shown, "%.3g", ratio);
  s.warnings.push_back(std::string("spray.volume: ") + shown +
                       " times the bed's pore volume; the excess stays on supersaturated "
                       "particles (dry impregnation sprays 1.0)");
}

}  // namespace

Scene read_scene(const nlohmann::json& scene_json) {
  const InputObject in(scene_json, "");
  Scene s;
  if (in.has("source")) in.text("source");
  if (in.has("notes")) in.raw("notes");

  const InputObject drum = in.object("drum");
  s.drum_diameter_m = drum.quantity("diameter", Dimension::length);
  s.drum_length_m = drum.quantity("length", Dimension::length);
  const std::string axial = drum.optional_text("axial_boundary").value_or("periodic");
  if (axial == "periodic") s.axial_boundary = AxialBoundary::periodic;
  else if (axial == "walls") s.axial_boundary = AxialBoundary::walls;
  else drum.fail("axial_boundary", "expected \"periodic\" or \"walls\"");
  drum.reject_unknown();

  s.speed_rad_per_s = in.quantity("speed", Dimension::angular_speed, Bound::non_negative);

  const InputObject particles = in.object("particles");
  s.particle_size = read_size(particles);
  s.particle_count = particles.optional_integer("count", 1, max_particles);
  s.fill_level = particles.optional_number("fill_level");
  if (s.particle_count.has_value() == s.fill_level.has_value())
    particles.fail(s.particle_count ? "count" : "fill_level", "give exactly one of count and fill_level");
  if (s.fill_level && !(*s.fill_level < 1.0)) particles.fail("fill_level", "must lie in (0, 1)");
  if (auto phi = particles.optional_number("packing_fraction")) {
    if (*phi > 0.74) particles.fail("packing_fraction", "must lie in (0, 0.74]");
    s.packing_fraction = *phi;
  }
  particles.reject_unknown();

  s.particle = read_material(in.object("material"), Material{}, MaterialKeys::all_required, true);
  s.wall = in.has("wall")
               ? read_material(in.object("wall"), s.particle, MaterialKeys::all_required, false)
               : s.particle;
  s.wall.density_kg_per_m3 = s.particle.density_kg_per_m3;
  if (const auto rolling = in.optional_text("rolling_model")) s.rolling_model = rolling_model_named(in, *rolling);
  const std::string normal = in.optional_text("normal_model").value_or("hertz_edem");
  if (normal == "hertz_edem") s.normal_model = NormalModel::hertz_edem;
  else if (normal == "hertz_no_tension") s.normal_model = NormalModel::hertz_no_tension;
  else in.fail("normal_model", "expected \"hertz_edem\" or \"hertz_no_tension\"");

  if (auto ts = in.optional_object("time_step")) {
    if (auto f = ts->optional_number("rayleigh_fraction")) s.rayleigh_fraction = *f;
    s.time_step_s = ts->optional_quantity("seconds", Dimension::time);
    ts->reject_unknown();
  }
  if (auto run = in.optional_object("run")) {
    s.settle_max_s = run->optional_quantity("settle", Dimension::time, Bound::non_negative).value_or(1.0);
    s.revolutions = run->optional_number("revolutions", Bound::non_negative).value_or(3.0);
    if (s.revolutions > 1e6) run->fail("revolutions", "must be at most 1e6");
    run->reject_unknown();
  }
  if (auto seed = in.optional_integer("seed", 0, std::numeric_limits<long>::max())) s.seed = static_cast<std::uint64_t>(*seed);
  if (auto sp = in.optional_object("spray")) s.spray = read_spray(*sp);
  if (auto lq = in.optional_object("liquid")) s.liquid = read_liquid(*lq);
  if (auto sm = in.optional_object("sampling")) s.sampling = read_sampling(*sm);
  if (auto rp = in.optional_object("replay")) s.replay = read_replay(*rp);
  in.reject_unknown();
  if (s.replay && !(s.spray && s.liquid && !s.liquid->mass_follows_liquid))
    in.fail("replay", "needs spray, liquid and liquid.mass_follows_liquid = false (the "
                      "recorded flow must not depend on the liquid it carries)");
  if (s.spray && !s.liquid) in.fail("spray", "needs a \"liquid\" section (pore_volume)");
  if (s.spray)
    for (std::size_t k = 0; k < s.spray->nozzles.size(); ++k) {
      const Nozzle& n = s.spray->nozzles[k];
      const std::string key = "spray.nozzles[" + std::to_string(k) + "]";
      if (s.axial_boundary == AxialBoundary::walls &&
          (n.axial_position_m < 0.0 || n.axial_position_m > s.drum_length_m))
        throw InputError(key + ".axial_position: outside the drum (0 .. drum.length)");
      if (n.wetted_spot_diameter_m >= s.drum_diameter_m)
        throw InputError(key + ".wetted_spot_diameter: larger than the drum");
    }

  // Geometry that the kernel cannot represent, named by the key that causes it.
  const double d_max = s.particle_size.max_m();
  if (d_max >= 0.5 * s.drum_diameter_m)
    throw InputError("particles.diameter: " + std::to_string(d_max) +
                     " m is too large for drum.diameter " + std::to_string(s.drum_diameter_m) + " m");
  if (s.axial_boundary == AxialBoundary::periodic && s.drum_length_m < 2.2 * d_max)
    drum.fail("length", "a periodic slice must be at least 2.2 particle diameters long");
  if (s.axial_boundary == AxialBoundary::walls && s.drum_length_m < 2.0 * d_max)
    drum.fail("length", "must be at least two particle diameters");
  plan_time_step(s);  // refuses a step above the stability bound, naming it
  const RunSize size = run_size(s);  // refuses what the machine cannot hold or finish
  warn_about_spray(s, size);
  return s;
}

}  // namespace scaleup::dem
