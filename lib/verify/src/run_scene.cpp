// The run loop of one scene (scaleup/verify.hpp, "one run", says what it promises).
#include "scaleup/verify.hpp"
#include "liquid_sampling.hpp"
#include "run_state.hpp"

#include "scaleup/scaling.hpp"

#include <algorithm>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <stdexcept>

namespace scaleup::verify {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string num(double x) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.4g", x);
  return buffer;
}

long rotation_steps(const dem::Scene& scene, double dt) {
  if (scene.revolutions <= 0.0) return 0;
  const double rotation_s = scene.revolutions * 2.0 * std::numbers::pi / scene.speed_rad_per_s;
  return std::max(1L, std::lround(rotation_s / dt));
}

// The step count of the first event k * interval after `done` (k counts on from its last value),
// so that events sit on the time grid of the interval rather than drifting by rounding.
long next_event_step(double interval_s, double dt, long done, long& k) {
  long step = 0;
  do step = std::lround(static_cast<double>(++k) * interval_s / dt);
  while (step <= done);
  return step;
}

void check_interval_against_step(const std::string& option, const Interval& interval,
                                 double interval_s, double dt) {
  if (interval_s >= dt) return;
  const std::string given = interval.unit == Interval::Unit::revolutions
                                ? num(interval.value) + " rev (" + num(interval_s) + " s)"
                                : num(interval_s) + " s";
  throw InputError(option + " = " + given + " is shorter than the time step " + num(dt) + " s");
}

}  // namespace

double Interval::seconds(double speed_rad_per_s, std::string_view option) const {
  if (unit == Unit::seconds) return value;
  if (!(speed_rad_per_s > 0.0))
    throw InputError(std::string(option) + " = " + num(value) +
                     " rev: the drum does not turn (speed 0); give the interval in seconds");
  return value * 2.0 * std::numbers::pi / speed_rad_per_s;
}

Interval parse_interval(std::string_view option, const std::string& text) {
  const std::string name(option);
  const std::string shown = show_value(nlohmann::json(text));
  const std::optional<NumberAndUnit> parts = split_number_and_unit(text);
  if (!parts)
    throw InputError(name + " = " + shown +
                     ": no finite decimal number at its start (e.g. \"0.5 rev\")");
  const double number = parts->number;
  const std::string& unit = parts->unit;
  if (unit.empty())
    throw InputError(name + " = " + shown + ": no unit; give revolutions (\"0.5 rev\") or a " +
                     "time (\"0.1 s\", \"20 ms\")");
  Interval interval;
  if (unit == "rev" || unit == "revs" || unit == "revolution" || unit == "revolutions") {
    interval.unit = Interval::Unit::revolutions;
    interval.value = parse_quantity(nlohmann::json(number), Dimension::dimensionless, name);
  } else if (unit_dimension(unit) == Dimension::time) {
    interval.unit = Interval::Unit::seconds;
    interval.value = parse_quantity(nlohmann::json(text), Dimension::time, name);
  } else {
    throw InputError(name + " = " + shown + ": unknown unit \"" + input_excerpt(unit) +
                     "\"; expected rev (revolutions) or a time (" +
                     std::string(accepted_units(Dimension::time)) + ")");
  }
  if (!std::isfinite(interval.value) || !(interval.value > 0.0))
    throw InputError(name + " = " + shown + ": must be a finite interval greater than zero");
  return interval;
}

long planned_steps(const dem::Scene& scene) {
  const double dt = dem::plan_time_step(scene).time_step_s;
  long rotation = rotation_steps(scene, dt);
  if (scene.replay && scene.revolutions > 0) {
    // Mechanics until the flow is steady (two revolutions at the earliest, max_wait at the
    // latest: three is typical) and over the recording; replayed steps cost next to nothing.
    const double direct = std::min(3.0, scene.replay->max_wait_revolutions) +
                          scene.replay->record_revolutions;
    rotation = std::min(rotation, static_cast<long>(rotation * direct / scene.revolutions));
  }
  return static_cast<long>(scene.settle_max_s / dt) + rotation;
}

namespace {
void require_finite_at(const nlohmann::json& value, const std::string& path,
                       const std::string& file) {
  if (value.is_object()) {
    for (const auto& [key, item] : value.items())
      require_finite_at(item, path.empty() ? key : path + "." + key, file);
  } else if (value.is_array()) {
    for (std::size_t i = 0; i < value.size(); ++i)
      require_finite_at(value[i], path + "[" + std::to_string(i) + "]", file);
  } else if (value.is_number_float() && !std::isfinite(value.get<double>())) {
    throw std::runtime_error(file + ": " + path + " is " +
                             (std::isnan(value.get<double>()) ? "nan" : "inf") +
                             ": the run produced a non-finite value; nothing was written");
  }
}
}  // namespace

void require_finite(const nlohmann::json& value, const std::string& file) {
  require_finite_at(value, "", file);
}

RunResult run_scene(const dem::Scene& scene, const RunOptions& options) {
  const Clock::time_point start = Clock::now();
  // Refuse what cannot run before spending time on the filling.
  if (scene.revolutions > 0.0 && !(scene.speed_rad_per_s > 0.0))
    throw InputError("speed = 0: the drum does not turn, so run.revolutions = " +
                     num(scene.revolutions) + " never completes (give a speed or revolutions 0)");
  const double dt = dem::plan_time_step(scene).time_step_s;
  const long end = rotation_steps(scene, dt);
  double sample_s = 0, dump_s = 0;
  if (end > 0) {
    sample_s = options.sample_every.seconds(scene.speed_rad_per_s, "--sample-every");
    check_interval_against_step("--sample-every", options.sample_every, sample_s, dt);
  }
  if (options.dump_every) {
    if (options.snapshot_dir.empty()) throw std::logic_error("run_scene: dumps need snapshot_dir");
    dump_s = options.dump_every->seconds(scene.speed_rad_per_s, "--dump-every");
    check_interval_against_step("--dump-every", *options.dump_every, dump_s, dt);
  }
  const CheckpointOptions& cp = options.checkpoint;
  LoopState st;
  if ((!options.fork_path.empty() || !options.start_from.empty()) && !options.recast_seed)
    throw std::logic_error("run_scene: a fork or a start from one needs recast_seed");
  const bool resuming = cp.resume && !cp.path.empty() && run_state_exists(cp.path);
  const bool from_fork = !resuming && !options.start_from.empty();
  dem::Simulation sim = resuming    ? load_run_state(cp.path, scene, st)
                        : from_fork ? load_run_state(options.start_from, scene, st)
                                    : dem::Simulation(scene);
  if (from_fork) sim.reseed_droplets(*options.recast_seed);
  if (options.threads > 0) sim.set_threads(options.threads);
  const double n = static_cast<double>(sim.size());
  const double target_rev = scene.revolutions;
  RunResult& result = st.result;
  auto report = [&](const char* phase, long rotation_done) {
    if (!options.progress) return;
    const double rate = st.step_wall_s > 0 ? n * sim.steps() / st.step_wall_s : 0.0;
    const double eta = rate > 0 ? n * static_cast<double>(end - rotation_done) / rate : -1.0;
    options.progress({phase, sim.time_s(), sim.revolutions(), target_rev, rate, eta});
  };
  auto dump = [&] {
    char name[32];
    std::snprintf(name, sizeof name, "/snapshot_%06ld.vtk", st.dump_k);
    result.snapshots.push_back(options.snapshot_dir + name);
    dem::write_vtk(sim, result.snapshots.back());
  };
  auto sample = [&] {
    result.rows.push_back({sim.time_s(), sim.revolutions(), dem::observe(sim)});
    if (scene.spray) sample_liquid(result.liquid, sim, false);
  };

  Clock::time_point t0 = Clock::now();
  if (!resuming && !from_fork) {
    report("settling", 0);
    st.settled = sim.settle();
    st.step_wall_s += seconds_since(t0);
    st.settle_steps = sim.steps();
    st.settle_time_s = sim.time_s();
    result.liquid = start_liquid_series(scene);
    sample();
    st.settled_bed = result.rows.front().observed;
    if (options.dump_every) dump();
    st.next_sample = end > 0 ? std::min(end, next_event_step(sample_s, dt, 0, st.sample_k)) : 0;
    if (options.dump_every) st.next_dump = next_event_step(dump_s, dt, 0, st.dump_k);
    if (options.fixed_chunk_steps > 0) st.chunk = options.fixed_chunk_steps;
  }
  // Where droplet replicates start when this run never replays: the settled bed.
  if (!resuming && !from_fork && !options.fork_path.empty()) save_run_state(settled_fork(options.fork_path), sim, st);
  auto save_to = [&](const std::string& path) {
    st.earlier_wall_s += seconds_since(start);
    save_run_state(path, sim, st);
    st.earlier_wall_s -= seconds_since(start);
  };
  auto save = [&] { save_to(cp.path); };
  Clock::time_point last_checkpoint = Clock::now();
  while (st.done < end) {
    // A run without a checkpoint stops too (nothing saved), so that a signal or another run's
    // failure ends a batch of them rather than waiting for all to finish.
    if (cp.stop_requested && cp.stop_requested()) {
      const std::string where = "interrupted at " + num(sim.revolutions()) + " rev";
      if (cp.path.empty()) throw RunInterrupted(where);
      save();
      throw RunInterrupted(where + "; checkpoint " + cp.path + ".state.json");
    }
    if (!cp.path.empty() && seconds_since(last_checkpoint) >= cp.every_wall_s) {
      save();
      last_checkpoint = Clock::now();
    }
    long limit = st.done + st.chunk;
    if (scene.spray && !sim.spray_finished()) {
      // Stop within a step of the end of spray, so its RSD is sampled there and not later.
      const double left_s = (sim.spray_target_kg() - sim.liquid_sprayed_kg()) /
                            (scene.spray->flow_rate_m3_per_s * scene.spray->liquid_density_kg_per_m3);
      limit = std::min(limit, st.done + std::max(1L, static_cast<long>(left_s / dt)));
    }
    const long target = std::min({st.next_sample, st.next_dump, limit});
    if (options.threads_wanted && options.threads_wanted->load() != sim.threads())
      sim.set_threads(options.threads_wanted->load());
    t0 = Clock::now();
    sim.step(target - st.done);
    st.step_wall_s += seconds_since(t0);
    st.done = target;
    if (st.done == st.next_sample) {
      sample();
      st.next_sample = std::min(end, next_event_step(sample_s, dt, st.done, st.sample_k));
    }
    if (scene.spray && sim.spray_finished() && !st.spray_was_finished) {
      st.spray_was_finished = true;
      sample_liquid(result.liquid, sim, true);
    }
    if (st.done == st.next_dump) {
      dump();
      st.next_dump = next_event_step(dump_s, dt, st.done, st.dump_k);
    }
    // About ten progress calls a second whatever the particle count, unless the chunks must not
    // depend on the wall clock (a resumable run: the end-of-spray sample falls on a chunk end).
    if (st.step_wall_s > 0 && options.fixed_chunk_steps <= 0)
      st.chunk = std::clamp(static_cast<long>(0.1 * sim.steps() / st.step_wall_s), 1L, 10000L);
    // The fork is taken at a chunk's end, so that where it falls does not depend on the clock.
    if (!options.fork_path.empty() && !sim.recasting_replay_droplets() &&
        sim.replay_status().phase == dem::Simulation::ReplayStatus::Phase::replaying) {
      save_to(options.fork_path);
      sim.reseed_droplets(*options.recast_seed);
    }
    report("rotating", st.done);
  }
  // A finished run keeps its last state, so that a resume after a stop elsewhere need not redo it.
  if (!cp.path.empty()) save();
  return finish_run(scene, options, sim, st, sample_s, seconds_since(start));
}

std::string timeseries_csv(const std::vector<TimeseriesRow>& rows) {
  std::string out =
      "time_s,revolutions,kinetic_energy_J,angle_of_repose_deg,mean_speed_m_per_s,"
      "coordination_number,wall_slip_ratio,airborne_fraction,surface_bend_deg,fill_level,"
      "upper_half_fraction\n";
  char line[512];
  for (const TimeseriesRow& row : rows) {
    const dem::Observables& o = row.observed;
    char angle[32] = "", bend[32] = "", fill[32] = "";
    if (surface_found(o)) {
      std::snprintf(angle, sizeof angle, "%.9g", o.angle_of_repose_deg);
      std::snprintf(bend, sizeof bend, "%.9g", o.surface_bend_deg);
    }
    if (fill_found(o)) std::snprintf(fill, sizeof fill, "%.9g", o.fill_level);
    std::snprintf(line, sizeof line, "%.9g,%.9g,%.9g,%s,%.9g,%.9g,%.9g,%.9g,%s,%s,%.9g\n",
                  row.time_s, row.revolutions, o.kinetic_energy_j, angle, o.mean_speed_m_per_s,
                  o.coordination_number, o.wall_slip_ratio, o.airborne_fraction, bend, fill,
                  o.upper_half_fraction);
    out += line;
  }
  return out;
}

}  // namespace scaleup::verify
