// The bad-input corpus (issue 15), part 4: `scaleup calibrate` (its options and the measured
// CSV) and the calibration.json that `verify` and `design` take. Each is refused before any
// recording starts and before --out is made.
#include "cli/bad_inputs.hpp"

namespace scaleup_bad_inputs_calibrate {

using namespace scaleup::testing::bad_inputs;

const std::vector<std::string> tiny = {"--diameter-ratio", "16", "--settle", "0.3 s",
                                       "--slice-width-factor", "3"};

std::vector<std::string> joined(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// The tiny lab case calibrated against {dir}/m.csv holding `csv`.
Case measured(const std::string& what, const std::string& csv, const std::string& names,
              const std::vector<std::string>& options = {}) {
  Case c{"calibrate --measured " + what,
         joined(joined({"calibrate", "{data}/tiny_calibrate_lab.json", "--measured", "{dir}/m.csv",
                        "--out", "{out}"},
                       tiny),
                options),
         names};
  return with_setup(c, [csv](const fs::path& dir) { std::ofstream(dir / "m.csv", std::ios::binary) << csv; });
}

const std::string good = "time_min,position,water_content_dry_basis\n1,LL,0.1\n1,C,0.2\n2,LL,0.3\n2,C,0.4\n";

Case option(const std::vector<std::string>& options, const std::string& names) {
  return measured(listed("(good)", options), good, names, options);
}

// A calibration.json holding `text`, given to verify (planned only) and to design.
Case calibration_for(const std::string& command, const std::string& what, const std::string& text,
                     const std::string& names) {
  std::vector<std::string> args =
      command == "verify"
          ? joined({"verify", "{data}/tiny_verify_lab.json", "--scale", "2", "--dry-run"}, tiny)
          : std::vector<std::string>{"design", "{data}/table2_lab.json", "--scale", "2", "--json"};
  args.push_back("--calibration");
  args.push_back("{dir}/calibration.json");
  Case c{command + " --calibration " + what, args, names};
  return with_setup(c, [text](const fs::path& dir) { std::ofstream(dir / "calibration.json") << text; });
}

const std::vector<Case>& calibrate_cases() {
  static const std::vector<Case> cases = {
      {"calibrate without LAB.json", {"calibrate", "--measured", "m.csv", "--out", "{out}"}, "LAB.json"},
      {"calibrate without --out", joined({"calibrate", "{data}/tiny_calibrate_lab.json", "--measured", "m.csv"}, tiny), "--out"},
      {"calibrate without --measured", joined({"calibrate", "{data}/tiny_calibrate_lab.json", "--out", "{out}"}, tiny), "--measured"},
      {"calibrate --measured (missing file)", joined({"calibrate", "{data}/tiny_calibrate_lab.json", "--measured", "{dir}/none.csv", "--out", "{out}"}, tiny), "none.csv"},
      {"calibrate --measured (a directory)", joined({"calibrate", "{data}/tiny_calibrate_lab.json", "--measured", "{dir}", "--out", "{out}"}, tiny), "directory"},
      measured("(empty)", "", "no header"),
      measured("(comments only)", "# nothing\n\n", "no header"),
      measured("(binary)", std::string("\x00\xff\xfe,\x01\n", 6), "unknown column"),
      measured("(unknown column)", "time_s,rsd,rsd_std,colour\n1,0.1,0.01,red\n", "colour"),
      measured("(duplicated column)", "time_s,rsd,rsd,rsd_std\n1,0.1,0.1,0.01\n", "rsd appears twice"),
      measured("(two time columns)", "time_s,time_min,rsd,rsd_std\n1,1,0.1,0.01\n", "two time columns"),
      measured("(no time column)", "rsd,rsd_std\n0.1,0.01\n", "no time column"),
      measured("(both layouts)", "time_s,rsd,rsd_std,position\n1,0.1,0.01,C\n", "both layouts"),
      measured("(rsd without rsd_std)", "time_s,rsd\n1,0.1\n2,0.1\n", "rsd_std"),
      measured("(samples without position)", "time_s,water_content_dry_basis\n1,0.1\n", "position"),
      measured("(both content bases)", "time_s,position,water_content_dry_basis,water_content_wet_basis\n1,C,0.1,0.1\n", "one of water_content_dry_basis"),
      measured("(too few fields)", "time_s,rsd,rsd_std\n60,0.1\n", "line 2"),
      measured("(too many fields)", "time_s,rsd,rsd_std\n60,0.1,0.01,7\n", "line 2"),
      measured("(nan)", "time_s,rsd,rsd_std\n60,nan,0.01\n120,0.1,0.01\n", "column rsd"),
      measured("(inf time)", "time_s,rsd,rsd_std\ninf,0.1,0.01\n120,0.1,0.01\n", "column time_s"),
      measured("(1e999)", "time_s,rsd,rsd_std\n1e999,0.1,0.01\n120,0.1,0.01\n", "column time_s"),
      measured("(hex)", "time_s,rsd,rsd_std\n0x10,0.1,0.01\n120,0.1,0.01\n", "column time_s"),
      measured("(trailing words)", "time_s,rsd,rsd_std\n60 s,0.1,0.01\n120,0.1,0.01\n", "column time_s"),
      measured("(negative time)", "time_s,rsd,rsd_std\n-60,0.1,0.01\n120,0.1,0.01\n", "column time_s"),
      measured("(negative content)", "time_min,position,water_content_dry_basis\n1,C,-0.1\n1,L,0.1\n2,C,0.1\n2,L,0.2\n", "must not be negative"),
      measured("(wet basis 1)", "time_min,position,water_content_wet_basis\n1,C,1\n1,L,0.1\n2,C,0.1\n2,L,0.2\n", "must be below 1"),
      measured("(bad position)", "time_min,position,water_content_dry_basis\n1,top,0.1\n1,L,0.1\n", "column position"),
      measured("(position 1.5)", "time_min,position,water_content_dry_basis\n1,1.5,0.1\n1,L,0.1\n", "column position"),
      measured("(a single point)", "time_s,rsd,rsd_std\n60,0.1,0.01\n", "1 time(s) measured"),
      measured("(one time of samples)", "time_min,position,water_content_dry_basis\n1,C,0.1\n1,L,0.2\n", "1 time(s) measured"),
      measured("(one sample at a time)", "time_min,position,water_content_dry_basis\n1,C,0.1\n2,C,0.1\n2,L,0.2\n", "1 sample"),
      measured("(all contents 0)", "time_min,position,water_content_dry_basis\n1,C,0\n1,L,0\n2,C,0.1\n2,L,0.2\n", "every content is 0"),
      measured("(equal samples)", "time_min,position,water_content_dry_basis\n1,C,0.1\n1,L,0.1\n2,C,0.1\n2,L,0.2\n", "all equal"),
      measured("(rsd_std 0)", "time_s,rsd,rsd_std\n60,0.1,0\n120,0.1,0.01\n", "column rsd_std"),
      measured("(experiments 1.5)", "time_s,rsd,rsd_std,experiments\n60,0.1,0.01,1.5\n120,0.1,0.01,2\n", "column experiments"),
      measured("(duplicated time)", "time_s,rsd,rsd_std\n60,0.1,0.01\n60,0.2,0.01\n", "appears twice"),
      measured("(time 0)", "time_s,rsd,rsd_std\n0,0.1,0.01\n60,0.1,0.01\n", "--measured"),
      measured("(after the run)", "time_h,rsd,rsd_std\n1,0.1,0.01\n100,0.1,0.01\n", "--measured"),
      option({"--kappa-min", "0"}, "--kappa-min"),
      option({"--kappa-max", "0.9"}, "--kappa-max"),
      option({"--kappa-max", "nan"}, "--kappa-max"),
      option({"--kappa-min", "0.1", "--kappa-max", "0.01"}, "--kappa-min"),
      option({"--kappa-points", "2"}, "--kappa-points"),
      option({"--fillings", "0"}, "--fillings"),
      option({"--droplet-seeds", "1e9"}, "--droplet-seeds"),
      option({"--instants", "-1"}, "--instants"),
      option({"--refine", "99"}, "--refine"),
      option({"--shrinkage", "0"}, "--shrinkage"),
      option({"--replay", "off"}, "--replay"),
      option({"--transfer", "sometimes"}, "--transfer"),
      option({"--synthesize", "0.01", "--transfer", "both"}, "--transfer"),
      option({"--synthesize", "-0.01"}, "--synthesize"),
      option({"--synthesize", "0.01", "--noise", "2"}, "--noise"),
      option({"--synthesize", "0.01", "--sample-every", "5"}, "--sample-every"),
      option({"--synthesize", "0.01", "--sample-every", "1e6 s"}, "--sample-every"),
      option({"--cores", "0"}, "--cores"),
      calibration_for("verify", "(applies null)", "{\"applies\": null}", "applies"),
      calibration_for("verify", "(no applies)", "{\"kappa\": 0.01}", "applies"),
      calibration_for("verify", "(kappa 0.9)", "{\"applies\": {\"transfer_coefficient\": 0.9}}", "applies.transfer_coefficient"),
      calibration_for("verify", "(kappa negative)", "{\"applies\": {\"transfer_coefficient\": -1}}", "applies.transfer_coefficient"),
      calibration_for("verify", "(kappa a string)", "{\"applies\": {\"transfer_coefficient\": \"lots\"}}", "applies.transfer_coefficient"),
      calibration_for("verify", "(no kappa)", "{\"applies\": {\"transfer\": \"per_step\"}}", "applies.transfer_coefficient"),
      calibration_for("verify", "(bad mode)", "{\"applies\": {\"transfer_coefficient\": 0.01, \"transfer\": 3}}", "applies.transfer"),
      calibration_for("verify", "(unknown key)", "{\"applies\": {\"transfer_coefficient\": 0.01, \"kapa\": 1}}", "kapa"),
      calibration_for("verify", "(not JSON)", "time_s,rsd\n", "calibration.json"),
      calibration_for("verify", "(an array)", "[1, 2]", "calibration.json"),
      calibration_for("verify", "(deep)", deep_object(), "calibration.json"),
      calibration_for("design", "(applies null)", "{\"applies\": null}", "applies"),
      calibration_for("design", "(kappa 0.9)", "{\"applies\": {\"transfer_coefficient\": 0.9}}", "applies.transfer_coefficient"),
  };
  return cases;
}

}  // namespace scaleup_bad_inputs_calibrate

using namespace scaleup_bad_inputs_calibrate;

TEST_CASE("bad inputs: calibrate and calibration files", "[cli][bad_inputs]") {
  run_corpus(calibrate_cases(), "calibrate");
}
