// Renumbering the particles in space (simulation.cpp, rebuild_neighbours): it must change the
// order of the arrays and nothing else, the contact history included.
#include "scenes.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <unordered_map>

using namespace scaleup::dem;
using namespace scaleup::dem::testing;

namespace {

// Largest difference of the liquid held by the same particle (by id) in two runs.
double largest_liquid_gap_kg(const Simulation& a, const Simulation& b) {
  std::unordered_map<int, double> held;
  for (std::size_t i = 0; i < b.size(); ++i) held[b.ids()[i]] = b.liquid_kg()[i];
  double gap = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) gap = std::max(gap, std::abs(a.liquid_kg()[i] - held.at(a.ids()[i])));
  return gap;
}

// Largest distance between the same particle (by id) in two runs.
double largest_gap_m(const Simulation& a, const Simulation& b) {
  std::unordered_map<int, Vec3> where;
  for (std::size_t i = 0; i < b.size(); ++i) where[b.ids()[i]] = b.positions()[i];
  double gap = 0.0;
  const double length = a.scene().drum_length_m;
  for (std::size_t i = 0; i < a.size(); ++i) {
    Vec3 d = a.positions()[i] - where.at(a.ids()[i]);
    d.z() -= length * std::round(d.z() / length);  // one run may have wrapped z, the other not
    gap = std::max(gap, d.norm());
  }
  return gap;
}

}  // namespace

TEST_CASE("renumbering in space changes the order of the particles, not their motion", "[dem][sort]") {
  // Settled and rolling without sorting, then continued from the same checkpoint (which carries
  // the springs) with and without: the two runs start equal to the bit, springs included.
  Simulation bed(sprayed_rolling_bed(false));
  bed.settle();
  bed.step(500);
  const std::string path = "sorting_test.bin";
  bed.save_checkpoint(path);
  Simulation sorted = Simulation::load_checkpoint(sprayed_rolling_bed(true), path);
  Simulation unsorted = Simulation::load_checkpoint(sprayed_rolling_bed(false), path);
  std::remove(path.c_str());
  REQUIRE(unsorted.touching_pairs() > 2 * static_cast<long>(unsorted.size()));
  // On until a rebuild has sorted the bed (every 8th rebuild sorts): when that falls depends on
  // how the bed flows, which rounding changes (the 185th rebuild came within 200 steps, and after
  // the contact law was written once, with the wall's tangential dashpot rounded otherwise,
  // within 250).
  const auto renumbered = [&] {
    for (std::size_t i = 0; i < sorted.size(); ++i)
      if (sorted.ids()[i] != static_cast<int>(i)) return true;
    return false;
  };
  long stepped = 0;
  for (; stepped < 1000 && !renumbered(); stepped += 50) {
    sorted.step(50);
    unsorted.step(50);
  }
  INFO("sorted after " << stepped << " steps");
  REQUIRE(renumbered());
  // The sort changes the order of each particle's force sum, so the runs part by rounding, which
  // the rolling bed amplifies. Measured 2026-12-16: 1.0e-17 m after 200 steps; 2026-12-18:
  // 1.4e-17 m after 250 steps and 1.9e-15 m after 800. With the springs carried without their
  // change of sign 2.4e-5 m, and with them dropped at the sort 2.5e-5 m.
  const double gap = largest_gap_m(sorted, unsorted);
  INFO("largest gap " << gap << " m");
  CHECK(gap < 1e-12);
  CHECK(sorted.neighbour_rebuilds() == unsorted.neighbour_rebuilds());
  // The liquid follows its particle through the renumbering, and none is lost. Measured
  // 2026-12-16: 0 kg apart (88 droplets, 60 spheres oversaturated); with the liquid left
  // unpermuted at the sort, 6.9e-5 kg (5 droplets).
  REQUIRE(unsorted.supersaturated() + unsorted.droplets_cast() > 0);
  const double droplet_kg = 1000.0 * M_PI / 6.0 * std::pow(3e-3, 3);
  const double liquid_gap = largest_liquid_gap_kg(sorted, unsorted);
  INFO("largest liquid gap " << liquid_gap << " kg");
  CHECK(liquid_gap < 1e-9 * droplet_kg);
  CHECK(sorted.liquid_held_kg() == Approx(sorted.liquid_sprayed_kg()).epsilon(1e-12));

  // When the next sort falls is part of the state: a resumed sorted run continues bit for bit.
  sorted.save_checkpoint(path);
  Simulation resumed = Simulation::load_checkpoint(sprayed_rolling_bed(true), path);
  std::remove(path.c_str());
  sorted.step(200);
  resumed.step(200);
  bool identical = true;
  for (std::size_t i = 0; i < sorted.size(); ++i)
    identical = identical && sorted.ids()[i] == resumed.ids()[i] && sorted.positions()[i] == resumed.positions()[i];
  CHECK(identical);
}
