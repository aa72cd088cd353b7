// The bad-input corpus (issue 15), part 3: the commands that plan runs, `verify` (--dry-run, a
// run into --out, --resume of a damaged folder), `sweep froude`, `sweep size` and `bench
// fidelity`. Each must be refused before its first run starts.
#include "cli/bad_inputs.hpp"

namespace scaleup_bad_inputs_runs {

using namespace scaleup::testing::bad_inputs;
using nlohmann::json;

const std::vector<std::string> tiny = {"--diameter-ratio", "16", "--settle", "0.3 s"};

std::vector<std::string> joined(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// The tiny lab case with one key replaced, planned at --scale 2.
Case lab(const std::string& key, const std::string& raw, const std::string& names = "") {
  return {"verify --dry-run " + key + " = " + value_name(raw),
          joined({"verify", "{in}", "--scale", "2", "--dry-run"}, tiny),
          names.empty() ? key : names, {"tiny_verify_lab.json", key, raw}};
}
// The tiny lab case planned (--dry-run) or run into a fresh --out with these options.
Case plan(const std::vector<std::string>& options, const std::string& names) {
  return {listed("verify --dry-run", options),
          joined(joined({"verify", "{data}/tiny_verify_lab.json", "--dry-run"}, tiny), options),
          names};
}
Case verify(const std::vector<std::string>& options, const std::string& names) {
  return {listed("verify", options),
          joined(joined({"verify", "{data}/tiny_verify_lab.json", "--scale", "2"}, tiny), options),
          names};
}

// A folder as a stopped verify leaves it, with invocation.json as `text` and these checkpoint
// files; the run must leave all of it as it was.
std::function<void(const fs::path&)> stopped_run(std::string text,
                                                 std::map<std::string, std::string> files = {}) {
  return [text, files](const fs::path& dir) {
    fs::create_directories(dir / "run" / "checkpoints");
    std::ofstream(dir / "run" / "invocation.json") << text;
    for (const auto& [name, content] : files)
      std::ofstream(dir / "run" / "checkpoints" / name, std::ios::binary) << content;
  };
}
// invocation.json as verify writes it for the tiny case at --scale 2, after `damage`.
std::string invocation(const std::function<void(json&)>& damage = {}) {
  std::ifstream lab(data_dir() + "/tiny_verify_lab.json");
  json j = {{"options",
             {{"input_file", data_dir() + "/tiny_verify_lab.json"}, {"tolerance", "2%"},
              {"checkpoint_every", "5 min"},
              {"fidelity", {{"geometry", "slice"}, {"particle_diameter", ""}, {"settle", "0.3 s"},
                            {"replay", "1"}, {"slice_width_factor", nullptr},
                            {"diameter_ratio", 16}, {"extra_revolutions", nullptr},
                            {"rayleigh_fraction", nullptr}, {"shear_modulus_scale", nullptr}}},
              {"scale", 2}, {"diameter", ""}, {"length", ""}, {"replicates", 1},
              {"droplet_replicates", 1}, {"seed", 1},
              {"verdict", {{"target_rsd", 0.1}, {"rsd_tolerance", 0.02}, {"rms_tolerance", 0.01},
                           {"revolutions_tolerance", 0.1}, {"window_start", 0.25}}}}},
            {"input", json::parse(lab)}};
  if (damage) damage(j);
  return j.dump(2);
}
Case resume(const std::string& name, std::function<void(const fs::path&)> setup,
            const std::string& names) {
  return {"verify --resume: " + name, {"verify", "--resume", "{dir}/run"}, names, {},
          std::move(setup)};
}

// A fresh --out unless the case gives its own.
std::vector<std::string> with_out(const std::vector<std::string>& options) {
  const bool given = std::find(options.begin(), options.end(), "--out") != options.end();
  return given ? options : joined({"--out", "{out}"}, options);
}
Case froude(const std::vector<std::string>& options, const std::string& names,
            const std::string& rpm = "5,10") {
  return {listed("sweep froude --rpm " + shown(rpm, 30), options),
          joined({"sweep", "froude", "{data}/tiny_verify_lab.json", "--rpm", rpm, "--settle",
                  "0.3 s"}, with_out(options)),
          names};
}
Case size(const std::vector<std::string>& options, const std::string& names,
          const std::string& ratios = "12") {
  return {listed("sweep size --diameter-ratios " + shown(ratios, 30), options),
          joined({"sweep", "size", "{data}/tiny_verify_lab.json", "--diameter-ratios", ratios,
                  "--scales", "1", "--settle", "0.3 s"}, with_out(options)),
          names};
}
Case bench(const std::vector<std::string>& options, const std::string& names) {
  return {listed("bench fidelity --quick", options),
          joined({"bench", "fidelity", "{data}/fidelity_quick_lab.json", "--quick"}, options),
          names};
}
Case bench_lab(const std::string& key, const std::string& raw) {
  return {"bench fidelity " + key + " = " + value_name(raw),
          {"bench", "fidelity", "{in}", "--quick", "--out", "{out}"}, key,
          {"fidelity_quick_lab.json", key, raw}};
}

const std::vector<Case>& verify_cases() {
  static const std::vector<Case> cases = {
      lab("drum.diameter", "\"8 cm x\""),
      lab("drum.diameter", deep_array()),
      lab("spray.nozzles", "1e12"),
      lab("spray.nozzles", "4294967298"),
      lab("load.mass", "\"1e300 g\""),
      lab("speed", "\"20 rpm\", \"speed\": \"200 rpm\"", "speed"),
      lab("material.particle_diameter", "\"30 cm\""),
      lab("dem", "{\"particle\": {\"restitution\": 2}}", "dem.particle.restitution"),
      lab("dem", "{\"bogus\": 1}", "dem.bogus"),
      lab("dem", deep_object()),
      lab("dem", "{\"transfer_coefficient\": \"inf\"}", "dem.transfer_coefficient"),
      // One bound for every reader of the transfer law (dem::read_transfer_law), as scene files.
      lab("dem", "{\"transfer_coefficient\": 0.9}", "dem.transfer_coefficient"),
      lab("dem", "{\"transfer\": \"sometimes\"}", "dem.transfer"),
      {"verify: FIFO as the input (must not hang)",
       joined({"verify", "input.fifo", "--scale", "2", "--dry-run"}, tiny), "input.fifo", {},
       make_fifo},
      {"verify: no INPUT.json", joined({"verify", "--scale", "2", "--dry-run"}, tiny),
       "INPUT.json"},
      plan({"--scale", "2", "--cores", "-3"}, "--cores"),
      plan({"--scale", "2", "--cores", "0"}, "--cores"),
      plan({"--scale", "2", "--cores", "1e12"}, "--cores"),
      plan({"--scale", "2", "--cores", "4294967297"}, "--cores"),
      plan({"--scale", "2", "--cores", "99999"}, "--cores"),
      plan({"--scale", "2", "--cores", "2.5"}, "--cores"),
      plan({"--scale", "2", "--cores", "0x10"}, "--cores"),
      plan({"--scale", "2", "--replicates", "0"}, "--replicates"),
      plan({"--scale", "2", "--replicates", "-1"}, "--replicates"),
      plan({"--scale", "2", "--replicates", "1001"}, "--replicates"),
      plan({"--scale", "2", "--replicates", "4294967297"}, "--replicates"),
      plan({"--scale", "2", "--droplet-replicates", "0"}, "--droplet-replicates"),
      plan({"--scale", "2", "--droplet-replicates", "1001"}, "--droplet-replicates"),
      plan({"--scale", "2", "--target-rsd", "0"}, "--target-rsd"),
      plan({"--scale", "2", "--target-rsd", "1"}, "--target-rsd"),
      plan({"--scale", "2", "--target-rsd", "nan"}, "--target-rsd"),
      plan({"--scale", "2", "--rsd-tolerance", "-0.02"}, "--rsd-tolerance"),
      plan({"--scale", "2", "--rsd-tolerance", "inf"}, "--rsd-tolerance"),
      plan({"--scale", "2", "--rms-tolerance", "0"}, "--rms-tolerance"),
      plan({"--scale", "2", "--revolutions-tolerance", "-1"}, "--revolutions-tolerance"),
      plan({"--scale", "2", "--window-start", "1"}, "--window-start"),
      plan({"--scale", "2", "--window-start", "-0.1"}, "--window-start"),
      plan({"--scale", "2", "--seed", "-1"}, "--seed"),
      plan({"--scale", "2", "--seed", "1e30"}, "--seed"),
      plan({"--scale", "0"}, "--scale"),
      plan({"--scale", "-2"}, "--scale"),
      plan({"--scale", "inf"}, "--scale"),
      plan({"--scale", "nan"}, "--scale"),
      plan({"--scale", "1e300"}, "--scale"),
      plan({"--diameter", "-40 cm"}, "--diameter"),
      plan({"--diameter", "inf cm"}, "--diameter"),
      plan({"--diameter", "40 qq"}, "--diameter"),
      plan({"--diameter", "1e300 m"}, "--diameter"),
      plan({"--diameter", "40 cm", "--length", "-1 cm"}, "--length"),
      plan({"--length", "60 cm"}, "--length"),
      plan({"--scale", "2", "--checkpoint-every", "-5 min"}, "--checkpoint-every"),
      plan({"--scale", "2", "--checkpoint-every", "0 s"}, "--checkpoint-every"),
      plan({"--scale", "2", "--checkpoint-every", "nan s"}, "--checkpoint-every"),
      plan({"--scale", "2", "--checkpoint-every", "5 minutes please"}, "--checkpoint-every"),
      plan({"--scale", "2", "--settle", "-1 s"}, "--settle"),
      plan({"--scale", "2", "--settle", "1e300 s"}, "--settle"),
      plan({"--scale", "2", "--settle", "nan s"}, "--settle"),
      plan({"--scale", "2", "--settle", "1 s x"}, "--settle"),
      plan({"--scale", "2", "--extra-revolutions", "-5"}, "--extra-revolutions"),
      plan({"--scale", "2", "--extra-revolutions", "inf"}, "--extra-revolutions"),
      plan({"--scale", "2", "--extra-revolutions", "nan"}, "--extra-revolutions"),
      plan({"--scale", "2", "--extra-revolutions", "1e300"}, "--extra-revolutions"),
      plan({"--scale", "2", "--rayleigh-fraction", "5"}, "--rayleigh-fraction"),
      plan({"--scale", "2", "--rayleigh-fraction", "nan"}, "--rayleigh-fraction"),
      plan({"--scale", "2", "--shear-modulus-scale", "0"}, "--shear-modulus-scale"),
      plan({"--scale", "2", "--shear-modulus-scale", "nan"}, "--shear-modulus-scale"),
      plan({"--scale", "2", "--slice-width-factor", "inf"}, "--slice-width-factor"),
      plan({"--scale", "2", "--slice-width-factor", "1e300"}, "--slice-width-factor"),
      plan({"--scale", "2", "--slice-width-factor", "nan"}, "--slice-width-factor"),
      plan({"--scale", "2", "--diameter-ratio", "1"}, "--diameter-ratio"),
      plan({"--scale", "2", "--diameter-ratio", "1e300"}, "--diameter-ratio"),
      plan({"--scale", "2", "--diameter-ratio", "nan"}, "--diameter-ratio"),
      plan({"--scale", "2", "--particle-diameter", "1 mm"}, "--particle-diameter"),
      plan({"--scale", "2", "--geometry", "ring"}, "--geometry"),
      plan({"--scale", "2", "--geometry", "sl\xffice"}, "--geometry"),
      plan({"--scale", "2", "--replay", "100"}, "--replay"),
      plan({"--scale", "2", "--replay", "nan"}, "--replay"),
      {"verify --particle-diameter out of memory",
       {"verify", "{data}/tiny_verify_lab.json", "--scale", "2", "--dry-run", "--particle-diameter",
        "10 um", "--settle", "0.3 s"}, "--particle-diameter"},
      {"verify --particle-diameter 5 mm x",
       {"verify", "{data}/tiny_verify_lab.json", "--scale", "2", "--dry-run", "--particle-diameter",
        "5 mm x"}, "--particle-diameter"},
      {"verify a proposal with --scale",
       joined({"verify", "{data}/tiny_verify_broken_fr_proposal.json", "--scale", "2", "--dry-run"},
              tiny), "--scale"},
      {"verify a proposal, --tolerance 2",
       joined({"verify", "{data}/tiny_verify_broken_fr_proposal.json", "--tolerance", "2",
               "--dry-run"}, tiny), "--tolerance"},
      verify({}, "--out"),
      with_setup(verify({"--out", "existing.txt"}, "--out"), make_file),
      verify({"--out", "/proc/x"}, "--out"),
      verify({"--out", "{dir}/o\xff"}, "--out"),
      verify({"--out", "{out}", "--cores", "-3"}, "--cores"),
      verify({"--out", "{out}", "--checkpoint-every", "-5 min"}, "--checkpoint-every"),
      verify({"--out", "{out}", "--settle", "-1 s"}, "--settle"),
      resume("no such folder", {}, "invocation.json"),
      resume("no invocation.json", [](const fs::path& d) { fs::create_directories(d / "run"); },
             "invocation.json"),
      resume("invocation.json empty", stopped_run(""), "invocation.json"),
      resume("invocation.json not JSON", stopped_run("options: scale 2"), "invocation.json"),
      resume("invocation.json truncated", stopped_run(invocation().substr(0, 200)),
             "invocation.json"),
      resume("invocation.json an array", stopped_run("[]"), "invocation.json"),
      resume("invocation.json nested 60,000 deep", stopped_run(deep_array()), "invocation.json"),
      resume("options missing",
             stopped_run(invocation([](json& j) { j.erase("options"); })), "invocation.json"),
      resume("options.fidelity a string",
             stopped_run(invocation([](json& j) { j["options"]["fidelity"] = "slice"; })),
             "invocation.json"),
      resume("options.replicates a string",
             stopped_run(invocation([](json& j) { j["options"]["replicates"] = "two"; })),
             "invocation.json"),
      resume("options.replicates 4294967297",
             stopped_run(invocation([](json& j) { j["options"]["replicates"] = 4294967297LL; })),
             "invocation.json"),
      resume("options.seed 1e30",
             stopped_run(invocation([](json& j) { j["options"]["seed"] = 1e30; })),
             "invocation.json"),
      resume("options.verdict.target_rsd 2",
             stopped_run(invocation([](json& j) { j["options"]["verdict"]["target_rsd"] = 2; })),
             "--target-rsd"),
      resume("options.verdict.window_start missing",
             stopped_run(invocation([](json& j) { j["options"]["verdict"].erase("window_start"); })),
             "options.verdict.window_start"),
      resume("options.scale a string",
             stopped_run(invocation([](json& j) { j["options"]["scale"] = "big"; })),
             "invocation.json"),
      resume("input.drum.diameter 8 qq",
             stopped_run(invocation([](json& j) { j["input"]["drum"]["diameter"] = "8 qq"; })),
             "drum.diameter"),
      resume("a checkpoint state that is not JSON",
             stopped_run(invocation(), {{"lab_seed1.state.json", "{\"simulation\": "},
                                        {"plant_seed1.state.json", "garbage"}}),
             "checkpoints/"),
      resume("a checkpoint state of no known format, its simulation file damaged",
             stopped_run(invocation(),
                         {{"lab_seed1.state.json", "{\"simulation\": \"lab_seed1.100.sim\"}"},
                          {"lab_seed1.100.sim", std::string("scaleup-checkpoint-7\0garbage", 28)},
                          {"plant_seed1.state.json", "{\"simulation\": \"plant_seed1.100.sim\"}"},
                          {"plant_seed1.100.sim", "not a checkpoint"}}),
             "checkpoints/"),
  };
  return cases;
}

const std::vector<Case>& sweep_cases() {
  static const std::vector<Case> cases = {
      froude({}, "--rpm", "inf"),
      froude({}, "--rpm", "nan"),
      froude({}, "--rpm", "0"),
      froude({}, "--rpm", "-5"),
      froude({}, "--rpm", "5,abc"),
      froude({}, "--rpm", "1e300"),
      froude({}, "--rpm", "5,0x10"),
      {"sweep froude without --rpm",
       {"sweep", "froude", "{data}/tiny_verify_lab.json", "--settle", "0.3 s", "--out", "{out}"},
       "--rpm"},
      {"sweep froude without --out",
       {"sweep", "froude", "{data}/tiny_verify_lab.json", "--rpm", "5"}, "--out"},
      {"sweep froude: FIFO as the lab case (must not hang)",
       {"sweep", "froude", "input.fifo", "--rpm", "5", "--out", "{out}"}, "input.fifo", {},
       make_fifo},
      {"sweep froude drum.diameter = \"8 cm x\"",
       {"sweep", "froude", "{in}", "--rpm", "5", "--out", "{out}"}, "drum.diameter",
       {"tiny_verify_lab.json", "drum.diameter", "\"8 cm x\""}},
      {"sweep froude spray.nozzles = 4294967298",
       {"sweep", "froude", "{in}", "--rpm", "5", "--out", "{out}"}, "spray.nozzles",
       {"tiny_verify_lab.json", "spray.nozzles", "4294967298"}},
      froude({"--extra-revolutions", "-5"}, "--extra-revolutions"),
      froude({"--extra-revolutions", "inf"}, "--extra-revolutions"),
      froude({"--extra-revolutions", "1e300"}, "--extra-revolutions"),
      froude({"--settle", "-1 s"}, "--settle"),
      froude({"--settle", "1e300 s"}, "--settle"),
      froude({"--settle", "nan s"}, "--settle"),
      froude({"--particle-diameter", "-5 mm"}, "--particle-diameter"),
      froude({"--particle-diameter", "5 qq"}, "--particle-diameter"),
      froude({"--seed", "-1"}, "--seed"),
      froude({"--replicates", "0"}, "--replicates"),
      froude({"--replicates", "1e30"}, "--replicates"),
      froude({"--cores", "-2"}, "--cores"),
      froude({"--geometry", "cube"}, "--geometry"),
      froude({"--replay", "-1"}, "--replay"),
      froude({"--seed", "1e30"}, "--seed"),
      with_setup(froude({"--out", "existing.txt"}, "--out"), make_file),
      froude({"--out", "/proc/x"}, "--out"),
      froude({"--out", "{dir}/o\xff"}, "--out"),
      size({}, "--diameter-ratios", "1"),
      size({}, "--diameter-ratios", "inf"),
      size({}, "--diameter-ratios", "nan"),
      size({}, "--diameter-ratios", "1e300"),
      size({}, "--diameter-ratios", "abc"),
      size({"--scales", "0"}, "--scales"),
      size({"--scales", "-1"}, "--scales"),
      size({"--scales", "inf"}, "--scales"),
      size({"--scales", "nan"}, "--scales"),
      size({"--scales", "1e300"}, "--scales"),
      size({"--extra-revolutions", "-5"}, "--extra-revolutions"),
      size({"--out", "/proc/x"}, "--out"),
      {"sweep size without --diameter-ratios",
       {"sweep", "size", "{data}/tiny_verify_lab.json", "--settle", "0.3 s", "--out", "{out}"},
       "--diameter-ratios"},
  };
  return cases;
}

const std::vector<Case>& bench_cases() {
  static const std::vector<Case> cases = {
      bench({"--out", "{out}", "--cores", "-3"}, "--cores"),
      bench({"--out", "{out}", "--cores", "1e12"}, "--cores"),
      bench({"--out", "{out}", "--cores", "4294967297"}, "--cores"),
      bench({"--out", "{out}", "--replicates", "1"}, "--replicates"),
      bench({"--out", "{out}", "--replicates", "-1"}, "--replicates"),
      bench({"--out", "{out}", "--replicates", "1001"}, "--replicates"),
      bench({"--out", "{out}", "--scale", "1"}, "--scale"),
      bench({"--out", "{out}", "--scale", "inf"}, "--scale"),
      bench({"--out", "{out}", "--scale", "nan"}, "--scale"),
      bench({"--out", "{out}", "--scale", "1e300"}, "--scale"),
      bench({"--out", "{out}", "--settle", "-1 s"}, "--settle"),
      bench({"--out", "{out}", "--settle", "0 s"}, "--settle"),
      bench({"--out", "{out}", "--settle", "1e300 s"}, "--settle"),
      bench({"--out", "{out}", "--seed", "-1"}, "--seed"),
      with_setup(bench({"--out", "existing.txt"}, "--out"), make_file),
      bench({"--out", "/proc/x"}, "--out"),
      bench({"--out", ""}, "--out"),
      bench_lab("drum.diameter", "\"6 cm x\""),
      bench_lab("spray.nozzles", "1e12"),
      bench_lab("material.particle_density", "1e308"),
      {"bench fidelity: FIFO as the lab case (must not hang)",
       {"bench", "fidelity", "input.fifo", "--quick", "--out", "{out}"}, "input.fifo", {},
       make_fifo},
  };
  return cases;
}

}  // namespace scaleup_bad_inputs_runs

using namespace scaleup_bad_inputs_runs;

TEST_CASE("bad inputs: verify", "[cli][bad_inputs]") { run_corpus(verify_cases(), "verify"); }

TEST_CASE("bad inputs: sweep", "[cli][bad_inputs]") { run_corpus(sweep_cases(), "sweep"); }

TEST_CASE("bad inputs: bench fidelity", "[cli][bad_inputs]") {
  run_corpus(bench_cases(), "bench");
}
