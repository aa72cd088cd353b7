// What a LIGGGHTS deck cannot say about a scene (see liggghts_deck.hpp), and the bound on the step
// counts it writes. Every Scene field is either written by liggghts_deck.cpp or named here, so
// that an export never drops part of a scene without a word (issue 15).
#include "liggghts_deck.hpp"
#include "scaleup/rolling_model_names.hpp"

#include <cmath>
#include <cstdarg>
#include <cstdio>

#include "scaleup/scaling.hpp"

namespace scaleup::cli {
namespace {

bool sampling_is_default(const dem::Sampling& s) {
  const dem::Sampling d;
  return s.axial_fractions == d.axial_fractions &&
         s.particles_per_sample == d.particles_per_sample && s.axial_bins == d.axial_bins &&
         !s.every_s && !s.every_revolutions;
}

}  // namespace

// Carried as written (liggghts_deck.cpp): drum diameter, length and axial boundary (end walls as
// mesh caps), speed, particle count or fill level (with packing_fraction), single and discrete
// sizes, both materials, the time step, settle time, revolutions, gravity and the seed (LIGGGHTS'
// own random insertion). C++-only fields (skin_fraction, sort_in_space, enforce_time_step_bound,
// skip) never come from a scene file. Everything else is listed here.
std::vector<std::string> deck_omissions(const dem::Scene& s, const DeckOptions& o) {
  std::vector<std::string> out;
  if (s.spray) {
    const dem::SprayModel& p = *s.spray;
    out.push_back(deck_printf("spray (%zu nozzle(s), %.4g L/h, %.3g mm droplets): not carried, "
                         "LIGGGHTS-PUBLIC has no spray; no liquid is added",
                         p.nozzles.size(), p.flow_rate_m3_per_s * 3.6e6,
                         p.droplet_diameter_m * 1e3));
  }
  if (s.liquid) {
    const dem::LiquidModel& l = *s.liquid;
    out.push_back(deck_printf("liquid (pore volume %.4g mL/g, transfer coefficient %.4g, %s transfer, "
                         "mass_follows_liquid %s): not carried; no liquid is held or moved and "
                         "every particle keeps its dry mass",
                         l.pore_volume_m3_per_kg * 1e3, l.transfer_coefficient,
                         l.transfer == dem::LiquidModel::Transfer::per_contact ? "per_contact"
                                                                               : "per_step",
                         l.mass_follows_liquid ? "true" : "false"));
  }
  if (s.spray || s.liquid || !sampling_is_default(s.sampling))
    out.push_back(deck_printf("sampling (%zu axial samples of %d particles, %d axial bins%s): not "
                         "carried; the deck samples no water contents, it dumps positions only",
                         s.sampling.axial_fractions.size(), s.sampling.particles_per_sample,
                         s.sampling.axial_bins,
                         s.sampling.every_s || s.sampling.every_revolutions ? ", an interval"
                                                                            : ""));
  if (s.replay)
    out.push_back(deck_printf("replay (record %.3g revolution(s)): not carried; every step is "
                         "simulated",
                         s.replay->record_revolutions));
  const dem::SizeDistribution& d = s.particle_size;
  if (d.kind == dem::SizeDistribution::Kind::normal && d.std_m > 0.0)
    out.push_back(deck_printf("particles.diameter normal (mean %.4g mm, std %.4g mm): approximated by "
                         "9 constant sizes over mean +- 3 std (LIGGGHTS-PUBLIC templates take a "
                         "constant radius)",
                         d.mean_m * 1e3, d.std_m * 1e3));
  if (s.normal_model == dem::NormalModel::hertz_no_tension)
    out.push_back(deck_printf(
        "normal_model hertz_no_tension: carried as limitForce on with coefficientRestitution %.4g "
        "(particle) and %.4g (wall), whose EDEM damping is scaleup's re-solved one; LIGGGHTS' "
        "tangential damping follows those too, scaleup's follows %.4g and %.4g",
        dem::edem_equivalent_restitution(s.particle.restitution, s.normal_model),
        dem::edem_equivalent_restitution(s.wall.restitution, s.normal_model), s.particle.restitution,
        s.wall.restitution));
  const dem::RollingModelNames rolling = dem::rolling_model_names(s.rolling_model);
  if (!rolling.liggghts_runs_it)  // type A, the one model LIGGGHTS lacks
    out.push_back("rolling_model " + std::string(rolling.scene_key) + " (EDEM type A): approximated by LIGGGHTS' " +
                  std::string(rolling.liggghts) + " with " +
                  (o.rolling == RollingTransfer::torque
                       ? "2 x mu_r between particles (equal torque for equal spheres only)"
                       : "mu_r as given (half of type A's torque for equal spheres)"));
  return out;
}

long deck_steps(double steps, const std::string& source) {
  if (!(steps >= 0.0) || !(steps <= max_deck_steps))
    throw InputError(source + ": " + deck_printf("%.3g", steps) + " steps, more than the " +
                     deck_printf("%.0e", max_deck_steps) + " a deck may run");
  return std::lround(steps);
}

}  // namespace scaleup::cli
