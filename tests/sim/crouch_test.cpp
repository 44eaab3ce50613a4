// The crouch: the rule (limits, speed, acceleration), the World ducking a fighter under it,
// and the crouch's place in the state and the data files.

#include "kumite/sim/crouch.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "../support.h"
#include "kumite/sim/errors.h"
#include "kumite/sim/world.h"

using namespace kumite;
using kumite::test::ScratchDir;

namespace {

constexpr double kH = 1.0 / 120;  // one substep at 4 substeps per frame

// Steps `m` for `n` substeps under `command`; returns the fastest speed seen.
double run(const Crouch& c, CrouchMotion& m, double command, int n) {
  double fastest = 0;
  for (int i = 0; i < n; ++i) {
    m = stepCrouch(c, m, command, kH);
    fastest = std::max(fastest, std::abs(m.vel));
  }
  return fastest;
}

// The data-file error of character.kv with one edit ("" if it loads).
std::string loadWithEdit(const std::string& from, const std::string& to) {
  return test::loadErrorWithEdit("character.kv", from, to);
}

}  // namespace

TEST_CASE("a duck held past the lower limit stops exactly at the limit, at rest", "[crouch]") {
  const Crouch& c = test::builtinModel().crouch;
  CrouchMotion m;
  run(c, m, -1.0, 600);
  CHECK(m.pos == c.lower);
  CHECK(m.vel == 0.0);
  run(c, m, -1.0, 10);  // pushing on changes nothing
  CHECK(m.pos == c.lower);
  run(c, m, 1.0, 600);  // and rising stops at standing
  CHECK(m.pos == c.upper);
  CHECK(m.vel == 0.0);
}

TEST_CASE("the crouch speed never passes speed_max and follows the command at accel_max", "[crouch]") {
  const Crouch& c = test::builtinModel().crouch;
  CrouchMotion m;
  const CrouchMotion one = stepCrouch(c, m, -1.0, kH);
  CHECK(one.vel == Approx(-c.accel_max * kH));  // one substep's worth of acceleration, no more
  const double fastest = run(c, m, -1.0, 30);
  CHECK(fastest == Approx(c.speed_max));
  CHECK(fastest <= c.speed_max);
  // A command beyond ±1 is the full-scale command; half a command, half the speed.
  CrouchMotion a, b, half;
  run(c, a, -7.0, 12);
  run(c, b, -1.0, 12);
  CHECK(a.pos == b.pos);
  run(c, half, -0.5, 12);
  CHECK(half.vel == Approx(-0.5 * c.speed_max));
  CrouchMotion nan_cmd;
  run(c, nan_cmd, std::nan(""), 5);
  CHECK(nan_cmd.pos == 0.0);
}

TEST_CASE("the duck command lowers the whole fighter by the crouch travel and rise brings it back", "[crouch][world]") {
  const Model& m = test::builtinModel();
  World w(m);
  const double head0 = w.boneCenter(0, m.head).z(), other0 = w.boneCenter(1, m.head).z();
  Action duck = Action::guard(m);
  duck.crouch = -Action::kCrouchScale;
  for (int i = 0; i < 20; ++i) w.step(duck, Action::guard(m));
  MatchState s = w.save();
  CHECK(s.fighters[0].crouch_pos == m.crouch.lower);
  CHECK(w.crouchPosition(0) == m.crouch.lower);
  CHECK(s.fighters[1].crouch_pos == 0.0);
  CHECK(w.boneCenter(0, m.head).z() == Approx(head0 + m.crouch.lower).margin(0.03));  // the body rides down with it
  CHECK(w.boneCenter(1, m.head).z() == Approx(other0).margin(0.03));
  CHECK(w.pelvisOffset(0).z() == m.crouch.lower);
  // It stays down with the command released, and rises on the rise command.
  for (int i = 0; i < 5; ++i) w.step(Action::guard(m), Action::guard(m));
  CHECK(w.save().fighters[0].crouch_pos == m.crouch.lower);
  Action rise = Action::guard(m);
  rise.crouch = Action::kCrouchScale;
  for (int i = 0; i < 20; ++i) w.step(rise, Action::guard(m));
  CHECK(w.save().fighters[0].crouch_pos == 0.0);
  CHECK(w.boneCenter(0, m.head).z() == Approx(head0).margin(0.03));
}

TEST_CASE("a loaded crouched state puts the fighter where the state says", "[crouch][world]") {
  const Model& m = test::builtinModel();
  MatchState s = initialState(m);
  s.fighters[1].crouch_pos = -0.2;
  World w(m);
  w.load(s);
  CHECK(w.crouchPosition(1) == -0.2);
  CHECK(w.boneCenter(1, m.head).z() == Approx(World(m).boneCenter(1, m.head).z() - 0.2));
  CHECK(w.save() == s);
}

TEST_CASE("a crouch position out of its limits is refused when decoding a state", "[crouch][state]") {
  const Model& m = test::builtinModel();
  MatchState s = initialState(m);
  s.fighters[0].crouch_pos = m.crouch.lower - 0.01;
  CHECK_THROWS_WITH(MatchState::fromBytes(s.toBytes(m), m), Catch::Contains("f0.crouch.pos") && Catch::Contains("out of range"));
  s = initialState(m);
  s.fighters[1].crouch_vel = 2 * m.crouch.speed_max;
  CHECK_THROWS_WITH(MatchState::fromBytes(s.toBytes(m), m), Catch::Contains("f1.crouch.vel"));
  s = initialState(m);
  s.fighters[1].action.crouch = Action::kCrouchScale + 1;
  CHECK_THROWS_WITH(MatchState::fromBytes(s.toBytes(m), m), Catch::Contains("crouch command out of range"));
}

TEST_CASE("a broken [crouch] section is refused naming the file, the line and the problem", "[crouch][model]") {
  CHECK_THAT(loadWithEdit("[crouch]\nlower = -0.30", "[crouch]\nlower = 0.1"),
             Catch::Contains("character.kv:") && Catch::Contains("crouch") && Catch::Contains("lower <= 0 <= upper"));
  CHECK_THAT(loadWithEdit("[crouch]\nlower = -0.30", "[crouch]\nlower = -1.5"), Catch::Contains("above the floor"));
  CHECK_THAT(loadWithEdit("accel_max = 30", "accel_max = 0"), Catch::Contains("accel_max") && Catch::Contains("must be > 0"));
  CHECK_THAT(loadWithEdit("speed_max = 1.5", "speed_max = fast"), Catch::Contains("crouch.speed_max"));
  CHECK_THAT(loadWithEdit("accel_max = 30\n", "accel_max = 30\njump = 1\n"),
             Catch::Contains("crouch.jump") && Catch::Contains("unknown key"));
  CHECK_THAT(loadWithEdit("\n[crouch]\n", "\n[stance]\n"), Catch::Contains("unknown section"));
}

TEST_CASE("the crouch limits are part of the simulation hash", "[crouch][model]") {
  ScratchDir dir;
  test::copyBuiltinData(dir.path());
  test::replaceInFile(dir.path() / "character.kv", "accel_max = 30", "accel_max = 20");
  CHECK(loadModel(dir.path()).simulationHash() != test::builtinModel().simulationHash());
}

TEST_CASE("a track fighter ducks along its track: the planner's rollouts see the opponent's crouch", "[crouch][track]") {
  const Model& m = test::builtinModel();
  MatchState s = initialState(m);
  s.fighters[1].action.crouch = -Action::kCrouchScale;
  World rec(m);
  rec.load(s);
  rec.recordTrack(1);
  std::vector<double> head_z;
  for (int i = 0; i < 8; ++i) {
    rec.step(s.fighters[0].action, s.fighters[1].action);
    head_z.push_back(rec.boneCenter(1, m.head).z());
  }
  auto track = std::make_shared<const FighterTrack>(rec.takeTrack());
  World follow(m, 1);
  follow.load(s);
  follow.followTrack(track);
  for (int i = 0; i < 8; ++i) {
    follow.step(s.fighters[0].action, s.fighters[1].action);
    CHECK(follow.boneCenter(1, m.head).z() == Approx(head_z[static_cast<std::size_t>(i)]).margin(1e-9));
  }
  CHECK(follow.crouchPosition(1) == m.crouch.lower);
}
