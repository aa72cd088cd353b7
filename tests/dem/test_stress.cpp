// Stress runs (issue 6): a dense bed at high speed, particles placed overlapping, extreme but
// valid materials, each at the largest step the refusal bound allows (max_rayleigh_fraction):
// the most a valid scene can ask. Each run either completes with sane observables or stops at a
// guard that names what went wrong; none may produce a NaN or leave a particle outside the drum.
#include "scenes.hpp"

#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

using namespace scaleup::dem;
using namespace scaleup::dem::testing;

namespace {

// A 6 cm periodic slice, 4 diameters long, 30 % full of 4 mm Table 1 spheres: about 220
// particles, settled for up to 0.4 s; the step is the bound unless a test says otherwise.
Scene small_drum(double rpm) {
  Scene s;
  s.drum_diameter_m = 0.06;
  s.drum_length_m = 0.016;
  s.particle_size.mean_m = 4e-3;
  s.fill_level = 0.3;
  s.settle_max_s = 0.4;
  s.speed_rad_per_s = rpm * 2.0 * M_PI / 60.0;
  s.rayleigh_fraction = max_rayleigh_fraction;
  return s;
}

double froude(const Scene& s) {
  return s.speed_rad_per_s * s.speed_rad_per_s * s.drum_diameter_m / (2.0 * s.gravity_m_per_s2);
}

// The physical ranges every state and observable must lie in. Speeds: a particle is driven only
// by the wall (tip speed) and gravity (free fall over at most D), so none can exceed the plan's
// impact speed v_wall + sqrt(2 g D) by much; twice it leaves room for the energy that
// collisions of nearly elastic particles concentrate in a few, and still catches a blow-up.
void check_sane(const Simulation& sim) {
  const Scene& s = sim.scene();
  const double drum_r = 0.5 * s.drum_diameter_m;
  const double speed_bound = 2.0 * sim.time_step().impact_speed_m_per_s;
  bool finite = true, inside = true;
  double fastest = 0.0, mass = 0.0;
  for (std::size_t i = 0; i < sim.size(); ++i) {
    const Vec3& x = sim.positions()[i];
    finite = finite && std::isfinite(x.sum() + sim.velocities()[i].sum() +
                                     sim.angular_velocities()[i].sum());
    inside = inside && std::hypot(x.x(), x.y()) < drum_r;
    fastest = std::max(fastest, sim.velocities()[i].norm());
    mass += sim.masses()[i];
  }
  INFO("t = " << sim.time_s() << " s, " << sim.revolutions() << " rev; fastest particle "
              << fastest << " m/s, bound " << speed_bound << " m/s");
  REQUIRE(finite);
  CHECK(inside);
  CHECK(fastest < speed_bound);
  CHECK(sim.max_overlap_fraction_seen() <= max_overlap_fraction);
  const Observables o = observe(sim);
  for (double x : {o.angle_of_repose_deg, o.surface_bend_deg, o.mean_speed_m_per_s,
                   o.coordination_number, o.fill_level, o.wall_slip_ratio, o.airborne_fraction,
                   o.upper_half_fraction, o.kinetic_energy_j})
    CHECK(std::isfinite(x));
  CHECK(o.kinetic_energy_j <= 0.5 * mass * speed_bound * speed_bound);
  CHECK(o.mean_speed_m_per_s < speed_bound);
  // Monodisperse spheres touch at most 12 others (kissing number) and the cylinder wall.
  CHECK(o.coordination_number >= 0.0);
  CHECK(o.coordination_number <= 13.0);
  CHECK(o.upper_half_fraction >= 0.0);
  CHECK(o.upper_half_fraction <= 1.0);
  CHECK(o.airborne_fraction >= 0.0);
  CHECK(o.airborne_fraction <= 1.0);
  if (o.surface_fitted) {
    CHECK(o.angle_of_repose_deg >= 0.0);
    CHECK(o.angle_of_repose_deg <= 90.0);
  }
  if (o.fill_measured) {
    CHECK(o.fill_level > 0.0);
    CHECK(o.fill_level < 1.0);
  }
}

struct Outcome {
  Observables last_rev{};   // means over the last revolution's ten samples
  double wall_s = 0.0;
};

// Settles the bed, turns the drum `revolutions` times checking every tenth of a revolution, and
// averages the observables over the last revolution.
Outcome run(Simulation& sim, double revolutions) {
  const auto start = std::chrono::steady_clock::now();
  sim.settle();
  check_sane(sim);
  const double dt = sim.time_step().time_step_s;
  const double rev_s = 2.0 * M_PI / sim.scene().speed_rad_per_s;
  const long chunk = std::max(1L, std::lround(0.1 * rev_s / dt));
  const int samples = static_cast<int>(std::lround(10.0 * revolutions));
  Outcome out;
  Observables& m = out.last_rev;
  for (int k = 1; k <= samples; ++k) {
    sim.step(chunk);
    check_sane(sim);
    if (k <= samples - 10) continue;
    const Observables o = observe(sim);
    m.angle_of_repose_deg += 0.1 * o.angle_of_repose_deg;
    m.mean_speed_m_per_s += 0.1 * o.mean_speed_m_per_s;
    m.wall_slip_ratio += 0.1 * o.wall_slip_ratio;
    m.upper_half_fraction += 0.1 * o.upper_half_fraction;
    m.airborne_fraction += 0.1 * o.airborne_fraction;
    m.coordination_number += 0.1 * o.coordination_number;
  }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace

// Timings (Release, one loaded core): 3.5 s, 1.8 s.
TEST_CASE("stress: a dense bed at 50 rpm and at Fr = 1, at the step bound, stays sane",
          "[dem][stress]") {
  SECTION("50 rpm (Fr = 0.084)") {
    Simulation sim(small_drum(50.0));
    const Outcome r = run(sim, 2.0);
    INFO("angle " << r.last_rev.angle_of_repose_deg << " deg, slip " << r.last_rev.wall_slip_ratio);
    // Measured: 43 deg, slip 0.30. The wall carries the frictional bed up (not slipping: below
    // judge_regime's 0.5) to a cascading surface steeper than the static angle (about 30 deg).
    CHECK(r.last_rev.wall_slip_ratio < 0.5);
    CHECK(r.last_rev.angle_of_repose_deg > 25.0);
    CHECK(r.last_rev.angle_of_repose_deg < 60.0);
  }
  SECTION("Fr = 1 (173 rpm)") {
    Scene s = small_drum(0.0);
    s.speed_rad_per_s = std::sqrt(2.0 * s.gravity_m_per_s2 / s.drum_diameter_m);
    REQUIRE(froude(s) == Approx(1.0));
    Simulation sim(s);
    const Outcome r = run(sim, 3.0);
    INFO("airborne " << r.last_rev.airborne_fraction << ", upper half "
                     << r.last_rev.upper_half_fraction);
    // Measured: 29 % airborne, 28 % above the axis. At Fr = 1 the wall's centripetal
    // acceleration at the top equals g: particles are carried over and thrown (cataracting,
    // more than judge_regime's 5 % airborne), but a slipping 30 % bed does not yet centrifuge.
    CHECK(r.last_rev.airborne_fraction > 0.05);
    CHECK(r.last_rev.upper_half_fraction < 0.5);
  }
}

// Each at the bound for its restitution (max_rayleigh_fraction_for: 0.225 T_R at e = 0.05, where
// the constant 0.5 tripped the overlap guard during the pour), at 30 rpm.
static Observables extreme(Material m) {
  Scene s = small_drum(30.0);
  s.particle = m;
  s.wall = m;
  s.rayleigh_fraction = max_rayleigh_fraction_for(m.restitution);
  Simulation sim(s);
  return run(sim, 2.0).last_rev;
}

// Timing: about 10 s (e = 0.05 needs 2.2 x the steps of e = 0.99: its bound is 0.225 T_R).
TEST_CASE("stress: extreme restitution at the step bound", "[dem][stress]") {
  Material m;
  SECTION("restitution 0.05 and 0.99: a cascading bed either way") {
    for (double e : {0.05, 0.99}) {
      m.restitution = e;
      const Observables o = extreme(m);
      INFO("e " << e << ": angle " << o.angle_of_repose_deg << " deg, slip " << o.wall_slip_ratio);
      // Measured: 52 and 37 deg, slip 0.33 and 0.34: restitution barely matters in a dense bed.
      CHECK(o.wall_slip_ratio < 0.5);
      CHECK(o.angle_of_repose_deg > 25.0);
      CHECK(o.angle_of_repose_deg < 65.0);
    }
  }
}

// Timing: 6 s.
TEST_CASE("stress: extreme static friction at the step bound", "[dem][stress]") {
  Material m;
  SECTION("static friction 0: the wall cannot drag the bed") {
    m.static_friction = 0.0;
    const Observables o = extreme(m);
    INFO("angle " << o.angle_of_repose_deg << " deg, slip " << o.wall_slip_ratio);
    // Without friction the wall pushes only along its normal, through the axis: no torque about
    // it, so the bed stays at the bottom with a flat surface while the drum turns beneath it
    // (measured: slip 0.996, angle 1.1 deg, nothing above the axis).
    CHECK(o.wall_slip_ratio > 0.95);
    CHECK(o.angle_of_repose_deg < 5.0);
    CHECK(o.upper_half_fraction == 0.0);
  }
  SECTION("static friction 2: the bed turns with the wall") {
    m.static_friction = 2.0;
    const Observables o = extreme(m);
    INFO("angle " << o.angle_of_repose_deg << " deg, slip " << o.wall_slip_ratio);
    // Measured: slip 0.12, angle 46 deg (Table 1's 0.8: 0.30 and 43 deg at 50 rpm).
    CHECK(o.wall_slip_ratio < 0.3);
    CHECK(o.angle_of_repose_deg > 30.0);
  }
}

// Timing: 7.5 s for the six runs.
TEST_CASE("stress: particles placed overlapping fly apart or stop at the overlap guard",
          "[dem][stress]") {
  // A cubic block of 4 mm spheres at the bottom of the drum, each overlapping its six lattice
  // neighbours by `overlap` x radius (the periodic slice is four lattice spacings long).
  Scene s = small_drum(30.0);
  const double r = 0.5 * s.particle_size.mean_m;
  auto block = [&](double overlap) {
    std::vector<ParticleState> ps;
    const double spacing = (2.0 - overlap) * r;
    s.drum_length_m = 4.0 * spacing;
    for (int k = 0; k < 4; ++k)
      for (int j = 0; j < 5; ++j)
        for (int i = -5; i <= 5; ++i) {
          ParticleState p;
          p.position = Vec3(i * spacing, -0.5 * s.drum_diameter_m + 1.5 * r + j * spacing,
                            (k + 0.5) * spacing);
          p.radius_m = r;
          if (std::hypot(p.position.x(), p.position.y()) < 0.5 * s.drum_diameter_m - r)
            ps.push_back(p);
        }
    s.particle_count = static_cast<long>(ps.size());
    return ps;
  };
  auto guard_message = [&](double overlap) -> std::string {
    try {
      const std::vector<ParticleState> ps = block(overlap);
      Simulation sim(s, ps);
      run(sim, 1.0);  // checks every state on the way
    } catch (const GuardTripped& e) {
      return e.what();
    }
    return "";
  };
  SECTION("at the default step 0.2 T_R, 10 and 20 % fly apart and settle; 30 % is refused") {
    s.rayleigh_fraction = 0.2;
    // The stored elastic energy, 8/15 E* sqrt(R*) delta^5/2 per pair, throws the particles
    // apart at about 1 m/s (10 %) and 2 m/s (20 %); Hertz impacts at those speeds overlap by
    // well under the 0.25 guard, so the run must complete (measured: largest overlap 0.23 of a
    // radius, the initial one, at 20 %).
    CHECK(guard_message(0.1).empty());
    CHECK(guard_message(0.2).empty());
    const std::string m = guard_message(0.3);
    INFO(m);
    CHECK(m.find("overlap") != std::string::npos);
    CHECK(m.find("above 0.25") != std::string::npos);
    CHECK(m.find("rayleigh_fraction") != std::string::npos);
  }
  SECTION("at the bound 0.5 T_R, the compressed block is past its limit: the guard stops it") {
    s.rayleigh_fraction = max_rayleigh_fraction;
    // A contact's stiffness grows as delta^1/2: overlapping by 0.1 of a radius instead of the
    // bed's 0.004 under gravity makes the block's frequencies (25)^1/4 = 2.2 x higher, so 0.5
    // T_R is beyond the dense bed's limit of 0.65 T_R / 2.2. The overlaps grow instead of
    // relaxing (measured: trips at step 980 for 10 %, 4 for 20 %, 0 for 30 %), and the message
    // names the cure.
    for (double overlap : {0.1, 0.2, 0.3}) {
      const std::string m = guard_message(overlap);
      INFO("overlap " << overlap << ": " << m);
      CHECK(m.find("overlap") != std::string::npos);
      CHECK(m.find("try a smaller time_step.rayleigh_fraction") != std::string::npos);
    }
  }
}
