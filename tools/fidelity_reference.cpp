#include "fidelity_reference.hpp"

#include "scaleup/rsd.hpp"
#include "scaleup/scaling.hpp"

#include <cmath>

namespace scaleup::cli {

namespace {

using nlohmann::json;

constexpr const char* identity_keys[] = {"lab_input", "scale", "fidelity", "dem", "first_seed"};

json run_json(const ScaleRun& r) {
  return {{"revolutions", r.curve.revolutions}, {"time_s", r.curve.time_s},
          {"rsd", r.curve.rsd},
          {"spray_end_revolutions",
           r.spray_end_revolutions ? json(*r.spray_end_revolutions) : json()},
          {"wall_time_s", r.wall_s}, {"particle_steps", r.particle_steps},
          {"particles", r.particles}};
}

std::vector<double> finite_numbers(const InputObject& o, const char* key) {
  const json& a = o.raw(key);
  if (!a.is_array()) o.fail(key, "must be an array of numbers");
  std::vector<double> out;
  out.reserve(a.size());
  for (const json& x : a) {
    if (!x.is_number() || !std::isfinite(x.get<double>()))
      o.fail(key, "must hold finite numbers only, found " + show_value(x));
    out.push_back(x.get<double>());
  }
  return out;
}

ScaleRun read_run(const InputObject& o) {
  ScaleRun r;
  r.curve.revolutions = finite_numbers(o, "revolutions");
  r.curve.time_s = finite_numbers(o, "time_s");
  r.curve.rsd = finite_numbers(o, "rsd");
  if (r.curve.time_s.size() != r.curve.rsd.size() ||
      r.curve.revolutions.size() != r.curve.rsd.size())
    o.fail("rsd", "revolutions, time_s and rsd must have one value per sample each");
  try {
    rsd::check_curve(r.curve, 2, o.path_of("rsd"));
  } catch (const rsd::DataError& e) {
    throw InputError(e.what());
  }
  if (o.raw("spray_end_revolutions").is_null())
    r.spray_end_revolutions.reset();
  else
    r.spray_end_revolutions = o.number("spray_end_revolutions", Bound::non_negative);
  r.wall_s = o.number("wall_time_s", Bound::non_negative);
  // Work is counted in particle-steps, far beyond a dimensionless number's 1e9.
  const json& steps = o.raw("particle_steps");
  if (!steps.is_number() || !(steps.get<double>() >= 0 && steps.get<double>() <= 1e18))
    o.fail("particle_steps", "must be a number of particle-steps from 0 to 1e18");
  r.particle_steps = steps.get<double>();
  r.particles = o.integer("particles", 2, 1L << 40);
  o.reject_unknown();
  return r;
}

}  // namespace

json reference_identity(const json& lab_input, double scale, const json& fidelity,
                        const json& dem, long first_seed) {
  return {{"lab_input", lab_input}, {"scale", scale}, {"fidelity", fidelity}, {"dem", dem},
          {"first_seed", first_seed}};
}

json stored_reference_json(const ReferenceRuns& runs, const json& identity, const json& made_by) {
  // Every file in data/ says where its numbers come from.
  json j = {{"source", "the direct coupled runs of scaleup bench fidelity's reference, made by "
                       "the command in made_by; not a lab case"},
            {"identity", identity}, {"made_by", made_by}};
  for (int s = 0; s < 2; ++s) {
    json list = json::array();
    for (const ScaleRun& r : runs[s]) list.push_back(run_json(r));
    j["runs"][scale_names[s]] = list;
  }
  return j;
}

ReferenceRuns read_stored_reference(const std::string& path, const json& identity) {
  const json j = read_json_file(path);
  const InputObject top(j, input_excerpt(path, 200));
  const InputObject id = top.object("identity");
  for (const char* key : identity_keys)
    if (id.raw(key) != identity.at(key))
      id.fail(key, "differs from this bench's (" + show_value(identity.at(key)) +
                       "): the stored reference was made from another scene or settings");
  id.reject_unknown();
  if (!top.raw("made_by").is_object()) top.fail("made_by", "must be an object");
  top.optional_text("source");
  const InputObject runs = top.object("runs");
  ReferenceRuns out;
  for (int s = 0; s < 2; ++s) {
    const json& list = runs.raw(scale_names[s]);
    if (!list.is_array() || list.size() < 2)
      runs.fail(scale_names[s], "must list at least two replicate runs (the noise floor compares them)");
    for (std::size_t k = 0; k < list.size(); ++k) {
      const std::string where = runs.path_of(scale_names[s]) + "[" + std::to_string(k) + "]";
      if (!list[k].is_object()) throw InputError(where + ": must be an object");
      out[s].push_back(read_run(InputObject(list[k], where)));
    }
  }
  runs.reject_unknown();
  top.reject_unknown();
  return out;
}

}  // namespace scaleup::cli
