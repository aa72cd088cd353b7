// One material reader (lib/dem read_material) for a scene file's "material" and "wall" and for a
// lab case's "dem.particle" and "dem.wall": one set of bounds, so a value one input accepts the
// other cannot refuse. Bounds: an isotropic solid's Poisson ratio lies in (-1, 0.5) (Landau &
// Lifshitz, Theory of Elasticity, Sec. 5); a restitution in (0, 1].
#include "scaleup/dem.hpp"
#include "scaleup/scaling.hpp"

#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

using scaleup::InputObject;
using namespace scaleup::dem;
using Catch::Contains;
using nlohmann::json;

namespace {

const json full = {{"shear_modulus", "2e6 Pa"}, {"poisson_ratio", 0.25}, {"restitution", 0.5},
                   {"static_friction", 0.8}};

Material read(const json& j, MaterialKeys keys, const Material& defaults = {}) {
  return read_material(InputObject(j, "dem.wall"), defaults, keys, false);
}

}  // namespace

TEST_CASE("a lab case's dem block changes only the keys it gives", "[dem][scene][material]") {
  Material defaults;
  defaults.rolling_friction = 0.3;
  const Material same = read(json::object(), MaterialKeys::missing_from_defaults, defaults);
  CHECK(same.shear_modulus_pa == defaults.shear_modulus_pa);
  CHECK(same.rolling_friction == 0.3);
  const Material softer = read({{"shear_modulus", "1 MPa"}}, MaterialKeys::missing_from_defaults);
  CHECK(softer.shear_modulus_pa == Approx(1e6));
  CHECK(softer.restitution == Material{}.restitution);
}

TEST_CASE("a scene file gives every key but rolling friction", "[dem][scene][material]") {
  CHECK_THROWS_WITH(read({{"poisson_ratio", 0.25}}, MaterialKeys::all_required),
                    Contains("dem.wall.shear_modulus"));
  CHECK(read(full, MaterialKeys::all_required).rolling_friction == 0.0);
}

TEST_CASE("both readers hold a material to the same bounds", "[dem][scene][material][errors]") {
  for (const MaterialKeys keys : {MaterialKeys::all_required, MaterialKeys::missing_from_defaults}) {
    auto with = [&](const char* key, json value) {
      json j = full;
      j[key] = std::move(value);
      return j;
    };
    CHECK(read(with("poisson_ratio", -0.3), keys).poisson_ratio == -0.3);
    CHECK(read(with("restitution", 1.0), keys).restitution == 1.0);
    CHECK_THROWS_WITH(read(with("poisson_ratio", 0.5), keys), Contains("dem.wall.poisson_ratio"));
    CHECK_THROWS_WITH(read(with("poisson_ratio", -1.0), keys), Contains("(-1, 0.5)"));
    CHECK_THROWS_WITH(read(with("restitution", 0.0), keys), Contains("dem.wall.restitution"));
    CHECK_THROWS_WITH(read(with("restitution", 1.01), keys), Contains("(0, 1]"));
    CHECK_THROWS_WITH(read(with("static_friction", -0.1), keys), Contains("dem.wall.static_friction"));
    CHECK_THROWS_WITH(read(with("restitutoin", 0.5), keys), Contains("dem.wall.restitutoin"));
  }
}
