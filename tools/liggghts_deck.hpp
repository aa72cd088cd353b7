// A scene as a LIGGGHTS 3.x input deck and drum mesh (`scaleup export liggghts`, issue #6): the
// same material, contact law, drum, rotation and time step, for side-by-side runs and for runs
// that outgrow one machine (LIGGGHTS runs the deck with MPI).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "scaleup/dem.hpp"

namespace scaleup::cli {

// How the particle-particle rolling coefficient is carried over. LIGGGHTS' cdt torque is
// mu_r F_n R_i R_j / (R_i + R_j); EDEM's type A (scaleup) is mu_r |F_n| R_i. `torque` writes 2
// mu_r, (R_i + R_j) / R_j for equal spheres, so that the torques are equal in magnitude there (in a
// size distribution they differ by that ratio's spread); `coefficient` writes the scene's mu_r
// unchanged.
enum class RollingTransfer { torque, coefficient };

struct DeckOptions {
  std::optional<double> settle_s;     // replaces run.settle (the deck always settles this long)
  std::optional<double> revolutions;  // replaces run.revolutions
  double dump_every_s = 0.0;          // of rotation, in the last revolution; 0: 1/20 revolution
  long bench_steps = 0;               // > 0: after 0.3 s of rotation, time this many steps twice
  RollingTransfer rolling = RollingTransfer::torque;
  std::string scene_name;  // shown in the deck's header
  // Where settle_s, revolutions and dump_every_s came from, as typed ("--revolutions = 1e300"),
  // for the message when one asks for more steps than a deck may run; empty: the scene's key.
  std::string settle_given, revolutions_given, dump_every_given;
};

// The drum wall as a closed ASCII STL surface: the cylinder (and, between end walls, the two end
// discs), normals pointing into the drum, every cylinder vertex on the drum radius.
struct DrumMesh {
  int segments = 0;       // around the circumference
  int rings = 0;          // along the axis
  bool end_caps = false;  // axial_boundary walls
  long facets = 0;
  double sagitta_m = 0;  // largest gap between a facet and the true cylinder: R (1 - cos(pi/N))
  std::string stl;
};

// Segments so that the facets stand off the cylinder by less than 1 % of the smallest particle
// radius (a particle then meets the wall within 1 % of where scaleup's exact cylinder puts it).
int drum_segments(const dem::Scene& scene);
DrumMesh drum_mesh(const dem::Scene& scene);

// in.drum; reads drum.stl from the directory it is run in. Throws InputError for an option that
// does not fit the scene. Its header lists deck_omissions().
std::string liggghts_deck(const dem::Scene& scene, const DrumMesh& mesh, const DeckOptions& o);

// Each part of the scene the deck does not carry, or carries only approximately, one sentence
// each starting with the scene key ("spray (...): not carried, ..."); empty when it carries all
// (liggghts_deck_notes.cpp).
std::vector<std::string> deck_omissions(const dem::Scene& scene, const DeckOptions& o);

// A step count for a deck command, refused above max_deck_steps (InputError "SOURCE: N steps,
// more than the 1e+12 a deck may run") before it is narrowed to an integer: 1e300 revolutions
// once wrote "run -9223372036854775808".
inline constexpr double max_deck_steps = 1e12;
long deck_steps(double steps, const std::string& source);

// printf into a string, for the deck's lines (at most 511 characters each).
std::string deck_printf(const char* pattern, ...);

}  // namespace scaleup::cli
