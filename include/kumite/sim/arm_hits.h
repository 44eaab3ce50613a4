#pragma once
// The arm-hit rule as plain functions (the World applies them; tests and the HUD read them):
// a hard hit of the opponent's hand on an upper arm or forearm weakens that arm for a while
// (data/params.kv [arm_hit]). Arm hits score no points.

#include <cstdint>

#include "kumite/sim/match_state.h"
#include "kumite/sim/model.h"

namespace kumite {

/// The arm (0 left, 1 right) whose chain, from the shoulder down to the hand, holds `bone`;
/// -1 for the pelvis, torso and head.
int armOf(const Model& model, int bone);

/// True if `bone` can take an arm hit: an upper arm or forearm (an arm bone but not a hand).
bool takesArmHits(const Model& model, int bone);

/// True if a hit closing at `speed` m/s on an arm is hard enough to weaken it.
bool hardArmHit(const ArmHitParams& rules, double speed);

/// Fighter `f`'s arm_weak_until after a hard hit on arm `arm` during frame `frame`: the arm
/// is weak for the rest of that frame and the next rules.frames frames (a new hit starts the
/// time again, never shortens it).
void weakenArm(const ArmHitParams& rules, FighterState& f, int arm, std::uint32_t frame);

/// True if arm `arm` of `f` is weakened while frame `frame` is stepped.
bool armWeak(const FighterState& f, int arm, std::uint32_t frame);

/// Frames left of arm `arm`'s weakness at the start of frame `frame` (0: full strength).
int armWeakFramesLeft(const FighterState& f, int arm, std::uint32_t frame);

/// Frames left, at frame `frame`, until arm `arm` of `f` has recovered its full torque after its
/// own hand's last scoring hit ([score] recovery_torque and recovery_frames); 0 when it has, or
/// when the rule is off (recovery_torque 1).
int armRecoveryFramesLeft(const ScoreParams& rules, const FighterState& f, int arm, std::uint32_t frame);

/// What the torque limits of arm `arm` of `f` are multiplied by while frame `frame` is stepped
/// for its recovery: recovery_torque right after its hand's scoring hit, rising linearly to 1
/// at recovery_frames (the other arm, and the points' recovery_scope, do not enter).
double recoveryTorqueScale(const ScoreParams& rules, const FighterState& f, int arm, std::uint32_t frame);

/// What the torque limits of `bone` of `f` are multiplied by while frame `frame` is stepped:
/// for an arm bone, [arm_hit] torque_factor while the arm is weakened, times its recovery share
/// (recoveryTorqueScale); 1 for the trunk.
double torqueScale(const Model& model, const FighterState& f, int bone, std::uint32_t frame);

}  // namespace kumite
