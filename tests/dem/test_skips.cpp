// Leaving out the work a scene does not use changes no result (issue 6): each skip of
// Scene::skip, turned off, runs the general path with the term present and doing nothing, and the
// run ends in the same bits. bench/bench_skips.cpp measures what each skip saves.
#include "scaleup/dem.hpp"
#include "scaleup/rolling_model_names.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <vector>

using namespace scaleup::dem;

namespace {

// A small periodic slice, released from its lattice with the drum turning: pours, collides and
// slides against the wall within a few hundred steps.
Scene small_slice() {
  Scene s;
  s.drum_diameter_m = 0.05;
  s.drum_length_m = 0.01;
  s.speed_rad_per_s = 3.0;
  s.particle_size.mean_m = 2.5e-3;
  s.particle_count = 300;
  return s;
}

std::vector<double> state_after(const Scene& s, long steps) {
  Simulation sim(s);
  sim.step(steps);
  std::vector<double> out;
  for (auto span : {sim.positions(), sim.velocities(), sim.angular_velocities()})
    for (const Vec3& v : span) out.insert(out.end(), v.data(), v.data() + 3);
  for (double kg : sim.liquid_kg()) out.push_back(kg);
  return out;
}

void same_bits(const Scene& s, const std::function<void(SkipUnused&)>& general) {
  Scene off = s;
  general(off.skip);
  const std::vector<double> a = state_after(s, 600), b = state_after(off, 600);
  REQUIRE(a.size() == b.size());
  std::size_t first = a.size(), count = 0;
  double diff = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::memcmp(&a[i], &b[i], sizeof(double)) != 0) {
      first = std::min(first, i);
      ++count;
      diff = std::max(diff, std::abs(a[i] - b[i]));
    }
  INFO(count << " of " << a.size() << " values differ, the first at " << first << ", by up to " << diff);
  CHECK(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

}  // namespace

TEST_CASE("skipping end walls in a periodic slice changes no bit", "[dem][skip]") {
  same_bits(small_slice(), [](SkipUnused& k) { k.end_walls = false; });
}

TEST_CASE("skipping the rolling term at mu_r = 0 changes no bit, any model", "[dem][skip]") {
  Scene s = small_slice();
  s.particle.rolling_friction = s.wall.rolling_friction = 0.0;
  // Each model's force loop reads whole vectors only and stores nothing through the pair's index
  // (pair_kernel.hpp): with a scatter or a gather there, GCC vectorised the loop twice and fused
  // multiply-adds differently in one of the copies, and type A and epsd2 compiled in at zero then
  // moved a run's rounding.
  for (RollingModel model : {RollingModel::epsd_type_a, RollingModel::cdt, RollingModel::epsd2}) {
    INFO("model " << rolling_model_names(model).scene_key);
    s.rolling_model = model;
    same_bits(s, [](SkipUnused& k) { k.rolling = false; });
  }
}

TEST_CASE("skipping the tangential history at mu_s = 0 changes no bit", "[dem][skip]") {
  Scene s = small_slice();
  s.particle.static_friction = s.wall.static_friction = 0.0;
  s.particle.rolling_friction = s.wall.rolling_friction = 0.0;
  same_bits(s, [](SkipUnused& k) { k.friction = false; });
}

TEST_CASE("skipping the transfer pass while nothing is supersaturated changes no bit",
          "[dem][skip]") {
  Scene s = small_slice();
  s.liquid = LiquidModel{};
  s.spray = SprayModel{};
  s.spray->nozzles.push_back(Nozzle{0.005, 0.0, 0.02});
  for (double delay : {1e3, 0.0}) {  // before the spray; spraying, none yet over capacity
    s.spray->start_delay_s = delay;
    same_bits(s, [](SkipUnused& k) { k.liquid = false; });
  }
}
