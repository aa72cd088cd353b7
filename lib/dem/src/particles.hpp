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

  // Every array above, listed once: resizing, renumbering in space and the checkpoint with its
  // size checks (simulation.cpp, checkpoint.cpp) all go through this list, so a field added to
  // the struct and here is carried by each of them. `fn(array, Sized)`; p const or not.
  template <class P, class F> static void each_array(P& p, F&& fn) {
    fn(p.x, Sized::always); fn(p.v, Sized::always); fn(p.v_end, Sized::always);
    fn(p.w, Sized::always); fn(p.f, Sized::always); fn(p.torque, Sized::always);
    fn(p.rolling, Sized::always); fn(p.radius, Sized::always); fn(p.mass, Sized::always);
    fn(p.inv_mass, Sized::always); fn(p.inv_inertia, Sized::always); fn(p.id, Sized::always);
  }

  std::size_t size() const { return x.size(); }

  void resize(std::size_t n) {
    each_array(*this, [n](auto& a, Sized) {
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
