// The Verlet list (lib/dem/src/neighbours.cpp) against a brute-force search over all pairs: the
// same pairs and images, rows in the order the passes rely on, the transposed rows, the contact
// history carried across a rebuild, and every contact listed until the next rebuild is due. Then
// the history through a renumbering (each_pair_array's roles: springs flip, flags are kept) and
// the rolling springs kept only by a scene that uses them.
#include "../../lib/dem/src/neighbours.hpp"  // lib/dem internals
#include "../../lib/dem/src/simulation_impl.hpp"
#include "scenes.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <random>
#include <set>
#include <tuple>
#include <vector>

using namespace scaleup::dem;

namespace {

// Spheres of radius r (+- spread) at random in a box 2 cm x 2 cm x `length` inside a drum of
// radius 0.05 m, at a solid fraction of about 0.4 for r = 1 mm: many in contact, many listed.
Particles cloud(double r, double spread, double length, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::size_t n = static_cast<std::size_t>(40000.0 * length);
  Particles p;
  p.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    p.x[i] = Vec3(-0.01 + 0.02 * u(rng), -0.03 + 0.02 * u(rng), length * u(rng));
    p.radius[i] = r * (1.0 + spread * (2.0 * u(rng) - 1.0));
    p.set_mass(i, 1.0);
  }
  return p;
}

using Pair = std::tuple<int, int, int>;  // i < j, image of j

std::set<Pair> brute_force(const Particles& p, double skin, double length, bool periodic) {
  std::set<Pair> out;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j)
      for (int s = periodic ? -1 : 0; s <= (periodic ? 1 : 0); ++s) {
        Vec3 d = p.x[i] - p.x[j];
        d.z() -= s * length;
        const double reach = p.radius[i] + p.radius[j] + skin;
        if (d.squaredNorm() < reach * reach) out.insert({static_cast<int>(i), static_cast<int>(j), s});
      }
  return out;
}

std::set<Pair> listed(const NeighbourList& nl) {
  std::set<Pair> out;
  for (std::size_t k = 0; k < nl.pairs(); ++k) out.insert({nl.row[k], nl.partner[k], nl.image[k]});
  return out;
}

}  // namespace

TEST_CASE("the neighbour list holds exactly the pairs within reach of a brute-force search",
          "[dem][neighbours]") {
  std::mt19937_64 rng(7);
  // Periodic slices long enough for a z grid and too short for one (all images tried), walls;
  // one size and sizes spread by +-40 % (the cells follow the largest).
  struct Case {
    bool periodic;
    double length, spread;
  };
  for (const Case& c : {Case{true, 0.02, 0.0}, Case{true, 0.009, 0.4}, Case{false, 0.02, 0.4}}) {
    const double r = 1e-3, skin = 0.3e-3;
    Particles p = cloud(r, c.spread, c.length, rng);
    const Domain domain{0.05, c.length, c.periodic};
    NeighbourList nl(domain, 2.0 * r * (1.0 + c.spread), skin);
    nl.rebuild(p);
    INFO("periodic " << c.periodic << ", length " << c.length << ", spread " << c.spread << ": " << nl.pairs()
                     << " pairs");
    const std::set<Pair> expected = brute_force(p, skin, c.length, c.periodic);
    CHECK(nl.pairs() > 500);
    CHECK(nl.pairs() == expected.size());  // no pair twice
    CHECK(listed(nl) == expected);
    // Rows: row_start brackets row i's pairs, partners ascending (the history merge needs it).
    bool rows_ok = nl.row_start.front() == 0 && nl.row_start.back() == static_cast<int>(nl.pairs());
    for (std::size_t i = 0; i < p.size(); ++i)
      for (int k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k)
        rows_ok = rows_ok && nl.row[k] == static_cast<int>(i) && (k == nl.row_start[i] || nl.partner[k - 1] < nl.partner[k]);
    CHECK(rows_ok);
    // Transposed rows: j's incoming pairs, each once, in pair order.
    bool transposed_ok = nl.in_start.back() == static_cast<int>(nl.pairs());
    std::vector<int> seen(nl.pairs(), 0);
    for (std::size_t j = 0; j < p.size(); ++j)
      for (int q = nl.in_start[j]; q < nl.in_start[j + 1]; ++q) {
        const int k = nl.in_pair[q];
        ++seen[k];
        transposed_ok = transposed_ok && nl.partner[k] == static_cast<int>(j) && (q == nl.in_start[j] || nl.in_pair[q - 1] < k);
      }
    for (int s : seen) transposed_ok = transposed_ok && s == 1;
    CHECK(transposed_ok);
  }
}

TEST_CASE("every contact is listed until a particle has moved half the skin, and history is carried",
          "[dem][neighbours]") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double r = 1e-3, skin = 0.3e-3, length = 0.02;
  Particles p = cloud(r, 0.3, length, rng);
  NeighbourList nl(Domain{0.05, length, true}, 2.6e-3, skin);
  nl.rebuild(p);
  const Particles built = p;
  // Give each pair in contact a spring that names it, as a force pass would leave it.
  std::map<std::pair<int, int>, Vec3> springs;
  for (std::size_t k = 0; k < nl.pairs(); ++k) {
    Vec3 d = p.x[nl.row[k]] - p.x[nl.partner[k]];
    d.z() -= nl.image[k] * length;
    if (d.norm() < p.radius[nl.row[k]] + p.radius[nl.partner[k]]) {
      nl.touching[k] = 1;
      nl.shear[k] = Vec3(nl.row[k], nl.partner[k], 1.0) * 1e-9;
      springs[{nl.row[k], nl.partner[k]}] = nl.shear[k];
    }
  }
  REQUIRE(springs.size() > 200);
  // Every particle moves just under half the skin, in a random direction.
  for (std::size_t i = 0; i < p.size(); ++i) {
    Vec3 step(u(rng), u(rng), u(rng));
    p.x[i] += 0.499 * skin * step.normalized();
  }
  CHECK_FALSE(nl.needs_rebuild(p));
  const std::set<Pair> held = listed(nl);
  std::size_t missed = 0, contacts = 0;
  for (const Pair& c : brute_force(p, 0.0, length, true)) {
    ++contacts;
    missed += !held.count(c);
  }
  INFO(contacts << " contacts after the move");
  CHECK(contacts > 200);
  CHECK(missed == 0);
  // One particle further than half the skin: a rebuild is due.
  Particles further = p;
  further.x[0] = built.x[0] + Vec3(0.6 * skin, 0.0, 0.0);
  CHECK(nl.needs_rebuild(further));
  // The rebuilt list (everything within a skin of its start, so every spring's pair is in it)
  // keeps each spring at its pair, and no other.
  nl.rebuild(p);
  CHECK(listed(nl) == brute_force(p, skin, length, true));
  std::size_t carried = 0, wrong = 0;
  for (std::size_t k = 0; k < nl.pairs(); ++k) {
    const auto it = springs.find({nl.row[k], nl.partner[k]});
    if (it == springs.end()) {
      wrong += nl.shear[k] != Vec3::Zero() || nl.touching[k] != 0;
    } else {
      ++carried;
      wrong += nl.shear[k] != it->second || nl.touching[k] != 1;
    }
  }
  CHECK(carried == springs.size());
  CHECK(wrong == 0);
}

namespace {

// Three spheres in a row along x: 0-1 and 1-2 touch, 0-2 is listed (within the skin) but apart;
// each pair's springs are set to values that name it, as a force pass would leave them.
struct Row3 {
  Particles p;
  NeighbourList nl{Domain{0.05, 0.01, false}, 2e-3, 2e-3, true};
};
Row3 three_in_a_row() {
  Row3 s;
  s.p.resize(3);
  for (int i = 0; i < 3; ++i) {
    s.p.x[i] = Vec3(1.9e-3 * i, 0.0, 0.005);
    s.p.radius[i] = 1e-3;
    s.p.set_mass(i, 1.0);
  }
  s.nl.rebuild(s.p);
  for (std::size_t k = 0; k < s.nl.pairs(); ++k) {
    const int i = s.nl.row[k], j = s.nl.partner[k];
    s.nl.touching[k] = j == i + 1;
    s.nl.shear[k] = 1e-6 * Vec3(i + 1, j + 1, 3.0);
    s.nl.rolling_spring[k] = 1e-7 * Vec3(5.0, i + 1, j + 1);
  }
  return s;
}

// Where pair (i, j) of the list sits, or -1.
int pair_at(const NeighbourList& nl, int i, int j) {
  for (int k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k)
    if (nl.partner[k] == j) return k;
  return -1;
}

}  // namespace

TEST_CASE("renumbering keeps the touching pairs' history, their springs flipped where i and j trade places",
          "[dem][neighbours][renumber]") {
  const Row3 before = three_in_a_row();
  REQUIRE(before.nl.pairs() == 3);
  const int k01 = pair_at(before.nl, 0, 1), k12 = pair_at(before.nl, 1, 2);
  REQUIRE(k01 >= 0);
  REQUIRE(k12 >= 0);

  SECTION("the same numbering: the same springs, the pair not touching dropped") {
    Row3 s = before;
    s.nl.renumber({0, 1, 2});
    REQUIRE(s.nl.pairs() == 2);
    CHECK(s.nl.row_start == std::vector<int>{0, 1, 2, 2});
    CHECK(s.nl.partner == std::vector<int>{1, 2});
    CHECK(s.nl.shear[0] == before.nl.shear[k01]);
    CHECK(s.nl.rolling_spring[1] == before.nl.rolling_spring[k12]);
    CHECK(s.nl.touching == std::vector<std::uint8_t>{1, 1});
  }
  SECTION("reversed: old pair (1, 2) is new (0, 1), seen from its other particle") {
    Row3 s = before;
    const std::vector<int> order{2, 1, 0};  // new particle k is old order[k]
    s.nl.renumber(order);
    REQUIRE(s.nl.pairs() == 2);
    CHECK(s.nl.row_start == std::vector<int>{0, 1, 2, 2});
    CHECK(s.nl.partner == std::vector<int>{1, 2});
    CHECK(s.nl.shear[0] == Vec3(-before.nl.shear[k12]));
    CHECK(s.nl.shear[1] == Vec3(-before.nl.shear[k01]));
    CHECK(s.nl.rolling_spring[0] == Vec3(-before.nl.rolling_spring[k12]));
    CHECK(s.nl.rolling_spring[1] == Vec3(-before.nl.rolling_spring[k01]));
    CHECK(s.nl.touching == std::vector<std::uint8_t>{1, 1});
    // The next rebuild, of the particles in the new numbering, carries that history to its pairs.
    Particles p = s.p;
    for (std::size_t k = 0; k < order.size(); ++k) p.x[k] = s.p.x[order[k]];
    s.nl.rebuild(p);
    REQUIRE(s.nl.pairs() == 3);
    const int a = pair_at(s.nl, 0, 1), b = pair_at(s.nl, 1, 2), apart = pair_at(s.nl, 0, 2);
    REQUIRE(a >= 0);
    REQUIRE(b >= 0);
    REQUIRE(apart >= 0);
    CHECK(s.nl.shear[a] == Vec3(-before.nl.shear[k12]));
    CHECK(s.nl.rolling_spring[b] == Vec3(-before.nl.rolling_spring[k01]));
    CHECK(s.nl.touching[a] == 1);
    CHECK(s.nl.touching[apart] == 0);
    CHECK(s.nl.shear[apart] == Vec3::Zero());
    CHECK(s.nl.rolling_spring[apart] == Vec3::Zero());
  }
}

TEST_CASE("a scene that does not roll by epsd2 keeps no rolling springs", "[dem][neighbours][epsd2]") {
  for (RollingModel model : {RollingModel::epsd_type_a, RollingModel::cdt, RollingModel::epsd2}) {
    INFO("model " << static_cast<int>(model));
    Scene scene = testing::dense_bed();
    scene.axial_boundary = AxialBoundary::walls;  // end walls too
    scene.rolling_model = model;
    Simulation::Impl s(scene, fill_drum(scene));
    s.run(200);
    REQUIRE(s.neighbours.pairs() > 0);
    const bool epsd2 = model == RollingModel::epsd2;
    CHECK(s.neighbours.rolling_spring.size() == (epsd2 ? s.neighbours.pairs() : 0));
    CHECK(s.wall_rolling_spring.size() == (epsd2 ? s.p.size() : 0));
    CHECK(s.end_rolling_spring.size() == (epsd2 ? s.p.size() : 0));
  }
}
