#include "kumite/control/aim.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "kumite/control/costs.h"

namespace kumite {
namespace {

// Elbow bend of the aimed arm: nearly straight, so the fist reaches the target with the
// arm's full length and arrives before the elbow locks.
constexpr double kAimElbow = 10.0 * std::numbers::pi / 180.0;

}  // namespace

void aimArm(const World& world, int f, int hand, const Eigen::Vector3d& point, Plan::Targets& targets) {
  const Model& m = world.model();
  const int hand_bone = m.hand[static_cast<std::size_t>(hand)];
  const int elbow = m.bones[static_cast<std::size_t>(hand_bone)].parent;
  const int shoulder = m.bones[static_cast<std::size_t>(elbow)].parent;
  const int parent = m.bones[static_cast<std::size_t>(shoulder)].parent;
  const Eigen::Quaterniond parent_rot = world.bonePose(f, parent).orientation;
  const Eigen::Vector3d from = world.bonePose(f, shoulder).position;
  const Eigen::Vector3d dir = (parent_rot.conjugate() * (point - from)).normalized();
  // The rotation taking the hanging arm (-z in the bone frame) onto the direction.
  const Eigen::Vector3d rest(0, 0, -1);
  const Eigen::Vector3d axis = rest.cross(dir);
  const double s = axis.norm();
  const Eigen::Vector3d rv = s < 1e-9 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(axis / s * std::atan2(s, rest.dot(dir)));
  const Bone& sb = m.bones[static_cast<std::size_t>(shoulder)];
  for (int d = 0; d < 3; ++d) {
    const auto k = static_cast<std::size_t>(d);
    targets[static_cast<std::size_t>(sb.first_dof + d)] = std::clamp(rv[d], sb.lower[k], sb.upper[k]);
  }
  const Bone& eb = m.bones[static_cast<std::size_t>(elbow)];
  targets[static_cast<std::size_t>(eb.first_dof)] = std::clamp(kAimElbow, eb.lower[0], eb.upper[0]);
  const Bone& wb = m.bones[static_cast<std::size_t>(hand_bone)];
  targets[static_cast<std::size_t>(wb.first_dof)] = std::clamp(0.0, wb.lower[0], wb.upper[0]);
}

Plan::Targets aimedGuard(const World& world, int f, const FighterTasks& tasks) {
  Plan::Targets t = world.model().guardTargets();
  for (int h = 0; h < 2; ++h) {
    const Task& task = tasks[static_cast<std::size_t>(h)];
    if (task.kind == TaskKind::Punch) aimArm(world, f, h, punchPoint(world, 1 - f, task.target), t);
  }
  return t;
}

}  // namespace kumite
