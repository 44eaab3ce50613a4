// Actuators are PD servos; joint limits are stiff one-sided springs (multiples of the joint's
// kp and kd) that are not capped by the actuator's torque limit: they model the anatomy, not
// the muscles. Both act on the position predicted one substep ahead; the implicit part of
// each (its H) is taken back in joint_space.cpp.

#include "actuators.h"

#include <algorithm>
#include <cmath>

namespace kumite::detail {

Eigen::Vector3d logMap(const Eigen::Quaterniond& qin) {
  Eigen::Quaterniond q = qin;
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d v = q.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v;
  const double angle = 2.0 * std::atan2(s, q.w());
  return v * (angle / s);
}

Eigen::Quaterniond expMap(const Eigen::Vector3d& r) {
  const double angle = r.norm();
  if (angle < 1e-12) return Eigen::Quaterniond(1.0, 0.5 * r.x(), 0.5 * r.y(), 0.5 * r.z()).normalized();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, r / angle));
}

namespace {

// One-sided spring-damper pushing the predicted coordinate `x` back inside [lo, hi]; the
// damper acts only while the coordinate moves further out. Returns the torque and its H.
struct Stop {
  double torque = 0, h = 0;
};
Stop limitStop(double x, double rate, double lo, double hi, double k, double d, double step) {
  if (x < lo) {
    const bool out = rate < 0;
    return {k * (lo - x) - (out ? d * rate : 0.0), step * step * k + (out ? step * d : 0.0)};
  }
  if (x > hi) {
    const bool out = rate > 0;
    return {k * (hi - x) - (out ? d * rate : 0.0), step * step * k + (out ? step * d : 0.0)};
  }
  return {};
}

}  // namespace

JointDrive ballDrive(const Bone& bone, const PhysicsParams& physics, const Eigen::Quaterniond& q, const Eigen::Vector3d& omega,
                     Eigen::Vector3d target, double h) {
  JointDrive d;
  d.dofs = 3;
  for (int i = 0; i < 3; ++i)
    target[i] = std::clamp(target[i], bone.lower[static_cast<std::size_t>(i)], bone.upper[static_cast<std::size_t>(i)]);
  const Eigen::Quaterniond q_pred = (q * expMap(omega * h)).normalized();
  const Eigen::Vector3d error = logMap(q_pred.conjugate() * expMap(target));  // child frame
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    d.muscle[i] = bone.kp[k] * error[i] - bone.kd[k] * omega[i];
    d.muscle_h[i] = h * bone.kd[k] + h * h * bone.kp[k];
    d.muscle_max[i] = bone.torque_max[k];
  }

  // Limits on the rotation-vector components, in the parent frame, as stiff as the weakest
  // axis allows (the limit torque reaches every child axis). A child-frame rotation
  // increment moves the parent-frame components by R (to first order), so H = R^T H_p R.
  const Eigen::Vector3d r = logMap(q_pred);
  const Eigen::Matrix3d R = q.toRotationMatrix();
  const Eigen::Vector3d omega_parent = R * omega;
  const double k = physics.joint_limit_stiffness * std::min({bone.kp[0], bone.kp[1], bone.kp[2]});
  const double c = physics.joint_limit_damping * std::min({bone.kd[0], bone.kd[1], bone.kd[2]});
  Eigen::Vector3d lim = Eigen::Vector3d::Zero();
  Eigen::Vector3d lim_h = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    const auto j = static_cast<std::size_t>(i);
    const Stop s = limitStop(r[i], omega_parent[i], bone.lower[j], bone.upper[j], k, c, h);
    lim[i] = s.torque;
    lim_h[i] = s.h;
  }
  d.limit = R.transpose() * lim;
  d.limit_h = R.transpose() * lim_h.asDiagonal() * R;
  return d;
}

JointDrive hingeDrive(const Bone& bone, const PhysicsParams& physics, double q, double qdot, double target, double h) {
  JointDrive d;
  d.dofs = 1;
  target = std::clamp(target, bone.lower[0], bone.upper[0]);
  const double q_pred = q + h * qdot;
  d.muscle[0] = bone.kp[0] * (target - q_pred) - bone.kd[0] * qdot;
  d.muscle_h[0] = h * bone.kd[0] + h * h * bone.kp[0];
  d.muscle_max[0] = bone.torque_max[0];
  const Stop s = limitStop(q_pred, qdot, bone.lower[0], bone.upper[0], physics.joint_limit_stiffness * bone.kp[0],
                           physics.joint_limit_damping * bone.kd[0], h);
  d.limit[0] = s.torque;
  d.limit_h(0, 0) = s.h;
  return d;
}

JointDrive railDrive(const Rail& rail, double x, double v, double command, double h) {
  JointDrive d;
  d.dofs = 1;
  const double v_target = std::clamp(command, -1.0, 1.0) * rail.speed_max;
  d.muscle[0] = rail.gain * (v_target - v);
  d.muscle_h[0] = h * rail.gain;
  d.muscle_max[0] = rail.force_max;
  const Stop s = limitStop(x + h * v, v, rail.lower, rail.upper, rail.limit_stiffness, rail.limit_damping, h);
  d.limit[0] = s.torque;
  d.limit_h(0, 0) = s.h;
  return d;
}

}  // namespace kumite::detail
