// Writing a scene as a LIGGGHTS 3.x deck (see liggghts_deck.hpp). Every line that carries a
// scene value says which key it comes from; the header lists where the two codes' physics differ.
#include "liggghts_deck.hpp"
#include "scaleup/rolling_model_names.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <numbers>
#include <vector>

#include "scaleup/scaling.hpp"

namespace scaleup::cli {

std::string deck_printf(const char* pattern, ...) {
  char buffer[512];
  va_list args;
  va_start(args, pattern);
  std::vsnprintf(buffer, sizeof buffer, pattern, args);
  va_end(args);
  return buffer;
}

namespace {

constexpr double pi = std::numbers::pi;


// A deck line with its provenance in a trailing comment, aligned so that the deck reads as a
// table of commands against scaleup keys.
void add(std::string& deck, const std::string& command, const std::string& why = "") {
  deck += command;
  if (!why.empty()) {
    deck += std::string(command.size() < 56 ? 56 - command.size() : 1, ' ');
    deck += "# " + why;
  }
  deck += '\n';
}

void note(std::string& deck, const std::string& text) { deck += "# " + text + "\n"; }

// LIGGGHTS refuses seeds that are not primes above 10000; distinct primes per random stream.
long prime_at_least(long n) {
  for (;; ++n) {
    bool prime = n > 1;
    for (long k = 2; k * k <= n && prime; ++k) prime = n % k != 0;
    if (prime) return n;
  }
}

double youngs_modulus_pa(const dem::Material& m) {
  return 2.0 * m.shear_modulus_pa * (1.0 + m.poisson_ratio);
}

// As lib/dem's particle_count_for (private there): a fill level is the bed's share of the drum
// volume, the bed holding solids at the scene's packing fraction.
long particle_count(const dem::Scene& s) {
  if (s.particle_count) return *s.particle_count;
  const double drum_volume_m3 = pi * 0.25 * s.drum_diameter_m * s.drum_diameter_m * s.drum_length_m;
  const double count =
      *s.fill_level * drum_volume_m3 * s.packing_fraction / s.particle_size.mean_volume_m3();
  if (!(count <= max_deck_steps))  // before lround, which has no answer past LONG_MAX
    throw InputError(deck_printf("particles.fill_level = %.4g: %.3g particles, more than a deck takes",
                            *s.fill_level, count));
  return std::max(1L, std::lround(count));
}

// Where LIGGGHTS 3.8's models (src/normal_model_hertz.h, tangential_model_history.h,
// rolling_model_cdt.h) differ from scaleup's (lib/dem/src/contact_law.hpp).
constexpr const char* differences = R"(#
# Same mechanics as scaleup's lib/dem, with these known differences:
# - Contact law: LIGGGHTS' hertz model has EDEM's forms, as scaleup: S_n = 2 E* sqrt(R* delta),
#   S_t = 8 G* sqrt(R* delta), gamma = -2 sqrt(5/6) beta sqrt(S m*), beta = ln e / sqrt(ln^2 e +
#   pi^2); 1/E*, 1/G* from E, nu per type (Eqs. 4 and 9). Normal force not clamped at zero
#   (normal_model hertz_edem), or clamped by limitForce on (hertz_no_tension; see below).
# - Normal damping: scaleup evaluates it at the normal velocity predicted for the end of the step,
#   LIGGGHTS at velocity Verlet's half-step velocity: a small difference, largest at low e.
# - Sliding: LIGGGHTS caps the tangential spring alone at mu_s F_n and drops the tangential
#   damping while sliding (scaleup caps spring + damping), and projects the spring into the
#   tangent plane without restoring its length (scaleup keeps the length).
# - Rolling: cdt is a constant directional torque like EDEM's type A, but it is
#   mu_r F_n,elastic R_i R_j / (R_i + R_j) along omega_i - omega_j (none between particles that
#   spin alike), where type A (scaleup's default) is mu_r |F_n| R_i along omega_i, never reversing
#   a spin within a step. At the wall both use R_i and omega_i.
# - Rolling, epsd2 scenes: the same elastic-plastic spring on both sides (k_r = k_t R*^2, capped
#   at mu_r R* |F_n|, no damping), its torque kept per contact as LIGGGHTS keeps it.
)";

// LIGGGHTS' model for the scene's: its own where scaleup runs it, else cdt for type A (the
// library's table of rolling models says which).
std::string liggghts_rolling(const dem::Scene& s) {
  return std::string(dem::rolling_model_names(s.rolling_model).liggghts);
}
bool same_rolling_model(const dem::Scene& s) { return dem::rolling_model_names(s.rolling_model).liggghts_runs_it; }

std::string rolling_note(const dem::Scene& s, RollingTransfer how) {
  if (same_rolling_model(s))
    return std::string("#   This scene has rolling_model ") + liggghts_rolling(s) +
           ": scaleup runs this same model, mu_r as given.\n";
  return how == RollingTransfer::torque
             ? "#   Particle-particle coefficient below: 2 mu_r, the torque of type A for equal "
               "spheres.\n"
             : "#   Particle-particle coefficient below: mu_r as given, half of type A's torque "
               "for equal spheres.\n";
}

struct Vertex {
  double x, y, z;
};

void facet(std::string& stl, const Vertex& a, const Vertex& b, const Vertex& c, const Vertex& n) {
  stl += deck_printf("  facet normal %.12e %.12e %.12e\n    outer loop\n", n.x, n.y, n.z);
  for (const Vertex* v : {&a, &b, &c})
    stl += deck_printf("      vertex %.12e %.12e %.12e\n", v->x, v->y, v->z);
  stl += "    endloop\n  endfacet\n";
}

// The particle-particle rolling coefficient for LIGGGHTS (see RollingTransfer).
double rolling_pp(const dem::Scene& s, RollingTransfer how) {
  const bool doubled = how == RollingTransfer::torque && !same_rolling_model(s);
  return doubled ? 2.0 * s.particle.rolling_friction
                                        : s.particle.rolling_friction;
}

// LIGGGHTS' limitForce clamps F_n at zero and keeps EDEM's damping of the e it is given, so a
// no-tension deck gives it the e' whose EDEM damping is scaleup's re-solved one: then both
// measure e.
double no_tension_restitution(double e, const char* key) {
  const double equivalent = dem::edem_equivalent_restitution(e, dem::NormalModel::hertz_no_tension);
  if (!(equivalent > 0.0))
    throw InputError(deck_printf("%s = %.4g with normal_model hertz_no_tension: its damping is more "
                                 "than EDEM's form gives at any restitution, so LIGGGHTS cannot run it",
                                 key, e));
  return equivalent;
}

void materials(std::string& deck, const dem::Scene& s, RollingTransfer how) {
  const dem::Material& p = s.particle;
  const dem::Material& w = s.wall;
  note(deck, "Atom type 1: the particles (material.*); type 2: the drum wall (wall.*, default");
  note(deck,
       "material.*). Pairs (1,2) = (2,1) take the wall's values, as scaleup's contact_law.hpp;");
  note(deck, "(2,2) is unused.");
  add(deck,
      deck_printf("fix m1 all property/global youngsModulus peratomtype %.10g %.10g",
             youngs_modulus_pa(p), youngs_modulus_pa(w)),
      "E = 2 G (1 + nu) from material/wall.shear_modulus, poisson_ratio");
  add(deck,
      deck_printf("fix m2 all property/global poissonsRatio peratomtype %.10g %.10g", p.poisson_ratio,
             w.poisson_ratio),
      "material/wall.poisson_ratio");
  const auto pairs = [&](const char* name, double pp, double pw, const char* why) {
    add(deck,
        deck_printf("fix m_%s all property/global %s peratomtypepair 2 %.10g %.10g %.10g %.10g", name,
               name, pp, pw, pw, pw),
        why);
  };
  if (s.normal_model == dem::NormalModel::hertz_no_tension) {
    const double ep = no_tension_restitution(p.restitution, "material.restitution");
    const double ew = no_tension_restitution(w.restitution, "wall.restitution");
    pairs("coefficientRestitution", ep, ew,
          deck_printf("hertz_no_tension: EDEM's damping of these is scaleup's re-solved damping for "
                      "material/wall.restitution %.4g / %.4g (see header)",
                      p.restitution, w.restitution).c_str());
  } else {
    pairs("coefficientRestitution", p.restitution, w.restitution, "material/wall.restitution");
  }
  pairs("coefficientFriction", p.static_friction, w.static_friction,
        "material/wall.static_friction");
  pairs("coefficientRollingFriction", rolling_pp(s, how), w.rolling_friction,
        rolling_pp(s, how) != p.rolling_friction
            ? "2 x material.rolling_friction (see header), wall.rolling_friction"
            : "material/wall.rolling_friction as given (see header)");
}

void insertion(std::string& deck, const dem::Scene& s, const DrumMesh& mesh, const long count) {
  const long seed = 10007 + 1009 * static_cast<long>(s.seed % 100000);
  const long seed_template = prime_at_least(seed), seed_pick = prime_at_least(seed_template + 1),
             seed_place = prime_at_least(seed_pick + 1);
  const dem::SizeDistribution& d = s.particle_size;
  const double rho = s.particle.density_kg_per_m3;
  // LIGGGHTS-PUBLIC 3.8 templates take a constant radius only: a normal distribution goes in as
  // sizes binned over its truncation range, mean +- 3 std as in scaleup (lib/dem/src/filling.cpp).
  std::vector<double> sizes_m, numbers;
  if (d.kind == dem::SizeDistribution::Kind::discrete) {
    sizes_m = d.sizes_m;
    numbers = d.fractions;
  } else if (d.kind == dem::SizeDistribution::Kind::normal && d.std_m > 0.0) {
    const int bins = 9;
    const double lo = d.min_m(), width = (d.max_m() - lo) / bins;
    const auto cdf = [&](double x) {
      return 0.5 * std::erfc(-(x - d.mean_m) / (d.std_m * std::sqrt(2.0)));
    };
    for (int b = 0; b < bins; ++b) {
      sizes_m.push_back(lo + (b + 0.5) * width);
      numbers.push_back(cdf(lo + (b + 1) * width) - cdf(lo + b * width));
    }
  } else {
    sizes_m = {d.mean_m};
    numbers = {1.0};
  }
  double number_sum = 0.0, mass_sum = 0.0;
  for (std::size_t k = 0; k < sizes_m.size(); ++k) {
    number_sum += numbers[k];
    mass_sum += numbers[k] * std::pow(sizes_m[k], 3);
  }
  std::vector<std::string> templates;
  std::vector<double> weights;  // LIGGGHTS weighs templates by mass; the scene gives numbers
  long template_seed = seed_template;
  for (std::size_t k = 0; k < sizes_m.size(); ++k) {
    templates.push_back("pts" + std::to_string(k + 1));
    weights.push_back(numbers[k] * std::pow(sizes_m[k], 3) / mass_sum);
    add(deck,
        deck_printf("fix %s all particletemplate/sphere %ld atom_type 1 density constant %.10g radius "
               "constant %.10g",
               templates.back().c_str(), template_seed, rho, 0.5 * sizes_m[k]),
        sizes_m.size() == 1
            ? std::string("particles.diameter / 2, material.density")
            : deck_printf("particles.diameter: %.4g mm, number fraction %.4g = mass fraction %.4g",
                     1e3 * sizes_m[k], numbers[k] / number_sum, weights.back()));
    template_seed = prime_at_least(std::max(template_seed, seed_place) + 1);
  }
  std::string list;
  for (std::size_t k = 0; k < templates.size(); ++k)
    list += deck_printf(" %s %.10g", templates[k].c_str(), weights[k]);
  add(deck, deck_printf("fix pdd all particledistribution/discrete %ld %zu%s", seed_pick,
                   templates.size(), list.c_str()));
  // Inside the facets (the polygon's inscribed circle), whole particles only (all_in), so that no
  // particle starts in the wall or across the periodic seam.
  const double fill_r = 0.5 * s.drum_diameter_m - mesh.sagitta_m - 0.05 * d.min_m();
  add(deck, deck_printf("region fill cylinder z 0 0 %.10g 0 %.10g units box", fill_r, s.drum_length_m),
      "inside the drum's facets, 0 <= z <= drum.length");
  add(deck,
      deck_printf("fix ins all insert/pack seed %ld distributiontemplate pdd maxattempt 1000 "
             "insert_every once overlapcheck yes all_in yes vel constant 0 0 0 "
             "particles_in_region %ld region fill",
             seed_place, count),
      s.particle_count ? "particles.count"
                       : "particles.fill_level x drum volume x packing_fraction / particle volume");
}

}  // namespace

int drum_segments(const dem::Scene& scene) {
  const double drum_r = 0.5 * scene.drum_diameter_m, r_min = 0.5 * scene.particle_size.min_m();
  // Sagitta R (1 - cos(pi/N)) < 0.01 r_min; about pi sqrt(50 R / r_min) segments.
  int n = static_cast<int>(std::ceil(pi / std::acos(1.0 - 0.01 * r_min / drum_r)));
  while (drum_r * (1.0 - std::cos(pi / n)) >= 0.01 * r_min) ++n;
  return std::max(n, 16);
}

DrumMesh drum_mesh(const dem::Scene& scene) {
  DrumMesh m;
  const double drum_r = 0.5 * scene.drum_diameter_m, length = scene.drum_length_m;
  m.segments = drum_segments(scene);
  // Rings a few diameters long: LIGGGHTS hands each facet to the rank that holds its centre, and
  // facets much longer than a rank's slab of the domain would all sit on one rank.
  m.rings = std::max(1, static_cast<int>(std::ceil(length / (4.0 * scene.particle_size.max_m()))));
  m.end_caps = scene.axial_boundary == dem::AxialBoundary::walls;
  m.sagitta_m = drum_r * (1.0 - std::cos(pi / m.segments));
  std::string& stl = m.stl;
  stl = "solid drum\n";
  const auto rim = [&](int k, double z) {
    const double a = 2.0 * pi * (k % m.segments) / m.segments;
    return Vertex{drum_r * std::cos(a), drum_r * std::sin(a), z};
  };
  for (int k = 0; k < m.segments; ++k) {
    const double mid = 2.0 * pi * (k + 0.5) / m.segments;
    const Vertex inward{-std::cos(mid), -std::sin(mid), 0.0};
    for (int j = 0; j < m.rings; ++j) {
      const double z0 = length * j / m.rings, z1 = length * (j + 1) / m.rings;
      // Counter-clockwise seen from inside the drum, so the right-hand normal points inward.
      facet(stl, rim(k, z0), rim(k, z1), rim(k + 1, z0), inward);
      facet(stl, rim(k + 1, z0), rim(k, z1), rim(k + 1, z1), inward);
      m.facets += 2;
    }
  }
  if (m.end_caps)
    for (int k = 0; k < m.segments; ++k) {
      facet(stl, Vertex{0, 0, 0}, rim(k, 0), rim(k + 1, 0), Vertex{0, 0, 1});
      facet(stl, Vertex{0, 0, length}, rim(k + 1, length), rim(k, length), Vertex{0, 0, -1});
      m.facets += 2;
    }
  stl += "endsolid drum\n";
  return m;
}

std::string liggghts_deck(const dem::Scene& s, const DrumMesh& mesh, const DeckOptions& o) {
  const dem::TimeStepPlan plan = dem::plan_time_step(s);
  const double dt = plan.time_step_s;
  const double settle_s = o.settle_s.value_or(s.settle_max_s);
  const double revolutions = o.revolutions.value_or(s.revolutions);
  const bool periodic = s.axial_boundary == dem::AxialBoundary::periodic;
  const bool turns = s.speed_rad_per_s > 0.0;
  const double period_s = turns ? 2.0 * pi / s.speed_rad_per_s : 0.0;
  if (o.bench_steps > 0 && !turns)
    throw InputError("--bench-steps: the drum does not turn (speed = 0)");
  const long count = particle_count(s);
  const double drum_r = 0.5 * s.drum_diameter_m, length = s.drum_length_m;
  const double d_min = s.particle_size.min_m(), d_max = s.particle_size.max_m();
  const double margin = 2.0 * d_max;  // the box only has to hold the mesh and its particles
  const std::string step_source = deck_printf("time_step = %.4g s", dt);

  std::string deck;
  note(deck, "LIGGGHTS 3.x input deck written by `scaleup export liggghts " + o.scene_name + "`.");
  note(deck,
       "Run it in this directory: liggghts -in in.drum, or mpirun -np P liggghts -in in.drum");
  deck += differences;
  deck += rolling_note(s, o.rolling);
  note(deck,
       deck_printf("- Drum: %d x %d facet pairs, standing off the cylinder by up to %.3g m (%.2g %%",
              mesh.segments, mesh.rings, mesh.sagitta_m, 100.0 * mesh.sagitta_m / (0.5 * d_min)));
  note(deck, "  of the smallest radius); scaleup's wall is the exact cylinder.");
  note(deck,
       "- Filling: random insert/pack here, a jittered lattice in scaleup: the packings differ.");
  note(deck, "  The bed settles the whole settle time here; scaleup stops once it is at rest.");
  const std::vector<std::string> omitted = deck_omissions(s, o);
  note(deck, omitted.empty() ? "Every part of the scene is carried by this deck."
                             : "Not carried by this deck, or only approximated:");
  for (const std::string& item : omitted) note(deck, "- " + item);
  deck += "\n";

  add(deck, "atom_style granular");
  add(deck, "atom_modify map array");
  add(deck, periodic ? "boundary f f p" : "boundary f f f",
      periodic ? "drum.axial_boundary periodic: z wraps with period drum.length"
               : "drum.axial_boundary walls");
  add(deck, "newton off");
  add(deck, "communicate single vel yes");
  add(deck, "units si");
  add(deck, "processors 1 1 *", "MPI ranks cut the drum into slabs along its axis z");
  add(deck,
      deck_printf("region box block %.10g %.10g %.10g %.10g %.10g %.10g units box", -drum_r - margin,
             drum_r + margin, -drum_r - margin, drum_r + margin, periodic ? 0.0 : -margin,
             periodic ? length : length + margin),
      "drum.diameter, drum.length");
  add(deck, "create_box 2 box");
  add(deck, deck_printf("neighbor %.10g bin", 0.25 * d_min),
      "skin d/4: LIGGGHTS ran this slice fastest with it (of d/10, d/4, d/2)");
  add(deck, "neigh_modify delay 0");
  deck += "\n";
  materials(deck, s, o.rolling);
  deck += "\n";
  const bool no_tension = s.normal_model == dem::NormalModel::hertz_no_tension;
  const std::string clamp = no_tension ? " limitForce on" : "";
  add(deck,
      std::string("pair_style gran model hertz tangential history rolling_friction ") + liggghts_rolling(s) + clamp,
      std::string("Hertz-Mindlin no-slip (EDEM form") + (no_tension ? ", F_n >= 0" : "") + "), " +
          liggghts_rolling(s) + " rolling: see header");
  add(deck, "pair_coeff * *");
  add(deck, deck_printf("timestep %.10g", dt),
      s.time_step_s ? "time_step.seconds"
                    : deck_printf("time_step.rayleigh_fraction %.4g x T_R %.6g s (smallest particle)",
                             plan.rayleigh_fraction, plan.rayleigh_time_s));
  add(deck, deck_printf("fix gravi all gravity %.10g vector 0 -1 0", s.gravity_m_per_s2),
      "gravity along -y");
  deck += "\n";
  add(deck, "fix drum all mesh/surface file drum.stl type 2",
      mesh.end_caps ? "the drum: cylinder and end walls, wall material"
                    : "the drum cylinder, wall material");
  add(deck,
      std::string("fix walls all wall/gran model hertz tangential history rolling_friction ") +
          liggghts_rolling(s) + " mesh n_meshes 1 meshes drum" + clamp);
  deck += "\n";
  insertion(deck, s, mesh, count);
  add(deck, "fix integr all nve/sphere", "velocity Verlet, as scaleup");
  add(deck, "compute rke all erotate/sphere");
  add(deck, "thermo_style custom step atoms ke c_rke");
  add(deck, deck_printf("thermo %ld", std::max(1L, deck_steps(0.05 / dt, step_source))),
      "every 0.05 s simulated");
  add(deck, "thermo_modify norm no");
  deck += "\n";

  const std::string settle_source =
      o.settle_given.empty() ? deck_printf("run.settle = %.4g s", settle_s) : o.settle_given;
  // Truncated, as Simulation::settle's limit.
  const long settle_steps = deck_steps(std::floor(settle_s / dt), settle_source);
  add(deck, deck_printf("run %ld", settle_steps),
      deck_printf("settle %.4g s with the drum at rest (%s)", settle_s,
             o.settle_s ? "--settle" : "run.settle"));
  add(deck, "unfix ins");
  if (!turns) {
    add(deck, "dump bed all custom 1 dump_*.txt id x y z radius vx vy vz",
        "speed = 0: the settled bed only");
    add(deck, "run 0");
    return deck;
  }
  add(deck,
      deck_printf("fix spin all move/mesh mesh drum rotate origin 0 0 0 axis 0 0 1 period %.10g",
             period_s),
      deck_printf("speed %.6g rad/s, counter-clockwise seen from +z", s.speed_rad_per_s));
  if (o.bench_steps > 0) {
    add(deck, deck_printf("run %ld", deck_steps(0.3 / dt, step_source)),
        "0.3 s to start the bed rolling, as bench/bench_slice.cpp");
    note(deck,
         "Timed: read 'Loop time of X on P procs for N steps with M atoms' of the next two runs.");
    add(deck, deck_printf("run %ld", o.bench_steps), "--bench-steps");
    add(deck, deck_printf("run %ld", o.bench_steps), "--bench-steps, again: best of two");
    return deck;
  }
  const std::string speed_source = deck_printf("speed = %.4g rpm", s.speed_rad_per_s * 30.0 / pi);
  const long rotation_steps = deck_steps(
      revolutions * period_s / dt,
      o.revolutions_given.empty() ? deck_printf("run.revolutions = %.4g", revolutions)
                                  : o.revolutions_given);
  const long last_steps = std::min(rotation_steps, deck_steps(period_s / dt, speed_source));
  const double dump_s = o.dump_every_s > 0.0 ? o.dump_every_s : 0.05 * period_s;
  const long dump_every = std::max(
      1L, deck_steps(dump_s / dt, o.dump_every_given.empty() ? speed_source : o.dump_every_given));
  if (rotation_steps > last_steps)
    add(deck, deck_printf("run %ld", rotation_steps - last_steps),
        deck_printf("run.revolutions %.4g: all but the last revolution", revolutions));
  add(deck, deck_printf("dump bed all custom %ld dump_*.txt id x y z radius vx vy vz", dump_every),
      deck_printf("every %.4g s of rotation: the angle of repose over the last revolution",
             dump_every * dt));
  add(deck, deck_printf("run %ld", last_steps), "the last revolution");
  return deck;
}

}  // namespace scaleup::cli
