// A drum setting of the design (the lab, or the plant it proposes) as a DEM scene: a periodic
// slice under one nozzle (Sec. 5.1) or the whole drum with end walls and every nozzle (Sec. 4).
#pragma once

#include "scaleup/dem.hpp"
#include "scaleup/scaling.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>

namespace scaleup::cli {

enum class Geometry { slice, full };

// How closely the simulation follows the real process; every field goes into report.json so a
// result always says what it was computed with. 
struct Fidelity {
  Geometry geometry = Geometry::slice;
  double slice_width_factor = 1.0;            // slice width / one nozzle's wetted spot diameter
  std::optional<double> particle_diameter_m;  // the same coarse-grained d at every scale
  std::optional<double> diameter_ratio;       // D/d kept equal across scales instead
  std::optional<double> extra_revolutions;    // after the end of spray; default 10 % of it
  // Time step / Rayleigh time. 0.35: within the direct run's replicate noise at both scales in
  // bench/fidelity.json (1.75x fewer steps than 0.2), with room below the 0.5 bound that the
  // stability tests allow (0.5 was within too, at no room).
  double rayleigh_fraction = 0.35;
  double shear_modulus_scale = 1.0;           // softer contacts: G x this, dt ~ G^-1/2
  std::optional<double> replay_revolutions;   // record K revolutions of steady flow, replay
  double settle_max_s = 1.0;
  int samples_per_run = 100;                  // observable and RSD samples over the rotation
};
nlohmann::json to_json(const Fidelity& fidelity);

// The DEM's material and liquid settings: the paper's Table 1 unless the input's "dem" block
// says otherwise (particle density and pore volume always come from the drum setting).
struct DemSettings {
  dem::Material particle, wall;
  double transfer_coefficient = 0.01;  // kappa, Sec. 3
  double droplet_diameter_m = 1e-3;    // the paper gives none
  double liquid_density_kg_per_m3 = 1000.0;
};
// Reads {"particle": {...}, "wall": {...}, "transfer_coefficient", "droplet_diameter",
// "liquid_density"}; material keys shear_modulus, poisson_ratio, restitution, static_friction,
// rolling_friction. Null: the defaults. InputError names "dem.<key>".
DemSettings read_dem_settings(const nlohmann::json& dem_block);
nlohmann::json to_json(const DemSettings& settings);

struct BuiltScene {
  dem::Scene scene;
  DrumSetting simulated;         // the slice's own setting (the drum's with `full`)
  double width_m = 0;            // slice width, or drum length
  double load_fraction = 1;      // of the drum's load in the simulated part
  double spray_end_revolutions = 0;
  double particle_diameter_m = 0;
  std::string particle_size_mode;  // "real", "coarse-grained: same d", "coarse-grained: same D/d"
  std::vector<std::string> notes;
  nlohmann::json description;    // what report.json shows of the scene
};

// Throws InputError naming the option when the scene cannot be built (a slice with too few
// particles, a coarse-graining that leaves D/d below 2, ...).
BuiltScene build_scene(const DrumSetting& drum, const Fidelity& fidelity,
                       const DemSettings& settings, std::uint64_t seed);

// A lab-case (or proposal) JSON without its "dem" block, which lib/scaling does not know.
nlohmann::json without_dem_block(const nlohmann::json& input, nlohmann::json& dem_block);

}  // namespace scaleup::cli
