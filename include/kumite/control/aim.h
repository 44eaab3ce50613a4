#pragma once
// The default pose of a fighter with tasks: the guard, with each punching arm aimed at its
// target and each moving arm reaching its target. The planner samples n_default_pose
// candidates around this pose; for a hand without a task it is the paper's default pose.
//
// Why: from the guard, a punch is ~6 σ_Pose away in the shoulder alone. Sampled around the
// guard, no candidate of the first frames beats standing still and the hand never leaves
// it (kumite-bench quality: the failed punches). Around the aimed arm the search starts in
// the basin of the strike; around the reaching arm a move starts where it ends.

#include "kumite/control/plan.h"
#include "kumite/control/task.h"
#include "kumite/sim/world.h"

namespace kumite {

/// Joint targets that point fighter `f`'s upper arm at `point` (world) from its shoulder
/// with the elbow almost straight, written into `targets` for that arm (`hand` 0 left, 1
/// right); the torso's current orientation is the shoulder's parent frame.
void aimArm(const World& world, int f, int hand, const Eigen::Vector3d& point, Plan::Targets& targets);

/// Joint targets that put fighter `f`'s `hand` centre at `point` (world), found by damped
/// least squares on the shoulder and elbow from the guard (the torso held as it is now; the
/// wrist straight). An unreachable point gives the arm stretched towards it.
void reachArm(const World& world, int f, int hand, const Eigen::Vector3d& point, Plan::Targets& targets);

/// The guard pose with every arm whose hand has a Punch task aimed at its target (a curved
/// punch's: at the point of its path ahead of the fist, control/costs.h punchAim) and every
/// arm whose hand has a Move task reaching its target.
Plan::Targets taskDefaultPose(const World& world, int f, const FighterTasks& tasks);

}  // namespace kumite
