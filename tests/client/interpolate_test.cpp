// Interpolating between two confirmed states for smooth drawing at slow game speeds.

#include "client/interpolate.h"

#include <Eigen/Geometry>
#include <catch2/catch.hpp>

#include "../support.h"
#include "kumite/sim/scenario.h"
#include "kumite/sim/world.h"

using namespace kumite;
using kumite::client::interpolateState;

namespace {

Eigen::Quaterniond quat(const std::vector<double>& p, std::size_t k) { return {p[k + 3], p[k], p[k + 1], p[k + 2]}; }

// Two consecutive frames of a match in motion.
std::pair<MatchState, MatchState> twoFrames() {
  const Model& m = test::builtinModel();
  World w(m);
  w.load(initialState(m));
  for (std::uint32_t f = 0; f < 20; ++f)
    w.step(scenarioAction(m, Scenario::Random, 3, 0, f), scenarioAction(m, Scenario::Random, 3, 1, f));
  const MatchState a = w.save();
  w.step(scenarioAction(m, Scenario::Random, 3, 0, 20), scenarioAction(m, Scenario::Random, 3, 1, 20));
  return {a, w.save()};
}

}  // namespace

TEST_CASE("blend 0 gives the previous pose, 1 the current one", "[interpolate]") {
  const Model& m = test::builtinModel();
  const auto [a, b] = twoFrames();
  const MatchState s0 = interpolateState(m, a, b, 0), s1 = interpolateState(m, a, b, 1);
  for (std::size_t f = 0; f < 2; ++f) {
    CHECK(s0.fighters[f].rail_pos == a.fighters[f].rail_pos);
    CHECK(s1.fighters[f].rail_pos == b.fighters[f].rail_pos);
    for (std::size_t i = 0; i < a.fighters[f].joint_pos.size(); ++i) {
      CHECK(s0.fighters[f].joint_pos[i] == Approx(a.fighters[f].joint_pos[i]).margin(1e-12));
      CHECK(s1.fighters[f].joint_pos[i] == Approx(b.fighters[f].joint_pos[i]).margin(1e-12));
    }
  }
  CHECK(s0.frame == b.frame);  // everything but the pose is the current state's
  CHECK(s0.fighters[0].score == b.fighters[0].score);
}

TEST_CASE("ball joints slerp and stay unit, hinges and the rail lerp", "[interpolate]") {
  const Model& m = test::builtinModel();
  const auto [a, b] = twoFrames();
  const MatchState h = interpolateState(m, a, b, 0.25);
  for (std::size_t f = 0; f < 2; ++f) {
    const auto& fa = a.fighters[f];
    const auto& fb = b.fighters[f];
    const auto& fh = h.fighters[f];
    CHECK(fh.rail_pos == Approx(fa.rail_pos + 0.25 * (fb.rail_pos - fa.rail_pos)));
    std::size_t k = 0;
    for (const Bone& bone : m.bones) {
      if (bone.joint == JointType::Ball) {
        const Eigen::Quaterniond q = quat(fh.joint_pos, k), qa = quat(fa.joint_pos, k), qb = quat(fb.joint_pos, k);
        CHECK(q.norm() == Approx(1).margin(1e-12));
        CHECK(q.angularDistance(qa.slerp(0.25, qb)) < 1e-9);
        // A quarter of the way: the angle to the start is a quarter of the whole.
        CHECK(q.angularDistance(qa) == Approx(0.25 * qa.angularDistance(qb)).margin(1e-9));
        k += 4;
      } else if (bone.joint == JointType::Hinge) {
        CHECK(fh.joint_pos[k] == Approx(fa.joint_pos[k] + 0.25 * (fb.joint_pos[k] - fa.joint_pos[k])));
        k += 1;
      }
    }
  }
}

TEST_CASE("slerp takes the shorter arc when the stored quaternions have opposite signs", "[interpolate]") {
  const Model& m = test::builtinModel();
  auto [a, b] = twoFrames();
  // q and -q are the same rotation: negate one of b's ball quaternions.
  std::size_t k = 0;
  for (const Bone& bone : m.bones) {
    if (bone.joint == JointType::Ball) break;
    if (bone.joint == JointType::Hinge) k += 1;
  }
  for (int i = 0; i < 4; ++i) b.fighters[0].joint_pos[k + std::size_t(i)] *= -1;
  const MatchState h = interpolateState(m, a, b, 0.5);
  const Eigen::Quaterniond qa = quat(a.fighters[0].joint_pos, k), qb = quat(b.fighters[0].joint_pos, k);
  CHECK(quat(h.fighters[0].joint_pos, k).angularDistance(qa) <= qa.angularDistance(qb) + 1e-9);
}

TEST_CASE("states that are not consecutive frames are not blended", "[interpolate]") {
  const Model& m = test::builtinModel();
  const auto [a, b] = twoFrames();
  const MatchState fresh = initialState(m);  // a restart: current is frame 0, previous is old
  CHECK(interpolateState(m, a, fresh, 0.5) == fresh);
  MatchState far = b;
  far.frame += 5;
  CHECK(interpolateState(m, a, far, 0.5) == far);
}
