#pragma once
// Test set-up for hits: fighter 0's right arm aimed straight at a target on fighter 1,
// the hand a few centimetres away, fighter 0 sliding in on its rail at a chosen speed.

#include <Eigen/Geometry>
#include <cmath>

#include "kumite/sim/match_state.h"
#include "kumite/sim/world.h"

namespace kumite::test {

/// Targets for a fighter with the arms hanging straight down (elbows at their limit 0).
inline std::array<double, kActuatedDof> armsDown(const Model& m) {
  auto t = m.guardTargets();
  for (const char* name : {"upper_arm_l", "upper_arm_r", "forearm_l", "forearm_r", "hand_l", "hand_r"}) {
    const Bone& b = m.bones[static_cast<std::size_t>(m.boneIndex(name))];
    for (int d = 0; d < actuatedDof(b.joint); ++d) t[static_cast<std::size_t>(b.first_dof + d)] = 0.0;
  }
  const Bone& torso = m.bones[static_cast<std::size_t>(m.torso)];
  for (int d = 0; d < 3; ++d) t[static_cast<std::size_t>(torso.first_dof + d)] = 0.0;
  return t;
}

/// A state in which fighter 0's right hand is `gap` metres from fighter 1's bone
/// `target_bone` (fighter 1 in `defender`'s pose), arm straight and aimed at its centre,
/// fighter 0 moving in at `speed`.
inline MatchState strikeBoneState(const Model& m, int target_bone, double speed, double gap,
                                  const std::array<double, kActuatedDof>& defender) {
  const int shoulder = m.boneIndex("upper_arm_r");
  const Bone& hand = m.bones[static_cast<std::size_t>(m.hand[1])];
  const double r_target = m.bones[static_cast<std::size_t>(target_bone)].radius;
  double distance = 0.9;
  MatchState s;
  World w(m);
  for (int iter = 0; iter < 8; ++iter) {
    s = initialState(m, distance);
    setFighterPose(m, s.fighters[1], defender);
    auto pose = armsDown(m);
    setFighterPose(m, s.fighters[0], pose);
    w.load(s);
    // Aim: the rotation taking the upper arm's rest direction (-z) onto the target direction,
    // in the torso frame, which is the fighter frame here (torso at zero).
    const Eigen::Isometry3d frame = w.fighterFrame(0);
    const Eigen::Vector3d from = frame.inverse() * w.bonePose(0, shoulder).position;
    const Eigen::Vector3d to = frame.inverse() * w.boneCenter(1, target_bone);
    const Eigen::Vector3d dir = (to - from).normalized();
    const Eigen::Vector3d rest(0, 0, -1);
    const Eigen::Vector3d axis = rest.cross(dir).normalized();
    const Eigen::Vector3d rv = axis * std::acos(std::clamp(rest.dot(dir), -1.0, 1.0));
    const Bone& sb = m.bones[static_cast<std::size_t>(shoulder)];
    for (int d = 0; d < 3; ++d) pose[static_cast<std::size_t>(sb.first_dof + d)] = rv[d];
    setFighterPose(m, s.fighters[0], pose);
    w.load(s);
    const double now = (w.boneCenter(1, target_bone) - w.handPosition(0, 1)).norm() - r_target - hand.radius;
    distance -= (now - gap);
  }
  s.fighters[0].rail_vel = speed;
  s.fighters[0].action.rail = Action::kRailScale;
  return s;
}

/// strikeBoneState on fighter 1's head or chest.
inline MatchState strikeState(const Model& m, HitTarget target, double speed, double gap = 0.03) {
  return strikeBoneState(m, target == HitTarget::Head ? m.head : m.torso, speed, gap, armsDown(m));
}

/// Steps up to `frames` frames with both fighters holding their state's action; returns all hits.
inline std::vector<Hit> holdAndStep(World& w, int frames) {
  std::vector<Hit> hits;
  for (int i = 0; i < frames; ++i) {
    const MatchState s = w.save();
    const FrameEvents ev = w.step(s.fighters[0].action, s.fighters[1].action);
    hits.insert(hits.end(), ev.hits.begin(), ev.hits.end());
  }
  return hits;
}

}  // namespace kumite::test
