// Spray, absorption and transfer of liquid (Shen et al. Sec. 3, after Eq. 10). Nothing here runs
// before the spray starts, and the transfer pass runs only while a particle is supersaturated.
#include "simulation_impl.hpp"

#include <algorithm>
#include <cmath>

namespace scaleup::dem {

void Simulation::Impl::setup_liquid() {
  if (!scene.liquid) return;
  const std::size_t n = p.size();
  const double rho_l = scene.spray ? scene.spray->liquid_density_kg_per_m3 : 1000.0;
  liquid.assign(n, 0.0);
  dry_mass = p.mass;
  capacity.resize(n);
  double dry_total = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    capacity[i] = scene.liquid->pore_volume_m3_per_kg * dry_mass[i] * rho_l;
    dry_total += dry_mass[i];
  }
  if (!scene.spray) return;
  const SprayModel& sp = *scene.spray;
  // Default: 100 % pore filling of the whole load (issue #4).
  spray_target = sp.volume_m3 ? *sp.volume_m3 * rho_l
                              : scene.liquid->pore_volume_m3_per_kg * dry_total * rho_l;
  droplet_mass = rho_l * M_PI / 6.0 * std::pow(sp.droplet_diameter_m, 3);
  spray_rng.seed(scene.seed ^ 0x9e3779b97f4a7c15ULL);
}

void Simulation::Impl::absorb(std::size_t i, double kg) {
  const bool was_over = liquid[i] > capacity[i];
  liquid[i] += kg;
  if (scene.liquid->mass_follows_liquid) p.set_mass(i, dry_mass[i] + liquid[i]);
  supersaturated += static_cast<long>(liquid[i] > capacity[i]) - static_cast<long>(was_over);
}

void Simulation::Impl::deliver_droplet(std::size_t hit) {
  // The last droplet carries exactly what is left, so the target is met to the last bit.
  const double kg = std::min(droplet_mass, spray_target - sprayed);
  absorb(hit, kg);
  ++droplets;
  // Counted, not summed: adding the same droplet mass 10^5 times rounds the same way each time,
  // and the running sum drifted 2e-12 from what the particles hold (tests/dem/test_drift.cpp).
  sprayed = kg < droplet_mass ? spray_target
                              : std::min(spray_target, static_cast<double>(droplets) * droplet_mass);
}

// Sec. 3: droplets fall vertically onto the bed, uniformly over the nozzle's wetted spot; each is
// absorbed by the first particle surface below it. The nozzles take turns.
std::size_t Simulation::Impl::cast_droplet(std::mt19937_64& rng) {
  const Nozzle& nozzle = scene.spray->nozzles[next_nozzle];
  next_nozzle = (next_nozzle + 1) % scene.spray->nozzles.size();
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int attempt = 0; attempt < 100; ++attempt) {
    // Uniform over the wetted spot: radius ~ sqrt(u).
    const double rho = 0.5 * nozzle.wetted_spot_diameter_m * std::sqrt(unit(rng));
    const double phi = 2.0 * M_PI * unit(rng);
    const int hit = neighbours.first_hit_below(p, nozzle.lateral_position_m + rho * std::cos(phi),
                                               nozzle.axial_position_m + rho * std::sin(phi));
    if (hit >= 0) return static_cast<std::size_t>(hit);
  }
  throw GuardTripped("spray: 100 droplets in a row missed the bed under the nozzle at z = " +
                     std::to_string(nozzle.axial_position_m) +
                     " m; is the wetted spot over the bed?");
}

void Simulation::Impl::spray_step() {
  const SprayModel& sp = *scene.spray;
  // Q_spr = N m / rho: droplets per second at the set flow rate.
  droplets_due += sp.flow_rate_m3_per_s * sp.liquid_density_kg_per_m3 / droplet_mass * dt;
  while (droplets_due >= 1.0 && sprayed < spray_target) {
    droplets_due -= 1.0;
    const std::size_t hit = cast_droplet(spray_rng);
    deliver_droplet(hit);
    if (hit_log) hit_log->push_back(static_cast<int>(hit));
  }
  if (sprayed >= spray_target && !spray_end) spray_end = time;
}

void Simulation::Impl::transfer_step() {
  const std::size_t n = p.size();
  NeighbourList& nl = neighbours;
  const double kappa = scene.liquid->transfer_coefficient;
  // per_contact: once, in the pass where the contact began (bit 1); per_step: every pass.
  const std::uint8_t wanted = scene.liquid->transfer == LiquidModel::Transfer::per_contact ? 2 : 1;
  if (pair_flow.size() != nl.pairs()) pair_flow.assign(nl.pairs(), 0.0);
  liquid_delta.resize(n);
  // Jacobi update from the contents at the start of the pass: each pair's flow is computed once,
  // subtracted in i's row and gathered into j in pair order, so the result and its rounding do
  // not depend on the thread count, and sum(delta) = 0 to rounding.
#pragma omp parallel for num_threads(thread_count) if (n >= parallel_threshold) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    double out = 0.0;
    const double li = liquid[i];
    const bool over_i = li > capacity[i];
    for (int k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k) {
      double q = 0.0;
      if (nl.touching[k] & wanted) {
        const int j = nl.partner[k];
        if (over_i || liquid[j] > capacity[j]) q = kappa * (li - liquid[j]);  // Q_tr = kappa (m_i - m_j)
      }
      pair_flow[k] = q;
      out += q;
    }
    liquid_delta[i] = -out;
  }
  long over = 0, below_zero = 0;
#pragma omp parallel for num_threads(thread_count) if (n >= parallel_threshold) schedule(static) reduction(+ : over, below_zero)
  for (std::size_t j = 0; j < n; ++j) {
    double in = 0.0;
    for (int q = nl.in_start[j]; q < nl.in_start[j + 1]; ++q) in += pair_flow[nl.in_pair[q]];
    const double change = liquid_delta[j] + in;
    if (change != 0.0) {
      liquid[j] += change;
      if (scene.liquid->mass_follows_liquid) p.set_mass(j, dry_mass[j] + liquid[j]);
    }
    over += liquid[j] > capacity[j];
    below_zero += liquid[j] < 0.0;
  }
  supersaturated = over;
  if (below_zero > 0) throw_transfer_overshoot();
}

// A particle gives kappa (m_i - m_j) to each drier partner in one pass: with kappa times its
// contacts above 1, it gives more than it holds, and the contents oscillate with a growing
// amplitude. Stopped at the first negative content, before anything is not finite.
void Simulation::Impl::throw_transfer_overshoot() const {
  throw GuardTripped("liquid transfer: a particle's liquid fell below zero at kappa = " +
                     show_value(nlohmann::json(scene.liquid->transfer_coefficient)) +
                     " (" + transfer_name(scene.liquid->transfer) + "): kappa times a particle's "
                     "contacts exceeds 1, so it gives more than it holds; lower kappa");
}

}  // namespace scaleup::dem

namespace scaleup::dem {

void Simulation::set_transfer_coefficient(double kappa) {
  Impl& s = *impl_;
  if (!s.scene.liquid) throw InputError("transfer_coefficient: this scene has no liquid model");
  if (!(kappa >= 0.0 && kappa <= LiquidModel::max_transfer_coefficient))
    throw InputError("transfer_coefficient = " + show_value(nlohmann::json(kappa)) +
                     ": must lie in [0, 0.5] (kappa > 0.5 overshoots equal contents)");
  // The transfer passes read kappa from the scene at every step: nothing else holds it.
  s.scene.liquid->transfer_coefficient = kappa;
}

}  // namespace scaleup::dem
