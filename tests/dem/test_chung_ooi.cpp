// Chung & Ooi (2011) tests 1-3 (normal impacts) through the engine, for both normal models, and
// the no-tension model's set-up: its damping, the scene key, the time-step bound. Set-ups,
// references and tolerances: ../shared/benchmarks/chung-ooi.md and README.md ("Chung & Ooi (2011)
// and the normal models").
#include "test_chung_ooi.hpp"

#include "../../lib/dem/src/contact_law.hpp"  // hertz_restitution, normal_damping: lib/dem internals

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

using namespace scaleup::dem;
using namespace scaleup::dem::chung_ooi;

namespace {

constexpr NormalModel both_models[] = {NormalModel::hertz_edem, NormalModel::hertz_no_tension};
const char* name_of(NormalModel m) { return m == NormalModel::hertz_edem ? "hertz_edem" : "hertz_no_tension"; }

// Test 3's restitutions: the range 0.05 .. 0.99, denser than the paper's 0 .. 1 by 0.2
// (e = 0 is a contact that never ends, and e = 1 has no damping to calibrate).
const std::vector<double> restitutions = {0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 0.99};

}  // namespace

TEST_CASE("Chung & Ooi test 1: elastic head-on impact of two spheres follows Hertz (Table 3)",
          "[dem][chung_ooi]") {
  // Paper Table 3 (max overlap, max force, contact duration), R = 0.01 m, +-10 m/s.
  struct Case {
    Solid solid;
    double overlap_um, force_n, duration_us;
  };
  for (const Case& c : {Case{glass, 274.1, 10697.0, 40.3}, Case{limestone, 368.3, 7108.0, 54.2}}) {
    for (NormalModel model : both_models) {
      const double r = 0.01, v = 10.0, m = sphere_mass(c.solid, r);
      const Material mat = material(c.solid, 1.0, 0.0);
      const Hertz h = hertz(0.5 * m, 0.5 * r, effective_modulus_pa(mat, mat), 2.0 * v);
      Body low{Vec3::Zero(), Vec3(0.0, v, 0.0), Vec3::Zero(), r}, high{Vec3::Zero(), Vec3(0.0, -v, 0.0), Vec3::Zero(), r};
      const Impact out = pair_impact(mat, model, low, high, h.duration / steps_per_contact);
      INFO(c.solid.name << ", " << name_of(model) << ": overlap " << out.max_overlap << " m, force " << out.max_force
                        << " N, duration " << out.duration << " s");
      // The closed form to 1 %, and the paper's rounded values to 1 %.
      CHECK(out.max_overlap == Approx(h.overlap).epsilon(0.01));
      CHECK(out.max_force == Approx(h.force).epsilon(0.01));
      CHECK(out.duration == Approx(h.duration).epsilon(0.01));
      CHECK(out.max_overlap == Approx(c.overlap_um * 1e-6).epsilon(0.01));
      CHECK(out.max_force == Approx(c.force_n).epsilon(0.01));
      CHECK(out.duration == Approx(c.duration_us * 1e-6).epsilon(0.01));
    }
  }
}

TEST_CASE("Chung & Ooi test 2: elastic impact of a sphere on a rigid plane follows Hertz",
          "[dem][chung_ooi][wall]") {
  // The paper's values (chung-ooi.md): Al alloy 49.7 um, 11370 N, 731.6 us; Mg alloy's force
  // 7233 N. R = 0.1 m, 0.2 m/s.
  struct Case {
    Solid solid;
    double overlap_um, force_n, duration_us;  // 0: not given
  };
  for (const Case& c : {Case{al_alloy_2, 49.7, 11370.0, 731.6}, Case{mg_alloy, 0.0, 7233.0, 0.0}}) {
    for (NormalModel model : both_models) {
      const double r = 0.1, v = 0.2;
      const Material mat = material(c.solid, 1.0, 0.0);
      const Hertz h = hertz(sphere_mass(c.solid, r), r, effective_modulus_pa(mat, rigid(mat)), v);
      const Impact out =
          wall_impact(mat, rigid(mat), model, r, Vec3(0.0, -v, 0.0), Vec3::Zero(), h.duration / steps_per_contact);
      INFO(c.solid.name << ", " << name_of(model) << ": overlap " << out.max_overlap << " m, force " << out.max_force
                        << " N, duration " << out.duration << " s");
      CHECK(out.max_overlap == Approx(h.overlap).epsilon(0.01));
      CHECK(out.max_force == Approx(h.force).epsilon(0.01));
      CHECK(out.duration == Approx(h.duration).epsilon(0.01));
      if (c.overlap_um > 0.0) CHECK(out.max_overlap == Approx(c.overlap_um * 1e-6).epsilon(0.01));
      CHECK(out.max_force == Approx(c.force_n).epsilon(0.01));
      if (c.duration_us > 0.0) CHECK(out.duration == Approx(c.duration_us * 1e-6).epsilon(0.01));
    }
  }
}

TEST_CASE("the damping constants give the restitution asked for, integrated once", "[dem][chung_ooi]") {
  // The dimensionless contact (normal_damping.cpp) integrated to 1e-10: EDEM's damping gives e
  // unclamped, the solved damping gives e clamped, and EDEM's damping clamped gives more
  // (README: 0.25 for 0.1, 0.55 for 0.5, 0.90 for 0.9).
  for (double e : restitutions) {
    INFO("e = " << e);
    const double edem = normal_damping(e, NormalModel::hertz_edem);
    const double no_tension = normal_damping(e, NormalModel::hertz_no_tension);
    CHECK(hertz_restitution(edem, NormalModel::hertz_edem) == Approx(e).epsilon(1e-9));
    CHECK(hertz_restitution(no_tension, NormalModel::hertz_no_tension) == Approx(e).epsilon(1e-9));
    CHECK(no_tension > edem);
    CHECK(hertz_restitution(edem, NormalModel::hertz_no_tension) > e);
  }
  CHECK(hertz_restitution(normal_damping(0.1, NormalModel::hertz_edem), NormalModel::hertz_no_tension) ==
        Approx(0.2527).margin(1e-4));
  CHECK(hertz_restitution(normal_damping(0.5, NormalModel::hertz_edem), NormalModel::hertz_no_tension) ==
        Approx(0.5503).margin(1e-4));
  CHECK(normal_damping(1.0, NormalModel::hertz_no_tension) == 0.0);
}

TEST_CASE("the restitution LIGGGHTS' limitForce is given carries the no-tension damping", "[dem][chung_ooi]") {
  // export liggghts gives a clamped deck e', whose EDEM damping -2 sqrt(5/6) beta(e') must be the
  // damping solved for e with the clamp; where no e' in (0, 1) has it, 0.
  for (double e : restitutions) {
    INFO("e = " << e);
    CHECK(edem_equivalent_restitution(e, NormalModel::hertz_edem) == e);
    const double ep = edem_equivalent_restitution(e, NormalModel::hertz_no_tension);
    const double solved = normal_damping(e, NormalModel::hertz_no_tension);
    if (solved < 2.0 * std::sqrt(5.0 / 6.0)) {
      REQUIRE(ep > 0.0);
      CHECK(ep < e);
      CHECK(normal_damping(ep, NormalModel::hertz_edem) == Approx(solved).epsilon(1e-12));
    } else {
      CHECK(ep == 0.0);
    }
  }
  CHECK(edem_equivalent_restitution(1.0, NormalModel::hertz_no_tension) == 1.0);
}

namespace {

// Test 3 at one restitution: the speed ratio of a sphere rebounding from the plane (or of two
// spheres meeting head-on at the same relative speed) at `steps` steps per Hertz contact time.
double restitution_measured(const Solid& solid, NormalModel model, double e, bool wall, double steps) {
  const double r = 2.5e-3, v = 3.9, m = sphere_mass(solid, r);
  const Material mat = material(solid, e, 0.0);
  if (wall) {
    const Hertz h = hertz(m, r, effective_modulus_pa(mat, rigid(mat)), v);
    const Impact out = wall_impact(mat, rigid(mat), model, r, Vec3(0.0, -v, 0.0), Vec3::Zero(), h.duration / steps);
    return out.velocity[0].y() / v;
  }
  const Hertz h = hertz(0.5 * m, 0.5 * r, effective_modulus_pa(mat, mat), v);
  Body low{Vec3::Zero(), Vec3(0.0, 0.5 * v, 0.0), Vec3::Zero(), r}, high{Vec3::Zero(), Vec3(0.0, -0.5 * v, 0.0), Vec3::Zero(), r};
  const Impact out = pair_impact(mat, model, low, high, h.duration / steps);
  return (out.velocity[1].y() - out.velocity[0].y()) / v;
}

}  // namespace

TEST_CASE("Chung & Ooi test 3: the restitution measured is the input, 0.05 .. 0.99, both models",
          "[dem][chung_ooi][wall]") {
  // R = 2.5 mm at 3.9 m/s, frictionless, Al oxide and cast iron, onto the rigid plane and (not in
  // the paper) two spheres at the same relative speed. 1 % is the tolerance.
  for (const Solid& solid : {al_oxide, cast_iron}) {
    for (NormalModel model : both_models) {
      for (bool wall : {true, false}) {
        for (double e : restitutions) {
          const double measured = restitution_measured(solid, model, e, wall, steps_per_contact);
          INFO(solid.name << ", " << name_of(model) << (wall ? ", wall" : ", pair") << ": e = " << e
                          << ", measured " << measured);
          CHECK(measured == Approx(e).epsilon(0.01));
        }
      }
    }
  }
}

TEST_CASE("test 3's step is converged: halving it moves the restitution by under 0.1 %", "[dem][chung_ooi]") {
  for (NormalModel model : both_models) {
    for (double e : {0.05, 0.5, 0.99}) {
      const double at = restitution_measured(al_oxide, model, e, true, steps_per_contact);
      const double finer = restitution_measured(al_oxide, model, e, true, 2.0 * steps_per_contact);
      INFO(name_of(model) << ": e = " << e << ": " << at << " at t_c/1000, " << finer << " at t_c/2000");
      CHECK(std::abs(at - finer) < 1e-3 * e);
    }
  }
}

TEST_CASE("restitution at the engine's default step, 0.2 T_R, both models (recorded)", "[dem][chung_ooi]") {
  // Table 1 spheres (6.2 mm) head-on at 1 m/s, as test_contact checks hertz_edem: what a drum run
  // gets, where a contact lasts 10-20 steps. 5 % as there, where the step is within the bound:
  // without tension a scene at e = 0.1 is refused it (its bound is 0.105 T_R, the damping ratio
  // 1.13), and there it measured 0.107.
  for (NormalModel model : both_models) {
    for (double e : {0.1, 0.3, 0.5, 0.7, 0.9}) {
      Material mat;
      mat.restitution = e;
      mat.static_friction = mat.rolling_friction = 0.0;
      const double r = 0.5 * testing::table1_diameter_m, v = 1.0;
      Body low{Vec3::Zero(), Vec3(0.0, 0.5 * v, 0.0), Vec3::Zero(), r}, high{Vec3::Zero(), Vec3(0.0, -0.5 * v, 0.0), Vec3::Zero(), r};
      const Impact out = pair_impact(mat, model, low, high, 0.2 * rayleigh_time_s(r, mat), false);
      const double measured = (out.velocity[1].y() - out.velocity[0].y()) / v;
      WARN(name_of(model) << ": e = " << e << " at 0.2 T_R: measured " << measured);
      if (0.2 <= max_rayleigh_fraction_for(e, model)) CHECK(measured == Approx(e).epsilon(0.05));
    }
  }
}

TEST_CASE("without tension the normal force never pulls, while EDEM's form pulls as the spheres part",
          "[dem][chung_ooi][wall]") {
  // The rebound speed of a sphere on the plane, sampled every step: while the clamped force is
  // zero the sphere flies at constant speed; EDEM's attraction slows it after its peak speed.
  for (NormalModel model : both_models) {
    const Material mat = material(al_oxide, 0.5, 0.0);
    const double r = 2.5e-3, v = 3.9;
    const Hertz h = hertz(sphere_mass(al_oxide, r), r, effective_modulus_pa(mat, rigid(mat)), v);
    Scene s = impact_scene(mat, rigid(mat), model, {r}, h.duration / steps_per_contact);
    Body b{Vec3(0.0, -50.0 + r + 1e-6, 2.0), Vec3(0.0, -v, 0.0), Vec3::Zero(), r};
    Simulation sim(s, states({b}));
    double fastest = -v, slowed = 0.0;  // largest loss of rebound speed after its peak
    for (int k = 0; k < 2000; ++k) {
      sim.step();
      const double vy = sim.velocities()[0].y();
      fastest = std::max(fastest, vy);
      slowed = std::max(slowed, fastest - vy);
    }
    INFO(name_of(model) << ": peak rebound " << fastest << " m/s, lost after it " << slowed << " m/s");
    if (model == NormalModel::hertz_no_tension) CHECK(slowed == 0.0);
    else CHECK(slowed > 0.01 * fastest);
  }
}

TEST_CASE("scene key normal_model selects the model, and a bad value names the key", "[dem][chung_ooi][scene]") {
  nlohmann::json j = {{"drum", {{"diameter", "10 cm"}, {"length", "4 cm"}}},
                      {"speed", "10 rpm"},
                      {"particles", {{"diameter", "5 mm"}, {"count", 100}}},
                      {"material",
                       {{"density", "1500 kg/m^3"}, {"shear_modulus", "2e6 Pa"},
                        {"poisson_ratio", 0.25}, {"restitution", 0.5}, {"static_friction", 0.8},
                        {"rolling_friction", 0.1}}}};
  CHECK(read_scene(j).normal_model == NormalModel::hertz_edem);
  j["normal_model"] = "hertz_no_tension";
  CHECK(read_scene(j).normal_model == NormalModel::hertz_no_tension);
  j["normal_model"] = "hooke";
  CHECK_THROWS_WITH(read_scene(j), Catch::Contains("normal_model"));
}

TEST_CASE("the time-step bound follows the damping ratio the no-tension model needs", "[dem][chung_ooi]") {
  // Same e, more damping without tension, so a lower bound; the EDEM bounds are unchanged.
  CHECK(max_rayleigh_fraction_for(0.5, NormalModel::hertz_edem) == max_rayleigh_fraction_for(0.5));
  CHECK(max_rayleigh_fraction_for(0.1, NormalModel::hertz_edem) == max_rayleigh_fraction_for(0.1));
  CHECK(max_rayleigh_fraction_for(1.0, NormalModel::hertz_no_tension) == max_rayleigh_fraction);
  CHECK(max_rayleigh_fraction_for(0.8, NormalModel::hertz_no_tension) == max_rayleigh_fraction);
  for (double e : {0.05, 0.1, 0.3, 0.5}) {
    INFO("e = " << e);
    CHECK(max_rayleigh_fraction_for(e, NormalModel::hertz_no_tension) < max_rayleigh_fraction_for(e));
  }
  // z = damping / 2: 0.233 at e = 0.5 gives (g(0.233) / g(0.197))^2 = 0.931 of 0.5.
  CHECK(max_rayleigh_fraction_for(0.5, NormalModel::hertz_no_tension) == Approx(0.4657).margin(1e-3));
  Scene s = testing::open_space(0.5);
  s.normal_model = NormalModel::hertz_no_tension;
  s.rayleigh_fraction = 0.48;
  CHECK_THROWS_WITH(plan_time_step(s), Catch::Contains("restitution 0.5"));
  s.normal_model = NormalModel::hertz_edem;
  CHECK_NOTHROW(plan_time_step(s));
}
