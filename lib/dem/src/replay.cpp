// Replay of the steady flow (issue 6): waiting for steady flow, recording, and carrying the
// liquid on over the recording. See replay.hpp for what is recorded and why.
#include "simulation_impl.hpp"
#include "scaleup/scaling.hpp"

#include <algorithm>
#include <cmath>

namespace scaleup::dem {

std::size_t FlowRecording::bytes() const {
  return hit_start.size() * sizeof(std::int64_t) + hits.size() * sizeof(int) +
         event_start.size() * sizeof(std::int64_t) +
         (events.size() + open_at_start.size()) * sizeof(ContactEvent) +
         frame_values() * sizeof(Eigen::Vector3f) + contacts.size();
}

void Simulation::Impl::setup_replay() {
  if (!scene.replay) return;
  const ReplaySettings& rs = *scene.replay;
  if (!scene.spray || !scene.liquid)
    throw InputError("replay: needs a spray and a liquid model (it replays the liquid)");
  if (scene.liquid->mass_follows_liquid)
    throw InputError("replay: needs liquid.mass_follows_liquid = false, so that the recorded "
                     "flow does not depend on the liquid it will carry");
  if (scene.speed_rad_per_s == 0.0) throw InputError("replay: needs a turning drum (speed > 0)");
  if (!(rs.record_revolutions > 0) || rs.frames_per_revolution < 1)
    throw InputError("replay.record_revolutions and frames_per_revolution: must be above 0");
  replay.emplace();
  Replay& r = *replay;
  r.settings = rs;
  r.status.phase = ReplayStatus::Phase::waiting_for_steady_flow;
  r.steps_per_revolution =
      std::max(1L, std::lround(2.0 * M_PI / (std::abs(scene.speed_rad_per_s) * dt)));
  r.rec.frame_steps = std::max(1L, r.steps_per_revolution / rs.frames_per_revolution);
}

// A full frame: every InFrame array and the contact counts; otherwise the positions alone, into
// x_end (the seam's matching needs nothing else).
void Simulation::Impl::store_frame(bool full) {
  const std::size_t n = p.size();
  FlowRecording& rec = replay->rec;
  std::size_t k = 0;
  Particles::each_array(p, [&](const auto& a, Sized, auto tag) {
    if constexpr (in_frame_v<decltype(tag)>) {
      static_assert(std::is_same_v<typename std::decay_t<decltype(a)>::value_type, Vec3>);
      if (full || k == 0) {
        std::vector<Eigen::Vector3f>& out = full ? rec.frames[k] : rec.x_end;
        for (std::size_t i = 0; i < n; ++i) out.push_back(a[i].template cast<float>());
      }
      ++k;
    }
  });
  if (!full) return;
  const std::vector<int> c = contacts_per_particle(*this);
  for (std::size_t i = 0; i < n; ++i)
    rec.contacts.push_back(static_cast<std::uint8_t>(std::min(c[i], 255)));
}

namespace {
// Mean of a revolution's frame samples and its standard error from five batch means: frames a
// few apart are correlated (a slumping bed's avalanches last a fraction of a revolution), so the
// frames' own scatter would understate the error of their mean.
struct WindowMean {
  double mean = 0, standard_error = 0;
  int samples = 0;
};
WindowMean window_mean(const std::vector<double>& frames) {
  std::vector<double> x;
  for (double v : frames)
    if (std::isfinite(v)) x.push_back(v);
  WindowMean w;
  w.samples = static_cast<int>(x.size());
  if (x.empty()) return w;
  for (double v : x) w.mean += v;
  w.mean /= w.samples;
  const int batches = std::min(5, w.samples);
  if (batches < 2) return w;
  double scatter = 0;
  for (int b = 0; b < batches; ++b) {
    const std::size_t lo = x.size() * b / batches, hi = x.size() * (b + 1) / batches;
    double m = 0;
    for (std::size_t k = lo; k < hi; ++k) m += x[k];
    m /= static_cast<double>(hi - lo);
    scatter += (m - w.mean) * (m - w.mean);
  }
  w.standard_error = std::sqrt(scatter / (batches - 1) / batches);
  return w;
}
}  // namespace

// Steady: the mean kinetic energy and surface angle of the last full revolution agree with those
// of the one before, within the settings' tolerances or within two standard errors of their
// difference, whichever is larger. The error is the last revolution's, counted for both (had
// the flow been steady, both would scatter alike), so that the start-up revolution's large
// scatter cannot make it look like the revolution after it.
bool Simulation::Impl::flow_is_steady() {
  Replay& r = *replay;
  const long index = static_cast<long>(rotated_revolutions());
  bool steady = false;
  if (index != r.revolution_index) {
    if (r.revolution_index >= 0 && !r.frame_energy.empty()) {
      const WindowMean energy = window_mean(r.frame_energy), angle = window_mean(r.frame_angle);
      const bool angle_valid = 2 * angle.samples > energy.samples;
      r.log.push_back({energy.mean, energy.standard_error, angle.mean, angle.standard_error,
                       angle_valid});
      if (r.log.size() >= 2) {
        const Simulation::RevolutionMeans& before = r.log[r.log.size() - 2];
        const double allowance = 2.0 * std::sqrt(2.0);
        const bool energy_steady =
            std::abs(energy.mean - before.kinetic_energy_j) <
            std::max(r.settings.steady_energy_tolerance * before.kinetic_energy_j,
                     allowance * energy.standard_error);
        const bool angle_steady =
            !angle_valid || !before.angle_valid ||
            std::abs(angle.mean - before.angle_deg) <
                std::max(r.settings.steady_angle_tolerance_deg, allowance * angle.standard_error);
        steady = energy_steady && angle_steady && angle_valid == before.angle_valid;
      }
    }
    r.revolution_index = index;
    r.frame_energy.clear();
    r.frame_angle.clear();
  }
  r.frame_energy.push_back(kinetic_energy());
  const FreeSurface f = fit_free_surface(*this, contacts_per_particle(*this));
  r.frame_angle.push_back(f.valid ? std::atan(std::abs(f.slope)) * 180.0 / M_PI : NAN);
  return steady;
}

void Simulation::Impl::begin_recording(bool steady) {
  Replay& r = *replay;
  r.status.phase = ReplayStatus::Phase::recording;
  r.status.steady_detected = steady;
  r.status.recording_start_revolutions = rotated_revolutions();
  store_frame(true);
  hit_log = &r.rec.hits;
  if (scene.liquid->transfer == LiquidModel::Transfer::per_step)
    for (std::size_t i = 0; i < p.size(); ++i)
      for (int k = neighbours.row_start[i]; k < neighbours.row_start[i + 1]; ++k)
        if (neighbours.touching[k] & 1)
          r.rec.open_at_start.push_back({static_cast<int>(i), neighbours.partner[k]});
  r.open = r.rec.open_at_start;
}

// The contact events of the step just taken, in pair order.
void Simulation::Impl::record_contact_events() {
  Replay& r = *replay;
  const NeighbourList& nl = neighbours;
  if (scene.liquid->transfer == LiquidModel::Transfer::per_contact) {
    for (std::size_t i = 0; i < p.size(); ++i)
      for (int k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k)
        if (nl.touching[k] & 2) r.rec.events.push_back({static_cast<int>(i), nl.partner[k]});
    return;
  }
  // per_step: the difference between the open contacts after this step and before it (r.open,
  // kept sorted during recording).
  std::vector<ContactEvent> now;
  now.reserve(r.open.size() + 16);
  for (std::size_t i = 0; i < p.size(); ++i)
    for (int k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k)
      if (nl.touching[k] & 1) now.push_back({static_cast<int>(i), nl.partner[k]});
  std::size_t a = 0, b = 0;
  while (a < r.open.size() || b < now.size()) {
    const std::uint64_t ka = a < r.open.size() ? pair_key(r.open[a].i, r.open[a].j) : ~0ULL;
    const std::uint64_t kb = b < now.size() ? pair_key(now[b].i, now[b].j) : ~0ULL;
    if (ka == kb) ++a, ++b;
    else if (kb < ka) r.rec.events.push_back(now[b++]);
    else r.rec.events.push_back({-1 - r.open[a].i, r.open[a].j}), ++a;
  }
  r.open.swap(now);
}

void Simulation::Impl::replay_after_live_step() {
  Replay& r = *replay;
  using Phase = ReplayStatus::Phase;
  if (r.status.phase == Phase::waiting_for_steady_flow) {
    if (++r.waited_steps % r.rec.frame_steps != 0) return;
    const bool steady = flow_is_steady();
    if (steady || rotated_revolutions() >= r.settings.max_wait_revolutions) begin_recording(steady);
    return;
  }
  if (r.status.phase != Phase::recording) return;
  FlowRecording& rec = r.rec;
  record_contact_events();
  rec.hit_start.push_back(static_cast<std::int64_t>(rec.hits.size()));
  rec.event_start.push_back(static_cast<std::int64_t>(rec.events.size()));
  ++rec.steps;
  const long frames = std::max(1L, std::lround(r.settings.record_revolutions *
                                               r.steps_per_revolution / rec.frame_steps));
  if (rec.steps < frames * rec.frame_steps) {
    if (rec.steps % rec.frame_steps == 0) store_frame(true);
    return;
  }
  store_frame(false);
  hit_log = nullptr;
  r.status.phase = Phase::replaying;
  r.status.replay_start_revolutions = rotated_revolutions();
  r.status.recorded_steps = rec.steps;
  r.status.droplet_hits = static_cast<long>(rec.hits.size());
  r.status.contact_events = static_cast<long>(rec.events.size());
  r.status.recording_mib = static_cast<double>(rec.bytes()) / (1024.0 * 1024.0);
  r.cursor = rec.steps;  // the first replay step starts with a re-identification
}

void Simulation::Impl::reidentify() {
  Replay& r = *replay;
  const std::size_t n = p.size();
  std::vector<int> size_class(n, 0);
  if (scene.particle_size.kind != SizeDistribution::Kind::normal) {
    // Equal radii are bitwise equal here (they come from the same list of sizes).
    std::vector<double> sizes(p.radius.begin(), p.radius.end());
    std::sort(sizes.begin(), sizes.end());
    sizes.erase(std::unique(sizes.begin(), sizes.end()), sizes.end());
    for (std::size_t i = 0; i < n; ++i)
      size_class[i] = static_cast<int>(
          std::lower_bound(sizes.begin(), sizes.end(), p.radius[i]) - sizes.begin());
  }
  const std::vector<Eigen::Vector3f> start(r.rec.positions().begin(),
                                           r.rec.positions().begin() + n);
  std::vector<int> target;
  r.status.mean_match_distance_m =
      match_nearest(r.rec.x_end, start, size_class, 2.0 * p.radius[0],
                    domain.periodic ? domain.length_m : 0.0, target);
  std::vector<double> moved(n);
  for (std::size_t i = 0; i < n; ++i) moved[target[i]] = liquid[i];
  liquid.swap(moved);
  long over = 0;
  for (std::size_t i = 0; i < n; ++i) over += liquid[i] > capacity[i];
  supersaturated = over;
  r.open = r.rec.open_at_start;
  r.cursor = 0;
  r.hit_cursor = 0;
  ++r.status.boundaries;
}

void Simulation::Impl::load_frame(long f) {
  Replay& r = *replay;
  const std::size_t n = p.size(), base = static_cast<std::size_t>(f) * n;
  std::size_t k = 0;
  Particles::each_array(p, [&](auto& a, Sized, auto tag) {
    if constexpr (in_frame_v<decltype(tag)>) {
      const std::vector<Eigen::Vector3f>& frame = r.rec.frames[k++];
      for (std::size_t i = 0; i < n; ++i) a[i] = frame[base + i].template cast<double>();
    }
  });
  r.frame = f;
}

void Simulation::Impl::replay_step() {
  Replay& r = *replay;
  FlowRecording& rec = r.rec;
  if (r.cursor == rec.steps) reidentify();
  const long s = r.cursor;
  if (s % rec.frame_steps == 0) {
    load_frame(s / rec.frame_steps);
    if (r.recast) neighbours.bin_for_droplets(p);
  }
  ++step_count;
  time += dt;
  if (scene.spray && !spray_end && time - rotation_start >= scene.spray->start_delay_s) {
    // Recast droplets need no recorded recipient (a recording made before the spray has none).
    if (rec.hits.empty() && !r.recast)
      throw GuardTripped("replay: the recording holds no droplet, but the spray is still on; "
                         "record more revolutions (replay.record_revolutions)");
    // Droplets are due at the live rate; each goes to the next recorded recipient of this step
    // (or, when rounding makes one more due than were recorded, of the next).
    const SprayModel& sp = *scene.spray;
    droplets_due += sp.flow_rate_m3_per_s * sp.liquid_density_kg_per_m3 / droplet_mass * dt;
    const std::int64_t total = static_cast<std::int64_t>(rec.hits.size());
    while (droplets_due >= 1.0 && sprayed < spray_target) {
      droplets_due -= 1.0;
      if (r.recast) {
        deliver_droplet(cast_droplet(r.recast_rng));
        continue;
      }
      r.hit_cursor = std::min(std::max(r.hit_cursor, rec.hit_start[s]), total - 1);
      deliver_droplet(static_cast<std::size_t>(rec.hits[r.hit_cursor++]));
    }
    if (sprayed >= spray_target && !spray_end) spray_end = time;
  }
  replay_transfer(s);
  ++r.cursor;
}

// The transfer pass on recorded contacts, with the live pass's Jacobi update and summation
// order (per_contact: each particle's outflows in pair order, then its inflows in pair order),
// so that a recorded step replayed from the same contents gives the same bits.
void Simulation::Impl::replay_transfer(long s) {
  Replay& r = *replay;
  const FlowRecording& rec = r.rec;
  const bool per_step = scene.liquid->transfer == LiquidModel::Transfer::per_step;
  if (per_step) {
    auto& where = r.open_index;
    if (s == 0) {  // the open set was just reset to the recording's start
      where.clear();
      for (std::size_t k = 0; k < r.open.size(); ++k) where[pair_key(r.open[k].i, r.open[k].j)] = k;
    }
    for (std::int64_t e = rec.event_start[s]; e < rec.event_start[s + 1]; ++e) {
      const ContactEvent& ev = rec.events[e];
      if (ev.i >= 0) {
        where[pair_key(ev.i, ev.j)] = r.open.size();
        r.open.push_back(ev);
        continue;
      }
      const auto it = where.find(pair_key(-1 - ev.i, ev.j));
      if (it == where.end()) continue;
      const std::size_t k = it->second;
      where.erase(it);
      if (k + 1 != r.open.size()) {
        r.open[k] = r.open.back();
        where[pair_key(r.open[k].i, r.open[k].j)] = k;
      }
      r.open.pop_back();
    }
  }
  if (supersaturated == 0) return;
  const std::size_t n = p.size();
  if (r.out.size() != n) r.out.assign(n, 0.0), r.in.assign(n, 0.0);
  const double kappa = scene.liquid->transfer_coefficient;
  r.touched.clear();
  auto flow = [&](int i, int j) {
    const double li = liquid[i], lj = liquid[j];
    if (!(li > capacity[i] || lj > capacity[j])) return;
    const double q = kappa * (li - lj);  // Q_tr = kappa (m_i - m_j), Sec. 3
    r.out[i] += q, r.in[j] += q;
    r.touched.push_back(i), r.touched.push_back(j);
  };
  if (per_step)
    for (const ContactEvent& c : r.open) flow(c.i, c.j);
  else
    for (std::int64_t e = rec.event_start[s]; e < rec.event_start[s + 1]; ++e)
      flow(rec.events[e].i, rec.events[e].j);
  for (int i : r.touched) {
    if (r.out[i] == 0.0 && r.in[i] == 0.0) continue;  // already applied (listed twice)
    const bool was_over = liquid[i] > capacity[i];
    liquid[i] += -r.out[i] + r.in[i];
    if (liquid[i] < 0.0) throw_transfer_overshoot();
    supersaturated += static_cast<long>(liquid[i] > capacity[i]) - static_cast<long>(was_over);
    r.out[i] = r.in[i] = 0.0;
  }
}

void Simulation::reseed_droplets(std::uint64_t seed) {
  Impl& s = *impl_;
  if (!s.replaying()) {
    s.spray_rng.seed(seed);
    return;
  }
  Replay& r = *s.replay;
  r.recast = true;
  r.recast_rng.seed(seed);
  // The particles stand where the frame under way put them; droplets are cast onto those.
  if (r.frame >= 0) s.neighbours.bin_for_droplets(s.p);
}

bool Simulation::recasting_replay_droplets() const {
  return impl_->replay && impl_->replay->recast;
}

Simulation::ReplayStatus Simulation::replay_status() const {
  return impl_->replay ? impl_->replay->status : ReplayStatus{};
}

std::vector<Simulation::RevolutionMeans> Simulation::steady_flow_log() const {
  return impl_->replay ? impl_->replay->log : std::vector<RevolutionMeans>{};
}

}  // namespace scaleup::dem
