// `scaleup export liggghts` through the real executable: the deck carries the scene's numbers
// (recomputed here from the scene by the formulas, not taken from lib/dem), the drum mesh is a
// well-formed STL within 1 % of a particle radius of the cylinder, bad input exits 2 naming the
// key. LIGGGHTS itself is not needed (bench/liggghts_compare.sh runs it).
#include "cli/cli_run.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace scaleup_export_cli {

namespace fs = std::filesystem;

using namespace scaleup::testing::cli;

fs::path scratch_dir() { return scaleup::testing::cli::scratch_dir("export_cli"); }

const std::string slice = std::string(SCALEUP_DATA_DIR) + "/scenes/table3_small_slice.json";

// The numbers of the first deck command that starts with `prefix`, up to its comment; keywords
// between them are skipped.
std::vector<double> numbers_after(const std::string& deck, const std::string& prefix) {
  std::istringstream lines(deck);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind(prefix, 0) != 0) continue;
    std::istringstream rest(line.substr(prefix.size(), line.find('#') - prefix.size()));
    std::vector<double> out;
    for (std::string word; rest >> word;) {
      char* end = nullptr;
      const double x = std::strtod(word.c_str(), &end);
      if (*end == '\0') out.push_back(x);
    }
    return out;
  }
  FAIL("no deck line starts with: " << prefix);
  return {};
}

std::vector<long> run_lengths(const std::string& deck) {
  std::vector<long> runs;
  std::istringstream lines(deck);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("run ", 0) == 0) runs.push_back(std::stol(line.substr(4)));
  return runs;
}

struct Facet {
  double n[3];
  double v[3][3];
};

std::vector<Facet> read_stl(const fs::path& path) {
  std::istringstream in(slurp(path));
  std::string word;
  in >> word;
  REQUIRE(word == "solid");
  std::getline(in, word);
  std::vector<Facet> facets;
  while (in >> word && word == "facet") {
    Facet f{};
    in >> word;
    REQUIRE(word == "normal");
    in >> f.n[0] >> f.n[1] >> f.n[2] >> word;
    REQUIRE(word == "outer");
    in >> word;
    for (auto& v : f.v) {
      in >> word;
      REQUIRE(word == "vertex");
      in >> v[0] >> v[1] >> v[2];
    }
    in >> word;
    REQUIRE(word == "endloop");
    in >> word;
    REQUIRE(word == "endfacet");
    facets.push_back(f);
  }
  CHECK(word == "endsolid");
  return facets;
}

// The stated normal against the one of the vertex order (right-hand rule): 1 when they agree.
double right_hand_normal(const Facet& f) {
  double a[3], b[3];
  for (int k = 0; k < 3; ++k) {
    a[k] = f.v[1][k] - f.v[0][k];
    b[k] = f.v[2][k] - f.v[0][k];
  }
  const double c[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                       a[0] * b[1] - a[1] * b[0]};
  return (c[0] * f.n[0] + c[1] * f.n[1] + c[2] * f.n[2]) / std::hypot(c[0], c[1], c[2]);
}

// Edges keyed by their rounded end points (either order), with how many facets use each.
std::map<std::string, int> edge_uses(const std::vector<Facet>& facets) {
  std::map<std::string, int> uses;
  auto key = [](const double* a) {
    char b[96];
    std::snprintf(b, sizeof b, "%.9f,%.9f,%.9f", a[0], a[1], a[2]);
    return std::string(b);
  };
  for (const Facet& f : facets)
    for (int e = 0; e < 3; ++e) {
      std::string a = key(f.v[e]), b = key(f.v[(e + 1) % 3]);
      if (b < a) std::swap(a, b);
      ++uses[a + "|" + b];
    }
  return uses;
}

// The fewest segments whose sagitta R (1 - cos(pi/N)) is below 1 % of the particle radius.
int segments_for(double drum_r, double particle_r) {
  int n = 3;
  while (drum_r * (1.0 - std::cos(M_PI / n)) >= 0.01 * particle_r) ++n;
  return n;
}

fs::path write_scene(const std::string& name, const nlohmann::json& j) {
  const fs::path p = scratch_dir() / name;
  std::ofstream(p) << j.dump(2);
  return p;
}

}  // namespace scaleup_export_cli

using namespace scaleup_export_cli;

TEST_CASE("export liggghts: the Table 3 slice's deck carries its material, step and drum",
          "[export]") {
  const fs::path dir = scratch_dir() / "slice";
  const Run r = run_scaleup({"export", "liggghts", slice, "--out", dir.string()});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  REQUIRE(fs::exists(dir / "in.drum"));
  REQUIRE(fs::exists(dir / "drum.stl"));
  for (const auto& entry : fs::directory_iterator(dir))  // written through temporaries, renamed
    CHECK(entry.path().filename().string().find(".tmp.") == std::string::npos);
  const std::string deck = slurp(dir / "in.drum");
  CHECK_THAT(
      deck,
      Catch::Contains("\npair_style gran model hertz tangential history rolling_friction cdt") &&
          Catch::Contains("\natom_style granular") && Catch::Contains("\nunits si") &&
          Catch::Contains("\nboundary f f p") &&
          Catch::Contains("mesh/surface file drum.stl type 2") &&
          Catch::Contains("wall/gran model hertz tangential history rolling_friction cdt"));

  // Table 1 (errata): G = 2e6 Pa, nu = 0.25, e = 0.5, mu_s = 0.8, mu_r = 0.1; the wall defaults to
  // it.
  const double g = 2e6, nu = 0.25, e = 0.5, mu_s = 0.8, mu_r = 0.1;
  const double youngs = 2.0 * g * (1.0 + nu);  // 5e6 Pa
  const std::vector<double> modulus =
      numbers_after(deck, "fix m1 all property/global youngsModulus peratomtype");
  REQUIRE(modulus.size() == 2);
  CHECK(modulus[0] == Approx(youngs).epsilon(1e-9));
  CHECK(modulus[1] == Approx(youngs).epsilon(1e-9));
  CHECK(numbers_after(deck, "fix m2 all property/global poissonsRatio peratomtype") ==
        std::vector<double>{nu, nu});
  const std::string pair = " peratomtypepair 2";
  CHECK(numbers_after(deck,
                      "fix m_coefficientRestitution all property/global coefficientRestitution" +
                          pair) == std::vector<double>{e, e, e, e});
  CHECK(numbers_after(deck, "fix m_coefficientFriction all property/global coefficientFriction" +
                                pair) == std::vector<double>{mu_s, mu_s, mu_s, mu_s});
  // cdt's torque uses R_i R_j / (R_i + R_j) = R/2 for equal spheres, type A uses R_i: 2 mu_r
  // between particles gives the same torque; the wall's arm is R_i in both.
  const std::string rolling =
      "fix m_coefficientRollingFriction all property/global coefficientRollingFriction" + pair;
  const std::vector<double> rolling_torque = numbers_after(deck, rolling);
  REQUIRE(rolling_torque.size() == 4);
  CHECK(rolling_torque[0] == Approx(2.0 * mu_r));
  CHECK(rolling_torque[1] == Approx(mu_r));

  // Rayleigh time of the 2.5 mm particles, pi R sqrt(rho/G) / (0.1631 nu + 0.8766) (dem.hpp,
  // TimeStepPlan), times the scene's rayleigh_fraction 0.2.
  const double radius = 1.25e-3, rho = 1500.0;
  const double dt = 0.2 * M_PI * radius * std::sqrt(rho / g) / (0.1631 * nu + 0.8766);
  const std::vector<double> step = numbers_after(deck, "timestep");
  REQUIRE(step.size() == 1);
  CHECK(step[0] == Approx(dt).epsilon(1e-8));
  CHECK(numbers_after(deck, "fix gravi all gravity") == std::vector<double>{9.81, 0, -1, 0});
  const double period_s = 60.0 / 12.7;  // 12.7 rpm
  const std::vector<double> spin =
      numbers_after(deck, "fix spin all move/mesh mesh drum rotate origin 0 0 0 axis 0 0 1 period");
  REQUIRE(spin.size() == 1);
  CHECK(spin[0] == Approx(period_s).epsilon(1e-9));
  CHECK_THAT(deck, Catch::Contains("particles_in_region 8000 region fill"));
  // run.settle 1 s at rest, then run.revolutions 2 (split to dump the last revolution only).
  const std::vector<long> runs = run_lengths(deck);
  REQUIRE(runs.size() == 3);
  CHECK(runs[0] == static_cast<long>(1.0 / dt));
  CHECK(runs[1] + runs[2] == std::lround(2.0 * period_s / dt));
  CHECK(runs[2] == std::lround(period_s / dt));

  // The mesh: every vertex on the 5 cm radius, 0 <= z <= 4 cm, unit normals pointing inward, and
  // the segments the fewest whose facets stay within 1 % of the particle radius of the cylinder.
  const double drum_r = 0.05, length = 0.04;
  const std::vector<Facet> facets = read_stl(dir / "drum.stl");
  const int n = segments_for(drum_r, radius);
  CHECK(n == 141);  // R/r = 40: about pi sqrt(50 R / r)
  REQUIRE(!facets.empty());
  CHECK(facets.size() % (2 * n) == 0);
  CHECK_THAT(r.out, Catch::Contains(std::to_string(facets.size()) + " facets"));
  std::set<long> angles;
  double closest_m = drum_r;
  for (const Facet& f : facets) {
    CHECK(std::hypot(f.n[0], f.n[1], f.n[2]) == Approx(1.0).epsilon(1e-9));
    double centre[3] = {0, 0, 0};
    for (const auto& v : f.v) {
      CHECK(std::hypot(v[0], v[1]) == Approx(drum_r).epsilon(1e-9));
      CHECK(v[2] >= -1e-12);
      CHECK(v[2] <= length + 1e-12);
      angles.insert(std::lround(std::atan2(v[1], v[0]) / (2 * M_PI) * 1e6));
      for (int k = 0; k < 3; ++k) centre[k] += v[k] / 3;
    }
    CHECK(f.n[0] * centre[0] + f.n[1] * centre[1] < 0.0);  // into the drum
    CHECK(right_hand_normal(f) == Approx(1.0).epsilon(1e-9));
    closest_m = std::min(closest_m, -(f.n[0] * f.v[0][0] + f.n[1] * f.v[0][1]));  // plane to axis
  }
  CHECK(static_cast<int>(angles.size()) == n);
  CHECK(drum_r - closest_m < 0.01 * radius);
  // A tube: inner edges are shared by two facets; only the rims at z = 0 and z = L by one.
  int rim_edges = 0;
  for (const auto& [edge, uses] : edge_uses(facets)) {
    CHECK((uses == 2 || uses == 1));
    rim_edges += uses == 1;
  }
  CHECK(rim_edges == 2 * n);

  // --rolling coefficient writes mu_r unchanged.
  const Run as_given =
      run_scaleup({"export", "liggghts", slice, "--out", (scratch_dir() / "given").string(),
                   "--rolling", "coefficient"});
  REQUIRE(as_given.exit_code == 0);
  CHECK(numbers_after(slurp(scratch_dir() / "given" / "in.drum"), rolling) ==
        std::vector<double>{mu_r, mu_r, mu_r, mu_r});
}

TEST_CASE("export liggghts: end walls close the mesh; the benchmark deck times N steps twice",
          "[export]") {
  nlohmann::json scene = nlohmann::json::parse(slurp(slice));
  scene["drum"]["axial_boundary"] = "walls";
  scene["wall"] = {{"shear_modulus", "4e6 Pa"},
                   {"poisson_ratio", 0.3},
                   {"restitution", 0.6},
                   {"static_friction", 0.5},
                   {"rolling_friction", 0.05}};
  const fs::path dir = scratch_dir() / "walls";
  const Run r = run_scaleup(
      {"export", "liggghts", write_scene("walls.json", scene).string(), "--out", dir.string()});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const std::string deck = slurp(dir / "in.drum");
  CHECK_THAT(deck, Catch::Contains("\nboundary f f f"));
  // Particle type 1, wall type 2: E = 2 G (1 + nu) each; pairs with the wall take the wall's
  // values.
  const std::vector<double> modulus =
      numbers_after(deck, "fix m1 all property/global youngsModulus peratomtype");
  REQUIRE(modulus.size() == 2);
  CHECK(modulus[0] == Approx(2.0 * 2e6 * 1.25).epsilon(1e-9));
  CHECK(modulus[1] == Approx(2.0 * 4e6 * 1.3).epsilon(1e-9));
  CHECK(numbers_after(deck,
                      "fix m_coefficientRestitution all property/global coefficientRestitution "
                      "peratomtypepair 2") == std::vector<double>{0.5, 0.6, 0.6, 0.6});
  CHECK(numbers_after(
            deck,
            "fix m_coefficientRollingFriction all property/global coefficientRollingFriction "
            "peratomtypepair 2") == std::vector<double>{0.2, 0.05, 0.05, 0.05});
  const std::vector<Facet> facets = read_stl(dir / "drum.stl");
  for (const Facet& f : facets) {
    CHECK(std::hypot(f.n[0], f.n[1], f.n[2]) == Approx(1.0).epsilon(1e-9));
    CHECK(right_hand_normal(f) == Approx(1.0).epsilon(1e-9));
    for (const auto& v : f.v) {
      const bool on_rim = std::abs(std::hypot(v[0], v[1]) - 0.05) < 1e-9;
      const bool on_axis =
          std::hypot(v[0], v[1]) < 1e-12 && (v[2] == 0.0 || std::abs(v[2] - 0.04) < 1e-12);
      CHECK((on_rim || on_axis));
    }
  }
  for (const auto& [edge, uses] : edge_uses(facets)) CHECK(uses == 2);  // closed: every edge twice

  const fs::path bench = scratch_dir() / "bench";
  REQUIRE(run_scaleup({"export", "liggghts", slice, "--out", bench.string(), "--settle", "0.5 s",
                       "--bench-steps", "4000"})
              .exit_code == 0);
  const std::string timed = slurp(bench / "in.drum");
  const std::vector<long> runs = run_lengths(timed);
  const double dt = numbers_after(timed, "timestep").at(0);
  REQUIRE(runs.size() == 4);
  CHECK(runs[0] == static_cast<long>(0.5 / dt));
  CHECK(runs[1] == std::lround(0.3 / dt));  // as bench_slice: 0.3 s to start the bed rolling
  CHECK(runs[2] == 4000);
  CHECK(runs[3] == 4000);
  CHECK(timed.find("\ndump ") == std::string::npos);
}

TEST_CASE("export liggghts: bad input exits 2 with one line naming the key, writing nothing",
          "[export]") {
  nlohmann::json scene = nlohmann::json::parse(slurp(slice));
  scene["material"]["restitution"] = 1.5;
  const std::string bad_scene = write_scene("bad.json", scene).string();
  struct Case {
    std::vector<std::string> args;
    std::string names;
  };
  const fs::path dir = scratch_dir() / "refused";
  const std::vector<Case> cases = {
      {{bad_scene, "--out", dir.string()}, "material.restitution"},
      {{slice}, "--out"},
      {{}, "SCENE.json"},
      {{slice, "--out", dir.string(), "--settle", "0.5"}, "--settle"},
      {{slice, "--out", dir.string(), "--revolutions", "-1"}, "--revolutions"},
      {{slice, "--out", dir.string(), "--rolling", "both"}, "--rolling"},
      {{slice, "--out", dir.string(), "--dump-every", "3"}, "--dump-every"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args{"export", "liggghts"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const Run r = run_scaleup(args);
    INFO(r.err);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Catch::StartsWith("scaleup: error: ") && Catch::Contains(c.names));
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  }
  CHECK_FALSE(fs::exists(dir / "in.drum"));
}

namespace scaleup_export_cli {

TEST_CASE("export liggghts: a cdt scene keeps its mu_r; --rolling torque is refused for it",
          "[export]") {
  nlohmann::json scene = nlohmann::json::parse(slurp(slice));
  scene["rolling_model"] = "cdt";
  const double mu_r = scene["material"]["rolling_friction"].get<double>();
  const std::string cdt_scene = write_scene("cdt.json", scene).string();
  const fs::path dir = scratch_dir() / "cdt";
  const Run r = run_scaleup({"export", "liggghts", cdt_scene, "--out", dir.string()});
  REQUIRE(r.exit_code == 0);
  const std::string deck = slurp(dir / "in.drum");
  // The same model on both sides: LIGGGHTS gets the scene's coefficient unchanged.
  CHECK(numbers_after(deck, "fix m_coefficientRollingFriction all property/global "
                            "coefficientRollingFriction peratomtypepair 2") ==
        std::vector<double>{mu_r, mu_r, mu_r, mu_r});
  CHECK_THAT(deck, Catch::Contains("rolling_model cdt"));
  const Run refused = run_scaleup({"export", "liggghts", cdt_scene, "--out",
                                   (scratch_dir() / "cdt_refused").string(), "--rolling", "torque"});
  CHECK(refused.exit_code == 2);
  CHECK_THAT(refused.err, Catch::Contains("--rolling"));
}

TEST_CASE("export liggghts: an epsd2 scene writes rolling_friction epsd2 and keeps its mu_r",
          "[export][epsd2]") {
  nlohmann::json scene = nlohmann::json::parse(slurp(slice));
  scene["rolling_model"] = "epsd2";
  const double mu_r = scene["material"]["rolling_friction"].get<double>();
  const fs::path dir = scratch_dir() / "epsd2";
  const Run r = run_scaleup({"export", "liggghts", write_scene("epsd2.json", scene).string(), "--out",
                             dir.string()});
  REQUIRE(r.exit_code == 0);
  const std::string deck = slurp(dir / "in.drum");
  // Pairs and walls both run LIGGGHTS' epsd2, none cdt.
  CHECK_THAT(deck, Catch::Contains("pair_style gran model hertz tangential history rolling_friction epsd2"));
  CHECK_THAT(deck, Catch::Contains("wall/gran model hertz tangential history rolling_friction epsd2"));
  CHECK_THAT(deck, !Catch::Contains("rolling_friction cdt"));
  CHECK(numbers_after(deck, "fix m_coefficientRollingFriction all property/global "
                            "coefficientRollingFriction peratomtypepair 2") ==
        std::vector<double>{mu_r, mu_r, mu_r, mu_r});
}

TEST_CASE("export liggghts: a no-tension scene clamps with limitForce, at the restitution of its damping",
          "[export]") {
  nlohmann::json scene = nlohmann::json::parse(slurp(slice));
  const double e = scene["material"]["restitution"].get<double>();
  const fs::path plain = scratch_dir() / "edem";
  REQUIRE(run_scaleup({"export", "liggghts", slice, "--out", plain.string()}).exit_code == 0);
  // The header names limitForce for either model; neither command of an EDEM deck carries it.
  const std::string plain_deck = slurp(plain / "in.drum");
  CHECK_THAT(plain_deck, !Catch::Contains("cdt limitForce on"));
  CHECK_THAT(plain_deck, !Catch::Contains("meshes drum limitForce on"));

  scene["normal_model"] = "hertz_no_tension";
  const fs::path dir = scratch_dir() / "no_tension";
  const Run r = run_scaleup({"export", "liggghts", write_scene("no_tension.json", scene).string(), "--out",
                             dir.string()});
  REQUIRE(r.exit_code == 0);
  const std::string deck = slurp(dir / "in.drum");
  CHECK_THAT(deck, Catch::Contains("pair_style gran model hertz tangential history rolling_friction cdt limitForce on"));
  CHECK_THAT(deck, Catch::Contains("meshes drum limitForce on"));
  // The clamp keeps EDEM's damping of the e it is given, so the deck gives less than e: the
  // re-solved damping at e = 0.5 is 18 % above EDEM's, which e' = 0.436 has.
  const std::vector<double> given = numbers_after(
      deck, "fix m_coefficientRestitution all property/global coefficientRestitution peratomtypepair 2");
  REQUIRE(given.size() == 4);
  for (double ep : given) CHECK(ep == Approx(0.4363).margin(5e-4));
  CHECK(e == 0.5);
  CHECK_THAT(r.err, Catch::Contains("normal_model hertz_no_tension"));

  // At e = 0.1 the re-solved damping (2.27) is past what EDEM's form gives at any e (2 sqrt(5/6)
  // = 1.83): no deck can run it, and the export says so, writing nothing.
  scene["material"]["restitution"] = 0.1;
  scene["time_step"] = {{"rayleigh_fraction", 0.05}};
  const fs::path refused_dir = scratch_dir() / "no_tension_refused";
  const Run refused = run_scaleup({"export", "liggghts", write_scene("no_tension_low_e.json", scene).string(),
                                   "--out", refused_dir.string()});
  CHECK(refused.exit_code == 2);
  CHECK(refused.out.empty());
  CHECK_THAT(refused.err, Catch::Contains("material.restitution = 0.1"));
  CHECK(!fs::exists(refused_dir / "in.drum"));
}

}  // namespace scaleup_export_cli
