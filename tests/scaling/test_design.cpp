// design_plant() on the paper's cases: Table 2 at N = 2, Table 3's slices, a plant that is not
// geometrically similar, equipment limits, the spray flux, the audit and the JSON document.
#include "scaleup/scaling.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

using namespace scaleup;

namespace {
DrumSetting data_case(const char* name) {
  return read_drum_setting(read_json_file(std::string(SCALEUP_DATA_DIR) + "/" + name));
}
Design at_scale(const DrumSetting& lab, double n) {
  PlantRequest r;
  r.scale = n;
  return design_plant(lab, r);
}
bool any_contains(const std::vector<std::string>& list, const std::string& part) {
  return std::any_of(list.begin(), list.end(),
                     [&](const std::string& s) { return s.find(part) != std::string::npos; });
}
}  // namespace

TEST_CASE("scaling: Table 2: the small drum at scale 2 gives the large drum", "[design][table2]") {
  const Design d = at_scale(data_case("table2_lab.json"), 2.0);
  // Issue #2's required tolerances; then the errata values 12.02 rpm, 16.97 L/h, 13.6 kg to half
  // their last printed digit (as elsewhere in these tests, margin 0.005 on two decimals).
  CHECK(std::abs(d.plant.speed_rpm() - 12.0) <= 0.1);
  CHECK(std::abs(d.plant.flow_rate_L_per_h() - 17.0) <= 0.2);
  CHECK(d.plant.mass_kg == Approx(13.6).epsilon(1e-12));
  CHECK(d.plant.speed_rpm() == Approx(12.02).margin(0.005));
  CHECK(d.plant.flow_rate_L_per_h() == Approx(16.97).margin(0.005));
  // Errata: area x N^2 gives a 15.0 cm spot (Table 2 prints 15.5 cm).
  CHECK(d.plant.wetted_spot_diameter_m == Approx(0.15).epsilon(1e-12));
  // The liquid keeps the lab's liquid-to-load ratio: 1.01 L x 8 = 8.08 L.
  CHECK(d.plant.liquid_volume_m3 * 1e3 == Approx(8.08).epsilon(1e-12));
  // Errata: the revolutions at the end of spray follow N^0; the issue asks for 1 %.
  CHECK(d.plant_figures.revolutions_at_end_of_spray ==
        Approx(d.lab_figures.revolutions_at_end_of_spray).epsilon(0.01));
  CHECK(d.plant_figures.revolutions_at_end_of_spray ==
        Approx(d.lab_figures.revolutions_at_end_of_spray).epsilon(1e-12));
  CHECK(d.scale_factor == 2.0);
  CHECK(d.geometrically_similar);
  CHECK(d.lab_regime == Regime::cascading);
  CHECK(d.plant_regime == Regime::cascading);
  CHECK(d.limit_proposals.empty());
  // The audit: 30 % stated against 17.4 % is a warning, 1.01 L against 1.02 L a note.
  CHECK(any_contains(d.warnings, "stated fill level 30.0 % but 1.70 kg fills 17.4 %"));
  CHECK(any_contains(d.notes, "liquid volume 1.010 L is 99.0 % of the pore volume 1.020 L"));
  CHECK_FALSE(any_contains(d.warnings, "liquid volume"));
  // The same particles at twice the diameter: D/d doubles, which no group keeps, and the note
  // says so with what verify measured.
  CHECK(any_contains(d.notes, "D/d: lab 32.3, plant 64.5: not one of the five groups"));
}

TEST_CASE("scaling: Table 3: 12.7 rpm at 10 cm gives 8.98 rpm at 20 cm and 7.33 rpm at 30 cm",
          "[design][table3]") {
  const DrumSetting small = data_case("table3_small_slice_lab.json");
  const Design medium = at_scale(small, 2.0), large = at_scale(small, 3.0);
  // Errata: 12.7/sqrt(N) = 8.98 and 7.33 rpm; 0.6 N^2.5 = 3.39 and 9.35 L/h.
  CHECK(medium.plant.speed_rpm() == Approx(8.98).margin(0.005));
  CHECK(large.plant.speed_rpm() == Approx(7.33).margin(0.005));
  CHECK(medium.plant.flow_rate_L_per_h() == Approx(3.39).margin(0.005));
  CHECK(large.plant.flow_rate_L_per_h() == Approx(9.35).margin(0.005));
  // Errata: Fr = 0.0090 in the small slice, the optimal Fr of Sec. 5.2.
  CHECK(small.speed_rpm() == Approx(12.7).epsilon(1e-14));
  CHECK(groups_of(small).froude == Approx(0.0090).epsilon(0.01));
  // Errata: 0.6 L/kg of liquid at 30 % fill: 0.059, 0.47, 1.59 L (1.59 L is the errata's rounding;
  // 27 x 0.0586 L = 1.58 L, hence 1 %).
  CHECK(small.liquid_volume_m3 * 1e3 == Approx(0.059).epsilon(0.01));
  CHECK(medium.plant.liquid_volume_m3 * 1e3 == Approx(0.47).epsilon(0.01));
  CHECK(large.plant.liquid_volume_m3 * 1e3 == Approx(1.59).epsilon(0.01));
  // Errata: the end of spray at about 75 revolutions in each slice.
  CHECK(medium.plant_figures.revolutions_at_end_of_spray == Approx(75).epsilon(0.02));
  CHECK(large.plant_figures.revolutions_at_end_of_spray == Approx(75).epsilon(0.02));
  CHECK(medium.plant_regime == Regime::rolling);
}

TEST_CASE("scaling: a plant with its own length keeps Fr, C_Q, FL and Pi2 and reports Pi1",
          "[design][length]") {
  const DrumSetting lab = data_case("table2_lab.json");
  PlantRequest r;
  r.diameter_m = 0.4;
  r.length_m = 0.8;
  const Design d = design_plant(lab, r);
  CHECK_FALSE(d.geometrically_similar);
  CHECK(d.plant.length_m == 0.8);
  CHECK(d.plant_groups.froude == Approx(d.groups.froude).epsilon(1e-12));
  CHECK(d.plant_groups.flow_rate_number == Approx(d.groups.flow_rate_number).epsilon(1e-12));
  CHECK(d.plant_groups.fill_level == Approx(d.groups.fill_level).epsilon(1e-12));
  CHECK(d.plant_groups.wetted_area_ratio == Approx(d.groups.wetted_area_ratio).epsilon(1e-12));
  CHECK(d.plant_groups.length_to_diameter == Approx(2.0).epsilon(1e-12));
  CHECK(any_contains(d.warnings, "Pi1 = L/D is 1.33 times the lab's"));
  // M = M_lab N_D^2 N_L = 1.7 x 4 x 8/3.
  CHECK(d.plant.mass_kg == Approx(1.7 * 4 * 8 / 3.0).epsilon(1e-12));
  // --diameter alone is the similar plant of --scale 2.
  PlantRequest by_diameter;
  by_diameter.diameter_m = 0.4;
  const Design similar = design_plant(lab, by_diameter);
  CHECK(similar.geometrically_similar);
  CHECK(similar.plant.length_m == Approx(0.6).epsilon(1e-14));
}

TEST_CASE("scaling: requests that cannot size a plant are input errors", "[design]") {
  const DrumSetting lab = data_case("table2_lab.json");
  PlantRequest none;
  CHECK_THROWS_AS(design_plant(lab, none), InputError);
  PlantRequest both;
  both.scale = 2;
  both.diameter_m = 0.4;
  CHECK_THROWS_AS(design_plant(lab, both), InputError);
  PlantRequest length_only;
  length_only.scale = 2;
  length_only.length_m = 1.0;
  CHECK_THROWS_WITH(design_plant(lab, length_only), Catch::Contains("--length"));
  PlantRequest zero;
  zero.scale = 0.0;
  CHECK_THROWS_WITH(design_plant(lab, zero), Catch::Contains("--scale"));
  PlantRequest crossed;
  crossed.scale = 2;
  crossed.limits.min_speed_rad_per_s = 2.0;
  crossed.limits.max_speed_rad_per_s = 1.0;
  CHECK_THROWS_WITH(design_plant(lab, crossed), Catch::Contains("--min-rpm"));
}

TEST_CASE("scaling: equipment limits give proposals, never a clipped plant", "[design][limits]") {
  const DrumSetting lab = data_case("table2_lab.json");
  PlantRequest r;
  r.scale = 2;
  r.limits.max_flow_rate_m3_per_s = 12e-3 / 3600;  // 12 L/h pump, the plant needs 16.97 L/h
  const Design d = design_plant(lab, r);
  // The plant column stays what the groups require.
  CHECK(d.plant.flow_rate_L_per_h() == Approx(16.97).margin(0.005));
  CHECK(any_contains(d.warnings, "above --max-flow-rate 12.00 L/h"));
  REQUIRE(d.limit_proposals.size() == 2);
  // Nearest: keep Fr, lower Q, so C_Q falls and the spray takes 16.97/12 longer.
  const LimitProposal& keep_fr = d.limit_proposals[0];
  CHECK(keep_fr.setting.flow_rate_L_per_h() == Approx(12.0).epsilon(1e-12));
  CHECK(keep_fr.setting.speed_rpm() == Approx(d.plant.speed_rpm()).epsilon(1e-12));
  CHECK(keep_fr.broken_groups == std::vector<std::string>{"flow_rate_number"});
  CHECK(keep_fr.spray_time_factor == Approx(16.9706 / 12.0).epsilon(1e-4));
  CHECK(keep_fr.revolutions_factor == Approx(16.9706 / 12.0).epsilon(1e-4));
  CHECK_THAT(keep_fr.consequence, Catch::Contains("C_Q falls"));
  // Alternative: keep C_Q by slowing the drum with the pump, giving up Fr.
  const LimitProposal& keep_cq = d.limit_proposals[1];
  CHECK(keep_cq.broken_groups == std::vector<std::string>{"froude"});
  CHECK(keep_cq.groups.flow_rate_number == Approx(d.groups.flow_rate_number).epsilon(1e-12));
  CHECK(keep_cq.revolutions_factor == Approx(1.0).epsilon(1e-12));
  CHECK(keep_cq.groups.froude == Approx(d.groups.froude * std::pow(12 / 16.9706, 2)).epsilon(1e-4));

  PlantRequest fast;
  fast.scale = 2;
  fast.limits.max_speed_rad_per_s = 10 * 2 * std::numbers::pi / 60;  // drive tops out at 10 rpm
  const Design slow = design_plant(lab, fast);
  REQUIRE(slow.limit_proposals.size() == 1);
  CHECK(slow.limit_proposals[0].setting.speed_rpm() == Approx(10.0).epsilon(1e-12));
  CHECK(slow.limit_proposals[0].broken_groups == std::vector<std::string>{"froude"});
  CHECK(slow.limit_proposals[0].groups.flow_rate_number ==
        Approx(slow.groups.flow_rate_number).epsilon(1e-12));
  // Inside the limits: no proposal, no warning about limits.
  PlantRequest roomy;
  roomy.scale = 2;
  roomy.limits.max_speed_rad_per_s = 100.0;
  roomy.limits.min_flow_rate_m3_per_s = 1e-9;
  CHECK(design_plant(lab, roomy).limit_proposals.empty());
}

TEST_CASE(
    "scaling: the spray flux grows as D at constant C_Q and leaves the drop-controlled regime",
    "[design][spray]") {
  DrumSetting lab = data_case("table2_lab.json");
  lab.droplet_diameter_m = 1e-3;  // 1 mm drops: Psi_a = 0.047 in the lab
  const Design d = at_scale(lab, 5.0);
  REQUIRE(d.lab_spray_flux);
  REQUIRE(d.plant_spray_flux);
  CHECK(d.lab_spray_flux->dimensionless_spray_flux < drop_controlled_spray_flux_limit);
  CHECK(d.plant_spray_flux->dimensionless_spray_flux ==
        Approx(5.0 * d.lab_spray_flux->dimensionless_spray_flux).epsilon(1e-12));
  CHECK(any_contains(d.warnings, "outside the drop-controlled regime; the lab is inside it"));
  const Design small = at_scale(lab, 1.5);
  CHECK(any_contains(small.notes, "both drop-controlled"));
}

TEST_CASE("scaling: the audit: rounding is silent, up to 5 % a note, beyond a warning",
          "[design][audit]") {
  DrumSetting lab = data_case("table2_lab.json");  // 1.7 kg: pore volume 1.02 L
  auto audit_of_liquid = [&](double litres) {
    lab.liquid_volume_m3 = litres * 1e-3;
    return audit_setting(lab, "lab");
  };
  CHECK_FALSE(any_contains(audit_of_liquid(1.022).notes, "liquid volume"));   // +0.2 %
  CHECK(any_contains(audit_of_liquid(1.05).notes, "liquid volume 1.050 L"));  // +2.9 %
  const Audit over = audit_of_liquid(1.10);                                   // +7.8 %
  CHECK(any_contains(over.warnings, "liquid volume 1.100 L is 107.8 %"));
  CHECK(any_contains(over.warnings, "no longer dry impregnation"));
  CHECK(any_contains(audit_of_liquid(0.9).warnings, "liquid volume 0.900 L is 88.2 %"));
  lab.liquid_volume_m3 = 1.02e-3;
  lab.stated_fill_level = 0.18;  // 17.4 % computed: +3.3 %, a note
  CHECK(any_contains(audit_setting(lab, "lab").notes, "stated fill level 18.0 %"));
  lab.stated_fill_level = 0.20;  // +14.8 %, a warning
  CHECK(any_contains(audit_setting(lab, "lab").warnings, "stated fill level 20.0 %"));
  // D/d below 10 (Sec. 5.2): a warning about particle size.
  lab.material.particle_diameter_m = 0.025;
  CHECK(any_contains(audit_setting(lab, "lab").warnings, "D/d = 8"));
}

TEST_CASE("scaling: regime warnings outside the rolling/cascading window", "[design][regime]") {
  DrumSetting lab = data_case("table2_lab.json");
  lab.speed_rad_per_s =
      50 * 2 * std::numbers::pi / 60;  // Fr = 0.28 at D = 20 cm, the paper's 50 rpm
  CHECK(any_contains(at_scale(lab, 2.0).warnings, "cataracting"));
  lab.speed_rad_per_s = 0.5 * 2 * std::numbers::pi / 60;  // Fr = 2.8e-5
  CHECK(any_contains(at_scale(lab, 2.0).warnings, "slumping or slipping"));
}

TEST_CASE("scaling: the JSON document has the documented keys and no NaN", "[design][json]") {
  const nlohmann::json j = to_json(at_scale(data_case("table2_lab.json"), 2.0));
  CHECK(j.at("scale_factor") == 2.0);
  for (const char* key :
       {"length_to_diameter", "wetted_area_ratio", "froude", "flow_rate_number", "fill_level"}) {
    CHECK(j.at("groups").contains(key));
    CHECK(j.at("plant_groups").at(key).get<double>() ==
          Approx(j.at("groups").at(key).get<double>()).epsilon(1e-12));
  }
  for (const char* side : {"lab", "plant"})
    for (const char* key : {"diameter_m", "length_m", "speed_rpm", "flow_rate_L_per_h", "mass_kg",
                            "wetted_spot_diameter_m", "liquid_volume_L", "spray_time_min",
                            "revolutions_at_end_of_spray", "regime"}) {
      INFO(side << "." << key);
      CHECK(j.at(side).contains(key));
    }
  CHECK(j.at("plant").at("speed_rpm").get<double>() == Approx(12.02).margin(0.005));
  CHECK(j.at("plant").at("regime") == "cascading");
  CHECK(j.at("warnings").is_array());
  CHECK(j.at("notes").is_array());
  // nlohmann writes NaN as null: the only nulls allowed are the absent droplet size and flux.
  std::vector<std::string> nulls;
  std::function<void(const nlohmann::json&, const std::string&)> walk =
      [&](const nlohmann::json& v, const std::string& key) {
        if (v.is_null()) nulls.push_back(key);
        if (v.is_number_float()) CHECK(std::isfinite(v.get<double>()));
        if (v.is_structured())
          for (auto it = v.begin(); it != v.end(); ++it)
            walk(it.value(), v.is_object() ? it.key() : key);
      };
  walk(j, "");
  for (const std::string& key : nulls) {
    INFO(key);
    CHECK((key == "droplet_diameter_m" || key == "spray_flux"));
  }
  CHECK(nulls.size() == 4);  // lab and plant, two each
}
