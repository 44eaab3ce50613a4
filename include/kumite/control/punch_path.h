#pragma once
// The geometry of a curved punch's path (Task::path): between the puncher's frame, where the
// path is kept, and the world, where the fist is; and the nearest point of the path to a
// fist, which the planner's path-following cost and the quality bench measure.

#include <Eigen/Core>
#include <array>
#include <vector>

#include "kumite/control/task.h"
#include "kumite/sim/world.h"

namespace kumite {

/// A path's waypoints in world coordinates.
using WorldPath = std::array<Eigen::Vector3d, kPathPoints>;

/// `path` of fighter `f` in the world as `world` stands now (the fighter's frame at its
/// current rail position).
WorldPath worldPath(const World& world, int f, const PunchPath& path);

/// The path through `points` (world coordinates, in drawing order; at least one) kept in
/// fighter `f`'s frame at its current rail position (PunchPath::through resamples it).
PunchPath fighterPath(const World& world, int f, const std::vector<Eigen::Vector3d>& points);

/// Where a point is relative to a path.
struct PathNearest {
  double distance = 0;                              ///< m from the point to the path
  double along = 0;                                 ///< m along the path to the nearest point
  double length = 0;                                ///< m, the whole path
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< the nearest point of the path
};

/// The point of the polyline `path` nearest to `p` (the first one along the path on a tie).
PathNearest nearestOnPath(const WorldPath& path, const Eigen::Vector3d& p);

/// The point `along` metres along `path` (clamped to its ends).
Eigen::Vector3d pointAlong(const WorldPath& path, double along);

}  // namespace kumite
