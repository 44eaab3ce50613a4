#pragma once
// The paper's cost terms (Method, "Fitness Computation"), evaluated on a World after each
// rollout frame. Fitness is the negated mean of these costs over the visited states.

#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "kumite/control/task.h"
#include "kumite/sim/world.h"

namespace kumite {

/// Constant reference data for the costs, derived once from the Model.
struct CostModel {
  /// Computes the guard pose's bone rotations and hand positions.
  explicit CostModel(const Model& model);
  std::vector<Eigen::Quaterniond> guard_rotation;  ///< per bone, relative to the fighter frame
  std::array<Eigen::Vector3d, 2> guard_hand;       ///< hand centres in the fighter frame at rail 0
  std::vector<int> arm_side;                       ///< per bone: 0 left arm, 1 right arm, -1 not an arm
  TaskLifecycle lifecycle;                         ///< when a task is active
};

/// One state's cost, by term.
struct StateCost {
  double pose = 0;   ///< Σ_b (angle(q_b, q_b^guard) / σ_Pose)², skipping the bones of an arm with a task
  double move = 0;   ///< Σ_h (‖p_h − p_h^desired‖ / σ_Move)² over hands with a Move task
  double punch = 0;  ///< the paper's three-part punch term over hands with a Punch task (a curved punch: aimed along its path,
                     ///< its hit counted once the fist came along it)
  double path = 0;   ///< Σ_h (d(p_h, path_h) / σ_Path)² over hands with a curved Punch not landed yet (ours)
  /// The sum of the terms.
  double total() const { return pose + move + punch + path; }
};

/// What a rollout remembers between frames: whether each hand's punch has landed, and how
/// far along its path a curved punch's fist has come (m; -1 before the rollout's first frame).
struct RolloutMemory {
  std::array<bool, 2> punched{};
  std::array<double, 2> path_along{-1.0, -1.0};
};

/// The point a punch at `target` aims for on fighter `f`: the head centre, or the top of
/// the chest capsule.
Eigen::Vector3d punchPoint(const World& world, int f, HitTarget target);

/// Where fighter `f`'s fist at `fist` heads for on its Punch `task`: for a curved punch the
/// point of its path `lookahead` m beyond the fist's nearest one, until that would pass the
/// path's end; then, and for a straight punch, the target's punchPoint.
Eigen::Vector3d punchAim(const World& world, int f, const Task& task, const Eigen::Vector3d& fist, double lookahead);

/// The paper's PunchPower: maps a scoring hit's closing speed to [punch_power_min, max].
double punchPower(const Model& model, double speed);

/// Cost of the state `world` is in after a rollout frame, for fighter `f` pursuing `tasks`
/// (Null tasks cost nothing); `events` are the frame's events. Updates `memory`.
StateCost stateCost(const CostModel& costs, const World& world, int f, const FighterTasks& tasks, const FrameEvents& events,
                    RolloutMemory& memory);

}  // namespace kumite
