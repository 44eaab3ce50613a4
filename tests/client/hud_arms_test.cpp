// The HUD's weakened-arms line.

#include "client/hud_arms.h"

#include <catch2/catch.hpp>

using namespace kumite;

TEST_CASE("the HUD names the weakened arms and the time they stay weak", "[hud]") {
  FighterState f;
  const double dt = 1.0 / 30;
  CHECK(client::weakArmsLabel(f, 100, dt).empty());
  f.arm_weak_until = {136, 0};
  CHECK(client::weakArmsLabel(f, 100, dt) == "left arm weak 1.2 s");
  CHECK(client::weakArmsLabel(f, 136, dt).empty());  // recovered at its frame
  f.arm_weak_until = {0, 109};
  CHECK(client::weakArmsLabel(f, 100, dt) == "right arm weak 0.3 s");
  f.arm_weak_until = {142, 106};
  CHECK(client::weakArmsLabel(f, 100, dt) == "arms weak 1.4 s / 0.2 s");
  CHECK(client::weakArmsLabel(f, 106, dt) == "left arm weak 1.2 s");
}

TEST_CASE("the HUD names the arms still recovering from their own scoring hit", "[hud]") {
  ScoreParams rules;
  rules.recovery_frames = 60;
  rules.recovery_torque = 0.5;
  FighterState f;
  const double dt = 1.0 / 30;
  CHECK(client::recoveringArmsLabel(rules, f, 100, dt).empty());  // no hit yet
  f.hands[1].last_hit_frame = 88;
  CHECK(client::recoveringArmsLabel(rules, f, 100, dt) == "right arm recovering 1.6 s");
  CHECK(client::recoveringArmsLabel(rules, f, 148, dt).empty());  // recovered
  f.hands[0].last_hit_frame = 97;
  CHECK(client::recoveringArmsLabel(rules, f, 100, dt) == "arms recovering 1.9 s / 1.6 s");
  rules.recovery_torque = 1;  // the rule off: nothing to show
  CHECK(client::recoveringArmsLabel(rules, f, 100, dt).empty());
}
