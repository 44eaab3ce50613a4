#include "joint_space.h"

#include <algorithm>
#include <cmath>

namespace kumite::detail {

JointSpace::JointSpace(const Model& model) : model_(model) {
  const std::size_t nb = model.bones.size();
  offset_.resize(nb);
  for (const Bone& b : model.bones) inertia_.push_back(b.inertia());
  chain_.resize(nb);
  for (std::size_t i = 0; i < nb; ++i) {
    const Bone& b = model.bones[i];
    offset_[i] = b.joint == JointType::Rail ? 0 : 1 + b.first_dof;
  }
  for (std::size_t i = 0; i < nb; ++i) {
    std::vector<Column> c;
    for (int j = static_cast<int>(i); j >= 0; j = model.bones[static_cast<std::size_t>(j)].parent) {
      const Bone& b = model.bones[static_cast<std::size_t>(j)];
      const int dofs = b.joint == JointType::Ball ? 3 : 1;
      for (int d = dofs - 1; d >= 0; --d) c.push_back({j, d, offset_[static_cast<std::size_t>(j)] + d});
    }
    std::reverse(c.begin(), c.end());
    chain_[i] = std::move(c);
  }
  mass_.setZero();
  system_.setZero();
  work_.setZero();
  for (CoordVector* v : {&gravity_, &rhs_, &accel_, &torque_, &muscle_, &muscle_h_, &muscle_max_, &held_}) v->setZero();
}

void JointSpace::update(const std::vector<BoneFrame>& frames, const Eigen::Vector3d& gravity) {
  mass_.setZero();
  gravity_.setZero();
  // Column k of bone b's Jacobian at its COM: angular a_k, linear a_k x (com - pivot) for a
  // rotation, the axis itself for the rail. M = sum_b m Jv^T Jv + Jw^T I_world Jw.
  std::array<Eigen::Vector3d, kCoords> ang, lin, iang;
  for (std::size_t b = 0; b < frames.size(); ++b) {
    const Bone& bone = model_.bones[b];
    const BoneFrame& fb = frames[b];
    const Eigen::Matrix3d inertia = fb.rotation * inertia_[b].asDiagonal() * fb.rotation.transpose();
    const auto& chain = chain_[b];
    for (std::size_t k = 0; k < chain.size(); ++k) {
      const Column& c = chain[k];
      const Bone& j = model_.bones[static_cast<std::size_t>(c.bone)];
      const BoneFrame& fj = frames[static_cast<std::size_t>(c.bone)];
      if (j.joint == JointType::Rail) {
        ang[k].setZero();
        lin[k] = fj.rotation.col(0);
      } else {
        ang[k] = j.joint == JointType::Ball ? Eigen::Vector3d(fj.rotation.col(c.axis)) : Eigen::Vector3d(fj.rotation * j.axis);
        lin[k] = ang[k].cross(fb.com - fj.pivot);
      }
      iang[k] = inertia * ang[k];
      gravity_[c.coord] += bone.mass * lin[k].dot(gravity);
    }
    for (std::size_t r = 0; r < chain.size(); ++r)
      for (std::size_t s = 0; s <= r; ++s) {
        const double v = bone.mass * lin[r].dot(lin[s]) + ang[r].dot(iang[s]);
        mass_(chain[r].coord, chain[s].coord) += v;
        if (r != s) mass_(chain[s].coord, chain[r].coord) += v;
      }
  }
}

const CoordVector& JointSpace::solve(const std::vector<JointDrive>& drives) {
  system_ = mass_;
  rhs_ = gravity_;
  for (std::size_t b = 0; b < drives.size(); ++b) {
    const JointDrive& d = drives[b];
    const int o = offset_[b];
    for (int r = 0; r < d.dofs; ++r) {
      rhs_[o + r] += d.limit[r];
      for (int s = 0; s < d.dofs; ++s) system_(o + r, o + s) += d.limit_h(r, s);
      muscle_[o + r] = d.muscle[r];
      muscle_h_[o + r] = d.muscle_h[r];
      muscle_max_[o + r] = d.muscle_max[r];
    }
  }
  clamped_.fill(false);
  // A coordinate whose muscle saturates gives a constant torque: hold it, solve again. Each
  // pass holds at least one more coordinate, so this ends within n passes.
  for (int pass = 0; pass <= kCoords; ++pass) {
    CoordMatrix& a = work_;
    a = system_;
    for (int i = 0; i < kCoords; ++i) {
      const auto k = static_cast<std::size_t>(i);
      accel_[i] = rhs_[i] + (clamped_[k] ? held_[i] : muscle_[i]);
      if (!clamped_[k]) a(i, i) += muscle_h_[i];
    }
    // The first pass sees the same matrix in every substep of a frame (M is updated once per
    // frame, the drive gains are constant) unless a joint limit engages: factor it once.
    Eigen::LLT<CoordMatrix>& llt = pass == 0 ? first_llt_ : llt_;
    if (pass != 0 || !first_factored_ || a != first_matrix_) {
      llt.compute(a);
      if (pass == 0) {
        first_matrix_ = a;
        first_factored_ = true;
      }
    }
    accel_ = llt.solve(accel_);
    bool changed = false;
    for (int i = 0; i < kCoords; ++i) {
      const auto k = static_cast<std::size_t>(i);
      if (clamped_[k]) continue;
      const double t = muscle_[i] - muscle_h_[i] * accel_[i];
      if (std::abs(t) > muscle_max_[i]) {
        clamped_[k] = true;
        held_[i] = std::clamp(t, -muscle_max_[i], muscle_max_[i]);
        changed = true;
      }
    }
    if (!changed) break;
  }
  for (int i = 0; i < kCoords; ++i)
    torque_[i] = clamped_[static_cast<std::size_t>(i)] ? held_[i] : muscle_[i] - muscle_h_[i] * accel_[i];
  // The joint limits' share: tau_lim - H_lim * qddot, joint by joint.
  for (std::size_t b = 0; b < drives.size(); ++b) {
    const JointDrive& d = drives[b];
    const int o = offset_[b];
    for (int r = 0; r < d.dofs; ++r) {
      double t = d.limit[r];
      for (int s = 0; s < d.dofs; ++s) t -= d.limit_h(r, s) * accel_[o + s];
      torque_[o + r] += t;
    }
  }
  return torque_;
}

}  // namespace kumite::detail
