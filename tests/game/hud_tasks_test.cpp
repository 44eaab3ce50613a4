// The HUD's task summary that travels beside each action: round trips and the refusal of
// every bad field with the hand and the reason (the wire passes these bytes through unread).

#include "game/hud_tasks.h"

#include <bit>
#include <catch2/catch.hpp>
#include <limits>

#include "kumite/sim/errors.h"

using namespace kumite;

namespace {

HudBytes sample() { return encodeHudTasks({Task::move(Eigen::Vector3d(0.5, -0.25, 1.0), 77), Task::punch(HitTarget::Chest, 9)}); }

std::string refusal(HudBytes b) {
  try {
    decodeHudTasks(b);
  } catch (const DecodeError& e) {
    return e.what();
  }
  return "accepted";
}

}  // namespace

TEST_CASE("HUD tasks convert to and from Task", "[hud]") {
  const FighterTasks t{Task::move(Eigen::Vector3d(0.5, -0.25, 1.0), 77), Task::punch(HitTarget::Chest, 9)};
  CHECK(decodeHudTasks(encodeHudTasks(t)) == t);
  CHECK(decodeHudTasks(encodeHudTasks(FighterTasks{})) == FighterTasks{});
  const Task odd = Task::move(Eigen::Vector3d(0.1, 0.2, 0.3), 5);  // float precision: display only
  CHECK(decodeHudTasks(encodeHudTasks({odd, Task{}}))[0].position.isApprox(odd.position, 1e-6));
}

namespace {

PunchPath hookPath() {
  return PunchPath::through(
      {Eigen::Vector3d(0.3, -0.2, 1.4), Eigen::Vector3d(0.5, -0.5, 1.45), Eigen::Vector3d(0.9, -0.05, 1.55)});
}

}  // namespace

TEST_CASE("a curved punch's path travels exactly in the HUD tasks", "[hud][curve]") {
  const FighterTasks t{Task::curvedPunch(HitTarget::Head, hookPath(), 41), Task::punch(HitTarget::Chest, 9)};
  const FighterTasks back = decodeHudTasks(encodeHudTasks(t));
  CHECK(back == t);
  CHECK(back[0].path.curved());
  CHECK_FALSE(back[1].path.curved());
}

TEST_CASE("bad HUD paths are refused with the hand and the reason", "[hud][curve]") {
  const HudBytes good = encodeHudTasks({Task::punch(HitTarget::Head, 3), Task::curvedPunch(HitTarget::Chest, hookPath(), 9)});
  constexpr std::size_t kPath = 18, kRight = 55;  // the path's offset in a hand's bytes, the right hand's offset
  HudBytes b = good;
  b[kRight + kPath] = 3;
  CHECK_THAT(refusal(b), Catch::Contains("right hand: path size 3 is not 0 or 6"));
  b = good;
  b[kPath + 1] = 1;  // a waypoint byte of the left hand's absent path
  CHECK_THAT(refusal(b), Catch::Contains("left hand: waypoints without a path"));
  b = good;
  b[kRight + kPath + 1] = 0x50, b[kRight + kPath + 2] = 0x78;  // 0x7850 = 30800 mm
  CHECK_THAT(refusal(b), Catch::Contains("30800 mm is outside"));
  b = encodeHudTasks({Task::move(Eigen::Vector3d(0.5, 0, 1), 2), Task{}});
  b[kPath] = 6;  // a Move with a path
  CHECK_THAT(refusal(b), Catch::Contains("only a Punch has a path"));
}

TEST_CASE("bad HUD task fields are refused with the hand and the reason", "[hud]") {
  HudBytes b = sample();
  b[0] = 3;
  CHECK_THAT(refusal(b), Catch::Contains("left hand: task kind 3"));
  b = sample();
  b[56] = 3;
  CHECK_THAT(refusal(b), Catch::Contains("right hand: task target 3"));
  b = sample();
  b[56] = 0;
  CHECK_THAT(refusal(b), Catch::Contains("a Punch needs a target"));
  b = sample();
  b[1] = 1;
  CHECK_THAT(refusal(b), Catch::Contains("only a Punch has a target"));
  b = sample();
  const auto inf = std::bit_cast<std::uint32_t>(std::numeric_limits<float>::infinity());
  for (int i = 0; i < 4; ++i) b[static_cast<std::size_t>(6 + i)] = static_cast<std::uint8_t>(inf >> (8 * i));
  CHECK_THAT(refusal(b), Catch::Contains("task position is not a finite number"));
}
