// `scaleup calibrate` through the real executable on a tiny case (477 spheres of 5 mm, a spray
// of twenty revolutions): measurements synthesised at a known kappa over the fit's own recorded
// flows (--flows fit: the fit checked where the model is right), recovered within the fit's
// interval; noise widens it; data that cannot tell kappa are said so; verify and design take the
// result. How the fit fares on flows of their own is measured in the README (calibrate). ctest runs
// each TEST_CASE in its own process, so the synthetic data and the fits are made once, in one
// TEST_CASE with a SECTION per check.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cli/cli_run.hpp"
#include "cli/svg_xml.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace scaleup_calibrate_cli {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace scaleup::testing::cli;
using Catch::Matchers::Contains;

const std::string lab = std::string(SCALEUP_DATA_DIR) + "/tiny_calibrate_lab.json";
const std::vector<std::string> tiny = {"--diameter-ratio",     "16", "--settle", "0.3 s",
                                       "--slice-width-factor", "3"};
// Two fillings and a coarser profile keep the sanitized run near a minute (replays are 90 % of
// the test's time there); with the data on the fit's flows, two fillings suffice.
// `grid` unless a check gives its own.
const std::vector<std::string> lean = {"--fillings", "3"};
const std::vector<std::string> grid = {"--kappa-points", "7", "--refine", "3"};
const std::vector<double> truths = {0.004, 0.02};

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

struct Fixture {
  fs::path dir;
  std::map<double, json> fit;  // calibration.json of the fit to the data synthesised at kappa
};

std::string name_of(double kappa) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", kappa);
  return b;
}

json calibrate(const Fixture& f, const fs::path& measured,
               const std::vector<std::string>& more = {}) {
  const Run r = run_scaleup(with(with(with({"calibrate", lab, "--measured", measured.string(),
                                            "--out", f.dir.string(), "--json"},
                                           tiny),
                                      lean),
                                 more.empty() ? grid : more));
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  return json::parse(r.out);
}

// Synthetic samples at each true kappa (three experiments on the fit's three fillings, each with
// droplets of its own and 2 % noise on each content), then the fit of each. The three fillings
// are recorded once.
const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture x;
    x.dir = fresh("calibrate_cli", "synthetic");
    for (double kappa : truths) {
      const Run r = run_scaleup(with(
          {"calibrate", lab, "--out", x.dir.string(), "--synthesize", name_of(kappa),
           "--sample-every", "1 rev", "--flows", "fit", "--experiments", "3", "--noise", "0.02"},
          tiny));
      INFO(r.err);
      REQUIRE(r.exit_code == 0);
      fs::copy_file(x.dir / "synthetic_samples.csv", x.dir / ("samples_" + name_of(kappa) + ".csv"),
                    fs::copy_options::overwrite_existing);
    }
    for (double kappa : truths) {
      x.fit[kappa] = calibrate(x, x.dir / ("samples_" + name_of(kappa) + ".csv"));
      fs::copy_file(x.dir / "calibration.json", x.dir / ("calibration_" + name_of(kappa) + ".json"),
                    fs::copy_options::overwrite_existing);
    }
    return x;
  }();
  return f;
}

// The measured points of a fit as an RSD table whose rsd_std is `scale` times their sigma.
fs::path rsd_table(const Fixture& f, const json& fit, double scale, const std::string& name) {
  const fs::path p = f.dir / name;
  std::ofstream out(p);
  out << "time_s,rsd,rsd_std\n";
  for (const json& pt : fit["measured"]["points"])
    out << pt["time_s"].get<double>() << "," << pt["rsd"].get<double>() << ","
        << scale * pt["sigma"].get<double>() << "\n";
  return p;
}

double log_width(const json& fit) {
  return std::log10(fit["interval_95"][1].get<double>() / fit["interval_95"][0].get<double>());
}

TEST_CASE("calibrate: synthetic data recovered, noise, a flat case, verify and design",
          "[cli][calibrate]") {
  const Fixture& f = fixture();

  SECTION("each true kappa lies within its fit's 95 % interval, and the two are told apart") {
    for (double kappa : truths) {
      const json& c = f.fit.at(kappa);
      INFO("true kappa " << kappa << ": " << c["finding"].get<std::string>());
      CHECK(c["identifiable"] == true);
      CHECK(c["interval_95"][0].get<double>() <= kappa);
      CHECK(c["interval_95"][1].get<double>() >= kappa);
      CHECK(c["applies"]["transfer_coefficient"] == c["kappa"]);
      CHECK(c["applies"]["transfer"] == "per_contact");
      CHECK(c["measured"]["layout"] == "samples");
      CHECK(c["measured"]["points"].size() >= 20);
    }
    CHECK(f.fit.at(0.004)["interval_95"][1].get<double>() < 0.02);
    CHECK(f.fit.at(0.02)["interval_95"][0].get<double>() > 0.004);
  }

  SECTION("a second fit reuses the recordings, and each kappa costs replays only") {
    const json& c = f.fit.at(0.02);
    CHECK(c["timings"]["recordings_reused"] == true);
    CHECK(c["timings"]["recording_s"].get<double>() == 0.0);
    CHECK(c["recordings"].size() == 3);
    CHECK(c["timings"]["evaluations"].get<int>() ==
          static_cast<int>((c["profile"].size() + 3) * 3));
  }

  SECTION("more noise widens the interval") {
    const json& base = f.fit.at(0.02);
    const std::vector<std::string> coarse = {"--kappa-points", "5", "--refine", "2"};
    const json precise = calibrate(f, rsd_table(f, base, 1.0, "rsd_1x.csv"), coarse);
    const json noisy = calibrate(f, rsd_table(f, base, 3.0, "rsd_3x.csv"), coarse);
    CHECK(precise["measured"]["layout"] == "rsd");
    REQUIRE(precise["identifiable"] == true);
    INFO(precise["finding"].get<std::string>() << " / " << noisy["finding"].get<std::string>());
    CHECK(log_width(noisy) > 1.3 * log_width(precise));
  }

  SECTION("data that cannot tell kappa are said so, and verify refuses to apply them") {
    const json flat = calibrate(f, rsd_table(f, f.fit.at(0.02), 1000.0, "rsd_flat.csv"),
                                {"--kappa-points", "3", "--refine", "0"});
    CHECK(flat["identifiable"] == false);
    CHECK(flat["kappa"].is_null());
    CHECK(flat["applies"].is_null());
    CHECK_THAT(flat["finding"].get<std::string>(), Contains("cannot tell kappa"));
    const Run r =
        run_scaleup({"verify", std::string(SCALEUP_DATA_DIR) + "/tiny_verify_lab.json", "--scale",
                     "2", "--dry-run", "--calibration", (f.dir / "calibration.json").string()});
    CHECK(r.exit_code == 2);
    CHECK(r.out.empty());
    CHECK_THAT(r.err, Contains("applies") && Contains("could not tell kappa"));
  }

  SECTION("calibration.svg, .csv and .txt show the fit") {
    const json& c = f.fit.at(0.02);
    const std::string svg = slurp(f.dir / "calibration.svg");
    const auto elements = scaleup::testing::svg::parse(svg);
    // The last fit written is the flat one or the 0.02 one, depending on the section order;
    // either has one error bar per measured point and one band.
    CHECK(scaleup::testing::svg::with(elements, "line", "errorbar").size() >= 20);
    CHECK(scaleup::testing::svg::with(elements, "polygon", "band").size() == 1);
    const std::string csv = slurp(f.dir / "calibration.csv");
    CHECK(csv.rfind("kappa,chi2,wall_time_s\n", 0) == 0);
    CHECK(slurp(f.dir / "calibration.txt").find("scaleup calibrate: ") == 0);
    CHECK(c["profile"].size() >= 7);
    CHECK(c["fit"]["degrees_of_freedom"].get<int>() + 1 ==
          static_cast<int>(c["measured"]["points"].size()));
  }

  SECTION("verify and design take a calibration and record it") {
    const std::string file = (f.dir / "calibration_0.02.json").string();
    const double kappa = f.fit.at(0.02)["kappa"].get<double>();
    const Run v =
        run_scaleup(with({"verify", std::string(SCALEUP_DATA_DIR) + "/tiny_verify_lab.json",
                          "--scale", "2", "--dry-run", "--calibration", file},
                         {"--diameter-ratio", "16"}));
    INFO(v.err);
    REQUIRE(v.exit_code == 0);
    const json plan = json::parse(v.out);
    CHECK(plan["calibration"]["transfer_coefficient"].get<double>() == Approx(kappa));
    CHECK(plan["calibration"]["transfer"] == "per_contact");
    const Run d = run_scaleup({"design", std::string(SCALEUP_DATA_DIR) + "/table2_lab.json",
                               "--scale", "2", "--json", "--calibration", file});
    REQUIRE(d.exit_code == 0);
    CHECK(json::parse(d.out)["calibration"]["transfer_coefficient"].get<double>() == Approx(kappa));
  }
}

}  // namespace scaleup_calibrate_cli
