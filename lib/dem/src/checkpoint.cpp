// Checkpoints: the whole state of a run, so that a resumed run continues bit for bit (issue #5).
// A binary dump of every array the step reads, including the neighbour list and its history:
// rebuilding the list on resume would move the rebuilds (and with them the periodic wrap of z)
// and change the rounding of every later step.
#include "simulation_impl.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace scaleup::dem {
namespace {

constexpr char magic[] = "scaleup-checkpoint-6";

struct Writer {
  std::ostream& out;
  template <class T> void value(const T& v) { out.write(reinterpret_cast<const char*>(&v), sizeof(T)); }
  template <class T> void vector(const std::vector<T>& v) {
    value(static_cast<std::uint64_t>(v.size()));
    out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(sizeof(T) * v.size()));
  }
};

struct Reader {
  std::istream& in;
  template <class T> void value(T& v) {
    if (!in.read(reinterpret_cast<char*>(&v), sizeof(T))) throw std::runtime_error("truncated");
  }
  template <class T> void vector(std::vector<T>& v) {
    std::uint64_t n = 0;
    value(n);
    if (n > (1ULL << 34)) throw std::runtime_error("corrupt size");
    v.resize(n);
    if (!in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(sizeof(T) * n)))
      throw std::runtime_error("truncated");
  }
};

// One list of fields for both directions, so that save and load cannot drift apart.
template <class IO, class P, class N, class S>
void fields(IO& io, P& p, N& nl, S& s) {
  io.vector(p.x); io.vector(p.v); io.vector(p.v_end); io.vector(p.w); io.vector(p.f);
  io.vector(p.torque); io.vector(p.rolling); io.vector(p.radius); io.vector(p.mass);
  io.vector(p.inv_mass); io.vector(p.inv_inertia); io.vector(p.id);
  nl.state(io);
  io.vector(s.wall_shear); io.vector(s.end_shear);
  io.value(s.drum_speed); io.value(s.step_count); io.value(s.time); io.value(s.rotation_start);
  io.vector(s.liquid); io.vector(s.dry_mass); io.vector(s.capacity); io.vector(s.pair_flow);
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
  io.vector(rec.x); io.vector(rec.v); io.vector(rec.w); io.vector(rec.contacts);
  io.vector(rec.x_end);
  io.value(r.cursor); io.value(r.hit_cursor); io.value(r.frame); io.vector(r.open);
}

}  // namespace

template <class IO>
void NeighbourList::state(IO& io) {
  io.vector(row_start); io.vector(row); io.vector(partner); io.vector(image); io.vector(shear);
  io.vector(touching); io.vector(partner_force); io.vector(partner_torque); io.vector(partner_rolling);
  io.vector(in_start); io.vector(in_pair); io.value(origin_); io.value(cell_m_); io.value(cell_z_);
  io.value(nx_); io.value(ny_); io.value(nz_); io.vector(cell_start_); io.vector(cell_items_);
  io.vector(cell_of_); io.vector(x_at_build_); io.value(rebuilds_);
}

void Simulation::save_checkpoint(const std::string& path) const {
  Impl& s = *impl_;
  std::ostringstream buffer(std::ios::binary);
  Writer w{buffer};
  buffer.write(magic, sizeof(magic));
  w.value(s.dt);
  fields(w, s.p, s.neighbours, s);
  if (s.replay) replay_fields(w, *s.replay);
  const bool has_end = s.spray_end.has_value();
  w.value(has_end);
  w.value(s.spray_end.value_or(0.0));
  std::ostringstream rng;
  rng << s.spray_rng;
  const std::string text = rng.str();
  w.value(static_cast<std::uint64_t>(text.size()));
  buffer.write(text.data(), static_cast<std::streamsize>(text.size()));

  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    const std::string bytes = buffer.str();
    if (!out.write(bytes.data(), static_cast<std::streamsize>(bytes.size())) || !out.flush()) {
      std::remove(tmp.c_str());
      throw std::runtime_error(path + ": cannot write the checkpoint");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot move the checkpoint into place");
  }
}

Simulation Simulation::load_checkpoint(const Scene& scene, const std::string& path) {
  Simulation sim(scene, std::vector<ParticleState>{});
  Impl& s = *sim.impl_;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open the checkpoint");
  try {
    Reader r{in};
    char head[sizeof(magic)] = {};
    in.read(head, sizeof(magic));
    if (std::memcmp(head, magic, sizeof(magic)) != 0) throw std::runtime_error("not a scaleup checkpoint");
    double dt = 0.0;
    r.value(dt);
    if (dt != s.dt) throw std::runtime_error("written for another scene (time step differs)");
    fields(r, s.p, s.neighbours, s);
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
    std::uint64_t length = 0;
    r.value(length);
    std::string text(length, '\0');
    if (!in.read(text.data(), static_cast<std::streamsize>(length))) throw std::runtime_error("truncated");
    std::istringstream rng(text);
    rng >> s.spray_rng;
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  return sim;
}

}  // namespace scaleup::dem
