// What a rolling model (Scene::rolling_model) is called: in a scene file and in a LIGGGHTS deck.
// The names are rows of the library's one table of rolling models (lib/dem/src/rolling_models.hpp);
// apart from dem.hpp so that a model added there rebuilds only what reads its names.
#pragma once

#include "scaleup/dem.hpp"

#include <string_view>

namespace scaleup::dem {

struct RollingModelNames {
  std::string_view scene_key;  // the value of the scene key "rolling_model"
  std::string_view liggghts;   // LIGGGHTS' `rolling_friction` model a deck runs for it
  bool liggghts_runs_it;       // LIGGGHTS has this very model (else the deck approximates it)
};

RollingModelNames rolling_model_names(RollingModel model);

}  // namespace scaleup::dem
