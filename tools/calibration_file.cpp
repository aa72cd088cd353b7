#include "calibration_file.hpp"

#include "scaleup/scaling.hpp"

namespace scaleup::cli {

AppliedCalibration read_calibration(const std::string& path) {
  const std::string shown = input_excerpt(path, 200);
  const nlohmann::json j = read_json_file(path);
  const InputObject top(j, shown);
  if (!top.has("applies"))
    top.fail("applies", "missing (not a calibration.json of scaleup calibrate)");
  if (top.raw("applies").is_null())
    top.fail("applies",
             "that calibration could not tell kappa from its data (see its "
             "\"finding\"), so there is nothing to apply");
  const InputObject applies = top.object("applies");
  if (!applies.has("transfer_coefficient")) applies.fail("transfer_coefficient", "missing");
  AppliedCalibration c;
  c.file = path;
  dem::read_transfer_law(applies, c.law);
  applies.reject_unknown();
  c.record = {{"file", path},
              {"transfer_coefficient", c.law.transfer_coefficient},
              {"transfer", dem::transfer_name(c.law.transfer)}};
  // What the file says of itself, echoed only where it has the shape calibrate writes.
  if (j.contains("finding") && j["finding"].is_string())
    c.record["finding"] = input_excerpt(j["finding"].get<std::string>(), 300);
  if (j.contains("interval_95") && j["interval_95"].is_array() && j["interval_95"].size() == 2 &&
      j["interval_95"][0].is_number() && j["interval_95"][1].is_number())
    c.record["interval_95"] = j["interval_95"];
  return c;
}

void apply_calibration(const AppliedCalibration& c, dem::ModelSettings& settings) {
  settings.transfer_coefficient = c.law.transfer_coefficient;
  settings.transfer = c.law.transfer;
}

}  // namespace scaleup::cli
