// The rolling models, one row each: the scene's name for it, the term the force pass compiles in
// for it, and what a LIGGGHTS deck runs for it. The scene reader (scene.cpp), the force pass's
// dispatch (forces.cpp), the integrator's type A moment (simulation.cpp) and, through
// scaleup/rolling_model_names.hpp, the LIGGGHTS export (tools/liggghts_deck*.cpp) all read this
// table, so that a model is added as one row (and its kernel in contact_law.hpp).
#pragma once

#include "contact_law.hpp"
#include "scaleup/dem.hpp"
#include "scaleup/rolling_model_names.hpp"

#include <cstddef>

namespace scaleup::dem {

struct RollingModelRow {
  RollingModel model;
  Roll term;  // what the pass compiles in when mu_r > 0 (or the skip is off)
  RollingModelNames names;
};

inline constexpr RollingModelRow rolling_models[] = {
    // EDEM's type A has no LIGGGHTS counterpart: a deck approximates it by cdt.
    {RollingModel::epsd_type_a, Roll::type_a, {"epsd_type_a", "cdt", false}},
    {RollingModel::cdt, Roll::cdt, {"cdt", "cdt", true}},
    {RollingModel::epsd2, Roll::epsd2, {"epsd2", "epsd2", true}},
};

constexpr const RollingModelRow& rolling_model_row(RollingModel m) {
  for (const RollingModelRow& row : rolling_models)
    if (row.model == m) return row;
  return rolling_models[0];  // unreachable: every enumerator has its row (checked below)
}

constexpr bool every_model_has_its_row() {
  for (std::size_t k = 0; k < std::size(rolling_models); ++k)
    if (rolling_models[k].model != static_cast<RollingModel>(k)) return false;
  return std::size(rolling_models) == static_cast<std::size_t>(RollingModel::epsd2) + 1;
}
static_assert(every_model_has_its_row(), "one row per RollingModel, in the enum's order");

}  // namespace scaleup::dem
