// Particle snapshots as legacy VTK polydata (ParaView reads it; no VTK library needed).
#include "scaleup/dem.hpp"

#include <sstream>

namespace scaleup::dem {

void write_vtk(const Simulation& sim, const std::string& path) {
  std::ostringstream out;
  const std::size_t n = sim.size();
  out.precision(9);
  out << "# vtk DataFile Version 3.0\nscaleup particles t=" << sim.time_s()
      << " s\nASCII\nDATASET POLYDATA\nPOINTS " << n << " double\n";
  for (const Vec3& x : sim.positions()) out << x.x() << ' ' << x.y() << ' ' << x.z() << '\n';
  out << "VERTICES " << n << ' ' << 2 * n << '\n';
  for (std::size_t i = 0; i < n; ++i) out << "1 " << i << '\n';
  out << "POINT_DATA " << n << "\nVECTORS velocity double\n";
  for (const Vec3& v : sim.velocities()) out << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
  out << "SCALARS radius double 1\nLOOKUP_TABLE default\n";
  for (double r : sim.radii()) out << r << '\n';
  out << "SCALARS id int 1\nLOOKUP_TABLE default\n";
  for (int id : sim.ids()) out << id << '\n';
  write_file_atomically(path, out.str());
}

}  // namespace scaleup::dem
