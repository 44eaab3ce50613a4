#pragma once
// Small geometry helpers on capsules, shared by the simulation's hit rules and the planner.

#include <Eigen/Core>

namespace kumite {

/// A capsule in world coordinates: the segment a–b swept by a sphere of `radius`.
struct Capsule {
  Eigen::Vector3d a, b;
  double radius = 0;
};

/// Shortest distance between segments p1–q1 and p2–q2.
double segmentDistance(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1, const Eigen::Vector3d& p2,
                       const Eigen::Vector3d& q2);

/// Surface-to-surface distance of two capsules (negative when they overlap).
double capsuleDistance(const Capsule& x, const Capsule& y);

}  // namespace kumite
