// scaleup/dem.hpp — what lib/dem offers: a discrete element simulation of spheres in a rotating
// drum (Hertz-Mindlin no-slip contacts, EDEM form; Shen et al. Sec. 3, Eqs. 1-10 with the errata),
// the scene that describes one, and the observables a run reports.
#pragma once

#include "scaleup/scaling.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace scaleup::dem {

using Vec3 = Eigen::Vector3d;

// ------------------------------------------------------------------------------------- scene

struct Material {
  double density_kg_per_m3 = 1500.0;  // Table 1 (errata: kg/m^3)
  double shear_modulus_pa = 2e6;
  double poisson_ratio = 0.25;
  double restitution = 0.5;
  double static_friction = 0.8;
  double rolling_friction = 0.1;
};

enum class AxialBoundary { periodic, walls };

// Rolling resistance. epsd_type_a (EDEM's type A, the paper's): tau_i = -mu_r |F_n| R_i
// omega_i / |omega_i|, on each particle's own spin, never reversing it within a step. cdt
// (LIGGGHTS 3.8 rolling_friction cdt, for side-by-side runs): tau_i = -mu_r F_n,elastic R*
// (omega_i - omega_j)_perp / |omega_i - omega_j|, equal and opposite on the pair, the part along
// the normal (torsion) removed; at a wall omega_j = 0 and R* = R_i - delta/2, as LIGGGHTS does.
// epsd2 (Ai et al. 2011, LIGGGHTS 3.8 rolling_friction epsd2): an elastic-plastic spring per
// contact, M_r += k_r (omega_i - omega_j)_perp dt with k_r = 8 G* sqrt(R* delta) R*^2 (LIGGGHTS'
// k_t R*^2), held at |M_r| <= mu_r R* |F_n|, no damping; tau_i = -M_r, tau_j = +M_r; at a wall
// omega_j = 0 and R* = R_i, as LIGGGHTS' epsd2 does.
enum class RollingModel { epsd_type_a, cdt, epsd2 };

// Normal force. hertz_edem (EDEM's form, the paper's Eqs. 2-3): Hertz spring and damping
// -2 sqrt(5/6) beta sqrt(S_n m*) v_n, not clamped, so it pulls while the spheres part and the
// restitution is e exactly. hertz_no_tension: the same force clamped at zero, the Coulomb cap on
// the compressive force only, and the damping constant recalibrated (solved once at set-up) so
// that the restitution measured is e (lib/dem/src/normal_damping.cpp; README.md, "Chung & Ooi").
enum class NormalModel { hertz_edem, hertz_no_tension };

// Terms the kernel leaves out when a scene does not use them (all true). Setting one false runs
// the general path instead, with the term present and doing nothing, so that bench/bench_skips.cpp
// can measure what each skip saves and the tests can show it changes no result. C++ only.
struct SkipUnused {
  bool end_walls = true;  // periodic slice: no end-wall tests (false: walls at -+infinity)
  bool rolling = true;    // mu_r = 0: no rolling term (false: the term with mu_r = 0)
  bool friction = true;   // mu_s = 0: no tangential spring, history or torques
  bool liquid = true;     // no transfer pass before the spray or while none is supersaturated
};

// A nozzle above the bed spraying straight down onto a circular wetted spot (Sec. 3, Fig. 1).
struct Nozzle {
  double axial_position_m = 0.0;          // z of the spot's centre
  double lateral_position_m = 0.0;        // x of the spot's centre (0: the drum's mid-plane)
  double wetted_spot_diameter_m = 0.03;
};

// Discrete droplets at Q_spr = N m / rho (Sec. 3): each lands on the first particle its vertical
// path meets and is absorbed there; droplets are never DEM particles.
struct SprayModel {
  double flow_rate_m3_per_s = 0.6e-3 / 3600.0;   // all nozzles together, split equally
  double liquid_density_kg_per_m3 = 1000.0;
  std::vector<Nozzle> nozzles;
  double droplet_diameter_m = 1e-3;
  double start_delay_s = 0.0;                     // after the drum starts turning
  std::optional<double> volume_m3;                // default: pore volume x dry load
};

// Pore-volume absorption and transfer between touching particles (Sec. 3): a particle holds up
// to pore_volume x dry mass x liquid density; above that it is supersaturated, and in a contact
// with at least one supersaturated particle Q_tr = kappa (m_i - m_j) moves from the wetter to the
// drier, m being the liquid masses (the paper does not say which masses; see README).
struct LiquidModel {
  double pore_volume_m3_per_kg = 0.6e-3;          // 0.6 mL/g (Sec. 4.1)
  double transfer_coefficient = 0.01;             // kappa (Sec. 3)
  enum class Transfer { per_contact, per_step } transfer = Transfer::per_contact;
  bool mass_follows_liquid = true;                // dynamics use dry + liquid mass
  // Above 0.5 one transfer moves more than half the difference: it overshoots equal contents.
  static constexpr double max_transfer_coefficient = 0.5;
};
const char* transfer_name(LiquidModel::Transfer mode);  // "per_contact", "per_step"

// Replay of the steady flow (issue 6): once the bed's kinetic energy and surface angle are
// steady over a revolution, the mechanics of record_revolutions more are recorded (droplet
// recipients, contact starts and ends, position frames); after that, step() moves only the
// liquid, over the recording played again and again. At each replay boundary every particle
// continues as the recorded particle nearest to where it is (a one-to-one matching within its
// size), so liquid keeps travelling through the bed instead of repeating one orbit. Needs
// liquid.mass_follows_liquid = false: the recorded flow must not depend on the liquid.
struct ReplaySettings {
  double record_revolutions = 1.0;         // K
  int frames_per_revolution = 50;          // positions kept for samplers and observers
  // Steady: the mean kinetic energy and surface angle of revolution n agree with n-1's within
  // these tolerances, or within two standard errors of the difference where that is larger.
  double steady_energy_tolerance = 0.1;    // relative
  double steady_angle_tolerance_deg = 2.0;
  // Record from here even if not yet steady (the report says so). Table 2's plant slice slumps
  // on its smooth wall: its mean kinetic energy still fell 26 % from the second revolution to the
  // third, and each more revolution of waiting costs three minutes there (README, "Replay").
  double max_wait_revolutions = 3.0;
};

// How water contents are sampled for an RSD (Sec. 4.1 and 5).
enum class SamplingMode { all, experiment, axial_bins };
struct Sampling {
  std::vector<double> axial_fractions = {0.1, 0.3, 0.5, 0.7, 0.9};  // LL, L, C, R, RR (Fig. 3)
  int particles_per_sample = 22;                  // "approximately 20-25 particles" (Sec. 4.1)
  int axial_bins = 10;                            // profile of Figs. 5-6
  std::optional<double> every_s;                  // sampling interval (default: the tool's)
  std::optional<double> every_revolutions;
};

struct SizeDistribution {
  enum class Kind { single, normal, discrete } kind = Kind::single;
  double mean_m = 2.5e-3;             // single size, or the normal's mean
  double std_m = 0.0;                 // normal only; truncated at mean +- 3 std
  std::vector<double> sizes_m;        // discrete: diameters ...
  std::vector<double> fractions;      // ... and their number fractions (sum 1)
  double min_m() const;
  double max_m() const;
  double mean_volume_m3() const;      // expected particle volume
};

struct Scene {
  double drum_diameter_m = 0.1;
  double drum_length_m = 0.04;
  AxialBoundary axial_boundary = AxialBoundary::periodic;
  double speed_rad_per_s = 0.0;       // counter-clockwise seen from +z
  SizeDistribution particle_size;
  std::optional<long> particle_count;
  std::optional<double> fill_level;   // bed volume / drum volume (0, 1)
  // Solid fraction of a settled bed, used to turn a fill level into a count. Measured on this
  // kernel's poured beds of Table 1 material: 0.545 (tests/dem/test_bed.cpp); the paper's Pi5
  // uses 0.69 (Sec. 2), which no random packing of spheres reaches.
  double packing_fraction = 0.55;
  Material particle;
  Material wall;                      // density unused
  RollingModel rolling_model = RollingModel::epsd_type_a;  // scene key "rolling_model"
  NormalModel normal_model = NormalModel::hertz_edem;     // scene key "normal_model"
  double rayleigh_fraction = 0.2;
  std::optional<double> time_step_s;  // overrides rayleigh_fraction
  double settle_max_s = 1.0;
  double revolutions = 3.0;
  std::uint64_t seed = 1;
  double gravity_m_per_s2 = 9.81;     // along -y; the drum axis is z
  std::optional<SprayModel> spray;
  std::optional<LiquidModel> liquid;              // required when spray is given
  Sampling sampling;
  std::optional<ReplaySettings> replay;           // requires spray and liquid
  // Verlet skin as a fraction of the smallest diameter; default: 12 steps of travel at sqrt(g D),
  // within 0.1-0.5 (bench/bench_skin.cpp measured the choice on two drums).
  std::optional<double> skin_fraction;
  // Every few list rebuilds a bed of 2000 particles or more is renumbered in cell order (ids()
  // stay; the index order of positions() and the other arrays changes). Off: for the tests that
  // show it changes no result beyond rounding. C++ only.
  bool sort_in_space = true;
  // Stability studies (tests, bench) step past the bound on purpose; scene files cannot.
  bool enforce_time_step_bound = true;
  SkipUnused skip;
  // What read_scene found runnable but probably not meant (the tools print each).
  std::vector<std::string> warnings;
};

// Reads a scene file's JSON (quantities with units); InputError names the bad key.
Scene read_scene(const nlohmann::json& scene_json);

// One material's keys (shear_modulus, poisson_ratio, restitution, static_friction,
// rolling_friction, and density when with_density), each with the one set of bounds every reader
// holds it to. A scene file gives every key but rolling_friction (absent: none); a lab case's
// "dem" block gives only the keys it changes (missing_from_defaults). Unknown keys are refused.
enum class MaterialKeys { all_required, missing_from_defaults };
Material read_material(const InputObject& in, const Material& defaults, MaterialKeys keys,
                       bool with_density);
// The transfer law's keys, "transfer_coefficient" (kappa, 0 to max_transfer_coefficient) and
// "transfer" ("per_contact" or "per_step"), with one set of bounds for scene files, a lab case's
// "dem" block and calibration files; a key not given keeps `law`'s value.
void read_transfer_law(const InputObject& in, LiquidModel& law);

// What a run of the scene costs, estimated before anything is allocated. InputError (naming
// particles.count or fill_level, run.revolutions or run.settle) when it exceeds the limits below
// or the machine's memory. read_scene and the Simulation's filling both ask it.
inline constexpr long max_particles = 100'000'000;
inline constexpr double max_steps = 1e10;  // Table 2's whole plant drum takes 2e7
// Measured peak memory per particle of a dry run (README, "Inputs"), rounded up.
inline constexpr double bytes_per_particle = 2000.0;
struct RunSize {
  long particles;
  double memory_bytes, steps;
};
RunSize run_size(const Scene& scene);
long particle_count_for(const Scene& scene);  // particles.count, or what fill_level gives

// --------------------------------------------------------------------------------- time step

// The largest time step, as a fraction of the Rayleigh time, that the refusal check accepts for
// restitution >= 0.5 (Table 1). It sits below the stability limits measured by
// tests/dem/test_stability.cpp (see README).
inline constexpr double max_rayleigh_fraction = 0.5;

// The bound for a restitution (the smaller of particle and wall): strong damping lowers the
// explicit step's limit (a damped oscillator is stable for omega dt < 2 g(z), g(z) = sqrt(1 +
// z^2) - z, z the damping ratio), and a settled bed with e = 0.05 runs away from 0.3 T_R. Below
// e = 0.5 the bound is max_rayleigh_fraction (g(z) / g(z at e = 0.5))^2: 0.39 at e = 0.3, 0.26 at
// 0.1, 0.23 at 0.05, 0.20 at 0.02, each about 0.8 x the limit measured for it, as 0.5 is for 0.5.
double max_rayleigh_fraction_for(double restitution);
// The same bound for a normal model: it follows the damping ratio z, which hertz_no_tension
// raises for a given e (z = 0.23 at e = 0.5 against 0.20 for hertz_edem, 0.45 at 0.3 against
// 0.33, 1.78 at 0.05 against 0.63): 0.47 T_R at e = 0.5, 0.31 at 0.3, 0.11 at 0.1, 0.05 at 0.05.
double max_rayleigh_fraction_for(double restitution, NormalModel model);

// The restitution e' for which EDEM's damping, -2 sqrt(5/6) beta(e'), is the normal damping that
// `model` uses for restitution e: e itself for hertz_edem, lower for hertz_no_tension (its damping
// is solved for e with the clamp). A code that clamps without re-solving, LIGGGHTS' limitForce,
// measures e when given e' (scaleup export liggghts).
double edem_equivalent_restitution(double restitution, NormalModel model);

struct TimeStepPlan {
  double rayleigh_time_s;       // pi R sqrt(rho/G) / (0.1631 nu + 0.8766), smallest particle
  double time_step_s;
  double rayleigh_fraction;     // time_step_s / rayleigh_time_s
  double impact_speed_m_per_s;  // largest expected: wall tip speed + free fall over D
  double hertz_time_s;          // collision duration at that speed (Hertz, equal spheres)
};

// Throws InputError when the step is above max_rayleigh_fraction_for(restitution) x Rayleigh time.
TimeStepPlan plan_time_step(const Scene& scene);
// time_step_s, rayleigh_time_s, rayleigh_fraction, hertz_time_s, impact_speed_m_per_s.
nlohmann::json to_json(const TimeStepPlan& plan);

// Hertz collision duration t_c = 2.868 (m*^2 / (R* E*^2 v0))^(1/5) (Johnson, Contact Mechanics,
// Eq. 11.24), E* the effective modulus of Eq. 4 (errata form).
double hertz_contact_time_s(double reduced_mass_kg, double reduced_radius_m,
                            double effective_modulus_pa, double impact_speed_m_per_s);
double effective_modulus_pa(const Material& a, const Material& b);        // 1/E* (Eq. 4)
double effective_shear_modulus_pa(const Material& a, const Material& b);  // 1/G* (Eq. 9)
double rayleigh_time_s(double radius_m, const Material& m);

// -------------------------------------------------------------------------------- simulation

// A guard stopped the run: the message names the step, the particle and the quantity.
class GuardTripped : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ParticleState {
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  Vec3 angular_velocity = Vec3::Zero();
  double radius_m = 1e-3;
  double liquid_kg = 0.0;  // with a liquid model: what the particle holds at the start
};

// Limits the guards enforce (every step; particle-outside checks at each neighbour rebuild).
inline constexpr double max_overlap_fraction = 0.25;  // of the smaller radius of the pair

struct Observables {
  double angle_of_repose_deg;    // dynamic angle of the free surface (cross-section fit)
  double surface_bend_deg;       // slope change across the surface (quadratic fit): right end's
                                 // inclination minus the left's, > 0 for a hollow; 0 = flat
  // Standard errors of those two fits: how far the rough top of a few hundred spheres lets them
  // scatter by themselves (judge_regime holds a swing or a bend to them).
  double angle_error_deg;
  double bend_error_deg;
  double mean_speed_m_per_s;
  double coordination_number;    // contacts per particle (particle-particle and wall)
  double fill_level;             // bed cross-section below the free surface / drum cross-section
  double wall_slip_ratio;        // 1 - (speed of wall-touching particles) / (wall speed)
  double airborne_fraction;      // particles without contact more than a diameter above the surface
  double upper_half_fraction;    // particles above the drum axis (centrifuging lifts them)
  double kinetic_energy_j;
  bool surface_fitted = false;   // angle, bend and fill level are meaningful only when true
  bool fill_measured = false;    // the bed's core was deep enough to measure its packing
};

class Simulation;
Observables observe(const Simulation& sim);
// Water contents (liquid / dry mass) that an RSD is computed from: every particle (`all`), the
// five top-of-bed samples of Sec. 4.1 (`experiment`), or the axial profile (`axial_bins`).
std::vector<double> water_contents(const Simulation& sim, SamplingMode mode);

class Simulation {
 public:
  explicit Simulation(const Scene& scene);  // places the particles on a jittered lattice
  Simulation(const Scene& scene, const std::vector<ParticleState>& particles);  // as given
  ~Simulation();
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;

  void step(long count = 1);
  // Steps with the drum at rest until the mean kinetic energy per particle is below
  // settle_energy_fraction x (mean mass x g x mean diameter), or scene.settle_max_s has passed.
  // Returns whether the threshold was reached.
  bool settle();
  static constexpr double settle_energy_fraction = 1e-6;

  void set_threads(int threads);  // results do not depend on it (bit-identical)

  // The whole state, written atomically; loading it into a Simulation of the same scene
  // continues the run bit for bit (any thread count).
  void save_checkpoint(const std::string& path) const;
  static Simulation load_checkpoint(const Scene& scene, const std::string& path);
  int threads() const;

  const Scene& scene() const;
  const TimeStepPlan& time_step() const;
  long steps() const;
  double time_s() const;
  double rotation_time_s() const;  // time since the drum started turning
  double revolutions() const;      // of the drum since it started turning
  std::size_t size() const;

  // Per-particle arrays share one index order, which a bed of 2000 or more particles changes at
  // some neighbour rebuilds (Scene::sort_in_space); ids() names each particle for good.
  std::span<const Vec3> positions() const;  // z may lie outside [0, L) in a periodic slice
  std::span<const Vec3> velocities() const;
  std::span<const Vec3> angular_velocities() const;
  std::span<const double> radii() const;
  std::span<const double> masses() const;
  std::span<const int> ids() const;

  double kinetic_energy_j() const;     // translational + rotational

  // Liquid (empty spans / zeros without a liquid model).
  std::span<const double> liquid_kg() const;
  std::span<const double> dry_masses() const;
  double liquid_capacity_kg(std::size_t i) const;  // pore volume x dry mass x liquid density
  double liquid_sprayed_kg() const;
  double liquid_held_kg() const;                   // sum over particles (pairwise, for rounding)
  double spray_target_kg() const;                  // what the spray delivers in all
  bool spray_started() const;
  bool spray_finished() const;
  std::optional<double> spray_end_s() const;       // simulated time when the target was reached
  long supersaturated() const;                     // particles above capacity
  long droplets_cast() const;
  long touching_pairs() const;         // particle-particle contacts at the last force pass
  long wall_contacts() const;
  double max_overlap_fraction_seen() const;  // largest delta/R_min since construction
  long neighbour_rebuilds() const;

  // Replay (scene.replay): which phase the run is in and what the recording holds.
  struct ReplayStatus {
    enum class Phase { off, waiting_for_steady_flow, recording, replaying } phase = Phase::off;
    bool steady_detected = false;            // false: recording began at max_wait_revolutions
    double recording_start_revolutions = 0;
    double replay_start_revolutions = 0;
    long recorded_steps = 0;
    long contact_events = 0;                 // contact starts (and ends, for per_step)
    long droplet_hits = 0;
    double recording_mib = 0;
    long boundaries = 0;                     // replay boundaries passed (re-identifications)
    double mean_match_distance_m = 0;        // of the last re-identification
  };
  ReplayStatus replay_status() const;
  // From now on droplets are drawn with `seed`. Live, the spray's own stream is reseeded.
  // Replaying, every droplet is cast anew over the wetted spot onto the recorded positions of the
  // frame under way, instead of going to the recipient the recording holds. Runs that share a
  // state and differ in this seed are replicates of the liquid process over one flow (issue 17):
  // from a replaying state they cost a replay, not the mechanics.
  void reseed_droplets(std::uint64_t seed);
  bool recasting_replay_droplets() const;  // replaying with droplets cast anew
  // kappa from the next step on, for the candidates `scaleup calibrate` replays over one recorded
  // flow. scene() carries the new value, so a checkpoint saved afterwards loads into a scene with
  // it. InputError without a liquid model or outside [0, 0.5] (the scene files' bounds).
  void set_transfer_coefficient(double kappa);
  // The wait for steady flow, one row per finished revolution: the means its test compared.
  struct RevolutionMeans {
    double kinetic_energy_j = 0, kinetic_energy_error_j = 0;  // mean and its standard error
    double angle_deg = 0, angle_error_deg = 0;  // surface angle; meaningless unless angle_valid
    bool angle_valid = false;  // a surface was found in more than half the revolution's frames
  };
  std::vector<RevolutionMeans> steady_flow_log() const;

  struct Impl;  // defined in the library's private sources

 private:
  friend Observables observe(const Simulation& sim);
  friend std::vector<double> water_contents(const Simulation& sim, SamplingMode mode);
  std::unique_ptr<Impl> impl_;
};

// ----------------------------------------------------------------------- checkpoint header
// A checkpoint file is "scaleup-checkpoint-<format>" and a NUL, then (format 7 on) the payload's
// size and its FNV-1a 64 checksum, each 8 bytes little-endian, then the payload. The text
// prefix is the one format 6 and earlier began with, so an old file is named by its format
// instead of being called damaged. Defined in checkpoint_header.cpp, which needs nothing but the
// standard library and InputError (a fuzzer compiles it alone). Format 8 stores the arrays in
// the order of their declarations (each_particle_array, each_pair_array) and no scratch arrays.
// Format 9 adds the pairs' EPSD2 rolling springs, an array every pair list has (zeros unless the
// scene rolls by epsd2), so a format 8 file's pair arrays would be misread. Format 10 stores that
// array empty unless the scene rolls by epsd2 (it is kept only then), which a format 9 reader
// would call damaged and which a format 9 file, read as format 10, would hold stale. Format 11
// adds the replay's droplet recasting (its flag and random state). Format 12 numbers the
// neighbour grid's cells in columns along the axis (z fastest), so a format 11 file's cell arrays
// would bin the particles into the wrong cells.

struct CheckpointHeader {
  static constexpr std::uint32_t current_format = 12;
  std::uint32_t format = 0;
  std::size_t header_size = 0;      // bytes before the payload
  std::uint64_t payload_size = 0;
  std::uint64_t checksum = 0;       // FNV-1a 64 of the payload
};

// Checks the whole file's bytes: the header, the size (nothing missing or extra) and the
// checksum. Throws scaleup::InputError "PATH: ..." naming what is wrong (not a checkpoint, format
// N where this build reads 7, truncated at byte N of M, checksum mismatch); reads nothing outside
// `bytes` and allocates nothing from a size it reads.
CheckpointHeader read_checkpoint_header(std::string_view bytes, const std::string& path);
// The header that read_checkpoint_header accepts in front of this payload.
std::string checkpoint_header_bytes(std::string_view payload);
std::uint64_t fnv1a64(std::string_view bytes);

// -------------------------------------------------------------- a drum setting as a scene
// A drum setting of a design (lib/scaling: the lab, or the plant it proposes) as a scene: a
// periodic slice under one nozzle (Sec. 5.1) or the whole drum with end walls and every nozzle
// (Sec. 4), with its materials read by read_material's bounds.

enum class Geometry { slice, full };

// How closely the simulation follows the real process; every field goes into report.json so a
// result always says what it was computed with. The defaults are verify's, chosen against the
// direct run of bench/fidelity.json (README, "bench fidelity").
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
  // Record K revolutions of steady flow, then replay it with the liquid alone: 1 revolution is
  // within the direct run's replicate noise (bench/fidelity.json) at a fraction of the steps.
  std::optional<double> replay_revolutions = 1.0;
  double settle_max_s = 1.0;
  int samples_per_run = 100;                  // observable and RSD samples over the rotation
};
nlohmann::json to_json(const Fidelity& fidelity);

// The DEM's material and liquid settings: the paper's Table 1 unless the input's "dem" block
// says otherwise (particle density and pore volume always come from the drum setting).
struct ModelSettings {
  Material particle, wall;
  double transfer_coefficient = 0.01;  // kappa, Sec. 3
  LiquidModel::Transfer transfer = LiquidModel::Transfer::per_contact;
  double droplet_diameter_m = 1e-3;    // the paper gives none
  double liquid_density_kg_per_m3 = 1000.0;
};
// Reads {"particle": {...}, "wall": {...}, "transfer_coefficient", "transfer", "droplet_diameter",
// "liquid_density"}; material keys shear_modulus, poisson_ratio, restitution, static_friction,
// rolling_friction. Null: the defaults. InputError names "dem.<key>".
ModelSettings read_model_settings(const nlohmann::json& dem_block);
nlohmann::json to_json(const ModelSettings& settings);

struct DrumScene {
  Scene scene;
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
DrumScene scene_for_drum(const DrumSetting& drum, const Fidelity& fidelity,
                         const ModelSettings& settings, std::uint64_t seed);

// A lab-case (or proposal) JSON without its "dem" block, which lib/scaling does not know.
nlohmann::json without_dem_block(const nlohmann::json& input, nlohmann::json& dem_block);

// ------------------------------------------------------------------------------- observables


// Regime judged from the simulated bed (criteria in observers.cpp): "static", "slipping",
// "slumping", "rolling", "cascading", "cataracting", "centrifuging".
std::string judge_regime(const std::vector<Observables>& samples, double froude);

// Writes a legacy-VTK polydata file ParaView opens (positions, velocity, radius, id), atomically.
void write_vtk(const Simulation& sim, const std::string& path);

}  // namespace scaleup::dem
