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

// Bone indices of one arm, hand up to the shoulder's parent (the torso).
struct ArmBones {
  int hand, elbow, shoulder, parent;
};

ArmBones armBones(const Model& m, int hand) {
  ArmBones a{};
  a.hand = m.hand[static_cast<std::size_t>(hand)];
  a.elbow = m.bones[static_cast<std::size_t>(a.hand)].parent;
  a.shoulder = m.bones[static_cast<std::size_t>(a.elbow)].parent;
  a.parent = m.bones[static_cast<std::size_t>(a.shoulder)].parent;
  return a;
}

}  // namespace

void aimArm(const World& world, int f, int hand, const Eigen::Vector3d& point, Plan::Targets& targets) {
  const Model& m = world.model();
  const auto [hand_bone, elbow, shoulder, parent] = armBones(m, hand);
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

namespace {

Eigen::Quaterniond rotation(const Eigen::Vector3d& r) {
  const double a = r.norm();
  return a < 1e-12 ? Eigen::Quaterniond::Identity() : Eigen::Quaterniond(Eigen::AngleAxisd(a, r / a));
}

// An arm's bones and the point to reach, in the shoulder's parent frame.
struct ArmChain {
  const Bone *shoulder, *elbow, *hand;
  Eigen::Vector3d point;

  // Hand centre for shoulder rotation vector `rv` and elbow angle `elbow_angle` (wrist 0).
  Eigen::Vector3d handCentre(const Eigen::Vector3d& rv, double elbow_angle) const {
    const Eigen::Vector3d in_forearm = hand->pivot + hand->com();
    const Eigen::Vector3d in_upper = elbow->pivot + Eigen::AngleAxisd(elbow_angle, elbow->axis) * in_forearm;
    return shoulder->pivot + rotation(rv) * in_upper;
  }
};

}  // namespace

void reachArm(const World& world, int f, int hand, const Eigen::Vector3d& point, Plan::Targets& targets) {
  const Model& m = world.model();
  const auto [hand_bone, elbow, shoulder, parent] = armBones(m, hand);
  const BonePose pp = world.bonePose(f, parent);
  const ArmChain arm{&m.bones[static_cast<std::size_t>(shoulder)], &m.bones[static_cast<std::size_t>(elbow)],
                     &m.bones[static_cast<std::size_t>(hand_bone)], pp.orientation.conjugate() * (point - pp.position)};
  const Plan::Targets guard = m.guardTargets();
  const int s0 = arm.shoulder->first_dof, e0 = arm.elbow->first_dof;
  Eigen::Vector4d x(guard[static_cast<std::size_t>(s0)], guard[static_cast<std::size_t>(s0 + 1)],
                    guard[static_cast<std::size_t>(s0 + 2)], guard[static_cast<std::size_t>(e0)]);
  Eigen::Vector4d lo, hi;
  for (int d = 0; d < 3; ++d)
    lo[d] = arm.shoulder->lower[static_cast<std::size_t>(d)], hi[d] = arm.shoulder->upper[static_cast<std::size_t>(d)];
  lo[3] = arm.elbow->lower[0], hi[3] = arm.elbow->upper[0];
  auto at = [&](const Eigen::Vector4d& v) { return arm.handCentre(v.head<3>(), v[3]); };
  // Damped least squares: the damping keeps steps short near the arm's full stretch and
  // the solution near the guard along the elbow's free swivel.
  // Each step aims at most 5 cm closer, so a far point does not throw the arm around.
  constexpr double kDamping = 0.05, kStep = 1e-6, kMaxReach = 0.05;
  for (int iter = 0; iter < 60; ++iter) {
    const Eigen::Vector3d p = at(x);
    Eigen::Vector3d e = arm.point - p;
    if (e.norm() < 1e-5) break;
    if (e.norm() > kMaxReach) e *= kMaxReach / e.norm();
    Eigen::Matrix<double, 3, 4> J;
    for (int k = 0; k < 4; ++k) {
      Eigen::Vector4d y = x;
      y[k] += kStep;
      J.col(k) = (at(y) - p) / kStep;
    }
    const Eigen::Matrix3d A = J * J.transpose() + kDamping * kDamping * Eigen::Matrix3d::Identity();
    x = (x + J.transpose() * A.ldlt().solve(e)).cwiseMax(lo).cwiseMin(hi);
  }
  for (int d = 0; d < 3; ++d) targets[static_cast<std::size_t>(s0 + d)] = x[d];
  targets[static_cast<std::size_t>(e0)] = x[3];
  targets[static_cast<std::size_t>(arm.hand->first_dof)] = std::clamp(0.0, arm.hand->lower[0], arm.hand->upper[0]);
}

Plan::Targets taskDefaultPose(const World& world, int f, const FighterTasks& tasks) {
  Plan::Targets t = world.model().guardTargets();
  for (int h = 0; h < 2; ++h) {
    const Task& task = tasks[static_cast<std::size_t>(h)];
    // A curved punch's arm points further along its path than the cost's lookahead: the
    // pose is held over the whole plan, and the fist lags the arm.
    if (task.kind == TaskKind::Punch)
      aimArm(world, f, h, punchAim(world, f, task, world.handPosition(f, h), 2 * world.model().planner.path_lookahead), t);
    if (task.kind == TaskKind::Move) reachArm(world, f, h, task.position, t);
  }
  return t;
}

}  // namespace kumite
