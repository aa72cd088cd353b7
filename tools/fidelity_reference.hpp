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

// A stored reference: its runs and the filling seed of each replicate (replicate k of both scales
// used seeds[k]). A reference made in one bench has the seeds first_seed + k; one extended by a
// second bench (bench/fidelity_reference.sh --add) has those seeds and the added runs' own.
struct StoredReference {
  ReferenceRuns runs;
  std::vector<long> seeds;
};

// What a stored reference must have been made from to stand for the bench's own: the lab case as
// parsed, the plant scale, the reference fidelity, the model settings and the first seed. Equal
// JSON, key by key.
nlohmann::json reference_identity(const nlohmann::json& lab_input, double scale,
                                  const nlohmann::json& fidelity, const nlohmann::json& dem,
                                  long first_seed);

// The file `bench fidelity` writes as DIR/reference.json: {"source", "identity", "made_by",
// "replicate_seeds", "runs": {"lab": [...], "plant": [...]}}, each run its curve, spray end, wall
// time and work.
nlohmann::json stored_reference_json(const StoredReference& reference,
                                     const nlohmann::json& identity, const nlohmann::json& made_by);

// Reads such a file. InputError naming the file and the key for anything it cannot use: another
// identity than `identity` (naming the first key that differs), fewer than two replicates at a
// scale or not as many at both, seeds repeated or not one per replicate, a curve that is not
// finite and increasing, a negative or non-finite time or count. Without "replicate_seeds"
// replicate k has first_seed + k.
StoredReference read_stored_reference(const std::string& path, const nlohmann::json& identity);

// The knob rows of an earlier bench's fidelity.json, to be judged again against another reference
// without rerunning them (`--rejudge`): for each row that is not the reference, its setting (the
// one of `settings` with the same knob and fidelity, with the row's label and number of seeds)
// and its runs at each scale as the analysis takes them (the mean curve of its seeds from the
// window on, the wall time and work per run). The file's lab case, scale, reference fidelity and
// model settings must be `identity`'s, and the seeds its knob runs used `knob_seeds`: a knob run
// that shared a replicate's seed would not be independent of it. InputError naming the file and
// key.
struct StoredKnobRow {
  KnobSetting setting;
  std::array<ScaleRun, 2> runs;
};
// revolutions_per_s: each scale's drum speed, which gives a curve its times where a file from
// before curves kept them (the analysis compares revolutions only).
std::vector<StoredKnobRow> read_stored_knob_rows(const std::string& path,
                                                 const nlohmann::json& identity,
                                                 const std::vector<KnobSetting>& settings,
                                                 const std::vector<long>& knob_seeds,
                                                 std::array<double, 2> revolutions_per_s);

}  // namespace scaleup::cli
