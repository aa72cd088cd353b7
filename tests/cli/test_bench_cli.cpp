// `scaleup bench fidelity --quick` through the real executable: the structure of fidelity.json,
// the reference's own error of zero, the plot, and the refusals of bad options. The checks of one
// run's files are SECTIONs of one TEST_CASE (ctest runs each TEST_CASE in its own process, so
// the bench is run once).
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cli/cli_run.hpp"
#include "cli/svg_xml.hpp"

#include <algorithm>
#include <string>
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

TEST_CASE("bench fidelity --quick writes the table, fidelity.json and a scatter plot", "[bench]") {
  const QuickBench& b = quick_bench();
  SECTION("the table and fidelity.json") { check_table(b); }
  SECTION("the plot: a scatter with the floor and the front") { check_plot(b); }
}

TEST_CASE("bench fidelity refuses bad options with one line naming the option", "[bench]") {
  const fs::path d = fresh("bench_cli", "bad");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--replicates", "1"}, "--replicates = 1"},
      {{"--cores", "-1"}, "--cores = -1"},
      {{"--scale", "0.5"}, "--scale"},
      {{"--settle", "soon"}, "--settle"},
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
