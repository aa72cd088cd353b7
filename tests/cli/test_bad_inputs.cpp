// The bad-input corpus (issue 15), part 1: the command line itself, `design` and `check`. Each
// line is one case: what is mutated or given, and the key or option the message must name.
#include "cli/bad_inputs.hpp"

namespace scaleup_bad_inputs {

using namespace scaleup::testing::bad_inputs;

// The shipped lab case with one key replaced, designed at --scale 2.
Case lab(const std::string& key, const std::string& raw, const std::string& names = "") {
  return {"design " + key + " = " + value_name(raw), {"design", "{in}", "--scale", "2"},
          names.empty() ? key : names, {"table2_lab.json", key, raw}};
}
// The shipped lab case, with these options.
Case design(std::vector<std::string> options, const std::string& names) {
  const std::string name = listed("design", options);
  options.insert(options.begin(), {"design", "{data}/table2_lab.json"});
  return {name, options, names};
}
// A proposal (Table 3, small slice to large slice) with one key replaced.
Case proposal(const std::string& key, const std::string& raw, const std::string& names = "") {
  return {"check " + key + " = " + value_name(raw), {"check", "{in}"},
          names.empty() ? key : names, {"table3_small_to_large.json", key, raw}};
}
Case check(std::vector<std::string> options, const std::string& names) {
  const std::string name = listed("check", options);
  options.insert(options.begin(), {"check", "{data}/table3_small_to_large.json"});
  return {name, options, names};
}
// A whole file that is not a lab case at all, given to `design`.
Case lab_file(const std::string& name, const std::string& text, const std::string& names) {
  return {"design file: " + name, {"design", "{in}", "--scale", "2"}, names, {"", "", text}};
}

const std::vector<Case>& command_line_cases() {
  static const std::vector<Case> cases = {
      {"unknown subcommand", {"frobnicate"}, "unknown subcommand \"frobnicate\"; expected one of"},
      {"unknown subcommand, not UTF-8", {"fr\xff"}, "unknown subcommand"},
      {"no subcommand", {}, "subcommand"},
      {"unknown sweep kind", {"sweep", "frobnicate", "{data}/tiny_verify_lab.json"},
       "\"frobnicate\""},
      {"unknown export format", {"export", "lammps", "{data}/scenes/tiny_slice.json"},
       "\"lammps\""},
      {"unknown bench", {"bench", "speed"}, "\"speed\""},
      {"unknown top-level option", {"--frobnicate"}, "--frobnicate"},
      {"unknown design option", {"design", "{data}/table2_lab.json", "--scael", "2"}, "--scael"},
      {"extra positional", {"design", "{data}/table2_lab.json", "stray", "--scale", "2"}, "stray"},
      {"option without its value", {"design", "{data}/table2_lab.json", "--scale"}, "--scale"},
      {"flag given a value", {"design", "{data}/table2_lab.json", "--scale", "2", "--json=maybe"},
       "--json"},
      {"option twice", {"check", "{data}/table2_proposal.json", "--tolerance", "2%", "--tolerance",
                        "3%"}, "--tolerance"},
  };
  return cases;
}

const std::vector<Case>& design_cases() {
  static const std::vector<Case> cases = {
      // Nesting that would overflow a recursive parser's or printer's stack.
      lab("drum.diameter", deep_array()),
      lab("speed", deep_object()),
      lab("bogus_key", deep_array()),
      lab("notes", deep_array()),
      lab_file("60,000 nested arrays", deep_array(), "input.json"),
      // Integers that would wrap when narrowed.
      lab("spray.nozzles", "1e12"),
      lab("spray.nozzles", "4294967298"),
      lab("spray.nozzles", "-4294967294"),
      lab("spray.nozzles", "9223372036854775808"),
      lab("spray.nozzles", "18446744073709551617"),
      lab("spray.nozzles", "2.5"),
      lab("spray.nozzles", "0"),
      lab("spray.nozzles", "\"two\""),
      lab("spray.nozzles", "true"),
      lab("spray.nozzles", "null"),
      lab("spray.nozzles", "[2]"),
      // Huge, tiny and non-finite values.
      lab("drum.diameter", "1e308"),
      lab("drum.diameter", "\"1e308 m\""),
      lab("drum.diameter", "\"1e999 cm\""),
      lab("drum.diameter", "1e999"),
      lab("drum.diameter", "\"1e-300 m\""),
      lab("drum.length", "\"1e300 cm\""),
      lab("speed", "\"1e300 rpm\""),
      lab("spray.flow_rate", "1e308"),
      lab("load.mass", "\"1e300 kg\""),
      lab("liquid.volume", "\"1e300 L\""),
      lab("material.particle_density", "1e308"),
      lab("material.particle_diameter", "\"1e-30 m\""),
      lab("drum.diameter", "\"nan cm\""),
      lab("drum.diameter", "\"inf\""),
      lab("drum.diameter", "\"-inf cm\""),
      lab("drum.diameter", "\"-0\""),
      lab("drum.diameter", "\"0 cm\""),
      lab("drum.diameter", "\"-20 cm\""),
      lab("speed", "\"-17 rpm\""),
      lab("spray.flow_rate", "\"inf L/h\""),
      lab("load.fill_level", "\"nan %\""),
      lab("load.fill_level", "\"130 %\""),
      lab("material.packing_fraction", "0.9"),
      lab("material.packing_fraction", "\"inf\""),
      lab("material.pore_volume", "\"-0.6 mL/g\""),
      lab("spray.droplet_diameter", "\"-200 um\""),
      lab("spray.wetted_spot_diameter", "\"-7.5 cm\""),
      // Duplicate keys: the last one must not silently win.
      lab("speed", "\"17 rpm\", \"speed\": \"170 rpm\"", "speed"),
      lab("drum.diameter", "\"20 cm\", \"diameter\": \"40 cm\"", "drum.diameter"),
      lab("spray.nozzles", "2, \"nozzles\": 4", "spray.nozzles"),
      // Wrong types where a quantity is expected.
      lab("drum.diameter", "[20]"),
      lab("drum.diameter", "{\"value\": 20}"),
      lab("drum.diameter", "true"),
      lab("drum.diameter", "null"),
      lab("speed", "[\"17 rpm\"]"),
      lab("load.mass", "false"),
      lab("drum", "\"20 cm\""),
      lab("drum", "[]"),
      lab("source", "5"),
      // Trailing junk, hex, doubled units, no number, unknown or wrong units.
      lab("drum.diameter", "\"20 cm x\""),
      lab("drum.diameter", "\"0x14 cm\""),
      lab("drum.diameter", "\"20cmcm\""),
      lab("drum.diameter", "\"20 cm cm\""),
      lab("drum.diameter", "\"20 qq\""),
      lab("drum.diameter", "\"20 kg\""),
      lab("drum.diameter", "\"\""),
      lab("drum.diameter", "\"cm\""),
      lab("drum.diameter", "\"20 \xff cm\""),
      lab("speed", "\"17 rpm foo\""),
      lab("speed", "\"17 rpmm\""),
      lab("spray.flow_rate", "\"3 L/h/h\""),
      lab("load.mass", "\"1.7 kgs\""),
      lab("material.particle_density", "\"1500 kg/m^3 extra\""),
      lab("material.pore_volume", "\"0.6 mL/g/g\""),
      lab("liquid.volume", "\"1.01 L L\""),
      // Unknown and missing keys.
      lab("spede", "\"17 rpm\""),
      lab("drum.diamter", "\"20 cm\""),
      lab("material.colour", "\"white\""),
      lab("drum.diameter", erase_key),
      lab("speed", erase_key),
      // Physically impossible combinations.
      lab("material.particle_diameter", "\"30 cm\""),
      lab("spray.wetted_spot_diameter", "\"300 cm\""),
      // Whole files that are not a lab case.
      lab_file("truncated", "{\"drum\": {\"diameter\": ", "input.json"),
      lab_file("trailing junk after the document", "{} x", "input.json"),
      lab_file("null", "null", "input.json"),
      lab_file("a number", "20", "input.json"),
      {"design: FIFO as the input (must not hang)", {"design", "input.fifo", "--scale", "2"},
       "input.fifo", {}, make_fifo},
      {"design: /dev/zero as the input", {"design", "/dev/zero", "--scale", "2"}, "/dev/zero"},
      {"design: a directory as the input", {"design", "adir", "--scale", "2"}, "adir", {},
       make_subdir},
      {"design: a missing file", {"design", "missing.json", "--scale", "2"}, "missing.json"},
      {"design: an empty file", {"design", "empty.json", "--scale", "2"}, "empty.json", {},
       make_empty},
      {"design: a file over the size limit", {"design", "huge.json", "--scale", "2"}, "huge.json",
       {}, make_huge},
      {"design: no LAB.json", {"design", "--scale", "2"}, "LAB.json"},
      // Options.
      design({"--scale", "0"}, "--scale"),
      design({"--scale", "-2"}, "--scale"),
      design({"--scale", "inf"}, "--scale"),
      design({"--scale", "nan"}, "--scale"),
      design({"--scale", "1e300"}, "--scale"),
      design({"--scale", "2 cm"}, "--scale"),
      design({"--scale", "2x"}, "--scale"),
      design({"--scale", "0x2"}, "--scale"),
      design({"--scale", ""}, "--scale"),
      design({"--scale", "2\xff"}, "--scale"),
      design({"--diameter", "1e308 m"}, "--diameter"),
      design({"--diameter", "-40 cm"}, "--diameter"),
      design({"--diameter", "40 qq"}, "--diameter"),
      design({"--diameter", "40 cm cm"}, "--diameter"),
      design({"--diameter", "inf cm"}, "--diameter"),
      design({"--diameter", "1e300"}, "--diameter"),
      design({"--diameter", "40 cm", "--length", "-1 m"}, "--length"),
      design({"--length", "60 cm"}, "--length"),
      design({"--scale", "2", "--diameter", "40 cm"}, "--scale"),
      design({}, "--scale"),
      design({"--scale", "2", "--max-rpm", "-5"}, "--max-rpm"),
      design({"--scale", "2", "--max-rpm", "10 qq"}, "--max-rpm"),
      design({"--scale", "2", "--max-rpm", "1e300"}, "--max-rpm"),
      design({"--scale", "2", "--min-rpm", "nan"}, "--min-rpm"),
      design({"--scale", "2", "--max-flow-rate", "inf"}, "--max-flow-rate"),
      design({"--scale", "2", "--min-flow-rate", "1 L/h/h"}, "--min-flow-rate"),
  };
  return cases;
}

const std::vector<Case>& check_cases() {
  static const std::vector<Case> cases = {
      proposal("lab.drum.diameter", "\"10 qq\""),
      proposal("lab.drum.diameter", deep_array()),
      proposal("plant.spray.nozzles", "1e12"),
      proposal("plant.spray.nozzles", "4294967297"),
      proposal("lab.speed", "\"12.7 rpm\", \"speed\": \"127 rpm\"", "lab.speed"),
      proposal("plant.speed", "\"7.35 rpm x\""),
      proposal("plant.speed", "\"inf rpm\""),
      proposal("lab.load.fill_level", "\"1e300 %\""),
      proposal("lab.spray.flow_rate", "\"nan L/h\""),
      proposal("plant.drum.length", "\"-12 cm\""),
      proposal("plant.drum.diameter", "1e308"),
      proposal("plant.material.particle_diameter", "\"40 cm\""),
      proposal("stated_groups", "{\"froude\": \"abc\"}", "stated_groups.froude"),
      proposal("stated_groups", "{\"bogus\": 1}", "stated_groups.bogus"),
      proposal("stated_groups", deep_object()),
      proposal("lab", deep_array()),
      proposal("plant", "null"),
      proposal("lab", "[]"),
      proposal("labb", "{}"),
      proposal("plant", erase_key),
      {"check: a lab case instead of a proposal", {"check", "{data}/table2_lab.json"}, "lab"},
      {"check: FIFO as the input (must not hang)", {"check", "input.fifo"}, "input.fifo", {},
       make_fifo},
      {"check: a directory as the input", {"check", "adir"}, "adir", {}, make_subdir},
      {"check: /dev/zero as the input", {"check", "/dev/zero"}, "/dev/zero"},
      {"check: no PROPOSAL.json", {"check"}, "PROPOSAL.json"},
      check({"--tolerance", "2"}, "--tolerance"),
      check({"--tolerance", "-1%"}, "--tolerance"),
      check({"--tolerance", "nan"}, "--tolerance"),
      check({"--tolerance", "inf"}, "--tolerance"),
      check({"--tolerance", "2 %%"}, "--tolerance"),
      check({"--tolerance", "0x1"}, "--tolerance"),
      check({"--tolerance", ""}, "--tolerance"),
  };
  return cases;
}

}  // namespace scaleup_bad_inputs

using namespace scaleup_bad_inputs;

TEST_CASE("bad inputs: the command line itself", "[cli][bad_inputs]") {
  run_corpus(command_line_cases(), "command_line");
}

TEST_CASE("bad inputs: design", "[cli][bad_inputs]") { run_corpus(design_cases(), "design"); }

TEST_CASE("bad inputs: check", "[cli][bad_inputs]") { run_corpus(check_cases(), "check"); }
