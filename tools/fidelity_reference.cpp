#include "fidelity_reference.hpp"

#include "option_checks.hpp"

#include "scaleup/rsd.hpp"
#include "scaleup/scaling.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>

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

// A curve read from `o`: one value per sample each, finite, increasing, at least two samples.
void check_read_curve(const InputObject& o, const rsd::Curve& c) {
  if (c.time_s.size() != c.rsd.size() || c.revolutions.size() != c.rsd.size())
    o.fail("rsd", "revolutions, time_s and rsd must have one value per sample each");
  try {
    rsd::check_curve(c, 2, o.path_of("rsd"));
  } catch (const rsd::DataError& e) {
    throw InputError(e.what());
  }
}

// Work is counted in particle-steps, far beyond a dimensionless number's 1e9.
double read_particle_steps(const InputObject& o, const char* key) {
  const json& steps = o.raw(key);
  if (!steps.is_number() || !(steps.get<double>() >= 0 && steps.get<double>() <= 1e18))
    o.fail(key, "must be a number of particle-steps from 0 to 1e18");
  return steps.get<double>();
}

ScaleRun read_run(const InputObject& o) {
  ScaleRun r;
  r.curve.revolutions = finite_numbers(o, "revolutions");
  r.curve.time_s = finite_numbers(o, "time_s");
  r.curve.rsd = finite_numbers(o, "rsd");
  check_read_curve(o, r.curve);
  if (o.raw("spray_end_revolutions").is_null())
    r.spray_end_revolutions.reset();
  else
    r.spray_end_revolutions = o.number("spray_end_revolutions", Bound::non_negative);
  r.wall_s = o.number("wall_time_s", Bound::non_negative);
  r.particle_steps = read_particle_steps(o, "particle_steps");
  r.particles = o.integer("particles", 2, 1L << 40);
  o.reject_unknown();
  return r;
}

// One scale of a stored knob row: its curve (times from the drum's speed where the file kept
// none), wall time, particles and work (its share of the row's where the file kept only the sum:
// the analysis reports the sum alone).
ScaleRun read_row_run(const InputObject& row, const char* scale, double revolutions_per_s) {
  ScaleRun r;
  const InputObject curve = row.object("curves").object(scale);
  r.curve.revolutions = finite_numbers(curve, "revolutions");
  r.curve.rsd = finite_numbers(curve, "rsd");
  if (curve.has("time_s")) {
    r.curve.time_s = finite_numbers(curve, "time_s");
  } else {
    for (double rev : r.curve.revolutions) r.curve.time_s.push_back(rev / revolutions_per_s);
  }
  check_read_curve(curve, r.curve);
  r.wall_s = row.object("wall_time_s_by_scale").number(scale, Bound::non_negative);
  r.particles = row.object("particles").integer(scale, 2, 1L << 40);
  if (row.has("particle_steps_by_scale")) {
    r.particle_steps = read_particle_steps(row.object("particle_steps_by_scale"), scale);
  } else {
    const InputObject walls = row.object("wall_time_s_by_scale");
    const double total_wall =
        walls.number("lab", Bound::non_negative) + walls.number("plant", Bound::non_negative);
    r.particle_steps =
        read_particle_steps(row, "particle_steps") * (total_wall > 0 ? r.wall_s / total_wall : 0.5);
  }
  return r;
}

// The seeds an earlier bench gave its knob runs: a list, or (files from before lists) the first,
// the others following it.
std::vector<long> stored_knob_seeds(const InputObject& seeds, std::size_t count) {
  const json& k = seeds.raw("knob_runs");
  std::vector<long> out;
  for (std::size_t j = 0; j < count; ++j) {
    const json& x = k.is_array() ? (j < k.size() ? k[j] : json()) : k;
    if (!x.is_number_integer())
      seeds.fail("knob_runs", "must be a seed or a list of seeds, one per knob run");
    out.push_back(x.get<long>() + (k.is_array() ? 0L : static_cast<long>(j)));
  }
  return out;
}

}  // namespace

json reference_identity(const json& lab_input, double scale, const json& fidelity,
                        const json& dem, long first_seed) {
  return {{"lab_input", lab_input}, {"scale", scale}, {"fidelity", fidelity}, {"dem", dem},
          {"first_seed", first_seed}};
}

json stored_reference_json(const StoredReference& reference, const json& identity,
                           const json& made_by) {
  // Every file in data/ says where its numbers come from.
  json j = {{"source",
             "the direct coupled runs of scaleup bench fidelity's reference, made by "
             "the command in made_by; not a lab case"},
            {"identity", identity},
            {"made_by", made_by},
            {"replicate_seeds", reference.seeds}};
  for (int s = 0; s < 2; ++s) {
    json list = json::array();
    for (const ScaleRun& r : reference.runs[s]) list.push_back(run_json(r));
    j["runs"][scale_names[s]] = list;
  }
  return j;
}

StoredReference read_stored_reference(const std::string& path, const json& identity) {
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
  StoredReference out;
  for (int s = 0; s < 2; ++s) {
    const json& list = runs.raw(scale_names[s]);
    if (!list.is_array() || list.size() < 2)
      runs.fail(scale_names[s], "must list at least two replicate runs (the noise floor compares them)");
    if (list.size() > static_cast<std::size_t>(max_replicates))
      runs.fail(scale_names[s], "lists more than " + std::to_string(max_replicates) + " runs");
    for (std::size_t k = 0; k < list.size(); ++k) {
      const std::string where = runs.path_of(scale_names[s]) + "[" + std::to_string(k) + "]";
      if (!list[k].is_object()) throw InputError(where + ": must be an object");
      out.runs[s].push_back(read_run(InputObject(list[k], where)));
    }
  }
  runs.reject_unknown();
  // Replicate k of the lab and of the plant are one filling seed's.
  const std::size_t n = out.runs[0].size();
  if (out.runs[1].size() != n)
    runs.fail("plant", "must list as many runs as the lab (" + std::to_string(n) + ")");
  if (!top.has("replicate_seeds")) {
    const long first = identity.at("first_seed").get<long>();
    for (std::size_t k = 0; k < n; ++k) out.seeds.push_back(first + static_cast<long>(k));
  } else {
    const json& seeds = top.raw("replicate_seeds");
    if (!seeds.is_array() || seeds.size() != n)
      top.fail("replicate_seeds", "must list one seed per replicate (" + std::to_string(n) + ")");
    for (const json& x : seeds) {
      if (!x.is_number_integer() || x.get<long>() < 0 || x.get<long>() > max_seed)
        top.fail("replicate_seeds", "must hold seeds from 0 to " + std::to_string(max_seed) +
                                        ", found " + show_value(x));
      if (std::find(out.seeds.begin(), out.seeds.end(), x.get<long>()) != out.seeds.end())
        top.fail("replicate_seeds",
                 "repeats seed " + show_value(x) + ": a replicate must be a run of its own");
      out.seeds.push_back(x.get<long>());
    }
  }
  top.reject_unknown();
  return out;
}

std::vector<StoredKnobRow> read_stored_knob_rows(const std::string& path, const json& identity,
                                                 const std::vector<KnobSetting>& settings,
                                                 const std::vector<long>& knob_seeds,
                                                 std::array<double, 2> revolutions_per_s) {
  const json j = read_json_file(path);
  const InputObject top(j, input_excerpt(path, 200));
  const InputObject ref = top.object("reference");
  // The rows stand for runs of this bench only if they ran its scene and settings.
  for (auto [theirs, ours] : {std::pair{"input", "lab_input"}, std::pair{"scale", "scale"},
                              std::pair{"fidelity", "fidelity"}, std::pair{"dem", "dem"}})
    if (ref.raw(theirs) != identity.at(ours))
      ref.fail(theirs, "differs from this bench's (" + input_excerpt(identity.at(ours).dump(), 80) +
                           "): its knob rows ran another scene or settings");
  const InputObject seeds = ref.object("seeds");
  const json& rows = top.raw("rows");
  if (!rows.is_array()) top.fail("rows", "must be an array");
  std::vector<StoredKnobRow> out;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string where = top.path_of("rows") + "[" + std::to_string(i) + "]";
    if (!rows[i].is_object()) throw InputError(where + ": must be an object");
    const InputObject row(rows[i], where);
    const std::optional<std::string> knob = row.optional_text("knob");
    if (!knob) row.fail("knob", "missing");
    if (*knob == "reference") continue;
    const json& fidelity = row.raw("fidelity");
    const auto same = std::find_if(settings.begin() + 1, settings.end(), [&](const KnobSetting& k) {
      return k.knob == *knob && to_json(k.fidelity) == fidelity;
    });
    if (same == settings.end())
      row.fail("fidelity", "is none of this bench's settings of " + input_excerpt(*knob, 40));
    StoredKnobRow r{*same, {}};
    r.setting.setting = row.optional_text("setting").value_or(same->setting);
    // Rows from before the key ran one seed each.
    r.setting.seeds =
        static_cast<int>(row.optional_integer("seeds", 1, max_replicates).value_or(1));
    const std::vector<long> used =
        stored_knob_seeds(seeds, static_cast<std::size_t>(r.setting.seeds));
    for (std::size_t k = 0; k < used.size(); ++k)
      if (k >= knob_seeds.size() || used[k] != knob_seeds[k])
        seeds.fail("knob_runs",
                   "gave knob run " + std::to_string(k) + " seed " + std::to_string(used[k]) +
                       ", not this reference's knob seed: it may share a replicate's filling");
    for (int s = 0; s < 2; ++s) {
      if (row.has("stopped_by_guard")) {
        const json& why = row.object("stopped_by_guard").raw(scale_names[s]);
        if (why.is_string()) r.runs[s].stopped_by_guard = why.get<std::string>();
      } else {
        r.runs[s] = read_row_run(row, scale_names[s], revolutions_per_s[s]);
      }
    }
    if (row.has("stopped_by_guard") && !r.runs[0].stopped_by_guard && !r.runs[1].stopped_by_guard)
      row.fail("stopped_by_guard", "names no guard at either scale");
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace scaleup::cli
