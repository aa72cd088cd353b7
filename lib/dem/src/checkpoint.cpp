// Checkpoints: the whole state of a run, so that a resumed run continues bit for bit (issue #5).
// A binary dump of every array the step reads, including the neighbour list and its history:
// rebuilding the list on resume would move the rebuilds (and with them the periodic wrap of z)
// and change the rounding of every later step. The file is the header of checkpoint_header.cpp
// (format, size, checksum) and this payload; what cannot be trusted is refused with InputError
// before it is used (issue 15): a damaged file, another scene's, or arrays that disagree.
#include "simulation_impl.hpp"

#include "scaleup/scaling.hpp"


#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>

namespace scaleup::dem {
namespace {

struct Writer {
  std::string& out;
  template <class T> void value(const T& v) {
    out.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T> void vector(const std::vector<T>& v) {
    value(static_cast<std::uint64_t>(v.size()));
    out.append(reinterpret_cast<const char*>(v.data()), sizeof(T) * v.size());
  }
};

// Reads from the checksummed payload; every size is checked against what is left of it before
// anything is allocated, so that no count read from the file can run past it or exhaust memory.
struct Reader {
  std::string_view in;
  std::size_t at = 0;
  void take(void* to, std::size_t bytes, const char* what) {
    if (bytes > in.size() - at)
      throw InputError("damaged: " + std::string(what) + " of " + std::to_string(bytes) +
                       " bytes at byte " + std::to_string(at) + " runs past the payload's end (" +
                       std::to_string(in.size()) + " bytes)");
    if (bytes > 0) std::memcpy(to, in.data() + at, bytes);
    at += bytes;
  }
  template <class T> void value(T& v) { take(&v, sizeof(T), "a value"); }
  template <class T> void vector(std::vector<T>& v) {
    std::uint64_t n = 0;
    value(n);
    if (n > (in.size() - at) / sizeof(T))
      throw InputError("damaged: an array of " + std::to_string(n) + " entries at byte " +
                       std::to_string(at) + " runs past the payload's end (" +
                       std::to_string(in.size()) + " bytes)");
    v.resize(n);
    take(v.data(), sizeof(T) * n, "an array");
  }
};

// One list of fields for both directions, so that save and load cannot drift apart.
// The arrays come from their declarations (Simulation::Impl::each_particle_array,
// NeighbourList::each_pair_array), so that an array added there is saved and checked here.
template <class IO, class S>
void fields(IO& io, S& s) {
  S::each_particle_array(s, [&io](auto& a, Sized, auto) { io.vector(a); });
  s.neighbours.state(io);
  io.value(s.drum_speed); io.value(s.step_count); io.value(s.time); io.value(s.rotation_start);
  io.value(s.sprayed); io.value(s.spray_target); io.value(s.droplet_mass); io.value(s.droplets_due);
  io.value(s.droplets); io.value(s.supersaturated); io.value(s.next_nozzle); io.value(s.settling);
  io.value(s.max_overlap_last); io.value(s.max_overlap_seen); io.value(s.touching_pairs);
  io.value(s.wall_contacts);
}

// The replay's detection sums, its recording and where the replay stands.
template <class IO, class R>
void replay_fields(IO& io, R& r) {
  io.value(r.status); io.value(r.steps_per_revolution); io.value(r.revolution_index);
  io.vector(r.frame_energy); io.vector(r.frame_angle); io.value(r.waited_steps); io.vector(r.log);
  auto& rec = r.rec;
  io.value(rec.steps); io.value(rec.frame_steps); io.vector(rec.hit_start); io.vector(rec.hits);
  io.vector(rec.event_start); io.vector(rec.events); io.vector(rec.open_at_start);
  for (auto& frame_array : rec.frames) io.vector(frame_array);
  io.vector(rec.contacts);
  io.vector(rec.x_end);
  io.value(r.cursor); io.value(r.hit_cursor); io.value(r.frame); io.vector(r.open);
  io.value(r.recast);
}

// The rest of the physics a resumed run would otherwise mix: materials, rolling model, gravity,
// spray and liquid settings, as one checksum (a difference there is named only as a group).
std::uint64_t physics_checksum(const Scene& c) {
  std::string bytes;
  Writer w{bytes};
  for (const Material* m : {&c.particle, &c.wall})
    for (double x : {m->density_kg_per_m3, m->shear_modulus_pa, m->poisson_ratio, m->restitution,
                     m->static_friction, m->rolling_friction})
      w.value(x);
  w.value(c.rolling_model);
  w.value(c.normal_model);
  w.value(c.gravity_m_per_s2);
  if (c.spray) {
    const SprayModel& sp = *c.spray;
    for (double x : {sp.flow_rate_m3_per_s, sp.liquid_density_kg_per_m3, sp.droplet_diameter_m,
                     sp.start_delay_s, sp.volume_m3.value_or(-1.0)})
      w.value(x);
    for (const Nozzle& n : sp.nozzles)
      for (double x : {n.axial_position_m, n.lateral_position_m, n.wetted_spot_diameter_m})
        w.value(x);
  }
  if (c.liquid) {
    w.value(c.liquid->pore_volume_m3_per_kg);
    w.value(c.liquid->transfer_coefficient);
    w.value(c.liquid->transfer);
    w.value(c.liquid->mass_follows_liquid);
  }
  return fnv1a64(bytes);
}

// What a checkpoint must share with the scene it is loaded into; the first difference is named.
struct SceneSignature {
  double time_step_s, drum_diameter_m, drum_length_m, speed_rad_per_s;
  std::uint64_t seed;
  std::uint8_t periodic, spray, liquid, replay;
  std::uint64_t physics;

  static SceneSignature of(const Simulation::Impl& s) {
    const Scene& c = s.scene;
    return {s.dt, c.drum_diameter_m, c.drum_length_m, c.speed_rad_per_s, c.seed,
            c.axial_boundary == AxialBoundary::periodic, c.spray.has_value(),
            c.liquid.has_value(), c.replay.has_value(), physics_checksum(c)};
  }
  template <class IO> void io(IO& f) {
    f.value(time_step_s); f.value(drum_diameter_m); f.value(drum_length_m);
    f.value(speed_rad_per_s); f.value(seed); f.value(periodic); f.value(spray); f.value(liquid);
    f.value(replay); f.value(physics);
  }
};

std::string show(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", x);
  return b;
}

void require_same_scene(const SceneSignature& file, const SceneSignature& here) {
  const auto differs = [](const char* what, const std::string& f, const std::string& h) {
    throw InputError(std::string("written for another scene (") + what + " " + f +
                     " in the checkpoint, " + h + " in this scene)");
  };
  const auto flag = [](std::uint8_t b) { return std::string(b ? "yes" : "no"); };
  if (file.time_step_s != here.time_step_s)
    differs("time step", show(file.time_step_s) + " s", show(here.time_step_s) + " s");
  if (file.drum_diameter_m != here.drum_diameter_m)
    differs("drum diameter", show(file.drum_diameter_m) + " m", show(here.drum_diameter_m) + " m");
  if (file.drum_length_m != here.drum_length_m)
    differs("drum length", show(file.drum_length_m) + " m", show(here.drum_length_m) + " m");
  if (file.speed_rad_per_s != here.speed_rad_per_s)
    differs("speed", show(file.speed_rad_per_s) + " rad/s", show(here.speed_rad_per_s) + " rad/s");
  if (file.seed != here.seed)
    differs("seed", std::to_string(file.seed), std::to_string(here.seed));
  if (file.periodic != here.periodic)
    differs("periodic ends", flag(file.periodic), flag(here.periodic));
  if (file.spray != here.spray) differs("spray", flag(file.spray), flag(here.spray));
  if (file.liquid != here.liquid) differs("liquid", flag(file.liquid), flag(here.liquid));
  if (file.replay != here.replay) differs("replay", flag(file.replay), flag(here.replay));
  if (file.physics != here.physics)
    throw InputError("written for another scene (its materials, rolling model, gravity, spray or "
                     "liquid settings differ from this scene's)");
}

// The arrays a step indexes by particle or by pair agree in length, and every stored index is in
// range: a step never reads past an array, whatever the file held.
void require_consistent(const Simulation::Impl& s) {
  const Particles& p = s.p;
  const std::size_t n = p.size();
  const auto need = [](bool ok, const char* what) {
    if (!ok)
      throw InputError(std::string("damaged: ") + what + " disagree with the particle count");
  };
  Simulation::Impl::each_particle_array(s, [&](const auto& a, Sized sized, auto) {
    need(a.size() == n || (sized == Sized::when_used && a.empty()), "the particle arrays");
  });
  const NeighbourList& nl = s.neighbours;
  const std::size_t pairs = nl.partner.size();
  NeighbourList::each_pair_array([&](NeighbourList::PairRole, bool used, const auto& a) {
    need(a.size() == (used ? pairs : 0), "the neighbour list's pair arrays");
  }, nl);
  const auto rows_ok = [&](const std::vector<int>& start) {
    if (start.empty()) return pairs == 0;
    if (start.size() != n + 1 || start.front() != 0 ||
        static_cast<std::size_t>(start.back()) != pairs)
      return false;
    for (std::size_t i = 0; i < n; ++i)
      if (start[i] > start[i + 1]) return false;
    return true;
  };
  need(rows_ok(nl.row_start) && rows_ok(nl.in_start), "the neighbour list's rows");
  for (std::size_t k = 0; k < pairs; ++k) {
    need(nl.row[k] >= 0 && static_cast<std::size_t>(nl.row[k]) < n &&
             nl.partner[k] >= 0 && static_cast<std::size_t>(nl.partner[k]) < n &&
             nl.in_pair[k] >= 0 && static_cast<std::size_t>(nl.in_pair[k]) < pairs,
         "the neighbour list's indices");
  }
}

std::string read_whole_file(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status))
    throw InputError(path + ": cannot open the checkpoint (no such file)");
  if (!std::filesystem::is_regular_file(status))
    throw InputError(path + ": not a regular file, so not a checkpoint");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the checkpoint (permission denied?)");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return std::move(bytes).str();
}

}  // namespace

template <class IO>
void NeighbourList::state(IO& io) {
  io.vector(row_start); io.vector(in_start);
  each_pair_array([&io](PairRole, bool, auto& a) { io.vector(a); }, *this);
  io.value(origin_); io.value(cell_m_); io.value(cell_z_);
  io.value(nx_); io.value(ny_); io.value(nz_); io.vector(cell_start_); io.vector(cell_items_);
  io.vector(cell_of_); io.vector(x_at_build_); io.value(rebuilds_);
}

namespace {
// A generator's state as the standard's text form (portable across builds), after its length.
void write_random_state(Writer& w, std::string& payload, const std::mt19937_64& rng) {
  std::ostringstream text;
  text << rng;
  w.value(static_cast<std::uint64_t>(text.str().size()));
  payload += text.str();
}
void read_random_state(Reader& r, std::mt19937_64& rng, const char* what) {
  std::uint64_t length = 0;
  r.value(length);
  std::string text(r.in.size() - r.at < length ? 0 : length, '\0');
  r.take(text.data(), length, what);
  std::istringstream in(text);
  in >> rng;
  if (!in) throw InputError(std::string("damaged: ") + what + " is unreadable");
}
}  // namespace

void Simulation::save_checkpoint(const std::string& path) const {
  Impl& s = *impl_;
  std::string payload;
  Writer w{payload};
  SceneSignature::of(s).io(w);
  fields(w, s);
  if (s.replay) replay_fields(w, *s.replay);
  const bool has_end = s.spray_end.has_value();
  w.value(has_end);
  w.value(s.spray_end.value_or(0.0));
  write_random_state(w, payload, s.spray_rng);
  if (s.replay) write_random_state(w, payload, s.replay->recast_rng);

  write_file_atomically(path, checkpoint_header_bytes(payload) + payload);
}

Simulation Simulation::load_checkpoint(const Scene& scene, const std::string& path) {
  Simulation sim(scene, std::vector<ParticleState>{});
  Impl& s = *sim.impl_;
  const std::string bytes = read_whole_file(path);
  const CheckpointHeader header = read_checkpoint_header(bytes, path);
  try {
    Reader r{std::string_view(bytes).substr(header.header_size)};
    SceneSignature saved{};
    saved.io(r);
    require_same_scene(saved, SceneSignature::of(s));
    fields(r, s);
    if (s.replay) {
      Replay& rp = *s.replay;
      replay_fields(r, rp);
      if (rp.status.phase == Simulation::ReplayStatus::Phase::recording) s.hit_log = &rp.rec.hits;
      for (std::size_t k = 0; k < rp.open.size(); ++k)
        rp.open_index[pair_key(rp.open[k].i, rp.open[k].j)] = k;
    }
    bool has_end = false;
    double end = 0.0;
    r.value(has_end);
    r.value(end);
    if (has_end) s.spray_end = end;
    read_random_state(r, s.spray_rng, "the spray's random state");
    if (s.replay) read_random_state(r, s.replay->recast_rng, "the replay's droplet random state");
    if (r.at != r.in.size())
      throw InputError("damaged: " + std::to_string(r.in.size() - r.at) +
                       " bytes after the last field");
    require_consistent(s);
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
  return sim;
}

}  // namespace scaleup::dem
