#pragma once
// The tutorial: short steps that teach middle-level control the way the paper's players
// learned it. Punch the head with the left hand, the chest with the right, drag a hand to
// block, step with W/S, turn the camera, change the game speed. Each step is checked from
// what happened in the match (its hits, the player's tasks, where the hand and the fighter
// went, the camera, the game speed), never from a timer: a step not done is never passed.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "kumite/control/task.h"
#include "kumite/sim/world.h"

namespace kumite::client {

/// What the tutorial looks at, once per window frame.
struct TutorialView {
  std::uint32_t frame = 0;                                                                 ///< the match's frame
  std::vector<Hit> hits;                                                                   ///< scoring hits since the last look
  FighterTasks tasks{};                                                                    ///< the player's tasks
  std::array<Eigen::Vector3d, 2> hands{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};  ///< the player's hands, world m
  double rail = 0;          ///< the player's rail position, m (positive towards the opponent)
  double camera_yaw = 0;    ///< rad
  double camera_pitch = 0;  ///< rad
  double game_speed = 0.2;
};

/// One step: what it asks, and the hint under it.
struct TutorialStep {
  std::string name;  ///< short and stable (reports, tests): punch-head, punch-chest, block, step, camera, speed
  std::string title;
  std::string hint;
};

/// The tutorial's progress.
class Tutorial {
 public:
  /// Where the hand must get to (m from its Move target) for the block step.
  static constexpr double kBlockReach = 0.10;
  /// How far the fighter must step each way on the rail, m.
  static constexpr double kStep = 0.06;
  /// How far the camera must turn (yaw or pitch), rad (30 degrees).
  static constexpr double kTurn = 0.5236;

  /// Starts at the first step; `local` is the player's fighter (for the hits).
  explicit Tutorial(int local);

  /// Looks at one frame; true when this look finished a step (the next one starts).
  bool observe(const TutorialView& view);

  /// The steps.
  static const std::vector<TutorialStep>& steps();
  /// The step under way (steps().size() once all are done).
  std::size_t step() const { return step_; }
  /// True once every step is done.
  bool done() const { return step_ >= steps().size(); }
  /// What is done of the step under way, for the panel ("towards: done, away: not yet").
  std::string progress() const;

 private:
  void begin(const TutorialView& view);

  int local_;
  std::size_t step_ = 0;
  bool started_ = false;  // the step under way has taken its starting values
  std::uint32_t start_frame_ = 0;
  double start_rail_ = 0, max_rail_ = 0, start_yaw_ = 0, start_pitch_ = 0, start_speed_ = 0;
  bool stepped_in_ = false;
};

}  // namespace kumite::client
