// World physics: actuators, joint limits, rail, collisions, queries.

#include "kumite/sim/world.h"

#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <numbers>

#include "../support.h"
#include "kumite/sim/scenario.h"
#include "strike.h"

using namespace kumite;

namespace {

constexpr double kDeg = std::numbers::pi / 180;

// Largest deviation (rad) of fighter `f`'s joints from `targets`: the rotation angle between
// the ball joint's orientation and the target's, the angle difference for hinges.
double worstJointError(const Model& m, const FighterState& f, const std::array<double, kActuatedDof>& targets) {
  double worst = 0;
  std::size_t k = 0;
  for (const auto& b : m.bones) {
    if (b.joint == JointType::Ball) {
      const Eigen::Quaterniond q(f.joint_pos[k + 3], f.joint_pos[k], f.joint_pos[k + 1], f.joint_pos[k + 2]);
      Eigen::Vector3d rv;
      for (int d = 0; d < 3; ++d)
        rv[d] = std::clamp(targets[static_cast<std::size_t>(b.first_dof + d)], b.lower[static_cast<std::size_t>(d)],
                           b.upper[static_cast<std::size_t>(d)]);
      const Eigen::Quaterniond t =
          rv.norm() > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(rv.norm(), rv.normalized())) : Eigen::Quaterniond::Identity();
      worst = std::max(worst, q.angularDistance(t));
      k += 4;
    } else if (b.joint == JointType::Hinge) {
      const double t = std::clamp(targets[static_cast<std::size_t>(b.first_dof)], b.lower[0], b.upper[0]);
      worst = std::max(worst, std::abs(f.joint_pos[k] - t));
      k += 1;
    }
  }
  return worst;
}

}  // namespace

TEST_CASE("a fighter holding its guard pose stays in it", "[world]") {
  const Model& m = test::builtinModel();
  World w(m);
  const Eigen::Vector3d hand0 = w.handPosition(0, 1);
  for (int i = 0; i < 150; ++i) w.step(Action::guard(m), Action::guard(m));
  const MatchState s = w.save();
  for (const auto& f : s.fighters) CHECK(worstJointError(m, f, m.guardTargets()) < 3 * kDeg);
  CHECK((w.handPosition(0, 1) - hand0).norm() < 0.03);
  CHECK(w.maxJointSpeed(0) < 0.05);
  CHECK(std::abs(s.fighters[0].rail_pos) < 0.005);
}

TEST_CASE("actuators bring the joints to new targets", "[world]") {
  const Model& m = test::builtinModel();
  World w(m);
  const auto block = keyPose(m, KeyPose::Block);
  const Action a = Action::fromTargets(block, 0);
  for (int i = 0; i < 45; ++i) w.step(a, Action::guard(m));
  CHECK(worstJointError(m, w.save().fighters[0], a.targetsRadians()) < 6 * kDeg);
}

TEST_CASE("targets beyond the joint limits are held at the limits", "[world]") {
  const Model& m = test::builtinModel();
  World w(m);
  auto t = m.guardTargets();
  const Bone& elbow = m.bones[static_cast<std::size_t>(m.boneIndex("forearm_r"))];
  const Bone& torso = m.bones[static_cast<std::size_t>(m.torso)];
  t[static_cast<std::size_t>(elbow.first_dof)] = -90 * kDeg;      // hyperextension
  t[static_cast<std::size_t>(torso.first_dof + 2)] = 120 * kDeg;  // twist far past the limit
  const Action a = Action::fromTargets(t, 0);
  for (int i = 0; i < 60; ++i) w.step(a, Action::guard(m));
  const MatchState s = w.save();
  const auto& f = s.fighters[0];
  // Hinge angle of the right elbow and the torso's rotation vector, from the state.
  std::size_t k = 0;
  double elbow_angle = 0;
  Eigen::Vector3d torso_rv = Eigen::Vector3d::Zero();
  for (const auto& b : m.bones) {
    if (b.joint == JointType::Ball) {
      if (&b == &torso) {
        const Eigen::AngleAxisd aa(
            Eigen::Quaterniond(f.joint_pos[k + 3], f.joint_pos[k], f.joint_pos[k + 1], f.joint_pos[k + 2]));
        torso_rv = aa.axis() * aa.angle();
      }
      k += 4;
    } else if (b.joint == JointType::Hinge) {
      if (&b == &elbow) elbow_angle = f.joint_pos[k];
      k += 1;
    }
  }
  CHECK(elbow_angle > elbow.lower[0] - 2 * kDeg);
  CHECK(elbow_angle < elbow.lower[0] + 5 * kDeg);  // gravity sags the straight arm a little
  CHECK(torso_rv.z() < torso.upper[2] + 3 * kDeg);
  CHECK(torso_rv.z() > torso.upper[2] - 5 * kDeg);
}

TEST_CASE("the pelvis moves along its rail on command within the rail and speed limits", "[world]") {
  const Model& m = test::builtinModel();
  World w(m);
  Action in = Action::guard(m), out = Action::guard(m);
  in.rail = Action::kRailScale;
  out.rail = -Action::kRailScale;
  double fastest = 0;
  for (int i = 0; i < 45; ++i) {
    w.step(in, out);
    const MatchState s = w.save();
    fastest = std::max({fastest, std::abs(s.fighters[0].rail_vel), std::abs(s.fighters[1].rail_vel)});
  }
  CHECK(w.railPosition(0) == Approx(m.rail.upper).margin(0.02));
  CHECK(w.railPosition(1) == Approx(m.rail.lower).margin(0.02));
  CHECK(fastest <= m.rail.speed_max * 1.1);  // velocity tracking overshoots a little as the body sways
  CHECK(fastest >= m.rail.speed_max * 0.8);
  // Fighter 0 moved towards fighter 1 (world +x), fighter 1 away (also +x: it faces -x).
  CHECK(w.boneCenter(0, m.pelvis).x() > -m.physics.start_distance / 2 + m.rail.upper - 0.03);
  CHECK(w.boneCenter(1, m.pelvis).x() > m.physics.start_distance / 2 - m.rail.lower - 0.03);
}

TEST_CASE("the fighters collide with each other and do not pass through", "[world]") {
  const Model& m = test::builtinModel();
  World w(m);
  w.load(initialState(m, 0.75));
  Action a = Action::fromTargets(keyPose(m, KeyPose::Block), 1.0);
  int between = 0;
  double deepest = 0;
  for (int i = 0; i < 60; ++i) {
    w.step(a, a);
    for (const auto& c : w.contacts())
      if (c.fighter_a != c.fighter_b) {
        ++between;
        deepest = std::min(deepest, c.distance);
      }
  }
  CHECK(between > 0);
  CHECK(deepest > -0.03);
  // The pelvises never met: the fighters held each other off.
  CHECK(w.boneCenter(1, m.pelvis).x() - w.boneCenter(0, m.pelvis).x() > 0.3);
}

TEST_CASE("adjacent bones of one fighter never collide", "[world]") {
  const Model& m = test::builtinModel();
  World w(m);
  w.load(initialState(m, 0.8));
  int self_contacts = 0;
  for (std::uint32_t f = 0; f < 300; ++f) {
    w.step(scenarioAction(m, Scenario::Random, 21, 0, f), scenarioAction(m, Scenario::Random, 21, 1, f));
    for (const auto& c : w.contacts()) {
      if (c.fighter_a != c.fighter_b) continue;
      ++self_contacts;
      const Bone& a = m.bones[static_cast<std::size_t>(c.bone_a)];
      const Bone& b = m.bones[static_cast<std::size_t>(c.bone_b)];
      INFO(a.name << " touches " << b.name);
      CHECK(a.parent != c.bone_b);
      CHECK(b.parent != c.bone_a);
    }
  }
  SUCCEED("self contacts between non-adjacent bones: " << self_contacts);
}

TEST_CASE("ray casts hit the fighters' collision shapes", "[world]") {
  const Model& m = test::builtinModel();
  World w(m);
  const Eigen::Vector3d head = w.boneCenter(1, m.head);
  auto hit = w.rayCast(head + Eigen::Vector3d(0, 0, 1), head - Eigen::Vector3d(0, 0, 0.05));
  REQUIRE(hit);
  CHECK(hit->fighter == 1);
  CHECK(hit->bone == m.head);
  CHECK(hit->point.z() == Approx(head.z() + m.bones[static_cast<std::size_t>(m.head)].radius + 0.02).margin(0.03));
  CHECK_FALSE(w.rayCast(Eigen::Vector3d(0, 3, 3), Eigen::Vector3d(0, 3, -1)));
}

TEST_CASE("bone poses follow the joints: the head sits above the torso, hands in front", "[world]") {
  const Model& m = test::builtinModel();
  World w(m);
  for (int f = 0; f < 2; ++f) {
    const Eigen::Isometry3d frame = w.fighterFrame(f);
    const Eigen::Vector3d head = frame.inverse() * w.boneCenter(f, m.head);
    const Eigen::Vector3d torso = frame.inverse() * w.boneCenter(f, m.torso);
    const Eigen::Vector3d hand = frame.inverse() * w.handPosition(f, 0);
    CHECK(head.z() > torso.z() + 0.2);
    CHECK(hand.x() > 0.15);       // fists up in front...
    CHECK(hand.z() > torso.z());  // ...above the chest
    CHECK(hand.y() > 0);          // left hand on the left
  }
}
