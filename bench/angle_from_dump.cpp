// The dynamic angle of repose of LIGGGHTS custom dumps (`id x y z radius [vx vy vz]`, as the
// deck of `scaleup export liggghts` writes them), measured by scaleup's own observer: each dump is
// loaded into a Simulation of the same scene and passed to dem::observe, so the free-surface fit
// (lib/dem/src/observers.cpp: tops of contacting particles in one-diameter columns, wall columns
// dropped, line through the central 70 % of the chord) is the very code that measures scaleup's
// runs, not a copy of it. Averages as `scaleup simulate` does over its last revolution.
//   angle_from_dump SCENE.json dump_*.txt
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "scaleup/dem.hpp"
#include "scaleup/scaling.hpp"

using namespace scaleup;

namespace {

std::vector<dem::ParticleState> read_dump(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read");
  std::string line;
  long count = -1;
  while (std::getline(in, line)) {
    if (line.rfind("ITEM: NUMBER OF ATOMS", 0) == 0) {
      std::getline(in, line);
      count = std::stol(line);
    } else if (line.rfind("ITEM: ATOMS", 0) == 0) {
      break;
    }
  }
  std::istringstream header(line.substr(11));
  std::map<std::string, int> column;
  std::string name;
  for (int k = 0; header >> name; ++k) column[name] = k;
  for (const char* needed : {"x", "y", "z", "radius"})
    if (!column.count(needed))
      throw std::runtime_error(path + ": no column '" + needed + "' in the dump");
  const bool moving = column.count("vx") && column.count("vy") && column.count("vz");
  std::vector<dem::ParticleState> particles;
  std::vector<double> value(column.size());
  while (count-- > 0 && std::getline(in, line)) {
    std::istringstream row(line);
    for (double& v : value) row >> v;
    if (!row) throw std::runtime_error(path + ": short row: " + line);
    dem::ParticleState p;
    p.position = dem::Vec3(value[column["x"]], value[column["y"]], value[column["z"]]);
    if (moving)
      p.velocity = dem::Vec3(value[column["vx"]], value[column["vy"]], value[column["vz"]]);
    p.radius_m = value[column["radius"]];
    particles.push_back(p);
  }
  if (count >= 0) throw std::runtime_error(path + ": fewer atoms than its header says");
  return particles;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: angle_from_dump SCENE.json DUMP...\n");
    return 2;
  }
  try {
    const dem::Scene scene = dem::read_scene(read_json_file(argv[1]));
    std::vector<double> angles;
    for (int k = 2; k < argc; ++k) {
      const dem::Simulation sim(scene, read_dump(argv[k]));
      const dem::Observables o = dem::observe(sim);
      // As `scaleup simulate`: a fit leaves angle and bend at exactly zero when it found no
      // surface.
      const bool fitted = o.angle_of_repose_deg != 0.0 || o.surface_bend_deg != 0.0;
      std::printf(
          "%s: %zu particles, angle %.2f deg, bend %.2f deg, fill %.3f, mean speed %.4f m/s, "
          "wall slip %.3f, coordination %.2f%s\n",
          argv[k], sim.size(), o.angle_of_repose_deg, o.surface_bend_deg, o.fill_level,
          o.mean_speed_m_per_s, o.wall_slip_ratio, o.coordination_number,
          fitted ? "" : " (no surface fitted: left out)");
      if (fitted) angles.push_back(o.angle_of_repose_deg);
    }
    if (angles.empty()) {
      std::printf("angle of repose: no surface fitted in any dump\n");
      return 1;
    }
    double mean = 0.0, var = 0.0;
    for (double a : angles) mean += a;
    mean /= angles.size();
    for (double a : angles) var += (a - mean) * (a - mean);
    const double sd = angles.size() > 1 ? std::sqrt(var / (angles.size() - 1)) : 0.0;
    std::printf("angle of repose %.2f deg (std %.2f, %zu dumps)\n", mean, sd, angles.size());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "angle_from_dump: %s\n", e.what());
    return 2;
  }
  return 0;
}
