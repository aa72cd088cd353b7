// The reference of `scaleup bench fidelity` stored as data (issue 17): a reference that resolves
// 0.02 in RSD costs too much to rerun with every bench (D/d 30 and 60, about 40 minutes here), so
// its replicate runs are written once, with what made them, and read back by `--reference FILE`.
#pragma once

#include "fidelity_bench.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <string>
#include <vector>

namespace scaleup::cli {

// The replicates of each scale: runs[s][k] is replicate k of scale s (0 lab, 1 plant).
using ReferenceRuns = std::array<std::vector<ScaleRun>, 2>;

// What a stored reference must have been made from to stand for the bench's own: the lab case as
// parsed, the plant scale, the reference fidelity, the model settings and the first seed. Equal
// JSON, key by key.
nlohmann::json reference_identity(const nlohmann::json& lab_input, double scale,
                                  const nlohmann::json& fidelity, const nlohmann::json& dem,
                                  long first_seed);

// The file `bench fidelity` writes as DIR/reference.json: {"source", "identity", "made_by", "runs":
// {"lab": [...], "plant": [...]}}, each run its curve, spray end, wall time and work.
nlohmann::json stored_reference_json(const ReferenceRuns& runs, const nlohmann::json& identity,
                                     const nlohmann::json& made_by);

// Reads such a file. InputError naming the file and the key for anything it cannot use: another
// identity than `identity` (naming the first key that differs), fewer than two replicates at a
// scale, a curve that is not finite and increasing, a negative or non-finite time or count.
ReferenceRuns read_stored_reference(const std::string& path, const nlohmann::json& identity);

}  // namespace scaleup::cli
