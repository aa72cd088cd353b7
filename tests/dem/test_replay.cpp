// Replay of the steady flow (issue 6): what it must keep exactly (liquid, the spray's schedule,
// checkpoints) and the one-to-one re-identification it rests on. How far its RSD curves are from
// a direct run's is measured by `scaleup bench fidelity`, not asserted here.
#include "scenes.hpp"

#include "../../lib/dem/src/replay.hpp"  // match_nearest, an internal of lib/dem

#include "scaleup/scaling.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

using namespace scaleup::dem;
using scaleup::dem::testing::same_state;

namespace {

// A small fast-turning slice whose spray lasts several revolutions, recording half a revolution.
Scene replay_slice(LiquidModel::Transfer transfer) {
  Scene s;
  s.drum_diameter_m = 0.06;
  s.drum_length_m = 0.02;
  s.speed_rad_per_s = 30.0 * 2.0 * M_PI / 60.0;
  s.particle_size.mean_m = 5e-3;
  s.particle_count = 90;
  s.settle_max_s = 0.3;
  LiquidModel liquid;
  liquid.mass_follows_liquid = false;
  liquid.transfer = transfer;
  s.liquid = liquid;
  SprayModel spray;
  spray.flow_rate_m3_per_s = 1.0e-3 / 3600.0;  // 1 L/h on ~9 g: the spray ends in ~6 rev
  spray.nozzles = {Nozzle{0.01, 0.0, 0.02}};
  s.spray = spray;
  ReplaySettings replay;
  replay.record_revolutions = 0.5;
  replay.frames_per_revolution = 20;
  replay.max_wait_revolutions = 1.0;
  s.replay = replay;
  return s;
}

double revolution_s(const Scene& s) { return 2.0 * M_PI / s.speed_rad_per_s; }

}  // namespace

TEST_CASE("replay conserves liquid and ends the spray when the direct run does",
          "[dem][replay]") {
  for (auto transfer : {LiquidModel::Transfer::per_contact, LiquidModel::Transfer::per_step}) {
    // Twice the slice's spray rate: the spray ends in ~3 rev, still five recorded passes after
    // the recording, and the direct run that checks the schedule stops there.
    Scene s = replay_slice(transfer);
    s.spray->flow_rate_m3_per_s *= 2.0;
    Scene direct_scene = s;
    direct_scene.replay.reset();
    Simulation replayed(s), direct(direct_scene);
    replayed.settle();
    direct.settle();
    const long per_revolution = std::lround(revolution_s(s) / replayed.time_step().time_step_s);
    while (!replayed.spray_finished()) {
      replayed.step(per_revolution / 4);
      REQUIRE(replayed.revolutions() < 30.0);
    }
    while (!direct.spray_finished()) direct.step(per_revolution / 4);
    replayed.step(2 * per_revolution);
    const Simulation::ReplayStatus r = replayed.replay_status();
    INFO("transfer " << (transfer == LiquidModel::Transfer::per_step ? "per_step" : "per_contact")
                     << ": recording from " << r.recording_start_revolutions << " rev, "
                     << r.contact_events << " contact events, " << r.droplet_hits
                     << " droplets, " << r.recording_mib << " MiB, mean match distance "
                     << r.mean_match_distance_m << " m");
    REQUIRE(r.phase == Simulation::ReplayStatus::Phase::replaying);
    CHECK(r.boundaries >= 5);
    // Steady by then, or recording from max_wait_revolutions (checked once a frame).
    CHECK(r.recording_start_revolutions <= 1.0 + 1.0 / 20 + 1e-9);
    CHECK(r.contact_events > 0);
    CHECK(r.droplet_hits > 0);
    // A contact event or a droplet per stored particle-frame would not be compact: the frames
    // hold 37 bytes per particle, the rest is the events.
    CHECK(r.recording_mib < 5.0);
    // A matched particle moves about a diameter on average (the bed at the end of the recording
    // resembles the bed at its start; a match at random would be several centimetres off).
    // Measured: 3.5 mm with the scalar contact loop, 5.6 mm with the vectorised one, 8.9 mm
    // with its staged loads (staged_gather.hpp): each rounding puts the 1-revolution recording at
    // another phase of the slice's avalanches, so the bound is loose, at 2.5 diameters.
    CHECK(r.mean_match_distance_m < 2.5 * s.particle_size.mean_m);
    // The droplet schedule is the live one, step for step (same rate, same rounding).
    CHECK(replayed.spray_end_s() == direct.spray_end_s());
    // Re-identification is a permutation and transfer moves what it takes: conserved to rounding.
    CHECK(std::abs(replayed.liquid_held_kg() - replayed.liquid_sprayed_kg()) <=
          1e-12 * replayed.liquid_sprayed_kg());
    const auto liquid = replayed.liquid_kg();
    CHECK(*std::min_element(liquid.begin(), liquid.end()) > 0.0);
    // Samplers see the recorded positions: an experiment sample exists in every replayed frame.
    CHECK(water_contents(replayed, SamplingMode::experiment).size() == 5);
  }
}

TEST_CASE("the wait for steady flow logs each revolution and records by its rule",
          "[dem][replay]") {
  Scene s = replay_slice(LiquidModel::Transfer::per_contact);
  s.replay->max_wait_revolutions = 4.0;
  Simulation sim(s);
  sim.settle();
  const long per_revolution = std::lround(revolution_s(s) / sim.time_step().time_step_s);
  while (sim.replay_status().phase == Simulation::ReplayStatus::Phase::waiting_for_steady_flow) {
    sim.step(per_revolution / 20);
    REQUIRE(sim.revolutions() < 5.0);
  }
  const Simulation::ReplayStatus r = sim.replay_status();
  const auto log = sim.steady_flow_log();
  // One row per revolution finished before the recording began (checked at frames).
  REQUIRE(log.size() == static_cast<std::size_t>(r.recording_start_revolutions + 1e-9));
  for (const auto& m : log) {
    CHECK(m.kinetic_energy_j > 0.0);
    CHECK(m.kinetic_energy_error_j >= 0.0);
    CHECK(m.kinetic_energy_error_j < m.kinetic_energy_j);
    if (m.angle_valid) CHECK(m.angle_error_deg >= 0.0);
  }
  INFO("recording from " << r.recording_start_revolutions << " rev, steady " << r.steady_detected);
  if (r.steady_detected) {
    // The rule, applied to the last two rows, passes; applied to any earlier pair, it failed.
    auto passes = [&](std::size_t n) {
      const auto &a = log[n - 1], &b = log[n];
      const double allowance = 2.0 * std::sqrt(2.0);
      return std::abs(b.kinetic_energy_j - a.kinetic_energy_j) <
                 std::max(0.1 * a.kinetic_energy_j, allowance * b.kinetic_energy_error_j) &&
             (!a.angle_valid || !b.angle_valid ||
              std::abs(b.angle_deg - a.angle_deg) <
                  std::max(2.0, allowance * b.angle_error_deg)) &&
             a.angle_valid == b.angle_valid;
    };
    REQUIRE(log.size() >= 2);
    CHECK(passes(log.size() - 1));
    for (std::size_t n = 1; n + 1 < log.size(); ++n) CHECK_FALSE(passes(n));
  } else {
    CHECK(r.recording_start_revolutions >= s.replay->max_wait_revolutions);
  }
}

TEST_CASE("a replay resumed from a checkpoint continues bit for bit", "[dem][replay][checkpoint]") {
  const Scene s = replay_slice(LiquidModel::Transfer::per_step);
  Simulation straight(s);
  straight.settle();
  const long per_revolution = std::lround(revolution_s(s) / straight.time_step().time_step_s);
  straight.step(static_cast<long>(2.2 * per_revolution));  // inside the replay, mid-pass
  REQUIRE(straight.replay_status().phase == Simulation::ReplayStatus::Phase::replaying);
  const std::string path = "replay_checkpoint_test.bin";
  straight.save_checkpoint(path);
  straight.step(per_revolution);
  Simulation resumed = Simulation::load_checkpoint(s, path);
  resumed.step(per_revolution);
  bool identical = resumed.time_s() == straight.time_s();
  for (std::size_t i = 0; i < straight.size(); ++i)
    identical = identical && resumed.liquid_kg()[i] == straight.liquid_kg()[i] &&
                resumed.positions()[i] == straight.positions()[i];
  CHECK(identical);
  CHECK(resumed.replay_status().boundaries == straight.replay_status().boundaries);
  std::remove(path.c_str());
}

// Replicates of the liquid over one recorded flow (issue 17): runs forked from one replaying
// state that recast their droplets with their own seeds.
TEST_CASE("recast droplets make replicates of the liquid over one recording",
          "[dem][replay][recast]") {
  Scene s = replay_slice(LiquidModel::Transfer::per_contact);
  s.spray->flow_rate_m3_per_s *= 2.0;
  Simulation base(s);
  base.settle();
  const long per_revolution = std::lround(revolution_s(s) / base.time_step().time_step_s);
  base.step(static_cast<long>(1.8 * per_revolution));
  REQUIRE(base.replay_status().phase == Simulation::ReplayStatus::Phase::replaying);
  const std::string fork = "replay_recast_fork.bin", mid = "replay_recast_mid.bin";
  base.save_checkpoint(fork);
  auto recast = [&](std::uint64_t seed) {
    Simulation sim = Simulation::load_checkpoint(s, fork);
    sim.reseed_droplets(seed);
    return sim;
  };
  Simulation recorded = Simulation::load_checkpoint(s, fork), a = recast(7), b = recast(7),
             c = recast(8);
  CHECK(a.recasting_replay_droplets());
  CHECK_FALSE(recorded.recasting_replay_droplets());
  for (Simulation* sim : {&recorded, &a, &b, &c}) sim->step(per_revolution / 2);
  a.save_checkpoint(mid);
  for (Simulation* sim : {&recorded, &a, &b, &c}) sim->step(per_revolution / 2);
  Simulation a_resumed = Simulation::load_checkpoint(s, mid);
  a_resumed.step(per_revolution / 2);
  // One seed, one liquid history, also across a checkpoint (the recast state is saved).
  CHECK(same_state(a, b));
  CHECK(same_state(a, a_resumed));
  CHECK(a_resumed.recasting_replay_droplets());
  // Another seed, or the recorded recipients, give another one over the same flow.
  auto same_liquid = [](const Simulation& x, const Simulation& y) {
    return std::equal(x.liquid_kg().begin(), x.liquid_kg().end(), y.liquid_kg().begin());
  };
  CHECK_FALSE(same_liquid(a, c));
  CHECK_FALSE(same_liquid(a, recorded));
  for (const Simulation* sim : {&recorded, &a, &c}) {
    CHECK(sim->positions()[0] == recorded.positions()[0]);  // the flow is the recorded one
    CHECK(sim->droplets_cast() == recorded.droplets_cast());  // at the live rate
    CHECK(std::abs(sim->liquid_held_kg() - sim->liquid_sprayed_kg()) <=
          1e-12 * sim->liquid_sprayed_kg());
  }
  std::remove(fork.c_str());
  std::remove(mid.c_str());
}

TEST_CASE("re-identification is one-to-one, nearest first, within a size class",
          "[dem][replay][match]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f), jitter(-0.05f, 0.05f);
  // A jittered lattice and the same points displaced by much less than their spacing (1).
  std::vector<Eigen::Vector3f> to, from;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      for (int k = 0; k < 4; ++k) to.emplace_back(i + jitter(rng), j + jitter(rng), k + 0.5f);
  std::vector<int> order(to.size());
  for (std::size_t i = 0; i < to.size(); ++i) order[i] = static_cast<int>(i);
  std::shuffle(order.begin(), order.end(), rng);
  for (int q : order) from.push_back(to[q] + Eigen::Vector3f(jitter(rng), jitter(rng), 0.0f));
  std::vector<int> target;
  const std::vector<int> one_class(to.size(), 0);
  const double mean = match_nearest(from, to, one_class, 1.0, 0.0, target);
  bool recovered = true;
  for (std::size_t p = 0; p < from.size(); ++p) recovered = recovered && target[p] == order[p];
  CHECK(recovered);
  CHECK(mean < 0.1);

  // Random clouds: always a permutation, and classes never mix.
  std::vector<int> classes(to.size());
  for (std::size_t i = 0; i < classes.size(); ++i) classes[i] = static_cast<int>(i % 3);
  for (auto& x : from) x = Eigen::Vector3f(10 * unit(rng), 10 * unit(rng), 4 * unit(rng));
  // One class list serves both sides, as in a replay (sources and targets are the same
  // particles at two times).
  match_nearest(from, to, classes, 1.0, 4.0, target);
  std::vector<int> seen(to.size(), 0);
  bool classes_kept = true;
  for (std::size_t p = 0; p < from.size(); ++p) {
    ++seen[target[p]];
    classes_kept = classes_kept && classes[target[p]] == classes[p];
  }
  CHECK(std::all_of(seen.begin(), seen.end(), [](int c) { return c == 1; }));
  CHECK(classes_kept);

  // A periodic slice: z distances go to the nearest image.
  const std::vector<Eigen::Vector3f> a{{0, 0, 0.1f}, {5, 0, 2.0f}}, b{{5, 0, 2.0f}, {0, 0, 3.9f}};
  match_nearest(a, b, {0, 0}, 1.0, 4.0, target);
  CHECK(target[0] == 1);
  CHECK(target[1] == 0);
}

TEST_CASE("a replay scene needs mass_follows_liquid false", "[dem][replay][scene]") {
  nlohmann::json j = nlohmann::json::parse(R"({
    "drum": {"diameter": "6 cm", "length": "2 cm", "axial_boundary": "periodic"},
    "speed": "20 rpm", "particles": {"diameter": "5 mm", "count": 50},
    "material": {"density": "1500 kg/m^3", "shear_modulus": "2e6 Pa", "poisson_ratio": 0.25,
                 "restitution": 0.5, "static_friction": 0.8, "rolling_friction": 0.1},
    "spray": {"flow_rate": "1 L/h", "nozzles": [{"axial_position": "1 cm",
              "wetted_spot_diameter": "2 cm"}]},
    "liquid": {"pore_volume": "0.6 mL/g"},
    "replay": {"record_revolutions": 2}})");
  CHECK_THROWS_WITH(read_scene(j), Catch::Contains("replay") &&
                                       Catch::Contains("mass_follows_liquid"));
  j["liquid"]["mass_follows_liquid"] = false;
  CHECK(read_scene(j).replay->record_revolutions == 2.0);
  j["replay"]["record_revolutions"] = -1;
  CHECK_THROWS_WITH(read_scene(j), Catch::Contains("record_revolutions"));
}
