// `scaleup bench fidelity --quick` through the real executable: the structure of fidelity.json,
// the reference's own error of zero, the plot, and the refusals of bad options. The checks of one
// run's files are SECTIONs of one TEST_CASE (ctest runs each TEST_CASE in its own process, so
// the bench is run once).
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cli/cli_run.hpp"
#include "cli/svg_xml.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <string>
#include <tuple>
#include <vector>

namespace scaleup_bench_cli {

using nlohmann::json;
using namespace scaleup::testing::cli;

const std::string quick_lab = std::string(SCALEUP_DATA_DIR) + "/fidelity_quick_lab.json";

struct QuickBench {
  fs::path dir;
  Run run;
};

const QuickBench& quick_bench() {
  static const QuickBench b = [] {
    const fs::path d = fresh("bench_cli", "quick");
    // Scale 1.5, not the default 2: a plant slice of about 115 spheres instead of 271.
    const Run r = run_scaleup({"bench", "fidelity", quick_lab, "--quick", "--replicates", "2",
                               "--scale", "1.5", "--out", d.string(), "--cores", "2"});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    return QuickBench{d, r};
  }();
  return b;
}

void check_table(const QuickBench& b) {
  const json j = json::parse(slurp(b.dir / "fidelity.json"));
  for (const char* key : {"noise_floor", "rows", "pareto_front", "recommended", "reference",
                          "timings", "error_definition", "quick"})
    CHECK(j.contains(key));
  CHECK(j["quick"] == true);
  CHECK(j["noise_floor"]["replicates"] == 2);
  for (const char* s : {"lab", "plant"}) {
    CHECK(j["noise_floor"]["max_abs_drsd"][s].get<double>() >= 0);
    CHECK(j["reference"]["scenes"][s]["particles"].get<long>() >= 20);
  }
  const json& rows = j["rows"];
  REQUIRE(rows.size() == 5);  // the reference, three knob settings and verify's default
  CHECK(rows[4]["knob"] == "verify default");
  // verify judges the mean of its fillings (2 by default), so its row is the mean of as many
  // seeds; the reference row is the mean of the replicates; a knob setting is one run.
  CHECK(rows[4]["seeds"] == 2);
  CHECK(rows[0]["seeds"] == 2);
  CHECK(rows[1]["seeds"] == 1);
  CHECK_THAT(rows[4]["setting"].get<std::string>(), Catch::Contains("mean of 2 fillings"));
  for (const json& r : rows) {
    INFO(r["knob"]);
    for (const char* key : {"knob", "setting", "option", "fidelity", "wall_time_s", "speed_up",
                            "particle_steps", "max_abs_drsd", "error", "revolutions_to_rsd_0.1",
                            "d_revolutions_to_rsd_0.1", "within_noise_floor", "pareto_front",
                            "curves", "particles"})
      CHECK(r.contains(key));
    CHECK(r["wall_time_s"].get<double>() > 0);
    CHECK(r["error"].get<double>() >= 0);
    CHECK(r["curves"]["plant"]["rsd"].size() > 10);
  }
  // The reference against itself: no error, within its own floor, and on the front.
  const json& ref = rows[0];
  CHECK(ref["knob"] == "reference");
  CHECK(ref["max_abs_drsd"]["lab"].get<double>() == 0.0);
  CHECK(ref["max_abs_drsd"]["plant"].get<double>() == 0.0);
  CHECK(ref["speed_up"].get<double>() == Approx(1.0));
  CHECK(ref["within_noise_floor"] == true);
  CHECK(ref["pareto_front"] == true);
  const json& front = j["pareto_front"];
  CHECK(std::find(front.begin(), front.end(), json(0)) != front.end());
  // Softer contacts take bigger steps: less work than the reference, whatever the clock said.
  const auto soft = std::find_if(rows.begin(), rows.end(), [](const json& r) {
    return r["knob"] == "shear_modulus_scale";
  });
  REQUIRE(soft != rows.end());
  CHECK((*soft)["work_speed_up"].get<double>() > 1.5);
  CHECK(j["recommended"]["knob"].is_string());
  CHECK(j["recommended"]["rule"].get<std::string>().find("noise floor") != std::string::npos);

  // A row of k runs against the mean of n replicates is judged by the floor (one replicate
  // against the mean of the n - 1 others) times sqrt((1/k + 1/n) / (1 + 1/(n - 1))), the ratio
  // of the two differences' variances for independent runs: with n = 2, sqrt(3/4) for one run,
  // sqrt(1/2) for verify's two, and sqrt(1/4) for the reference's mean alone.
  for (const char* s : {"lab", "plant"}) {
    const double one = j["noise_floor"]["max_abs_drsd"][s].get<double>();
    CHECK(j["noise_floor"]["reference_mean_max_abs_drsd"][s].get<double>() == Approx(0.5 * one));
    CHECK(rows[1]["noise_floor"]["max_abs_drsd"][s].get<double>() == Approx(std::sqrt(0.75) * one));
    CHECK(rows[4]["noise_floor"]["max_abs_drsd"][s].get<double>() == Approx(std::sqrt(0.5) * one));
    CHECK(rows[4]["tolerance"][s].get<double>() == Approx(std::max(0.02, std::sqrt(0.5) * one)));
    CHECK(rows[4]["particle_steps_by_scale"][s].get<double>() > 0);
    // In revolutions to RSD 0.1: verify's 10 % of the reference's, or the noise where larger.
    const json& crossed = rows[0]["revolutions_to_rsd_0.1"][s];
    const json& rev_floor = rows[4]["noise_floor"]["d_revolutions_to_rsd_0.1"][s];
    if (crossed.is_number())
      CHECK(rows[4]["revolution_tolerance"][s].get<double>() ==
            Approx(std::max(0.1 * crossed.get<double>(), rev_floor.is_number() ? rev_floor.get<double>() : 0.0)));
    else
      CHECK(rows[4]["revolution_tolerance"][s].is_null());
  }

  CHECK(b.run.out.find("reference") != std::string::npos);
  CHECK(b.run.out.find("noise floor (2 replicates)") != std::string::npos);
  CHECK(b.run.out.find("recommended default for verify: ") != std::string::npos);
}

void check_plot(const QuickBench& b) {
  namespace svg = scaleup::testing::svg;
  const std::string text = slurp(b.dir / "fidelity.svg");
  const std::vector<svg::Element> doc = svg::parse(text);
  // One scatter per knob (reference, shear, Rayleigh, diameter, verify's default) and the
  // front's line.
  CHECK(svg::with(doc, "path", "curve").size() == 6);
  CHECK(svg::with(doc, "circle", "marker").size() == 5);
  CHECK(svg::with(doc, "line", "hline").size() == 2);  // one floor per scale
  CHECK(text.find("plant replicate noise floor") != std::string::npos);
  CHECK(text.find("Pareto front") != std::string::npos);
  CHECK(svg::lower(text).find("nan") == std::string::npos);
}

// The quick bench again on its own stored reference: the same floor without rerunning the
// replicates, and a knob run bit-identical to the first bench's (the same seed and scene); then
// its knob rows judged again.
void check_stored_reference(const QuickBench& b) {
  const fs::path stored = b.dir / "reference.json";
  REQUIRE(fs::exists(stored));
  const json ref = json::parse(slurp(stored));
  CHECK(ref["runs"]["lab"].size() == 2);
  CHECK(ref["runs"]["plant"].size() == 2);
  CHECK(ref["made_by"]["command"].get<std::string>().find("--replicates 2") != std::string::npos);
  CHECK(ref["identity"]["scale"] == 1.5);

  const fs::path d = fresh("bench_cli", "stored");
  const Run r = run_scaleup({"bench", "fidelity", quick_lab, "--quick", "--scale", "1.5",
                             "--reference", stored.string(), "--knobs", "verify_default",
                             "--out", d.string(), "--cores", "2"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK_FALSE(fs::exists(d / "reference.json"));  // it ran no reference to store
  const json first = json::parse(slurp(b.dir / "fidelity.json"));
  const json again = json::parse(slurp(d / "fidelity.json"));
  CHECK(again["noise_floor"] == first["noise_floor"]);
  CHECK(again["reference"]["stored_file"] == stored.string());
  REQUIRE(again["rows"].size() == 2);
  CHECK(again["rows"][1]["knob"] == "verify default");
  CHECK(again["rows"][1]["curves"] == first["rows"][4]["curves"]);
  CHECK(again["rows"][1]["max_abs_drsd"] == first["rows"][4]["max_abs_drsd"]);

  // The first bench's knob rows judged again without a run: the same rows, errors and floors.
  const fs::path rj = fresh("bench_cli", "rejudged");
  const auto rejudge = [&](const fs::path& reference, const fs::path& rows, const fs::path& out) {
    return run_scaleup({"bench", "fidelity", quick_lab, "--quick", "--scale", "1.5", "--reference",
                        reference.string(), "--rejudge", rows.string(), "--out", out.string()});
  };
  const fs::path first_rows = b.dir / "fidelity.json";
  const Run same = rejudge(stored, first_rows, rj);
  INFO(same.err);
  REQUIRE(same.exit_code == 0);
  CHECK(same.err.find("0 runs") != std::string::npos);
  const json judged = json::parse(slurp(rj / "fidelity.json"));
  CHECK(judged["noise_floor"] == first["noise_floor"]);
  REQUIRE(judged["rows"].size() == first["rows"].size());
  for (std::size_t i = 1; i < first["rows"].size(); ++i) {
    INFO(first["rows"][i]["knob"]);
    for (const char* key : {"knob", "setting", "seeds", "max_abs_drsd", "d_revolutions_to_rsd_0.1",
                            "noise_floor", "within_noise_floor", "wall_time_s", "particle_steps"})
      CHECK(judged["rows"][i][key] == first["rows"][i][key]);
  }

  // Against a reference of three replicates (the third a copy of the first under a seed of its
  // own) the floor is the three's, and the knob rows, whose seeds are 3 and 4, still fit: the
  // added replicate took seed 5.
  json three = ref;
  for (const char* s : {"lab", "plant"}) three["runs"][s].push_back(three["runs"][s][0]);
  three["replicate_seeds"] = {1, 2, 5};
  const fs::path three_file = rj / "three.json";
  std::ofstream(three_file) << three.dump();
  const Run more = rejudge(three_file, first_rows, rj);
  INFO(more.err);
  REQUIRE(more.exit_code == 0);
  const json judged3 = json::parse(slurp(rj / "fidelity.json"));
  CHECK(judged3["noise_floor"]["replicates"] == 3);
  CHECK(judged3["reference"]["seeds"]["replicates"] == json({1, 2, 5}));
  CHECK(judged3["reference"]["seeds"]["knob_runs"][0] == 3);

  // Refused, each with one line naming the key: knob rows whose seeds a replicate now has, rows
  // of another scale, a row of a fidelity this bench has no setting for.
  three["replicate_seeds"] = {1, 2, 3};
  std::ofstream(three_file) << three.dump();
  json other = first;
  other["reference"]["scale"] = 2.0;
  const fs::path other_scale = rj / "other_scale.json";
  std::ofstream(other_scale) << other.dump();
  other["reference"]["scale"] = 1.5;
  other["rows"][1]["fidelity"]["rayleigh_fraction"] = 0.123;
  const fs::path other_row = rj / "other_row.json";
  std::ofstream(other_row) << other.dump();
  for (const auto& [reference, rows, named] :
       {std::tuple{three_file, first_rows, "reference.seeds.knob_runs"},
        std::tuple{stored, other_scale, "reference.scale"},
        std::tuple{stored, other_row, "rows[1].fidelity"}}) {
    const Run r = rejudge(reference, rows, rj / "x");
    INFO(r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.out.empty());
    CHECK(r.err.find(named) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  }
  CHECK_FALSE(fs::exists(rj / "x" / "fidelity.json"));
}

void check_bad_stored_reference(const QuickBench& b) {
  const json good = json::parse(slurp(b.dir / "reference.json"));
  const fs::path d = fresh("bench_cli", "bad_stored");
  fs::create_directories(d);
  struct Bad {
    const char* what;
    std::function<void(json&)> edit;
    std::vector<std::string> options;
    std::string named;
  };
  const std::vector<Bad> cases = {
      {"another seed", [](json&) {}, {"--scale", "1.5", "--seed", "7"}, "identity.first_seed"},
      {"another scale", [](json&) {}, {"--scale", "2"}, "identity.scale"},
      {"one replicate", [](json& j) { j["runs"]["lab"].erase(1); }, {"--scale", "1.5"},
       "runs.lab"},
      {"a string in a curve", [](json& j) { j["runs"]["plant"][1]["rsd"][3] = "x"; },
       {"--scale", "1.5"}, "runs.plant[1].rsd"},
      {"a negative wall time", [](json& j) { j["runs"]["lab"][0]["wall_time_s"] = -1; },
       {"--scale", "1.5"}, "runs.lab[0].wall_time_s"},
      {"revolutions out of order", [](json& j) { j["runs"]["lab"][0]["revolutions"][2] = -5; },
       {"--scale", "1.5"}, "runs.lab[0]"},
      {"an unknown key", [](json& j) { j["runs"]["lab"][0]["weight"] = 1; }, {"--scale", "1.5"},
       "weight"},
      {"no identity", [](json& j) { j.erase("identity"); }, {"--scale", "1.5"},
       "identity: missing"},
      {"a seed twice", [](json& j) { j["replicate_seeds"] = {1, 1}; }, {"--scale", "1.5"},
       "replicate_seeds"},
      {"a seed short", [](json& j) { j["replicate_seeds"] = {1}; }, {"--scale", "1.5"},
       "replicate_seeds"},
      {"a lab run more than the plant", [](json& j) { j["runs"]["lab"].push_back(j["runs"]["lab"][0]); },
       {"--scale", "1.5"}, "runs.plant"},
  };
  for (const Bad& c : cases) {
    INFO(c.what);
    json j = good;
    c.edit(j);
    const fs::path file = d / "reference.json";
    std::ofstream(file) << j.dump();
    std::vector<std::string> a = {"bench", "fidelity", quick_lab, "--quick",
                                  "--reference", file.string(), "--knobs", "verify_default",
                                  "--out", (d / "out").string()};
    a.insert(a.end(), c.options.begin(), c.options.end());
    const Run r = run_scaleup(a);
    INFO(r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.out.empty());
    CHECK(r.err.find(c.named) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_FALSE(fs::exists(d / "out" / "fidelity.json"));
  }
}

// One TEST_CASE, so that the sections share one quick bench (one process).
TEST_CASE("bench fidelity --quick: the table, fidelity.json, the plot, a stored reference",
          "[bench]") {
  const QuickBench& b = quick_bench();
  SECTION("the table and fidelity.json") { check_table(b); }
  SECTION("the plot: a scatter with the floor and the front") { check_plot(b); }
  SECTION("--reference reads the replicates it wrote instead of running them") {
    check_stored_reference(b);
  }
  SECTION("a stored reference it cannot use is refused, naming the key") {
    check_bad_stored_reference(b);
  }
}

TEST_CASE("bench fidelity refuses bad options with one line naming the option", "[bench]") {
  const fs::path d = fresh("bench_cli", "bad");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--replicates", "1"}, "--replicates = 1"},
      {{"--cores", "-1"}, "--cores = -1"},
      {{"--scale", "0.5"}, "--scale"},
      {{"--settle", "soon"}, "--settle"},
      {{"--knobs", "shear"}, "--knobs = \"shear\""},
      {{"--knobs", "none,verify_default"}, "--knobs"},
      {{"--knobs", "none", "--reference", "r.json"}, "nothing to run"},
      {{"--knobs", "verify_default", "--rejudge", "f.json"}, "--rejudge"},
  };
  for (const auto& [args, named] : cases) {
    std::vector<std::string> a = {"bench", "fidelity", quick_lab, "--quick", "--out", d.string()};
    a.insert(a.end(), args.begin(), args.end());
    const Run r = run_scaleup(a);
    INFO(r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.out.empty());
    CHECK(r.err.rfind("scaleup: error: ", 0) == 0);
    CHECK(r.err.find(named) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  }
  const Run missing = run_scaleup({"bench", "fidelity", (d / "none.json").string(), "--quick"});
  CHECK(missing.exit_code == 2);
  CHECK(missing.err.find("none.json") != std::string::npos);
  CHECK_FALSE(fs::exists(d / "fidelity.json"));
}

}  // namespace scaleup_bench_cli
