// The paper's cost terms on hand-made states.

#include "kumite/control/costs.h"

#include <catch2/catch.hpp>
#include <numbers>

#include "../support.h"
#include "kumite/control/punch_path.h"

using namespace kumite;

namespace {

constexpr double kDeg = std::numbers::pi / 180;

struct Fixture {
  const Model& m = test::builtinModel();
  CostModel costs{m};
  World w{m};
  MatchState s = initialState(m, 0.8);

  // Rotates bone `name`'s joint by `deg` degrees about its first DOF axis in the state.
  void rotate(const char* name, double deg) {
    auto t = m.guardTargets();
    const Bone& b = m.bones[static_cast<std::size_t>(m.boneIndex(name))];
    t[static_cast<std::size_t>(b.first_dof)] += deg * kDeg;
    setFighterPose(m, s.fighters[0], t);
  }
  StateCost cost(const FighterTasks& tasks, const FrameEvents& ev = {}, RolloutMemory* mem = nullptr) {
    w.load(s);
    RolloutMemory local;
    return stateCost(costs, w, 0, tasks, ev, mem ? *mem : local);
  }
};

}  // namespace

TEST_CASE("pose cost is zero in the guard and (angle / sigma_Pose)^2 for one turned bone", "[costs]") {
  Fixture f;
  CHECK(f.cost({}).pose == Approx(0).margin(1e-6));
  f.rotate("hand_l", 20);  // the hand has no children: exactly one bone turns by 20°
  CHECK(f.cost({}).pose == Approx(std::pow(20 * kDeg / f.m.paper.sigma_pose, 2)).epsilon(1e-3));
  f.rotate("forearm_l", 20);  // forearm and hand both turn
  CHECK(f.cost({}).pose == Approx(2 * std::pow(20 * kDeg / f.m.paper.sigma_pose, 2)).epsilon(1e-3));
}

TEST_CASE("pose cost leaves out the arm whose hand has a task", "[costs]") {
  Fixture f;
  f.rotate("forearm_l", 40);
  FighterTasks tasks{};
  CHECK(f.cost(tasks).pose > 7.9);
  tasks[0] = Task::move(Eigen::Vector3d(0, 0, 1.5), 0);
  CHECK(f.cost(tasks).pose == Approx(0).margin(1e-6));
  tasks[0] = Task{};
  tasks[1] = Task::move(Eigen::Vector3d(0, 0, 1.5), 0);  // the other hand: no effect
  CHECK(f.cost(tasks).pose > 7.9);
}

TEST_CASE("move cost is (distance / sigma_Move)^2", "[costs]") {
  Fixture f;
  f.w.load(f.s);
  const Eigen::Vector3d hand = f.w.handPosition(0, 1);
  FighterTasks tasks{};
  tasks[1] = Task::move(hand + Eigen::Vector3d(0.03, 0.0, 0.04), 0);  // 5 cm away
  CHECK(f.cost(tasks).move == Approx(std::pow(0.05 / f.m.paper.sigma_move, 2)).epsilon(1e-6));
  tasks[1].position = hand;
  CHECK(f.cost(tasks).move == Approx(0).margin(1e-9));
}

TEST_CASE("before a hit the punch cost is the hand velocity error over sigma_HandVelocity, squared", "[costs]") {
  Fixture f;
  FighterTasks tasks{};
  tasks[1] = Task::punch(HitTarget::Head, 0);
  // At rest the error is the whole desired velocity: punch_speed.
  CHECK(f.cost(tasks).punch == Approx(std::pow(f.m.planner.punch_speed / f.m.paper.sigma_hand_velocity, 2)).epsilon(1e-9));
  // Moving exactly at the desired velocity costs nothing: give the hand that velocity by
  // sliding the whole fighter along its rail towards a target straight ahead.
  f.w.load(f.s);
  const Eigen::Vector3d to = punchPoint(f.w, 1, HitTarget::Head) - f.w.handPosition(0, 1);
  CHECK(to.x() > 0);
  f.s.fighters[0].rail_vel = 2.0;
  const double c = f.cost(tasks).punch;
  const Eigen::Vector3d v(2.0, 0, 0), want = to.normalized() * f.m.planner.punch_speed;
  CHECK(c == Approx(std::pow((v - want).norm() / f.m.paper.sigma_hand_velocity, 2)).epsilon(1e-6));
}

TEST_CASE("a hit on the punch target earns -PunchPower once; afterwards the hand is pulled to its relaxed place", "[costs]") {
  Fixture f;
  FighterTasks tasks{};
  tasks[1] = Task::punch(HitTarget::Chest, 0);
  FrameEvents ev;
  ev.hits.push_back(Hit{0, 1, HitTarget::Chest, 4.0, 5, 0});
  RolloutMemory mem;
  const double now = f.cost(tasks, ev, &mem).punch;
  CHECK(now == Approx(-punchPower(f.m, 4.0)));
  CHECK(mem.punched[1]);
  // After the hit, in the guard: the hand is where it relaxes to, so the term is ~0.
  CHECK(f.cost(tasks, {}, &mem).punch == Approx(0).margin(1e-6));
  // A hit on the other target or by the other hand does not count.
  RolloutMemory fresh;
  FrameEvents wrong;
  wrong.hits.push_back(Hit{0, 1, HitTarget::Head, 4.0, 5, 0});
  wrong.hits.push_back(Hit{0, 0, HitTarget::Chest, 4.0, 5, 0});
  CHECK(f.cost(tasks, wrong, &fresh).punch > 0);
  CHECK_FALSE(fresh.punched[1]);
}

TEST_CASE("PunchPower maps the scoring speeds onto the paper's range 1000 to 3000", "[costs]") {
  const Model& m = test::builtinModel();
  CHECK(punchPower(m, m.score.hit_speed_min) == Approx(1000));
  CHECK(punchPower(m, m.score.hit_speed_full) == Approx(3000));
  CHECK(punchPower(m, 100) == Approx(3000));
  CHECK(punchPower(m, (m.score.hit_speed_min + m.score.hit_speed_full) / 2) == Approx(2000));
}

TEST_CASE("a task left out of planning by the lifecycle costs nothing", "[costs]") {
  FighterTasks tasks{};
  tasks[0] = Task::move(Eigen::Vector3d(0, 0, 1), 2);
  tasks[1] = Task::punch(HitTarget::Head, 10);
  Fixture f;
  f.w.load(f.s);
  RolloutMemory mem;
  CHECK(stateCost(f.costs, f.w, 0, f.costs.lifecycle.activeAt(tasks, 40), {}, mem).total() == Approx(0).margin(1e-6));
}

namespace {

// A curved punch of fighter 0's right hand at the head along the straight line from `from`
// (world) out to `via` and on to the target point: two legs, resampled onto the path grid.
Task curvedThrough(const World& w, const Eigen::Vector3d& from, const Eigen::Vector3d& via) {
  return Task::curvedPunch(HitTarget::Head, fighterPath(w, 0, {from, via, punchPoint(w, 1, HitTarget::Head)}), 0);
}

}  // namespace

TEST_CASE("a curved punch's path cost is zero on its path and (distance / sigma_Path)^2 off it", "[costs][curve]") {
  Fixture f;
  f.w.load(f.s);
  const Eigen::Vector3d hand = f.w.handPosition(0, 1);
  FighterTasks tasks{};
  // The path starts at the hand: on it, the path term is 0 (up to the millimetre grid).
  tasks[1] = curvedThrough(f.w, hand, hand + f.w.fighterFrame(0).linear() * Eigen::Vector3d(0.1, -0.3, 0));
  CHECK(f.cost(tasks).path == Approx(0).margin(std::pow(0.001 / f.m.planner.sigma_path, 2)));
  // Start the path 6 cm above the hand (straight up, the path leaving sideways): the fist is
  // 6 cm off it, and the cost grows with the square of that.
  const Eigen::Vector3d up = f.w.fighterFrame(0).linear() * Eigen::Vector3d(0, 0, 0.06);
  tasks[1] = curvedThrough(f.w, hand + up, hand + up + f.w.fighterFrame(0).linear() * Eigen::Vector3d(0, -0.3, 0));
  const double d = nearestOnPath(worldPath(f.w, 0, tasks[1].path), hand).distance;
  CHECK(d == Approx(0.06).margin(0.002));
  CHECK(f.cost(tasks).path == Approx(std::pow(d / f.m.planner.sigma_path, 2)).epsilon(1e-9));
  tasks[1] = curvedThrough(f.w, hand + 2 * up, hand + 2 * up + f.w.fighterFrame(0).linear() * Eigen::Vector3d(0, -0.3, 0));
  CHECK(f.cost(tasks).path > 3.5 * std::pow(d / f.m.planner.sigma_path, 2));
  // A straight punch has no path term.
  tasks[1] = Task::punch(HitTarget::Head, 0);
  CHECK(f.cost(tasks).path == 0);
}

TEST_CASE("a curved punch's fist is asked to move along its path, then at the target, and its hit scores as a straight one's",
          "[costs][curve]") {
  Fixture f;
  f.w.load(f.s);
  const Eigen::Vector3d hand = f.w.handPosition(0, 1);
  const Eigen::Vector3d side = hand + f.w.fighterFrame(0).linear() * Eigen::Vector3d(0.05, -0.35, 0);
  FighterTasks tasks{};
  tasks[1] = curvedThrough(f.w, hand, side);
  const double ahead = f.m.planner.path_lookahead;
  // At the start the fist heads along the first leg (sideways), not at the target.
  const Eigen::Vector3d aim = punchAim(f.w, 0, tasks[1], hand, ahead);
  CHECK((aim - hand).normalized().dot((side - hand).normalized()) > 0.99);
  CHECK((aim - hand).norm() == Approx(ahead).margin(0.002));
  // The velocity term uses that direction: at rest its error is the whole punch speed.
  CHECK(f.cost(tasks).punch == Approx(std::pow(f.m.planner.punch_speed / f.m.paper.sigma_hand_velocity, 2)).epsilon(1e-9));
  // Near the path's end the fist aims at the target point itself: the strike.
  const Eigen::Vector3d target = punchPoint(f.w, 1, HitTarget::Head);
  const Eigen::Vector3d near_end = target + (side - target).normalized() * (0.5 * ahead);
  CHECK((punchAim(f.w, 0, tasks[1], near_end, ahead) - target).norm() < 1e-9);
  // A hit that cuts the path short (the fist still at its start) earns nothing ...
  FrameEvents ev;
  ev.hits.push_back(Hit{0, 1, HitTarget::Head, 5.0, 8, 0});
  RolloutMemory short_cut;
  CHECK(f.cost(tasks, ev, &short_cut).punch > 0);
  CHECK_FALSE(short_cut.punched[1]);
  // ... one after the fist came along it earns -PunchPower, as a straight punch's, and ends
  // the path term.
  RolloutMemory mem;
  mem.path_along[1] = nearestOnPath(worldPath(f.w, 0, tasks[1].path), hand).length - f.m.planner.path_lookahead;
  const StateCost at_hit = f.cost(tasks, ev, &mem);
  CHECK(at_hit.punch == Approx(-punchPower(f.m, 5.0)));
  CHECK(at_hit.path == 0);
  CHECK(f.cost(tasks, {}, &mem).path == 0);
}
