// The simulation's set-up, the neighbour rebuilds with their renumbering in space, the guards and
// the public face. The time integration, velocity Verlet and its run loop, is integrator.cpp.
#include "rolling_models.hpp"
#include "simulation_impl.hpp"
#include "team_split.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

namespace scaleup::dem {

namespace {
Domain domain_of(const Scene& s) {
  return {0.5 * s.drum_diameter_m, s.drum_length_m, s.axial_boundary == AxialBoundary::periodic};
}
// Skin of the Verlet list. The list is rebuilt when any particle has moved half the skin, and in a
// drum the fastest particles run down the avalanche at about sqrt(g D): a thin skin (0.1 d)
// rebuilt every 2.4 steps in Table 2's 40 cm plant slice, 6 in a 10 cm one. Twelve steps of
// travel at that speed, kept within 0.1-0.5 d, was fastest in both (bench/bench_skin.cpp: 1.7x
// and 1.2x over 0.1 d); a thicker skin lengthens every row of the list.
// A periodic slice must stay two cutoffs long (NeighbourList: one image of each partner; a cutoff
// is the contact distance, the law's reach beyond it and the skin), so a narrow slice gets a
// thinner skin, never a refusal it need not have.
double skin_of(const Scene& s, double dt) {
  const double d = s.particle_size.min_m();
  if (s.skin_fraction) return *s.skin_fraction * d;
  const double travel = 12.0 * std::sqrt(s.gravity_m_per_s2 * s.drum_diameter_m) * dt;
  double skin = std::clamp(travel, 0.1 * d, 0.5 * d);
  if (s.axial_boundary == AxialBoundary::periodic) {
    const double room = 0.499 * s.drum_length_m - s.particle_size.max_m() - reach_beyond_contact_m;
    if (room > 0.0) skin = std::min(skin, room);
  }
  return skin;
}
}  // namespace

Simulation::Impl::Impl(const Scene& s, std::vector<ParticleState> initial)
    : scene(s),
      plan(plan_time_step(s)),
      neighbours(domain_of(s), s.particle_size.max_m(), skin_of(s, plan.time_step_s),
                 rolls_by_spring(rolling_model_row(s.rolling_model).term)),
      particle_contact(contact_constants(s.particle, s.particle, s.normal_model)),
      wall_contact(contact_constants(s.particle, s.wall, s.normal_model)),
      domain(domain_of(s)),
      dt(plan.time_step_s),
      drum_speed(s.speed_rad_per_s),
      end_wall_lo(domain.periodic ? -INFINITY : 0.0),
      end_wall_hi(domain.periodic ? INFINITY : domain.length_m) {
  const std::size_t n = initial.size();
  p.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    p.x[i] = initial[i].position;
    p.v[i] = initial[i].velocity;
    p.w[i] = initial[i].angular_velocity;
    p.radius[i] = initial[i].radius_m;
    p.id[i] = static_cast<int>(i);
    const double volume = 4.0 / 3.0 * M_PI * std::pow(p.radius[i], 3);
    p.set_mass(i, s.particle.density_kg_per_m3 * volume);
  }
  wall_shear.assign(n, Vec3::Zero());
  const bool end_walls = !domain.periodic || !s.skip.end_walls;
  if (end_walls) end_shear.assign(n, Vec3::Zero());
  if (rolls_by_spring(rolling_model_row(s.rolling_model).term)) {
    wall_rolling_spring.assign(n, Vec3::Zero());
    if (end_walls) end_rolling_spring.assign(n, Vec3::Zero());
  }
  thread_count = std::max(1, omp_get_max_threads());
  neighbours.set_threads(thread_count);
  setup_liquid();
  setup_replay();
  if (!liquid.empty())
    for (std::size_t i = 0; i < n; ++i) absorb(i, initial[i].liquid_kg);
  rebuild_neighbours();
  p.v_end = p.v;
  compute_forces();
  // Contacts present at the start did not begin in a step (per_contact transfer ignores them).
  for (auto& t : neighbours.touching) t &= 1;
}

// A flowing bed mixes its numbering, and then one thread's contiguous run of rows gathers the
// partners that the other core moves in its half of the kick and drift: 2 threads ran 1.87x
// slower on a shuffled 8000-particle slice than on a sorted one (bench/bench_order.cpp). Renumbering
// in column order every few rebuilds keeps the runs apart in space; below the parallel threshold
// it would gain nothing. A replay's recording and its playback name particles by index, so from
// the start of the recording the numbering stays as it is. The sort depends on the state alone,
// never on the thread count, so that runs stay bit-identical for any number of threads.
void Simulation::Impl::rebuild_neighbours() {
  constexpr long sort_every_rebuilds = 8;
  const bool numbering_fixed =
      replaying() || (replay && replay->status.phase == ReplayStatus::Phase::recording);
  if (scene.sort_in_space && p.size() >= parallel_threshold && !numbering_fixed &&
      neighbours.rebuilds() % sort_every_rebuilds == 0)
    sort_in_space();
  neighbours.rebuild(p);
}

void Simulation::Impl::sort_in_space() {
  const std::vector<int> order = neighbours.cell_order(p);
  each_particle_array(*this, [&](auto& a, Sized, auto) {
    if (a.empty()) return;
    std::remove_reference_t<decltype(a)> sorted(a.size());
    for (std::size_t k = 0; k < order.size(); ++k) sorted[k] = a[order[k]];
    a.swap(sorted);
  });
  neighbours.renumber(order);
}

void Simulation::Impl::trip(std::size_t i, const std::string& quantity, const std::string& why) const {
  std::ostringstream msg;
  msg << "guard stopped the run at step " << step_count << " (t = " << time << " s): particle "
      << p.id[i] << " " << quantity << ": " << why << "; the time step is " << dt << " s ("
      << plan.rayleigh_fraction << " x Rayleigh): try a smaller time_step.rayleigh_fraction";
  if (quantity == "overlap")
    msg << ", or, if it persists at small steps, a stiffer material (material.shear_modulus): "
        << "a soft material hit this hard overlaps by more than the guard allows";
  throw GuardTripped(msg.str());
}

void Simulation::Impl::check_guards() {
  const std::size_t n = p.size();
  const double drum_r = domain.drum_radius_m;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& x = p.x[i];
    if (!std::isfinite(x.sum()) || !std::isfinite(p.v[i].sum()) || !std::isfinite(p.w[i].sum()))
      trip(i, "state", "position, velocity or spin is not finite");
    if (x.x() * x.x() + x.y() * x.y() > drum_r * drum_r)
      trip(i, "position", "its centre left the drum (r > D/2)");
    if (!domain.periodic && (x.z() < 0.0 || x.z() > domain.length_m))
      trip(i, "position", "its centre passed an end wall");
  }
  if (max_overlap_last > max_overlap_fraction) {
    // Find the culprit only now: the force pass keeps just the largest value.
    for (std::size_t i = 0; i < n; ++i) {
      const double r2 = p.x[i].x() * p.x[i].x() + p.x[i].y() * p.x[i].y();
      const double wall = std::sqrt(r2) + p.radius[i] - drum_r;
      if (wall / p.radius[i] > max_overlap_fraction)
        trip(i, "overlap", "wall overlap " + std::to_string(wall / p.radius[i]) +
                               " x radius exceeds " + std::to_string(max_overlap_fraction));
      for (int k = neighbours.row_start[i]; k < neighbours.row_start[i + 1]; ++k) {
        const int j = neighbours.partner[k];
        Vec3 d = p.x[i] - p.x[j];
        if (domain.periodic) d.z() -= neighbours.image[k] * domain.length_m;
        const double overlap = p.radius[i] + p.radius[j] - d.norm();
        if (overlap / std::min(p.radius[i], p.radius[j]) > max_overlap_fraction)
          trip(i, "overlap", "overlap with particle " + std::to_string(p.id[j]) + " is " +
                                 std::to_string(overlap / std::min(p.radius[i], p.radius[j])) +
                                 " x radius, above " + std::to_string(max_overlap_fraction));
      }
    }
    trip(0, "overlap", "an overlap above " + std::to_string(max_overlap_fraction) + " x radius");
  }
}

// ------------------------------------------------------------------------------ public face

Simulation::Simulation(const Scene& scene) : Simulation(scene, fill_drum(scene)) {}

Simulation::Simulation(const Scene& scene, const std::vector<ParticleState>& particles)
    : impl_(std::make_unique<Impl>(scene, particles)) {}

Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

void Simulation::step(long count) {
  impl_->run(count);
}

bool Simulation::settle() {
  Impl& s = *impl_;
  s.drum_speed = 0.0;
  s.settling = true;
  const double mean_mass = std::accumulate(s.p.mass.begin(), s.p.mass.end(), 0.0) / size();
  const double threshold = settle_energy_fraction * mean_mass * s.scene.gravity_m_per_s2 *
                           s.scene.particle_size.mean_m * static_cast<double>(size());
  const long check_every = std::max(1L, static_cast<long>(0.01 / s.dt));
  const long max_steps = static_cast<long>(s.scene.settle_max_s / s.dt);
  bool settled = false;
  // At least 0.05 s, so that a lattice released at rest is not mistaken for a settled bed.
  const long min_steps = static_cast<long>(0.05 / s.dt);
  // Runs of steps up to each check, so that the steps between checks run ahead (run()).
  for (long k = 1; k <= max_steps;) {
    const long first_check = std::max(k, min_steps);
    const long check = (first_check + check_every - 1) / check_every * check_every;
    const long last = std::min(check, max_steps);
    s.run(last - k + 1);
    k = last + 1;
    if (last == check && kinetic_energy_j() < threshold) {
      settled = true;
      break;
    }
  }
  s.drum_speed = s.scene.speed_rad_per_s;
  s.settling = false;
  s.rotation_start = s.time;
  return settled;
}

void Simulation::set_threads(int threads) {
  impl_->thread_count = std::max(1, threads);
  impl_->neighbours.set_threads(impl_->thread_count);
}
int Simulation::threads() const { return impl_->thread_count; }
const Scene& Simulation::scene() const { return impl_->scene; }
const TimeStepPlan& Simulation::time_step() const { return impl_->plan; }
long Simulation::steps() const { return impl_->step_count; }
double Simulation::time_s() const { return impl_->time; }
double Simulation::rotation_time_s() const { return impl_->time - impl_->rotation_start; }
double Simulation::revolutions() const {
  return impl_->scene.speed_rad_per_s * rotation_time_s() / (2.0 * M_PI);
}
std::size_t Simulation::size() const { return impl_->p.size(); }
std::span<const Vec3> Simulation::positions() const { return impl_->p.x; }
std::span<const Vec3> Simulation::velocities() const { return impl_->p.v; }
std::span<const Vec3> Simulation::angular_velocities() const { return impl_->p.w; }
std::span<const double> Simulation::radii() const { return impl_->p.radius; }
std::span<const double> Simulation::masses() const { return impl_->p.mass; }
std::span<const int> Simulation::ids() const { return impl_->p.id; }
long Simulation::touching_pairs() const { return impl_->touching_pairs; }
long Simulation::wall_contacts() const { return impl_->wall_contacts; }
double Simulation::max_overlap_fraction_seen() const { return impl_->max_overlap_seen; }
long Simulation::neighbour_rebuilds() const { return impl_->neighbours.rebuilds(); }

std::span<const double> Simulation::liquid_kg() const { return impl_->liquid; }
std::span<const double> Simulation::dry_masses() const { return impl_->dry_mass; }
double Simulation::liquid_capacity_kg(std::size_t i) const {
  return impl_->capacity.empty() ? 0.0 : impl_->capacity[i];
}
double Simulation::liquid_sprayed_kg() const { return impl_->sprayed; }
double Simulation::spray_target_kg() const { return impl_->spray_target; }
bool Simulation::spray_started() const { return impl_->droplets > 0; }
bool Simulation::spray_finished() const { return impl_->spray_end.has_value(); }
std::optional<double> Simulation::spray_end_s() const { return impl_->spray_end; }
long Simulation::supersaturated() const { return impl_->supersaturated; }
long Simulation::droplets_cast() const { return impl_->droplets; }

double Simulation::liquid_held_kg() const {
  // Kahan summation: the conservation check compares this with the sprayed total to 1e-12.
  double sum = 0.0, carry = 0.0;
  for (double kg : impl_->liquid) {
    const double y = kg - carry;
    const double t = sum + y;
    carry = (t - sum) - y;
    sum = t;
  }
  return sum;
}

double Simulation::Impl::kinetic_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    e += 0.5 * p.mass[i] * p.v[i].squaredNorm() + 0.5 / p.inv_inertia[i] * p.w[i].squaredNorm();
  return e;
}

double Simulation::kinetic_energy_j() const { return impl_->kinetic_energy(); }

}  // namespace scaleup::dem
