// The task lifecycle: one rule for when a task is active and when it ends.

#include "kumite/control/task.h"

#include <catch2/catch.hpp>

#include "../support.h"
#include "kumite/game/local_session.h"

using namespace kumite;

TEST_CASE("a task is active for tau_MaxTask from the frame it was given", "[task]") {
  const TaskLifecycle life(test::builtinModel());
  CHECK(life.frames() == 15);  // 0.5 s at 30 frames per second
  const Task t = Task::punch(HitTarget::Head, 10);
  CHECK_FALSE(life.active(t, 9));
  CHECK(life.active(t, 10));
  CHECK(life.active(t, 24));
  CHECK_FALSE(life.active(t, 25));
  CHECK_FALSE(life.active(Task{}, 10));
  FighterTasks tasks{};
  tasks[0] = Task::move(Eigen::Vector3d(0, 0, 1), 2);
  tasks[1] = Task::punch(HitTarget::Head, 10);
  const FighterTasks at20 = life.activeAt(tasks, 20);
  CHECK(at20[0].kind == TaskKind::Null);  // given at 2: ran out at 17
  CHECK(at20[1] == tasks[1]);
}

TEST_CASE("a task ends when it runs out or, for a punch, when it lands on its target", "[task]") {
  const TaskLifecycle life(test::builtinModel());
  FighterState fighter;
  FighterTasks tasks{};
  tasks[0] = Task::punch(HitTarget::Head, 10);
  tasks[1] = Task::move(Eigen::Vector3d(0, 0, 1), 10);
  life.expire(tasks, fighter, 12);
  CHECK(tasks[0].kind == TaskKind::Punch);
  CHECK(tasks[1].kind == TaskKind::Move);
  // A hit on the other target, or one from before the punch began, does not end it.
  fighter.hands[0].last_hit_frame = 11;
  fighter.hands[0].last_hit_target = HitTarget::Chest;
  life.expire(tasks, fighter, 12);
  CHECK(tasks[0].kind == TaskKind::Punch);
  fighter.hands[0].last_hit_frame = 9;
  fighter.hands[0].last_hit_target = HitTarget::Head;
  life.expire(tasks, fighter, 12);
  CHECK(tasks[0].kind == TaskKind::Punch);
  fighter.hands[0].last_hit_frame = 12;
  life.expire(tasks, fighter, 13);
  CHECK(tasks[0].kind == TaskKind::Null);
  CHECK(tasks[1].kind == TaskKind::Move);
  life.expire(tasks, fighter, 25);
  CHECK(tasks[1].kind == TaskKind::Null);
}

TEST_CASE("a punch ends when its hand was blocked since it was given; a move does not", "[task][block]") {
  const TaskLifecycle life(test::builtinModel());
  FighterState fighter;
  FighterTasks tasks{};
  tasks[0] = Task::punch(HitTarget::Head, 10);
  tasks[1] = Task::move(Eigen::Vector3d(0, 0, 1), 10);
  // Blocked before the punch was given: an earlier punch's block.
  fighter.hands[0].last_blocked_frame = 9;
  fighter.hands[1].last_blocked_frame = 11;
  life.expire(tasks, fighter, 12);
  CHECK(tasks[0].kind == TaskKind::Punch);
  CHECK_FALSE(TaskLifecycle::blocked(tasks[0], fighter.hands[0]));
  CHECK(tasks[1].kind == TaskKind::Move);  // a hand that bumps an arm while moving keeps moving
  CHECK_FALSE(TaskLifecycle::blocked(tasks[1], fighter.hands[1]));
  // The other hand's block does not end this one's punch.
  fighter.hands[1].last_blocked_frame = 12;
  life.expire(tasks, fighter, 13);
  CHECK(tasks[0].kind == TaskKind::Punch);
  fighter.hands[0].last_blocked_frame = 10;  // blocked in the frame it was given
  CHECK(TaskLifecycle::blocked(tasks[0], fighter.hands[0]));
  CHECK(life.ended(tasks[0], fighter.hands[0], 11));
  life.expire(tasks, fighter, 13);
  CHECK(tasks[0].kind == TaskKind::Null);
  CHECK(tasks[1].kind == TaskKind::Move);
}

TEST_CASE("a task stamped for a later frame has not ended before it begins", "[task]") {
  const TaskLifecycle life(test::builtinModel());
  const Task t = TaskLifecycle::given(Task::punch(HitTarget::Chest, 3), 40);
  CHECK(t.start_frame == 40);
  CHECK_FALSE(life.ended(t, HandState{}, 30));
  CHECK_FALSE(life.active(t, 30));
  CHECK(life.ended(t, HandState{}, 55));
}

TEST_CASE("the local session stamps a task's start frame: the frame it first shapes", "[task]") {
  LocalSessionConfig cfg;
  cfg.wall_clock_cap = false;
  cfg.threads = 1;
  cfg.ai_level = 1;
  LocalSession session(test::builtinModel(), cfg);
  REQUIRE(session.stepBlocking());
  const std::uint32_t now = session.current().frame;
  session.setTask(0, Task::punch(HitTarget::Head, 999));  // whatever the caller wrote
  CHECK(session.tasks()[0][0].start_frame == now + 1);    // the frame under way is already being planned
  CHECK(session.tasks()[0][0].kind == TaskKind::Punch);
}

TEST_CASE("a curved punch's path is resampled to evenly spaced waypoints on the millimetre grid", "[task][curve]") {
  // An L: 0.3 m along x, then 0.2 m along y; 0.5 m in all, so waypoints every 0.1 m.
  const PunchPath p = PunchPath::through({Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0.3, 0, 1), Eigen::Vector3d(0.3, 0.2, 1)});
  REQUIRE(p.curved());
  CHECK(p.size == kPathPoints);
  CHECK(p.point(0).isApprox(Eigen::Vector3d(0, 0, 1)));
  CHECK(p.point(2).isApprox(Eigen::Vector3d(0.2, 0, 1)));
  CHECK(p.point(4).isApprox(Eigen::Vector3d(0.3, 0.1, 1)));
  CHECK(p.point(kPathPoints - 1).isApprox(Eigen::Vector3d(0.3, 0.2, 1)));
  // Rounded to the millimetre, out-of-range coordinates clamped, and exact once rounded.
  const PunchPath q = PunchPath::through({Eigen::Vector3d(0.00049, -0.0006, 99), Eigen::Vector3d(0.00049, -0.0006, 99)});
  CHECK(q.mm[0] == std::array<std::int16_t, 3>{0, -1, 30000});
  CHECK(PunchPath::through({q.point(0)}) == q);
  // A Punch with a path is a different task from the straight one.
  CHECK(Task::curvedPunch(HitTarget::Head, p, 3) != Task::punch(HitTarget::Head, 3));
  CHECK_FALSE(Task::punch(HitTarget::Head, 3).path.curved());
}
