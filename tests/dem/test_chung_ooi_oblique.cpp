// Chung & Ooi (2011) tests 4-8 (oblique impacts, impacts with spin) through the engine. In gross
// sliding the tangential impulse is mu times the normal one, and rigid-body mechanics gives each
// outcome in closed form (chung-ooi.md); elsewhere the paper's curves (digitised, as Kratos keeps
// them: applications/DEMApplication/tests/DEM3D_chung_ooi_tests) are the reference. Test 6 and 8
// separate the normal models: EDEM's form pulls at the end of a contact and its cap mu |F_n| keeps
// friction working then, so its sliding regime misses beta = x1 - 1 (issue 16); that deviation is
// recorded (WARN), the no-tension model's is asserted. Tolerances: README.md, "Chung & Ooi (2011)
// and the normal models".
#include "test_chung_ooi.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using namespace scaleup::dem;
using namespace scaleup::dem::chung_ooi;

namespace {

constexpr double deg = M_PI / 180.0;
const Vec3 up = Vec3::UnitY();

// The velocity of a sphere's contact point, its bottom (the contact is below its centre).
Vec3 bottom_point(const Vec3& v, const Vec3& w, double r) { return v + w.cross(-r * up); }

double steps_dt(const Hertz& h) { return h.duration / steps_per_contact; }

// One oblique impact on the plane, at approach speed v_n and tangential centre speed v_t along x.
struct Oblique {
  double v_t_ratio;       // v_t' / v_t
  double spin;            // omega_z' (rad/s); negative: rolling along +x
  double contact_ratio;   // tangent of the contact point's rebound angle, v_c' / v_n'
  double normal_ratio;    // v_n' / v_n
  double overlap_ratio;   // largest overlap / R
};
Oblique oblique(const Solid& solid, NormalModel model, double e, double mu, double r, double v_n, double v_t) {
  const Material mat = material(solid, e, mu);
  const Hertz h = hertz(sphere_mass(solid, r), r, effective_modulus_pa(mat, rigid(mat)), v_n);
  const Impact out = wall_impact(mat, rigid(mat), model, r, Vec3(v_t, -v_n, 0.0), Vec3::Zero(), steps_dt(h));
  const Vec3 v = out.velocity[0], w = out.spin[0];
  return {v.x() / v_t, w.z(), bottom_point(v, w, r).x() / v.y(), v.y() / v_n, out.max_overlap / r};
}

// Tests 6 and 8: a sphere of radius 0.1 m with spin omega_0 and no tangential centre speed, at
// v_n = 0.2 m/s onto the plane (r_big = 0) or onto an immovable sphere of radius r_big; e = 0.5,
// mu = 0.4. beta = -v_c' / (R omega_0), v_c the contact point's slip; tan_recoil = v_c' / v_n'.
struct Spun {
  double beta, tan_recoil;
};
Spun spun(const Solid& solid, NormalModel model, double x1, double r_big) {
  const double r = 0.1, v_n = 0.2, e = 0.5, mu = 0.4;
  const double omega = 3.5 * mu * (1.0 + e) * v_n / (r * x1);  // x1 = 3.5 mu (1 + e) v_n / (R omega_0)
  const Material mat = material(solid, e, mu);
  const double m = sphere_mass(solid, r);
  if (r_big == 0.0) {
    const Hertz h = hertz(m, r, effective_modulus_pa(mat, rigid(mat)), v_n);
    const Impact out = wall_impact(mat, rigid(mat), model, r, Vec3(0.0, -v_n, 0.0), Vec3(0.0, 0.0, omega), steps_dt(h));
    const Vec3 slip = bottom_point(out.velocity[0], out.spin[0], r);
    return {-slip.x() / (r * omega), slip.x() / out.velocity[0].y()};
  }
  // The large sphere is made immovable by a load of liquid a million times its mass (the mass
  // follows the liquid; no transfer, kappa = 0): m* = m (1 - 1e-6 m / M).
  const double r_red = r * r_big / (r + r_big);
  const Hertz h = hertz(m, r_red, effective_modulus_pa(mat, mat), v_n);
  Body big{Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), r_big, 1e6 * sphere_mass(solid, r_big)};
  Body small{Vec3::Zero(), Vec3(0.0, -v_n, 0.0), Vec3(0.0, 0.0, omega), r};
  Scene s = impact_scene(mat, rigid(mat), model, {r_big, r}, steps_dt(h));
  s.liquid = LiquidModel{};
  s.liquid->transfer_coefficient = 0.0;
  small.position = Vec3(0.0, r_big + r + 5.0 * steps_dt(h) * v_n, 2.0);
  big.position = Vec3(0.0, 0.0, 2.0);
  Simulation sim(s, states({big, small}));
  const Impact out =
      run_impact(sim, [&] { return r_big + r - (sim.positions()[1] - sim.positions()[0]).norm(); });
  const Vec3 big_point = out.velocity[0] + out.spin[0].cross(r_big * up);
  const Vec3 slip = bottom_point(out.velocity[1], out.spin[1], r) - big_point;
  return {-slip.x() / (r * omega), slip.x() / (out.velocity[1].y() - out.velocity[0].y())};
}

// The paper's Fig. for test 6 (Kratos benchmark6_graph1.dat): beta against x1, sliding points.
struct Point {
  double x, y;
};
const std::vector<Point> test6_al_sliding = {{0.1762, -0.8200}, {0.3524, -0.6335}, {0.5507, -0.4447}, {0.7709, -0.2428}};

}  // namespace

TEST_CASE("Chung & Ooi test 4: oblique impacts at 3.9 m/s slide as rigid-body mechanics says",
          "[dem][chung_ooi][wall]") {
  // R = 2.5 mm, e = 0.98, mu = 0.092; gross sliding for tan theta > 3.5 mu (1 + e), theta > 32.5 deg:
  // e_t = 1 - mu (1 + e) / tan theta, omega' = -2.5 mu (1 + e) V cos theta / R,
  // tan phi = (tan theta - 3.5 mu (1 + e)) / e (Maw, Barber & Fawcett 1976; chung-ooi.md). Each
  // to 1 %; tan phi to 1 % of the incident tan theta / e, the scale of the slip it is left from
  // (at 35 deg, 3 deg inside the limit, the slip that remains is a tenth of the incident one, and
  // the Mindlin spring's release as the contact unloads moves it by 1 % of itself).
  const double e = 0.98, mu = 0.092, r = 2.5e-3, speed = 3.9;
  for (const Solid& solid : {al_oxide, al_alloy}) {
    for (NormalModel model : {NormalModel::hertz_edem, NormalModel::hertz_no_tension}) {
      for (double theta : {35.0, 40.0, 50.0, 60.0, 70.0, 80.0, 85.0}) {
        const double t = std::tan(theta * deg);
        const Oblique o = oblique(solid, model, e, mu, r, speed * std::cos(theta * deg), speed * std::sin(theta * deg));
        INFO(solid.name << (model == NormalModel::hertz_edem ? ", hertz_edem" : ", hertz_no_tension")
                        << ", theta = " << theta << ": e_t " << o.v_t_ratio
                        << ", omega' " << o.spin << ", tan phi " << o.contact_ratio);
        CHECK(o.v_t_ratio == Approx(1.0 - mu * (1.0 + e) / t).epsilon(0.01));
        CHECK(o.spin == Approx(-2.5 * mu * (1.0 + e) * speed * std::cos(theta * deg) / r).epsilon(0.01));
        CHECK(o.contact_ratio == Approx((t - 3.5 * mu * (1.0 + e)) / e).margin(0.01 * t / e));
      }
    }
  }
}

TEST_CASE("Chung & Ooi test 4, sticking regime: against the paper's digitised curves",
          "[dem][chung_ooi][wall]") {
  // The paper's Fig. (Kratos benchmark4_graph1.dat, e_t against theta; graph2_ref, omega'; graph3_ref,
  // the rebound angle), read at theta = 10 .. 30 deg. The reading is good to about 0.002 (in the
  // sliding regime the same file's e_t lies 0.0017-0.0021 below the closed form, 50-80 deg); the
  // sticking regime depends on the tangential spring's form, which differs between codes, and
  // this law's e_t lay 0.006-0.012 above the curve when first measured: 0.02 guards that.
  struct Read {
    double theta, e_t_oxide, e_t_alloy, omega, phi_deg;
  };
  const std::vector<Read> fig = {{10.0, 0.6870, 0.6713, -213.0, -1.56},
                                 {15.0, 0.6244, 0.6129, -377.8, -5.54},
                                 {20.0, 0.6161, 0.6087, -510.6, -7.54},
                                 {25.0, 0.6343, 0.6334, -599.4, -7.54},
                                 {30.0, 0.6837, 0.6829, -616.5, -3.55}};
  const double e = 0.98, mu = 0.092, r = 2.5e-3, speed = 3.9;
  for (const Read& p : fig) {
    const double c = std::cos(p.theta * deg), s = std::sin(p.theta * deg);
    const Oblique oxide = oblique(al_oxide, NormalModel::hertz_no_tension, e, mu, r, speed * c, speed * s);
    const Oblique alloy = oblique(al_alloy, NormalModel::hertz_no_tension, e, mu, r, speed * c, speed * s);
    const double phi = std::atan(oxide.contact_ratio) / deg;
    WARN("test 4 theta " << p.theta << ": e_t oxide " << oxide.v_t_ratio << " (paper " << p.e_t_oxide << "), alloy "
                         << alloy.v_t_ratio << " (" << p.e_t_alloy << "), omega' " << oxide.spin << " (" << p.omega
                         << "), rebound angle " << phi << " deg (" << p.phi_deg << ")");
    CHECK(oxide.v_t_ratio == Approx(p.e_t_oxide).margin(0.02));
    CHECK(alloy.v_t_ratio == Approx(p.e_t_alloy).margin(0.02));
  }
}

TEST_CASE("Chung & Ooi test 5: oblique impacts at v_n = 5 m/s, sliding limits", "[dem][chung_ooi][wall]") {
  // R = 10 um, e = 1, mu = 0.3, x = v_t / (mu v_n). Sliding throughout for x > 3.5 (1 + e) = 7:
  // v_c' / (mu v_n') = x - 7 and R omega' / (mu v_n) = -2.5 (1 + e) = -5 (chung-ooi.md; the
  // paper's Fig., Kratos benchmark5_graph2.dat, reads -5.004 at x = 10 for steel). The rebound to
  // 1 % of x (as test 4's angle); the spin to 1 % plus delta_max / 2R: the engine's lever is
  // R - delta/2, and polyethylene's overlap reaches 2.7 % of R here (steel's 0.85 %).
  const double r = 1e-5, v_n = 5.0, mu = 0.3;
  for (const Solid& solid : {steel, polyethylene}) {
    for (double x : {7.5, 10.0, 14.0}) {
      const Oblique o = oblique(solid, NormalModel::hertz_no_tension, 1.0, mu, r, v_n, x * mu * v_n);
      const double rebound = o.contact_ratio / mu, spin = r * o.spin / (mu * v_n);
      INFO(solid.name << ", x = " << x << ": rebound " << rebound << ", spin " << spin);
      CHECK(rebound == Approx(x - 7.0).margin(0.01 * x));
      CHECK(spin == Approx(-5.0).epsilon(0.01 + 0.5 * o.overlap_ratio));
    }
  }
  // Below the sliding limit, against the figure (steel, polyethylene): recorded.
  for (const Point& p : {Point{1.341, -1.664}, Point{2.0, -2.524}, Point{2.989, -3.904}, Point{3.994, -4.837}}) {
    const Oblique o = oblique(steel, NormalModel::hertz_no_tension, 1.0, mu, r, v_n, p.x * mu * v_n);
    WARN("test 5 steel x = " << p.x << ": R omega'/(mu v_n) " << r * o.spin / (mu * v_n) << " (paper " << p.y
                             << ")");
  }
}

TEST_CASE("Chung & Ooi test 6: a spinning sphere on the plane, beta = x1 - 1 while it slides",
          "[dem][chung_ooi][wall]") {
  // Sliding throughout for x1 < 1: the slip falls by 3.5 mu J_n / m = 3.5 mu (1 + e) v_n, so
  // beta = x1 - 1 and tan(recoil) = (R omega_0 / v_n - 3.5 mu (1 + e)) / e (chung-ooi.md). Without
  // tension J_t = mu J_n holds exactly; what is left is the lever R - delta/2 (delta/R < 1e-3
  // here) and the step: 0.005 in beta (0.5 % of R omega_0, 1 % or better of beta itself).
  for (const Solid& solid : {al_alloy, nylon}) {
    for (const Point& p : test6_al_sliding) {
      const double x1 = p.x;
      const Spun nt = spun(solid, NormalModel::hertz_no_tension, x1, 0.0);
      const Spun edem = spun(solid, NormalModel::hertz_edem, x1, 0.0);
      const double omega = 3.5 * 0.4 * 1.5 * 0.2 / (0.1 * x1);
      const double tan_recoil = (0.1 * omega / 0.2 - 3.5 * 0.4 * 1.5) / 0.5;
      INFO(solid.name << ", x1 = " << x1 << ": no tension beta " << nt.beta << ", tan recoil " << nt.tan_recoil);
      CHECK(nt.beta == Approx(x1 - 1.0).margin(0.005));
      CHECK(nt.tan_recoil == Approx(tan_recoil).epsilon(0.01));
      WARN("test 6 " << solid.name << " x1 = " << x1 << ": beta - (x1 - 1): no tension " << nt.beta - (x1 - 1.0)
                     << ", hertz_edem " << edem.beta - (x1 - 1.0) << " (paper's figure " << p.y - (x1 - 1.0)
                     << "); tan recoil no tension " << nt.tan_recoil << ", hertz_edem " << edem.tan_recoil
                     << ", closed form " << tan_recoil);
    }
  }
}

TEST_CASE("Chung & Ooi test 6, sticking regime: against the paper's digitised curve", "[dem][chung_ooi][wall]") {
  // Kratos benchmark6_graph1.dat, Al alloy and nylon, x1 > 1 (beta rises through zero and falls
  // with x1; the curves differ by Poisson's ratio through the tangential compliance). Recorded,
  // not asserted: there beta is a small remainder of R omega_0, set by how the tangential spring
  // unloads, and this law's (EDEM's: S_t(delta) times the whole displacement) is not the paper's.
  struct Read {
    double x1, al, nylon;
  };
  for (const Read& p : {Read{1.189, 0.0974, 0.0930}, Read{1.454, 0.1193, 0.1193}, Read{2.093, 0.0579, 0.0952},
                        Read{2.996, -0.0497, 0.0074}, Read{5.749, -0.1748, -0.1594}, Read{11.89, -0.2582, -0.1133}}) {
    for (NormalModel model : {NormalModel::hertz_edem, NormalModel::hertz_no_tension}) {
      const Spun al = spun(al_alloy, model, p.x1, 0.0);
      const Spun ny = spun(nylon, model, p.x1, 0.0);
      WARN("test 6 " << (model == NormalModel::hertz_edem ? "hertz_edem" : "hertz_no_tension") << " x1 = " << p.x1
                     << ": beta Al alloy " << al.beta << " (paper " << p.al << "), nylon " << ny.beta << " (paper "
                     << p.nylon << ")");
    }
  }
}

TEST_CASE("Chung & Ooi test 7: two spheres whose contact points move together keep their spins",
          "[dem][chung_ooi]") {
  // R = 0.1 m, +-0.2 m/s, spins +omega_0 and -omega_0 about one axis, e = 0.5, mu = 0.4: the contact
  // points have the same velocity, so no tangential force acts: v_t' = 0, omega' = omega_0 (the
  // paper's Fig.: zero for every R omega_0 / v_n, Kratos benchmark7_graph1.dat).
  for (const Solid& solid : {al_alloy, copper}) {
    for (NormalModel model : {NormalModel::hertz_edem, NormalModel::hertz_no_tension}) {
      for (double ratio : {0.175, 2.0, 22.86}) {  // R omega_0 / v_n
        const double r = 0.1, v = 0.2, omega = ratio * v / r;
        const Material mat = material(solid, 0.5, 0.4);
        const Hertz h = hertz(0.5 * sphere_mass(solid, r), 0.5 * r, effective_modulus_pa(mat, mat), 2.0 * v);
        Body low{Vec3::Zero(), Vec3(0.0, v, 0.0), Vec3(omega, 0.0, 0.0), r};
        Body high{Vec3::Zero(), Vec3(0.0, -v, 0.0), Vec3(-omega, 0.0, 0.0), r};
        const Impact out = pair_impact(mat, model, low, high, steps_dt(h));
        INFO(solid.name << ", R omega_0 / v_n = " << ratio);
        // Zero but for rounding: a_i w_i + a_j w_j is 0 to one rounding of the product (a fused
        // multiply-add keeps it), which leaves a relative slip of 1e-17.
        CHECK(std::abs(out.velocity[0].z()) < 1e-12 * v);
        CHECK(std::abs(out.velocity[1].z()) < 1e-12 * v);
        CHECK(out.spin[0].x() == Approx(omega).epsilon(1e-12));
        CHECK(out.spin[1].x() == Approx(-omega).epsilon(1e-12));
        CHECK(out.velocity[1].y() - out.velocity[0].y() == Approx(2.0 * v * 0.5).epsilon(0.01));
      }
    }
  }
}

TEST_CASE("Chung & Ooi test 8: a spinning sphere onto an immovable larger sphere, beta = x1 - 1 sliding",
          "[dem][chung_ooi]") {
  // R1 = 0.1 m onto R2 = 0.5 m at rest, otherwise test 6: the same closed forms (the masses and
  // radii do not enter them: the slip changes by 3.5 mu J_n / m* either way), the same tolerance.
  for (const Solid& solid : {al_alloy, nylon}) {
    for (const Point& p : test6_al_sliding) {
      const double x1 = p.x;
      const Spun nt = spun(solid, NormalModel::hertz_no_tension, x1, 0.5);
      const Spun edem = spun(solid, NormalModel::hertz_edem, x1, 0.5);
      const double omega = 3.5 * 0.4 * 1.5 * 0.2 / (0.1 * x1);
      const double tan_recoil = (0.1 * omega / 0.2 - 3.5 * 0.4 * 1.5) / 0.5;
      INFO(solid.name << ", x1 = " << x1 << ": no tension beta " << nt.beta << ", tan recoil " << nt.tan_recoil);
      CHECK(nt.beta == Approx(x1 - 1.0).margin(0.005));
      CHECK(nt.tan_recoil == Approx(tan_recoil).epsilon(0.01));
      WARN("test 8 " << solid.name << " x1 = " << x1 << ": beta - (x1 - 1): no tension " << nt.beta - (x1 - 1.0)
                     << ", hertz_edem " << edem.beta - (x1 - 1.0) << "; tan recoil no tension " << nt.tan_recoil
                     << ", hertz_edem " << edem.tan_recoil << ", closed form " << tan_recoil);
    }
  }
}
