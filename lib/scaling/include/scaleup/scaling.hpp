// scaleup/scaling.hpp — what lib/scaling offers: reading inputs with units, and (design section)
// the five dimensionless groups of Shen et al. and the lab -> plant design built on them.
#pragma once

#include <nlohmann/json.hpp>

#include <array>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace scaleup {

// ---------------------------------------------------------------------------------------------
// Inputs
// ---------------------------------------------------------------------------------------------

// Bad input: the message is one line that names the key and the value. Tools exit with code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Dimension {
  dimensionless,  // plain number; "%" is accepted and divided by 100
  length,         // m (SI), cm, mm, um
  time,           // s (SI), ms, min, h
  mass,           // kg (SI), g
  angular_speed,  // rad/s (SI), rpm, rev/s
  flow_rate,      // m^3/s (SI), L/h, L/min, mL/min, mL/s
  density,        // kg/m^3 (SI), g/cm^3, g/mL
  specific_volume,  // m^3/kg (SI), mL/g, cm^3/g (pore volume)
  volume,         // m^3 (SI), L, mL
  pressure,       // Pa (SI), kPa, MPa, GPa, N/m^2 (moduli)
};

std::string_view dimension_name(Dimension d);   // "length", "flow rate", ...
std::string_view accepted_units(Dimension d);   // "m, cm, mm, um"

// "0.5 rev" -> {0.5, "rev"}: a plain decimal number at the start (after blanks) and the rest,
// trimmed; nullopt when the text does not start with one.
struct NumberAndUnit {
  double number;
  std::string unit;
};
std::optional<NumberAndUnit> split_number_and_unit(std::string_view text);
std::optional<Dimension> unit_dimension(std::string_view unit);  // "cm" -> length

// The magnitudes a quantity may have, in SI (zero is always allowed; bounds decide that).
struct PhysicalRange {
  double smallest, largest;
  const char* si_unit;
};
PhysicalRange physical_range(Dimension d);

// "20 cm" -> 0.2; a bare number is taken as SI. The number is plain decimal ("0x14", "inf" and
// trailing words are refused) and must lie in physical_range(d). `key` names it in the message.
double parse_quantity(const nlohmann::json& value, Dimension d, std::string_view key);

enum class Bound { positive, non_negative, any };

// A JSON object read key by key; keys never asked for are reported by reject_unknown(), so a typo
// ("diamter") is an error instead of a silently ignored setting.
class InputObject {
 public:
  InputObject(const nlohmann::json& value, std::string path);

  bool has(std::string_view key) const;
  std::string path_of(std::string_view key) const;  // "drum.diameter"

  double quantity(std::string_view key, Dimension d, Bound b = Bound::positive) const;
  std::optional<double> optional_quantity(std::string_view key, Dimension d,
                                          Bound b = Bound::positive) const;
  double number(std::string_view key, Bound b = Bound::positive) const;
  std::optional<double> optional_number(std::string_view key, Bound b = Bound::positive) const;
  // Checked against [min_value, max_value] as the JSON holds it, before any narrowing.
  long integer(std::string_view key, long min_value, long max_value) const;
  std::optional<long> optional_integer(std::string_view key, long min_value,
                                       long max_value) const;
  std::string text(std::string_view key) const;
  std::optional<std::string> optional_text(std::string_view key) const;
  bool flag(std::string_view key, bool fallback) const;
  InputObject object(std::string_view key) const;
  std::optional<InputObject> optional_object(std::string_view key) const;
  const nlohmann::json& raw(std::string_view key) const;  // marks the key as read

  void reject_unknown() const;  // throws InputError naming the first key never read
  [[noreturn]] void fail(std::string_view key, std::string_view why) const;

 private:
  const nlohmann::json& at(std::string_view key) const;
  const nlohmann::json* value_;
  std::string path_;
  mutable std::set<std::string, std::less<>> read_;
};

// What any JSON input may be: larger or deeper inputs are refused before they are parsed.
inline constexpr std::size_t max_input_bytes = 16u << 20;
inline constexpr std::size_t max_input_depth = 64;

// JSON text parsed within those bounds, duplicate keys refused; every failure is one InputError
// naming `origin` and where in the text it is.
nlohmann::json parse_json_text(std::string_view text, const std::string& origin);

// A regular file's bytes, at most max_input_bytes; a FIFO, device or directory is refused without
// reading it (InputError naming the path).
std::string read_input_file(const std::string& path);

// A regular file's JSON object (a FIFO, device or directory is refused without reading it; so is
// a top-level value that is not an object, which no scaleup input is).
nlohmann::json read_json_file(const std::string& path);

// Writes `content` to `path` through `path.tmp.<pid>` and an atomic rename, so that a reader
// never sees half a file; std::runtime_error naming the path when it cannot. Every file scaleup
// writes (reports, checkpoints, snapshots) goes through it.
void write_file_atomically(const std::string& path, std::string_view content);

// A value shown in an error: strings quoted, numbers as written, containers by their size; never
// more than a short excerpt.
std::string show_value(const nlohmann::json& value);
std::string input_excerpt(std::string_view text, std::size_t most_chars = 40);

// ---------------------------------------------------------------------------------------------
// Design: the five groups of Shen et al. (Sec. 2) and the lab -> plant design built on them.
// Everything is SI; the paper's g = 9.81 m/s^2 and Omega in rad/s (errata).
// ---------------------------------------------------------------------------------------------

inline constexpr double gravity_m_per_s2 = 9.81;

struct Material {
  double particle_density_kg_per_m3 = 0, packing_fraction = 0, pore_volume_m3_per_kg = 0,
         particle_diameter_m = 0;
};

// One drum as it is run: a lab case, or one side of a proposal.
struct DrumSetting {
  double diameter_m = 0, length_m = 0, speed_rad_per_s = 0, flow_rate_m3_per_s = 0;
  int nozzles = 1;
  double wetted_spot_diameter_m = 0;  // per nozzle
  double mass_kg = 0;
  double liquid_volume_m3 = 0;
  Material material;
  std::optional<double> droplet_diameter_m;
  std::optional<double> stated_fill_level;  // load.fill_level given beside load.mass: audited only
  bool liquid_volume_stated = false;        // false: liquid.volume defaulted to pore volume x mass

  double speed_rpm() const;
  double flow_rate_L_per_h() const;
  double wetted_area_m2() const;  // nozzles x pi d_spot^2 / 4
};

// The lab-case format of issue #2 (top-level "source" and "notes" are allowed and ignored).
// Errors name the key under `path` ("lab.drum.diameter").
DrumSetting read_drum_setting(const nlohmann::json& value, std::string path = "");

struct Groups {
  double length_to_diameter, wetted_area_ratio, froude, flow_rate_number, fill_level;
};
struct GroupInfo {
  const char* key;     // "froude", as in the JSON output
  const char* symbol;  // "Pi3 = Fr"
  const char* formula;
  double Groups::*member;
};
const std::array<GroupInfo, 5>& group_table();

// Pi3, Pi4, Pi5 of Sec. 2.
double froude_number(double speed_rad_per_s, double diameter_m);
double flow_rate_number(double flow_rate_m3_per_s, double speed_rad_per_s, double diameter_m);
double fill_level(double mass_kg, const Material& material, double diameter_m, double length_m);
Groups groups_of(const DrumSetting& setting);

double spray_time_s(const DrumSetting& setting);
double revolutions_at_end_of_spray(const DrumSetting& setting);
double bed_chord_m(double fill_level, double diameter_m);  // width of the flat bed surface

struct DerivedFigures {
  double spray_time_s, revolutions_at_end_of_spray, wall_tip_speed_m_per_s,
      fraction_of_critical_speed, critical_speed_rpm, bed_surface_area_m2,
      liquid_to_load_m3_per_kg, pore_filling, diameter_to_particle;
};
DerivedFigures derived_figures(const DrumSetting& setting);
// D/d (drum / particle diameter) is no group of Sec. 2, and with the lab's particles it grows as
// N. nullopt when the two scales' D/d agree within 10 %; else what differs and what scaleup's DEM
// measured it to do (README, "D/d is a sixth group"): the note of both design and verify.
std::optional<std::string> diameter_to_particle_note(double lab_diameter_to_particle,
                                                     double plant_diameter_to_particle);

// Transverse bed motion by Fr after Mellmann (2001), Powder Technol. 118:251-270, Table 1.
enum class Regime { slumping, rolling, cascading, cataracting, centrifuging };
Regime classify_regime(double froude);
std::string_view regime_name(Regime regime);
std::vector<std::string> mellmann_ranges_containing(double froude);  // the table's rows overlap
bool in_preferred_window(double froude);  // rolling or cascading: 1e-4 <= Fr < 0.1

// Litster et al. (2001), Powder Technol. 114:32-39: Psi_a = 3 Vdot / (2 Adot d_d).
inline constexpr double drop_controlled_spray_flux_limit = 0.1;
struct SprayFlux {
  double surface_speed_m_per_s, area_flux_m2_per_s, dimensionless_spray_flux;
};
double dimensionless_spray_flux(double flow_rate_m3_per_s, double area_flux_m2_per_s,
                                double droplet_diameter_m);
std::optional<SprayFlux> spray_flux_of(const DrumSetting& setting);  // needs droplet_diameter_m

struct EquipmentLimits {
  std::optional<double> min_speed_rad_per_s, max_speed_rad_per_s, min_flow_rate_m3_per_s,
      max_flow_rate_m3_per_s;
};
struct LimitProposal {  // the nearest setting inside the limits, and what it gives up
  DrumSetting setting;
  Groups groups;
  std::vector<std::string> broken_groups;  // keys of group_table()
  double spray_time_factor, revolutions_factor;  // proposal / required
  std::string reason, consequence;
};

struct PlantRequest {
  std::optional<double> scale;
  std::optional<double> diameter_m, length_m;
  EquipmentLimits limits;
};

struct Design {
  DrumSetting lab, plant;
  double scale_factor, length_scale_factor;
  bool geometrically_similar;
  Groups groups, plant_groups;
  DerivedFigures lab_figures, plant_figures;
  Regime lab_regime, plant_regime;
  std::optional<SprayFlux> lab_spray_flux, plant_spray_flux;
  std::vector<LimitProposal> limit_proposals;
  std::vector<std::string> warnings, notes;
};
Design design_plant(const DrumSetting& lab, const PlantRequest& request);

// Audit of a stated setting against itself (fill level, liquid volume, D/d, spot size).
struct Audit {
  std::vector<std::string> warnings, notes;
};
Audit audit_setting(const DrumSetting& setting, std::string_view side);

struct Comparison {
  std::string key, label;
  double lab, plant, ratio;
  bool kept;
};
struct StatedVersusRequired {
  std::string key, label, unit;
  double stated, required, deviation;  // deviation = stated / required - 1
  bool within_tolerance;
};
struct StatedGroup {  // a value a source prints for a group, against what its settings give
  std::string key;
  double stated, lab, plant;
};
struct CheckReport {
  DrumSetting lab, plant;
  double tolerance;
  std::vector<Comparison> groups, similarity;  // the five groups; other figures the rules keep
  std::vector<StatedVersusRequired> settings;  // the plant against design_plant(lab, its D, L)
  std::vector<StatedGroup> stated_groups;
  bool all_groups_kept;
  std::vector<std::string> warnings, notes;
};
// A proposal: {"lab": {...}, "plant": {...}} in the lab-case format, optional "stated_groups"
// (values a source prints for the groups) and "source"/"notes".
CheckReport check_proposal(const nlohmann::json& proposal, double tolerance);

nlohmann::json to_json(const Design& design);
nlohmann::json to_json(const CheckReport& report);

}  // namespace scaleup
