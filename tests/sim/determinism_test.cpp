// The determinism contract (DESIGN.md): golden hash, sync test, fresh vs reused worlds.

#include <catch2/catch.hpp>

#include "../support.h"
#include "kumite/sim/hash.h"
#include "kumite/sim/scenario.h"
#include "kumite/sim/world.h"

using namespace kumite;

namespace {

bool isArm(const Model& m, int bone) {
  const std::string& n = m.bones[static_cast<std::size_t>(bone)].name;
  return n.rfind("upper_arm", 0) == 0 || n.rfind("forearm", 0) == 0 || n.rfind("hand", 0) == 0;
}

bool armToArmContact(const Model& m, const World& w) {
  for (const auto& c : w.contacts())
    if (c.fighter_a != c.fighter_b && isArm(m, c.bone_a) && isArm(m, c.bone_b)) return true;
  return false;
}

FrameEvents stepScenario(World& w, Scenario sc, std::uint64_t seed, std::uint32_t frame) {
  const Model& m = w.model();
  return w.step(scenarioAction(m, sc, seed, 0, frame), scenarioAction(m, sc, seed, 1, frame));
}

// Unrelated history for a World: random rollouts from other states.
void scramble(World& w, std::uint64_t seed) {
  const Model& m = w.model();
  w.load(initialState(m, 0.8));
  for (int i = 0; i < 25; ++i) stepScenario(w, Scenario::Random, seed, static_cast<std::uint32_t>(i));
}

}  // namespace

// Regenerate deliberately when the simulation changes, and say why in the commit:
//   kumite --headless --scenario sparring --frames 300 --seed 0
TEST_CASE("golden hash of the scripted 300-frame sparring scenario", "[determinism]") {
  const Model& m = test::builtinModel();
  World w(m);
  for (std::uint32_t f = 0; f < 300; ++f) stepScenario(w, Scenario::Sparring, 0, f);
  const MatchState s = w.save();
  CHECK(s.frame == 300);
  CHECK(hashHex(s.hash(m)) == "fd73275d8efc7c1b");
}

TEST_CASE("sync test: every frame steps the same from its bytes in a fresh or a used World", "[determinism]") {
  const Model& m = test::builtinModel();
  const Scenario sc = Scenario::Random;
  const std::uint64_t seed = 11;
  World running(m), used(m);
  running.load(initialState(m, 0.8));  // close enough for the arms to meet
  int contact_frames = 0, hits = 0, ducked_frames = 0, crouch_moving = 0;
  for (std::uint32_t f = 0; f < 600; ++f) {
    const auto bytes = running.save().toBytes(m);
    const MatchState s = MatchState::fromBytes(bytes, m);
    const Action a = scenarioAction(m, sc, seed, 0, f), b = scenarioAction(m, sc, seed, 1, f);

    World fresh(m);
    fresh.load(s);
    scramble(used, f);
    used.load(s);
    const FrameEvents ev = running.step(a, b);
    REQUIRE(ev.stepped);
    fresh.step(a, b);
    used.step(a, b);
    const auto want = running.save().toBytes(m);
    INFO("frame " << f);
    REQUIRE(fresh.save().toBytes(m) == want);
    REQUIRE(used.save().toBytes(m) == want);
    contact_frames += armToArmContact(m, running);
    hits += static_cast<int>(ev.hits.size());
    const MatchState after = running.save();
    ducked_frames += after.fighters[0].crouch_pos < -0.05 || after.fighters[1].crouch_pos < -0.05;
    crouch_moving += after.fighters[0].crouch_vel != 0 || after.fighters[1].crouch_vel != 0;
  }
  INFO("arm-to-arm contact frames " << contact_frames << ", scoring hits " << hits << ", ducked frames " << ducked_frames
                                    << ", crouch moving " << crouch_moving);
  CHECK(contact_frames >= 100);
  CHECK(hits >= 1);
  // The crouch is exercised too: fighters duck and rise throughout.
  CHECK(ducked_frames >= 100);
  CHECK(crouch_moving >= 50);
}

TEST_CASE("the same scenario gives the same bytes in two worlds run side by side", "[determinism]") {
  const Model& m = test::builtinModel();
  World a(m), b(m);
  scramble(b, 99);
  b.load(initialState(m));
  for (std::uint32_t f = 0; f < 200; ++f) {
    stepScenario(a, Scenario::Random, 5, f);
    stepScenario(b, Scenario::Random, 5, f);
  }
  CHECK(a.save().toBytes(m) == b.save().toBytes(m));
}
