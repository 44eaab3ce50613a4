#include "kumite/sim/arm_hits.h"

#include <algorithm>

namespace kumite {

int armOf(const Model& model, int bone) {
  for (int a = 0; a < 2; ++a)
    for (int b = model.hand[static_cast<std::size_t>(a)]; b > 0 && b != model.torso;
         b = model.bones[static_cast<std::size_t>(b)].parent)
      if (b == bone) return a;
  return -1;
}

bool takesArmHits(const Model& model, int bone) {
  return armOf(model, bone) >= 0 && bone != model.hand[0] && bone != model.hand[1];
}

bool hardArmHit(const ArmHitParams& rules, double speed) { return rules.frames > 0 && speed >= rules.speed_min; }

void weakenArm(const ArmHitParams& rules, FighterState& f, int arm, std::uint32_t frame) {
  // Weak for the rest of this frame and rules.frames more: until (exclusive) frame + 1 + frames.
  const auto until =
      static_cast<std::int32_t>(std::min<std::int64_t>(static_cast<std::int64_t>(frame) + 1 + rules.frames, INT32_MAX));
  std::int32_t& u = f.arm_weak_until[static_cast<std::size_t>(arm)];
  u = std::max(u, until);
}

bool armWeak(const FighterState& f, int arm, std::uint32_t frame) {
  return static_cast<std::int64_t>(frame) < f.arm_weak_until[static_cast<std::size_t>(arm)];
}

int armWeakFramesLeft(const FighterState& f, int arm, std::uint32_t frame) {
  return static_cast<int>(
      std::max<std::int64_t>(0, f.arm_weak_until[static_cast<std::size_t>(arm)] - static_cast<std::int64_t>(frame)));
}

int armRecoveryFramesLeft(const ScoreParams& rules, const FighterState& f, int arm, std::uint32_t frame) {
  // The arm whose hand struck is the one still recovering; the other keeps the guard.
  const std::int32_t start = f.hands[static_cast<std::size_t>(arm)].last_hit_frame;
  if (rules.recovery_torque >= 1 || rules.recovery_frames <= 0 || start < 0) return 0;
  const std::int64_t since = std::max<std::int64_t>(0, static_cast<std::int64_t>(frame) - start);
  return static_cast<int>(std::max<std::int64_t>(0, rules.recovery_frames - since));
}

double recoveryTorqueScale(const ScoreParams& rules, const FighterState& f, int arm, std::uint32_t frame) {
  const int left = armRecoveryFramesLeft(rules, f, arm, frame);
  if (left == 0) return 1.0;
  const double t = static_cast<double>(rules.recovery_frames - left) / rules.recovery_frames;
  return rules.recovery_torque + (1 - rules.recovery_torque) * t;
}

double torqueScale(const Model& model, const FighterState& f, int bone, std::uint32_t frame) {
  const int arm = armOf(model, bone);
  if (arm < 0) return 1.0;
  return (armWeak(f, arm, frame) ? model.arm_hit.torque_factor : 1.0) * recoveryTorqueScale(model.score, f, arm, frame);
}

}  // namespace kumite
