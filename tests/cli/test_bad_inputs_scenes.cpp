// The bad-input corpus (issue 15), part 2: scenes, through `simulate` (a run and --dry-run) and
// `export liggghts`. None may start a run: each is refused while the scene is read.
#include "cli/bad_inputs.hpp"

namespace scaleup_bad_inputs_scenes {

using namespace scaleup::testing::bad_inputs;

std::string named(const std::string& what, const std::string& key, const std::string& raw) {
  return what + " " + key + " = " + value_name(raw);
}
// The tiny slice with one key replaced, simulated into a fresh --out.
Case scene(const std::string& key, const std::string& raw, const std::string& names = "") {
  return {named("simulate", key, raw), {"simulate", "{in}", "--out", "{out}"},
          names.empty() ? key : names, {"scenes/tiny_slice.json", key, raw}};
}
// The same, planned only: a dry run fills the drum, so a size must be refused before.
Case dry(const std::string& key, const std::string& raw, const std::string& names = "") {
  return {named("simulate --dry-run", key, raw), {"simulate", "{in}", "--dry-run"},
          names.empty() ? key : names, {"scenes/tiny_slice.json", key, raw}};
}
// The sprayed slice (spray, liquid, sampling) with one key replaced.
Case spray(const std::string& key, const std::string& raw, const std::string& names = "") {
  return {named("simulate spray", key, raw), {"simulate", "{in}", "--out", "{out}"},
          names.empty() ? key : names, {"scenes/tiny_spray_slice.json", key, raw}};
}
Case simulate(std::vector<std::string> options, const std::string& names) {
  const std::string name = listed("simulate", options);
  options.insert(options.begin(), {"simulate", "{data}/scenes/tiny_slice.json"});
  return {name, options, names};
}
Case exported(const std::string& key, const std::string& raw, const std::string& names = "") {
  return {named("export", key, raw), {"export", "liggghts", "{in}", "--out", "{out}"},
          names.empty() ? key : names, {"scenes/tiny_slice.json", key, raw}};
}
Case export_options(std::vector<std::string> options, const std::string& names) {
  const std::string name = listed("export", options);
  options.insert(options.begin(), {"export", "liggghts", "{data}/scenes/tiny_slice.json"});
  return {name, options, names};
}

const std::vector<Case>& simulate_cases() {
  static const std::vector<Case> cases = {
      scene("drum.diameter", deep_array()),
      scene("bogus_key", deep_object()),
      scene("notes", deep_array()),
      // Sizes that must be refused, with the memory they need, before anything is allocated.
      scene("particles.count", "1e9"),
      scene("particles.count", "1e12"),
      dry("particles.count", "1e9"),
      dry("particles.count", "1e12"),
      dry("particles.count", "4294967297"),
      dry("particles.count", "9223372036854775807"),
      scene("particles.count", "-1"),
      scene("particles.count", "0"),
      scene("particles.count", "2.5"),
      scene("particles.count", "\"250\""),
      scene("particles.count", "true"),
      scene("particles.count", "250, \"count\": 2500", "particles.count"),
      scene("particles.diameter", "\"30 cm\""),
      // A fill level of 10 um spheres is 1.6e10 particles: refused by count before the filling.
      spray("particles.diameter", "\"10 um\"", "particles.fill_level"),
      scene("particles.diameter", "\"nan mm\""),
      scene("particles.diameter", "\"5 mm x\""),
      scene("particles.diameter", "\"-5 mm\""),
      scene("particles.diameter", "\"1e-300 m\""),
      scene("particles.diameter", "[]"),
      spray("particles.fill_level", "1.5"),
      spray("particles.fill_level", "\"inf\""),
      scene("particles.packing_fraction", "0.9"),
      scene("drum.diameter", "\"1e308 m\""),
      spray("drum.diameter", "\"100 m\"", "particles.fill_level"),  // 4e8 particles
      scene("drum.diameter", "\"6 cm x\""),
      scene("drum.diameter", "\"6cmcm\""),
      scene("drum.diameter", "\"0x6 cm\""),
      scene("drum.length", "\"3 qq\""),
      scene("drum.length", "\"1e300 m\""),
      scene("drum.axial_boundary", "\"circular\""),
      scene("drum.axial_boundary", "5"),
      scene("speed", "\"20 rpm\", \"speed\": \"200 rpm\"", "speed"),
      scene("speed", "\"inf rpm\""),
      scene("speed", "\"1e300 rpm\""),
      scene("speed", "\"-20 rpm\""),
      scene("speed", "\"20 rpmx\""),
      scene("material.density", "\"1e308 kg/m^3\""),
      scene("material.shear_modulus", "\"-2e6 Pa\""),
      scene("material.shear_modulus", "\"2e6 Pa Pa\""),
      scene("material.shear_modulus", "\"1e308 Pa\""),
      scene("material.poisson_ratio", "0.7"),
      scene("material.poisson_ratio", "\"nan\""),
      scene("material.restitution", "1.5"),
      scene("material.restitution", "0"),
      scene("material.static_friction", "-0.1"),
      scene("material.static_friction", "\"inf\""),
      scene("material.rolling_friction", "-1"),
      scene("material.colour", "\"white\""),
      scene("time_step.rayleigh_fraction", "5"),
      scene("time_step.rayleigh_fraction", "-0.2"),
      scene("time_step.seconds", "\"1e300 s\""),
      scene("time_step.seconds", "\"-1 s\""),
      scene("run.revolutions", "1e300"),
      dry("run.revolutions", "1e300"),
      scene("run.revolutions", "\"0.5 foo rev\""),
      scene("run.revolutions", "-1"),
      scene("run.revolutions", "\"nan\""),
      scene("run.settle", "\"1e300 s\""),
      dry("run.settle", "\"1e300 s\""),
      scene("run.settle", "\"-1 s\""),
      scene("run.settle", "\"0.5 s s\""),
      scene("run.bogus", "1"),
      scene("seed", "-1"),
      scene("seed", "1e30"),
      scene("seed", "\"one\""),
      scene("seed", "1.5"),
      scene("seed", "18446744073709551616"),
      scene("rolling_model", "\"linear\""),
      spray("spray.nozzles", "1e12"),
      spray("spray.nozzles", "[]"),
      spray("spray.nozzles", deep_array()),
      spray("spray.nozzles[0].wetted_spot_diameter", "\"10 cm\""),
      spray("spray.nozzles[0].axial_position", "\"nan cm\""),
      spray("spray.flow_rate", "\"3 L/h x\""),
      spray("spray.flow_rate", "\"1e300 L/h\""),
      spray("spray.volume", "\"1e300 L\""),
      spray("spray.start", "\"-1 s\""),
      spray("spray.start", "\"soon\""),
      spray("spray.droplet_diameter", "\"-1 mm\""),
      spray("liquid.transfer_coefficient", "0.9"),
      spray("liquid.transfer", "\"sometimes\""),
      spray("liquid.pore_volume", "\"0.6 mL/g x\""),
      spray("liquid.mass_follows_liquid", "\"yes\""),
      spray("sampling.axial_bins", "4294967297"),
      spray("sampling.axial_bins", "1e12"),
      spray("sampling.axial_bins", "-2"),
      spray("sampling.every", "\"0.5 foo rev\""),
      spray("sampling.every", "\"-1 rev\""),
      spray("sampling.every", "\"0 s\""),
      spray("sampling.experiment", "{\"particles_per_sample\": 4294967298}",
            "sampling.experiment.particles_per_sample"),
      spray("sampling.experiment", "{\"axial_fractions\": [0.5, 2]}",
            "sampling.experiment.axial_fractions"),
      spray("replay", "{}"),
      // Files that are not a scene.
      {"simulate: a lab case as the scene",
       {"simulate", "{data}/table2_lab.json", "--out", "{out}"}, "particles"},
      {"simulate: FIFO as the scene (must not hang)", {"simulate", "input.fifo", "--out", "{out}"},
       "input.fifo", {}, make_fifo},
      {"simulate: /dev/zero as the scene", {"simulate", "/dev/zero", "--dry-run"}, "/dev/zero"},
      {"simulate: a directory as the scene", {"simulate", "adir", "--out", "{out}"}, "adir", {},
       make_subdir},
      {"simulate: a missing scene", {"simulate", "missing.json", "--out", "{out}"}, "missing.json"},
      {"simulate: an empty scene file", {"simulate", "empty.json", "--out", "{out}"}, "empty.json",
       {}, make_empty},
      {"simulate: no SCENE.json", {"simulate", "--out", "{out}"}, "SCENE.json"},
      // Options.
      simulate({"--out", "{out}", "--threads", "0"}, "--threads"),
      simulate({"--out", "{out}", "--threads", "-1"}, "--threads"),
      simulate({"--out", "{out}", "--threads", "1e12"}, "--threads"),
      simulate({"--out", "{out}", "--threads", "4294967297"}, "--threads"),
      simulate({"--out", "{out}", "--threads", "99999"}, "--threads"),
      simulate({"--out", "{out}", "--threads", "two"}, "--threads"),
      simulate({"--out", "{out}", "--sample-every", "0.5 foo rev"}, "--sample-every"),
      simulate({"--out", "{out}", "--sample-every", "-1 rev"}, "--sample-every"),
      simulate({"--out", "{out}", "--sample-every", "0.05"}, "--sample-every"),
      simulate({"--out", "{out}", "--sample-every", "inf rev"}, "--sample-every"),
      simulate({"--out", "{out}", "--dump-every", "-1 s"}, "--dump-every"),
      simulate({"--out", "{out}", "--dump-every", "0.5 qq"}, "--dump-every"),
      simulate({}, "--out"),
      with_setup(simulate({"--out", "existing.txt"}, "--out"), make_file),
      with_setup(simulate({"--out", "existing.txt/sub"}, "--out"), make_file),
      simulate({"--out", "/proc/x"}, "--out"),
      simulate({"--out", "{dir}/o\xff"}, "--out"),
  };
  return cases;
}

const std::vector<Case>& export_cases() {
  static const std::vector<Case> cases = {
      exported("run.revolutions", "1e300"),
      exported("particles.count", "1e12"),
      exported("drum.diameter", "\"6 cm x\""),
      exported("drum.diameter", deep_array()),
      exported("speed", "\"20 rpm\", \"speed\": \"40 rpm\"", "speed"),
      exported("run.settle", "\"1e300 s\""),
      export_options({"--out", "{out}", "--revolutions", "1e300"}, "--revolutions"),
      export_options({"--out", "{out}", "--revolutions", "-1"}, "--revolutions"),
      export_options({"--out", "{out}", "--revolutions", "nan"}, "--revolutions"),
      export_options({"--out", "{out}", "--settle", "-1 s"}, "--settle"),
      export_options({"--out", "{out}", "--settle", "1e300 s"}, "--settle"),
      export_options({"--out", "{out}", "--dump-every", "0 rev"}, "--dump-every"),
      export_options({"--out", "{out}", "--bench-steps", "-5"}, "--bench-steps"),
      export_options({"--out", "{out}", "--bench-steps", "1e12"}, "--bench-steps"),
      export_options({"--out", "{out}", "--bench-steps", "9223372036854775807"}, "--bench-steps"),
      export_options({"--out", "{out}", "--rolling", "sideways"}, "--rolling"),
      with_setup(export_options({"--out", "existing.txt"}, "--out"), make_file),
      export_options({"--out", "/proc/x"}, "--out"),
      export_options({}, "--out"),
      {"export: FIFO as the scene (must not hang)",
       {"export", "liggghts", "input.fifo", "--out", "{out}"}, "input.fifo", {}, make_fifo},
  };
  return cases;
}

}  // namespace scaleup_bad_inputs_scenes

using namespace scaleup_bad_inputs_scenes;

TEST_CASE("bad inputs: simulate", "[cli][bad_inputs]") { run_corpus(simulate_cases(), "simulate"); }

TEST_CASE("bad inputs: export liggghts", "[cli][bad_inputs]") {
  run_corpus(export_cases(), "export");
}
