#include "kumite/control/punch_path.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace kumite {

WorldPath worldPath(const World& world, int f, const PunchPath& path) {
  const Eigen::Isometry3d frame = world.fighterFrame(f);
  const Eigen::Vector3d rail(world.railPosition(f), 0, 0);
  WorldPath out;
  for (std::size_t k = 0; k < kPathPoints; ++k) out[k] = frame * (path.point(k) + rail);
  return out;
}

PunchPath fighterPath(const World& world, int f, const std::vector<Eigen::Vector3d>& points) {
  const Eigen::Isometry3d to_fighter = world.fighterFrame(f).inverse();
  const Eigen::Vector3d rail(world.railPosition(f), 0, 0);
  std::vector<Eigen::Vector3d> local;
  local.reserve(points.size());
  for (const Eigen::Vector3d& p : points) local.push_back(to_fighter * p - rail);
  return PunchPath::through(local);
}

PathNearest nearestOnPath(const WorldPath& path, const Eigen::Vector3d& p) {
  PathNearest best;
  best.distance = std::numeric_limits<double>::infinity();
  double along = 0;
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const Eigen::Vector3d seg = path[k + 1] - path[k];
    const double len2 = seg.squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - path[k]).dot(seg) / len2, 0.0, 1.0) : 0.0;
    const Eigen::Vector3d q = path[k] + t * seg;
    const double d = (p - q).norm();
    const double len = std::sqrt(len2);
    if (d < best.distance) best = {d, along + t * len, 0, q};
    along += len;
  }
  best.length = along;
  return best;
}

Eigen::Vector3d pointAlong(const WorldPath& path, double along) {
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const double len = (path[k + 1] - path[k]).norm();
    if (along <= len)
      return len > 0 ? Eigen::Vector3d(path[k] + (path[k + 1] - path[k]) * (std::max(0.0, along) / len)) : path[k];
    along -= len;
  }
  return path.back();
}

}  // namespace kumite
