// Particle state as a structure of arrays: the force loop streams through each field separately.
#pragma once

#include "scaleup/dem.hpp"

#include <type_traits>
#include <vector>

namespace scaleup::dem {

// Below this many particles a whole step takes tens of microseconds, about what waking and
// joining a team of threads in each of a step's five parallel loops costs: run them serially.
inline constexpr std::size_t parallel_threshold = 2000;

// Whether an array of the run's state always has one entry per particle (or per listed pair),
// or may be empty when the scene has no use for it (no liquid, no end walls).
enum class Sized { always, when_used };

// Whether a replay frame (replay.cpp) holds the array: what the observers and samplers read of a
// replayed step. Tags, so that only a Vec3 array can be one (frames hold them as floats).
struct InFrame {};
struct NotInFrame {};
template <class Tag> inline constexpr bool in_frame_v = std::is_same_v<Tag, InFrame>;

// The zero of an array's entries, for resizing (Eigen leaves a default Vec3 uninitialised).
template <class T> T zero_of() {
  if constexpr (std::is_same_v<T, Vec3>) return Vec3::Zero(); else return T{};
}

struct Particles {
  std::vector<Vec3> x;           // position (m)
  std::vector<Vec3> v;           // velocity (m/s); at the half step during the force pass
  std::vector<Vec3> v_end;       // predicted end-of-step velocity, for the normal damping
  std::vector<Vec3> w;           // angular velocity (rad/s)
  std::vector<Vec3> f;           // contact force of the last force pass (N)
  std::vector<Vec3> torque;      // contact torque of the last force pass (N m)
  std::vector<double> rolling;   // sum of mu_r |F_n| R_i over the contacts (N m), type A
  std::vector<double> radius;
  std::vector<double> mass;
  std::vector<double> inv_mass;
  std::vector<double> inv_inertia;  // 1 / (2/5 m R^2), solid sphere
  std::vector<int> id;           // stable identity for output

  // Every array above, listed once: resizing, renumbering in space, the checkpoint with its size
  // checks (simulation.cpp, checkpoint.cpp) and the replay's frames (replay.cpp) all go through
  // this list, so a field added to the struct and here is carried by each of them.
  // `fn(array, Sized, InFrame or NotInFrame)`; p const or not. Positions come first: the replay
  // matches particles across its seam on the first frame array.
  template <class P, class F> static void each_array(P& p, F&& fn) {
    const Sized a = Sized::always;
    fn(p.x, a, InFrame{}); fn(p.v, a, InFrame{}); fn(p.v_end, a, NotInFrame{});
    fn(p.w, a, InFrame{}); fn(p.f, a, NotInFrame{}); fn(p.torque, a, NotInFrame{});
    fn(p.rolling, a, NotInFrame{}); fn(p.radius, a, NotInFrame{}); fn(p.mass, a, NotInFrame{});
    fn(p.inv_mass, a, NotInFrame{}); fn(p.inv_inertia, a, NotInFrame{});
    fn(p.id, a, NotInFrame{});
  }
  // How many arrays a replay frame holds.
  static std::size_t frame_arrays() {
    Particles none;
    std::size_t k = 0;
    each_array(none, [&k](auto&, Sized, auto tag) { k += in_frame_v<decltype(tag)>; });
    return k;
  }

  std::size_t size() const { return x.size(); }

  void resize(std::size_t n) {
    each_array(*this, [n](auto& a, Sized, auto) {
      a.resize(n, zero_of<typename std::remove_reference_t<decltype(a)>::value_type>());
    });
  }

  void set_mass(std::size_t i, double m) {
    mass[i] = m;
    inv_mass[i] = 1.0 / m;
    inv_inertia[i] = 1.0 / (0.4 * m * radius[i] * radius[i]);
  }
};

}  // namespace scaleup::dem
