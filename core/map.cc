#include "core/map.h"

#include <fstream>
#include <iomanip>

namespace evtrack {

Status WritePly(const SemiDenseMap& map, const std::string& path) {
  std::ofstream f(path);
  if (!f) return Status::Error(path + ": cannot open for writing");
  f << "ply\nformat ascii 1.0\nelement vertex " << map.points.size()
    << "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  f << std::setprecision(7);
  for (const MapPoint& p : map.points)
    f << p.p_world.x() << ' ' << p.p_world.y() << ' ' << p.p_world.z() << '\n';
  if (!f) return Status::Error(path + ": write failed");
  return Status::Ok();
}

}  // namespace evtrack
