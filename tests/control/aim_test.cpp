// The task default pose: a punching arm aimed, a moving arm reaching.

#include "kumite/control/aim.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "../support.h"
#include "kumite/control/costs.h"

using namespace kumite;

namespace {

// Angle (rad) between fighter 0's shoulder-to-hand direction and its shoulder-to-point one
// once the fighter stands exactly in `targets`.
double aimError(const Model& m, const Plan::Targets& targets, int hand, HitTarget target, double distance) {
  MatchState s = initialState(m, distance);
  setFighterPose(m, s.fighters[0], targets);
  World w(m);
  w.load(s);
  const int shoulder =
      m.bones[static_cast<std::size_t>(m.bones[static_cast<std::size_t>(m.hand[static_cast<std::size_t>(hand)])].parent)].parent;
  const Eigen::Vector3d from = w.bonePose(0, shoulder).position;
  const Eigen::Vector3d to_hand = (w.handPosition(0, hand) - from).normalized();
  const Eigen::Vector3d to_point = (punchPoint(w, 1, target) - from).normalized();
  return std::acos(std::clamp(to_hand.dot(to_point), -1.0, 1.0));
}

}  // namespace

TEST_CASE("an aimed arm points the fist at the punch target", "[aim]") {
  const Model& m = test::builtinModel();
  for (int hand = 0; hand < 2; ++hand)
    for (HitTarget target : {HitTarget::Head, HitTarget::Chest})
      for (double distance : {0.7, 0.8, 0.9}) {
        World w(m);
        w.load(initialState(m, distance));
        FighterTasks tasks{};
        tasks[static_cast<std::size_t>(hand)] = Task::punch(target, 0);
        const Plan::Targets aimed = taskDefaultPose(w, 0, tasks);
        CAPTURE(hand, static_cast<int>(target), distance);
        // The nearly straight elbow (10°) bends the fist a few degrees off the line.
        CHECK(aimError(m, aimed, hand, target, distance) < 8.0 * std::numbers::pi / 180);
        // The guard pose itself points farther off: the aim is what changed.
        CHECK(aimError(m, m.guardTargets(), hand, target, distance) > 12.0 * std::numbers::pi / 180);
      }
}

TEST_CASE("a reaching arm puts the hand centre on a reachable point", "[aim]") {
  const Model& m = test::builtinModel();
  World w(m);
  w.load(initialState(m, 1.0));
  const Eigen::Isometry3d frame = w.fighterFrame(0);
  for (int hand = 0; hand < 2; ++hand)
    for (const Eigen::Vector3d& offset :
         {Eigen::Vector3d(0.15, 0, 0), Eigen::Vector3d(0.05, 0.1, -0.12), Eigen::Vector3d(0.2, -0.1, 0.1)}) {
      const Eigen::Vector3d point = w.handPosition(0, hand) + frame.linear() * offset;
      FighterTasks tasks{};
      tasks[static_cast<std::size_t>(hand)] = Task::move(point, 0);
      MatchState s = initialState(m, 1.0);
      setFighterPose(m, s.fighters[0], taskDefaultPose(w, 0, tasks));
      World posed(m);
      posed.load(s);
      CAPTURE(hand, offset.transpose());
      CHECK((posed.handPosition(0, hand) - point).norm() < 0.002);
    }
}

TEST_CASE("an unreachable point stretches the arm towards it", "[aim]") {
  const Model& m = test::builtinModel();
  World w(m);
  w.load(initialState(m, 1.0));
  const Eigen::Vector3d point = w.handPosition(0, 1) + w.fighterFrame(0).linear() * Eigen::Vector3d(1.5, 0, 0);
  FighterTasks tasks{};
  tasks[1] = Task::move(point, 0);
  MatchState s = initialState(m, 1.0);
  setFighterPose(m, s.fighters[0], taskDefaultPose(w, 0, tasks));
  World posed(m);
  posed.load(s);
  const double before = (w.handPosition(0, 1) - point).norm();
  const double after = (posed.handPosition(0, 1) - point).norm();
  CHECK(after < before - 0.2);
}

TEST_CASE("aiming changes only the punching arm's targets", "[aim]") {
  const Model& m = test::builtinModel();
  World w(m);
  w.load(initialState(m, 0.8));
  FighterTasks tasks{};
  tasks[1] = Task::punch(HitTarget::Head, 0);
  const Plan::Targets aimed = taskDefaultPose(w, 0, tasks);
  const Plan::Targets guard = m.guardTargets();
  const CostModel costs(m);
  int changed = 0;
  for (std::size_t b = 0; b < m.bones.size(); ++b) {
    const Bone& bone = m.bones[b];
    for (int d = 0; d < actuatedDof(bone.joint); ++d) {
      const auto i = static_cast<std::size_t>(bone.first_dof + d);
      if (costs.arm_side[b] == 1)
        changed += aimed[i] != guard[i];
      else
        CHECK(aimed[i] == guard[i]);
    }
  }
  CHECK(changed >= 3);
}
