#pragma once
// Actuator and joint-limit drives of one substep, linearized for the implicit solve in
// joint_space.h. Pure functions of the joint state, so they are unit-testable without Bullet.
//
// Each drive is  torque = tau - H * qddot  over the substep h: `tau` is the drive at the
// position predicted one substep ahead, q + h*qdot, and H = h*kd + h^2*kp is how much of it
// the joint's own acceleration during the substep takes back. Solving for qddot with the
// mass matrix is backward Euler on the springs and dampers, stable at any gain and substep.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "kumite/sim/model.h"

namespace kumite::detail {

/// Rotation vector (axis * angle, |angle| <= pi) of a unit quaternion.
Eigen::Vector3d logMap(const Eigen::Quaterniond& q);
/// Unit quaternion of a rotation vector.
Eigen::Quaterniond expMap(const Eigen::Vector3d& r);

/// One joint's drive (1 or 3 coordinates; for a ball joint in the child bone's frame).
struct JointDrive {
  int dofs = 0;                                          ///< 1 (hinge, rail) or 3 (ball)
  Eigen::Vector3d muscle = Eigen::Vector3d::Zero();      ///< actuator torque at the predicted position, unclamped
  Eigen::Vector3d muscle_h = Eigen::Vector3d::Zero();    ///< actuator's h*kd + h^2*kp per coordinate (diagonal)
  Eigen::Vector3d muscle_max = Eigen::Vector3d::Zero();  ///< actuator torque limit per coordinate
  Eigen::Vector3d limit = Eigen::Vector3d::Zero();       ///< joint-limit torque (never clamped: anatomy, not muscle)
  Eigen::Matrix3d limit_h = Eigen::Matrix3d::Zero();     ///< joint-limit's h*d + h^2*k, in the joint's coordinates
};

/// Drive of a ball joint at orientation `q` (child relative to parent) with angular velocity
/// `omega` (child frame), tracking rotation vector `target` (parent frame, clamped to the
/// bone's limits). Limits bound the parent-frame rotation-vector components.
JointDrive ballDrive(const Bone& bone, const PhysicsParams& physics, const Eigen::Quaterniond& q, const Eigen::Vector3d& omega,
                     Eigen::Vector3d target, double h);

/// Drive of a hinge at angle `q`, rate `qdot`, tracking `target` (clamped to limits).
JointDrive hingeDrive(const Bone& bone, const PhysicsParams& physics, double q, double qdot, double target, double h);

/// Drive of the rail at position `x`, velocity `v`, for a command in [-1, 1]: a velocity
/// servo (no position term) plus the rail's end stops.
JointDrive railDrive(const Rail& rail, double x, double v, double command, double h);

}  // namespace kumite::detail
