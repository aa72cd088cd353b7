// `scaleup export liggghts SCENE.json --out DIR`: the scene as a LIGGGHTS 3.x input deck
// (DIR/in.drum) and drum mesh (DIR/drum.stl), for the side-by-side runs of issue #6 and for
// plant-scale runs that outgrow one machine.
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "liggghts_deck.hpp"
#include "output_files.hpp"
#include "scaleup/dem.hpp"
#include "scaleup/rolling_model_names.hpp"
#include "scaleup/scaling.hpp"
#include "scaleup/verify.hpp"

namespace scaleup::cli {

using verify::parse_interval;
namespace {

struct ExportOptions {
  std::string scene_file, out_dir, settle, revolutions, dump_every, rolling;
  long bench_steps = 0;
};

void run_export_liggghts(const ExportOptions& o) {
  if (o.scene_file.empty())
    throw InputError("SCENE.json: missing (scaleup export liggghts SCENE.json --out DIR)");
  const dem::Scene scene = dem::read_scene(read_json_file(o.scene_file));
  if (o.out_dir.empty())
    throw InputError("--out: missing (the directory for in.drum and drum.stl)");
  DeckOptions deck;
  deck.scene_name = o.scene_file;
  if (!o.settle.empty()) {
    deck.settle_s = parse_quantity(o.settle, Dimension::time, "--settle");
    if (!(*deck.settle_s >= 0.0))
      throw InputError("--settle = " + o.settle + ": must be a time >= 0");
    deck.settle_given = "--settle = " + o.settle;
  }
  if (!o.revolutions.empty()) {
    deck.revolutions = parse_quantity(o.revolutions, Dimension::dimensionless, "--revolutions");
    if (!(*deck.revolutions > 0.0))
      throw InputError("--revolutions = " + o.revolutions + ": must be > 0");
    deck.revolutions_given = "--revolutions = " + o.revolutions;
  }
  if (!o.dump_every.empty()) {
    deck.dump_every_s =
        parse_interval("--dump-every", o.dump_every).seconds(scene.speed_rad_per_s, "--dump-every");
    deck.dump_every_given = "--dump-every = " + o.dump_every;
  }
  if (o.bench_steps < 0 || static_cast<double>(o.bench_steps) > max_deck_steps)
    throw InputError("--bench-steps = " + std::to_string(o.bench_steps) +
                     ": must be >= 0 and at most 1e12");
  deck.bench_steps = o.bench_steps;
  // cdt and epsd2 are LIGGGHTS' own models: the deck runs the scene's, mu_r unchanged.
  const dem::RollingModelNames rolling = dem::rolling_model_names(scene.rolling_model);
  const bool own = rolling.liggghts_runs_it;
  if (own && o.rolling == "torque")
    throw InputError(std::string("--rolling = torque: the scene's rolling_model is ") +
                     std::string(rolling.scene_key) +
                     ", LIGGGHTS' own model, so its mu_r is written unchanged; leave --rolling out");
  if (o.rolling.empty())
    deck.rolling = own ? RollingTransfer::coefficient : RollingTransfer::torque;
  else if (o.rolling == "torque")
    deck.rolling = RollingTransfer::torque;
  else if (o.rolling == "coefficient")
    deck.rolling = RollingTransfer::coefficient;
  else
    throw InputError("--rolling = " + o.rolling + ": expected \"torque\" or \"coefficient\"");

  const DrumMesh mesh = drum_mesh(scene);
  const std::string text = liggghts_deck(scene, mesh, deck);
  make_directory(o.out_dir);
  // The deck last: its presence says that the mesh it reads is in place.
  write_file_atomically(o.out_dir + "/drum.stl", mesh.stl);
  write_file_atomically(o.out_dir + "/in.drum", text);
  // Also in the deck's header; said here too, because a deck that silently lost the spray would
  // be compared with a run that had one.
  for (const std::string& item : deck_omissions(scene, deck))
    std::fprintf(stderr, "scaleup: note: in.drum: %s\n", item.c_str());
  std::printf(
      "wrote %s/in.drum and drum.stl (%ld facets: %d around x %d along the axis%s; facets within "
      "%.3g m "
      "of the cylinder)\nrun: cd %s && liggghts -in in.drum\n",
      o.out_dir.c_str(), mesh.facets, mesh.segments, mesh.rings, mesh.end_caps ? ", end walls" : "",
      mesh.sagitta_m, o.out_dir.c_str());
}

}  // namespace

void add_export_command(CLI::App& app) {
  CLI::App* exp = app.add_subcommand("export", "Write a scene for another DEM code.");
  exp->require_subcommand(1);
  auto options = std::make_shared<ExportOptions>();
  CLI::App* cmd = exp->add_subcommand(
      "liggghts",
      "Write DIR/in.drum, a LIGGGHTS 3.x input deck (atom_style granular, hertz tangential history "
      "rolling_friction cdt, the scene's materials and time step), and DIR/drum.stl, the drum as a "
      "rotating mesh: insert the particle count, settle run.settle with the drum at rest, turn it "
      "run.revolutions and dump positions (dump_*.txt: id x y z radius vx vy vz) every 1/20 "
      "revolution of the last one. The deck's header lists where the physics of the two codes "
      "differs and every part of the scene the deck does not carry (spray, liquid, sampling, "
      "replay, ...), which stderr also names, one 'scaleup: note:' line each. Exit codes: 0 "
      "written, 2 bad input (one line naming the key).");
  cmd->add_option("SCENE.json", options->scene_file, "scene file (as for scaleup simulate)")
      ->type_name("FILE");
  cmd->add_option("--out", options->out_dir, "output directory, created if missing (required)")
      ->type_name("DIR");
  cmd->add_option(
         "--settle", options->settle,
         "settle this long instead of run.settle (a time: \"0.5 s\"); LIGGGHTS always settles "
         "the whole time")
      ->type_name("TIME");
  cmd->add_option("--revolutions", options->revolutions,
                  "turn this many revolutions instead of run.revolutions")
      ->type_name("N");
  cmd->add_option("--dump-every", options->dump_every,
                  "interval between dumps in the last revolution: \"0.05 rev\" (default) or a time")
      ->type_name("INTERVAL");
  cmd->add_option(
         "--bench-steps", options->bench_steps,
         "benchmark deck: after settling and 0.3 s of rotation, run N steps twice (timed by "
         "LIGGGHTS' 'Loop time' lines), no dumps")
      ->type_name("N");
  cmd->add_option(
         "--rolling", options->rolling,
         "particle-particle rolling coefficient of a type A scene: \"torque\" (default) writes 2 x "
         "mu_r so that cdt's torque, which uses R_i R_j / (R_i + R_j), equals type A's mu_r F_n "
         "R_i for equal spheres; \"coefficient\" writes mu_r as given (always, for a scene with "
         "rolling_model cdt or epsd2)")
      ->type_name("HOW");
  cmd->callback([options] { run_export_liggghts(*options); });
}

}  // namespace scaleup::cli
