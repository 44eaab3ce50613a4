// The tutorial's steps: each passes only on what it asks for (a hit of that hand on that
// target, a hand dragged and arrived, a step each way, a camera turn, a speed change), in
// order; doing a later step's action first passes nothing; no timer passes a step.

#include "client/tutorial.h"

#include <catch2/catch.hpp>

using namespace kumite;
using namespace kumite::client;

namespace {

Hit hitBy(int fighter, int hand, HitTarget target, std::uint32_t frame) {
  Hit h;
  h.fighter = fighter;
  h.hand = hand;
  h.target = target;
  h.points = 3;
  h.frame = frame;
  return h;
}

TutorialView at(std::uint32_t frame) {
  TutorialView v;
  v.frame = frame;
  return v;
}

}  // namespace

TEST_CASE("the tutorial passes each step on what it asks for, in order", "[tutorial]") {
  Tutorial t(0);
  REQUIRE(Tutorial::steps().size() == 6);
  CHECK(t.step() == 0);
  // Time alone passes nothing.
  for (std::uint32_t f = 0; f < 2000; f += 50) CHECK_FALSE(t.observe(at(f)));
  // Punch the head with the left hand: not the opponent's hit, not the right hand, not the chest.
  TutorialView v = at(2001);
  v.hits = {hitBy(1, 0, HitTarget::Head, 2001), hitBy(0, 1, HitTarget::Head, 2001), hitBy(0, 0, HitTarget::Chest, 2001)};
  CHECK_FALSE(t.observe(v));
  v.hits = {hitBy(0, 0, HitTarget::Head, 2002)};
  CHECK(t.observe(v));
  CHECK(t.step() == 1);
  // Chest with the right hand.
  v = at(2010);
  v.hits = {hitBy(0, 0, HitTarget::Chest, 2010)};
  CHECK_FALSE(t.observe(v));
  v.hits = {hitBy(0, 1, HitTarget::Chest, 2011)};
  CHECK(t.observe(v));
  CHECK(t.step() == 2);
  // Block: a Move task given in this step, and the hand arrived.
  v = at(2020);
  v.tasks[0] = Task::move(Eigen::Vector3d(0.3, 0.1, 1.5), 2012);
  v.hands[0] = Eigen::Vector3d(0.3, 0.1, 1.2);
  CHECK_FALSE(t.observe(v));  // the hand is 0.3 m away
  v.hands[0] = Eigen::Vector3d(0.3, 0.12, 1.46);
  CHECK(t.observe(v));
  CHECK(t.step() == 3);
  // Step towards, then back.
  v = at(2030);
  v.rail = 0.0;
  CHECK_FALSE(t.observe(v));
  v.rail = -0.1;  // back first does not count
  CHECK_FALSE(t.observe(v));
  v.rail = 0.05;
  CHECK_FALSE(t.observe(v));
  CHECK(t.progress() == "towards: not yet   back: not yet");
  v.rail = 0.09;
  CHECK_FALSE(t.observe(v));
  CHECK(t.progress() == "towards: done   back: not yet");
  v.rail = 0.05;
  CHECK_FALSE(t.observe(v));
  v.rail = 0.02;
  CHECK(t.observe(v));
  CHECK(t.step() == 4);
  // The camera: a 30 degree turn (yaw wraps around).
  v = at(2040);
  v.camera_yaw = 0.3;  // 17 degrees: not yet
  CHECK_FALSE(t.observe(v));
  v.camera_yaw = 3.0;  // the step started at yaw 0
  CHECK(t.observe(v));
  CHECK(t.step() == 5);
  // The speed.
  v = at(2050);
  v.game_speed = 0.2 + 1e-9;
  v.camera_yaw = 3.0;
  CHECK_FALSE(t.observe(v));
  v.game_speed = 0.35;
  CHECK(t.observe(v));
  CHECK(t.done());
  CHECK_FALSE(t.observe(v));
}

TEST_CASE("a step done ahead of its turn passes nothing", "[tutorial]") {
  Tutorial t(1);
  TutorialView v = at(10);
  // Everything but the first step: right-hand chest hit, a drag, a step, a turn, a speed change.
  v.hits = {hitBy(1, 1, HitTarget::Chest, 10)};
  v.tasks[1] = Task::move(Eigen::Vector3d(0, 0, 1.5), 10);
  v.hands[1] = Eigen::Vector3d(0, 0, 1.5);
  v.camera_yaw = 1.0;
  v.game_speed = 0.5;
  for (double rail : {0.0, 0.2, 0.0}) {
    v.rail = rail;
    CHECK_FALSE(t.observe(v));
  }
  CHECK(t.step() == 0);
  // The hit of fighter 1's left hand on the head is this player's (local fighter 1).
  v.hits = {hitBy(1, 0, HitTarget::Head, 11)};
  CHECK(t.observe(v));
  // A hit from before the step began does not pass the next one.
  v.hits = {hitBy(1, 1, HitTarget::Chest, 5)};
  CHECK_FALSE(t.observe(v));
  CHECK(t.step() == 1);
}

TEST_CASE("the camera step takes a tilt too, and a turn across the wrap", "[tutorial]") {
  const auto toCamera = [](Tutorial& t) {
    TutorialView v;
    for (std::size_t i = 0; i < 4; ++i) {
      v.frame = static_cast<std::uint32_t>(i);
      switch (i) {
        case 0: v.hits = {hitBy(0, 0, HitTarget::Head, 0)}; break;
        case 1: v.hits = {hitBy(0, 1, HitTarget::Chest, 1)}; break;
        case 2:
          v.hits.clear();
          v.tasks[0] = Task::move(Eigen::Vector3d(0, 0, 1), 2);
          v.hands[0] = Eigen::Vector3d(0, 0, 1);
          break;
        default: break;
      }
      t.observe(v);
    }
    v.tasks = {};
    v.rail = 0.1;
    t.observe(v);
    v.rail = 0;
    t.observe(v);
    return v;
  };
  Tutorial tilt(0);
  TutorialView v = toCamera(tilt);
  REQUIRE(tilt.step() == 4);
  v.camera_pitch = 0.3;
  CHECK_FALSE(tilt.observe(v));
  v.camera_pitch = 0.6;
  CHECK(tilt.observe(v));
  Tutorial wrap(0);
  v = toCamera(wrap);
  REQUIRE(wrap.step() == 4);
  v.camera_yaw = 2 * 3.14159265358979 - 0.3;  // 17 degrees the other way round, not 343
  CHECK_FALSE(wrap.observe(v));
  v.camera_yaw = -0.6;
  CHECK(wrap.observe(v));
}
