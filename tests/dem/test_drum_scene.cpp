// A drum setting as a scene (lib/dem/src/drum_scene.cpp) on Table 2's lab drum (Shen et al.
// Table 2: D = 20 cm, L = 30 cm, 1.7 kg of 6.2 mm spheres, 3 L/h from two nozzles with 7.5 cm
// spots, Table 1 density 1500 kg/m^3).
#include "scaleup/dem.hpp"
#include "scaleup/scaling.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <string>

using namespace scaleup::dem;
using scaleup::DrumSetting;
using Catch::Contains;

namespace {

DrumSetting table2_lab() {
  nlohmann::json dem_block;
  return scaleup::read_drum_setting(without_dem_block(
      scaleup::read_json_file(std::string(SCALEUP_DATA_DIR) + "/table2_lab.json"), dem_block));
}

bool has_note(const DrumScene& s, const std::string& text) {
  for (const std::string& n : s.notes)
    if (n.find(text) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST_CASE("a slice under one nozzle carries the drum's load and spray per unit of load",
          "[dem][drum_scene]") {
  const DrumSetting lab = table2_lab();
  const DrumScene s = scene_for_drum(lab, Fidelity{}, ModelSettings{}, 1);
  // One spot wide (7.5 of 30 cm): a quarter of the load and of the spray, one nozzle.
  CHECK(s.width_m == Approx(0.075));
  CHECK(s.load_fraction == Approx(0.25));
  REQUIRE(s.scene.spray.has_value());
  CHECK(s.scene.spray->nozzles.size() == 1);
  CHECK(s.scene.spray->flow_rate_m3_per_s == Approx(0.25 * lab.flow_rate_m3_per_s));
  // 0.425 kg of spheres of 6.2 mm at 1500 kg/m^3 (1.872e-4 kg each): 2271.
  const double sphere_kg = 1500.0 * std::numbers::pi / 6.0 * std::pow(6.2e-3, 3);
  CHECK(static_cast<double>(*s.scene.particle_count) == Approx(0.25 * lab.mass_kg / sphere_kg).margin(1));
  CHECK(s.scene.axial_boundary == AxialBoundary::periodic);
  CHECK(s.particle_size_mode == "real");
  CHECK(s.scene.spray->droplet_diameter_m == Approx(1e-3));
  CHECK(!has_note(s, "droplets coarse-grained"));
}

TEST_CASE("coarse-graining scales the droplets with the particles", "[dem][drum_scene]") {
  // D/d 16 at D = 20 cm: 12.5 mm spheres, 2.016 times the real 6.2 mm, so 2.016 mm droplets
  // and as many droplets per particle as the real process has.
  Fidelity f;
  f.diameter_ratio = 16.0;
  const DrumScene s = scene_for_drum(table2_lab(), f, ModelSettings{}, 1);
  CHECK(s.particle_diameter_m == Approx(0.0125));
  CHECK(s.scene.spray->droplet_diameter_m == Approx(1e-3 * 0.0125 / 6.2e-3));
  CHECK(s.description["droplet_diameter_m"].get<double>() == Approx(s.scene.spray->droplet_diameter_m));
  CHECK(has_note(s, "droplets coarse-grained"));
}

TEST_CASE("a scene the drum cannot hold is refused naming the option", "[dem][drum_scene][errors]") {
  Fidelity f;
  f.particle_diameter_m = 0.15;  // D/d = 1.3
  CHECK_THROWS_WITH(scene_for_drum(table2_lab(), f, ModelSettings{}, 1),
                    Contains("--particle-diameter") && Contains("D/d"));
  f.particle_diameter_m = 0.05;  // a handful of spheres in the slice
  CHECK_THROWS_WITH(scene_for_drum(table2_lab(), f, ModelSettings{}, 1), Contains("at least 20"));
  CHECK_THROWS_WITH(read_model_settings({{"particle", {{"poisson_ratio", 0.6}}}}),
                    Contains("dem.particle.poisson_ratio"));
  CHECK_THROWS_WITH(read_model_settings({{"droplet_diameter", "-1 mm"}}),
                    Contains("dem.droplet_diameter"));
}
