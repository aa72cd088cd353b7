// `scaleup check PROPOSAL.json [--tolerance T] [--json]`: are a stated lab and plant similar?
#include "commands.hpp"
#include "design_text.hpp"
#include "option_checks.hpp"

#include "scaleup/scaling.hpp"

#include <cstdio>
#include <memory>

namespace scaleup::cli {
namespace {

struct CheckOptions {
  std::string proposal_file;
  std::optional<double> tolerance;  // checked while the command line is parsed
  bool json = false;
};

void run_check(const CheckOptions& o) {
  if (o.proposal_file.empty())
    throw InputError("PROPOSAL.json: missing (scaleup check PROPOSAL.json)");
  const double tolerance = o.tolerance.value_or(0.02);
  const CheckReport report = check_proposal(read_json_file(o.proposal_file), tolerance);
  // Built and checked for non-finite numbers (to_json) before anything is printed.
  const nlohmann::json document = to_json(report);
  const std::string out = o.json ? document.dump(2) + "\n" : check_text(report, o.proposal_file);
  std::fputs(out.c_str(), stdout);
}

}  // namespace

void add_check_command(CLI::App& app) {
  auto options = std::make_shared<CheckOptions>();
  CLI::App* cmd = app.add_subcommand(
      "check",
      "Check a proposal (a lab and a plant setting) against the five groups: each group at both "
      "scales, plant/lab, kept or not, and the plant's settings against what the rules give. "
      "Exits 0 whether or not the groups are kept (see all_groups_kept in --json).");
  cmd->add_option("PROPOSAL.json", options->proposal_file,
                  "proposal: {\"lab\": {...}, \"plant\": {...}} in the lab-case format, optional "
                  "\"stated_groups\" (values a source prints for the groups)")
      ->type_name("FILE");
  // "2%" and "0.02" are the same tolerance; a bare 2 would be 200 % and is refused.
  add_quantity(cmd, "--tolerance", options->tolerance, Dimension::dimensionless, 1.0,
               tolerance_limits,
               "largest relative deviation plant/lab - 1 that counts as kept: a fraction "
               "(0.02) or a percentage (2%); default 2%")
      ->type_name("FRACTION");
  cmd->add_flag("--json", options->json,
                "print one JSON document (SI units in the key names) instead of the table");
  cmd->callback([options] { run_check(*options); });
}

}  // namespace scaleup::cli
