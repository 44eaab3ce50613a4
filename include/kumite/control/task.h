#pragma once
// What a player asks of a hand (the paper's tasks): nothing, move it somewhere, or punch.
// One task per hand, so a player can block with one hand and punch with the other.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "kumite/sim/match_state.h"

namespace kumite {

/// The kind of a hand's task.
enum class TaskKind : std::uint8_t {
  Null = 0,   ///< no task: the hand returns to the guard (pose cost only)
  Move = 1,   ///< bring the hand to `position`
  Punch = 2,  ///< strike the opponent's `target` (head or chest) with this hand
};

/// Waypoints of a curved punch's path (the drawn path, resampled evenly along its length).
inline constexpr std::size_t kPathPoints = 6;
/// Largest |coordinate| of a path waypoint, m (the i16 millimetre grid's range, with margin).
inline constexpr double kMaxPathCoordinate = 30.0;

/// The path a curved punch's fist follows before it strikes (hooks, uppercuts): kPathPoints
/// waypoints from the hand to the target, in the puncher's own frame at its current rail
/// position (x towards the opponent, y to its left, z up; World::fighterFrame shifted by
/// the rail), so the path moves with the fighter along the rail. Kept on a 1 mm grid: the
/// planner pursues exactly the path that the wire, the match stream and records carry.
struct PunchPath {
  std::uint8_t size = 0;                                      ///< 0: no path (a straight punch), else kPathPoints
  std::array<std::array<std::int16_t, 3>, kPathPoints> mm{};  ///< waypoints, millimetres

  /// True for a curved punch's path.
  bool curved() const { return size != 0; }
  /// Waypoint `k` in metres (fighter frame at the rail position).
  Eigen::Vector3d point(std::size_t k) const { return Eigen::Vector3d(mm[k][0], mm[k][1], mm[k][2]) * 1e-3; }
  /// The path through `points` (fighter frame, m; at least one), resampled to kPathPoints
  /// waypoints evenly spaced along its length and rounded to the millimetre; coordinates are
  /// clamped to ±kMaxPathCoordinate.
  static PunchPath through(const std::vector<Eigen::Vector3d>& points);

  friend bool operator==(const PunchPath&, const PunchPath&) = default;
};

/// One hand's task.
struct Task {
  TaskKind kind = TaskKind::Null;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< Move: world position of the hand centre
  HitTarget target = HitTarget::None;                  ///< Punch: Head or Chest
  std::uint32_t start_frame = 0;  ///< frame the task was given, stamped by the session (it expires after τ_MaxTask)
  PunchPath path;                 ///< Punch: the curve the fist follows first (none: a straight punch)

  /// A Move task to `p`, given at `frame` (a session's setTask stamps its own frame).
  static Task move(const Eigen::Vector3d& p, std::uint32_t frame = 0) { return {TaskKind::Move, p, HitTarget::None, frame, {}}; }
  /// A Punch task at `t`, given at `frame` (a session's setTask stamps its own frame).
  static Task punch(HitTarget t, std::uint32_t frame = 0) { return {TaskKind::Punch, Eigen::Vector3d::Zero(), t, frame, {}}; }
  /// A curved Punch at `t` whose fist follows `path` first, given at `frame`.
  static Task curvedPunch(HitTarget t, const PunchPath& path, std::uint32_t frame = 0) {
    return {TaskKind::Punch, Eigen::Vector3d::Zero(), t, frame, path};
  }

  friend bool operator==(const Task& a, const Task& b) {
    return a.kind == b.kind && a.position == b.position && a.target == b.target && a.start_frame == b.start_frame &&
           a.path == b.path;
  }
};

/// The tasks of one fighter: [0] left hand, [1] right hand.
using FighterTasks = std::array<Task, 2>;

/// The life of a task, the one rule every user of tasks follows (costs, the AI, the local
/// session, the peer planner): a task is given at a frame the session stamps, is active from
/// then for τ_MaxTask, and becomes Null when it ran out or, for a punch, when it landed (the
/// paper: "if current task is completed, or time spent on task has passed τ_MaxTask") or
/// was blocked (ours: a blocked punch is over, it is not pulled back and thrown again).
class TaskLifecycle {
 public:
  /// The lifecycle under `model`'s τ_MaxTask.
  explicit TaskLifecycle(const Model& model);
  /// τ_MaxTask in frames.
  int frames() const { return frames_; }
  /// True while `task` is active at `frame` (given, not Null, not run out).
  bool active(const Task& task, std::uint32_t frame) const;
  /// `tasks` with every task not active at `frame` replaced by Null.
  FighterTasks activeAt(const FighterTasks& tasks, std::uint32_t frame) const;
  /// True when `task` is a punch that landed on its target since it was given (`hand` is the
  /// state of the hand pursuing it).
  static bool landed(const Task& task, const HandState& hand);
  /// True when `task` is a punch whose hand was blocked (struck an arm of the opponent,
  /// data/params.kv [arm_hit] block_speed_min) since it was given.
  static bool blocked(const Task& task, const HandState& hand);
  /// True when `task` has ended by `frame`: it landed, it was blocked, or its τ_MaxTask ran out.
  bool ended(const Task& task, const HandState& hand, std::uint32_t frame) const;
  /// Ends (sets to Null) every task of `tasks` that has ended by `frame`; `fighter` is the
  /// state of the fighter pursuing them.
  void expire(FighterTasks& tasks, const FighterState& fighter, std::uint32_t frame) const;
  /// `task` given at `frame`: the session stamps the start frame when it takes a task in,
  /// whatever the caller wrote there.
  static Task given(Task task, std::uint32_t frame) {
    task.start_frame = frame;
    return task;
  }

 private:
  int frames_;
};

}  // namespace kumite
