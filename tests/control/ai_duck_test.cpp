// The AI's duck (control/ai_duck.h): it ducks under a head punch it sees coming, at the
// levels whose duck_chance allows it, and rises again once the fist has passed.

#include "kumite/control/ai_duck.h"

#include <catch2/catch.hpp>

#include "../support.h"
#include "kumite/control/ai.h"

using namespace kumite;

namespace {

// The screen of `w` at frame `frame`, with fighter `f`'s hand `hand` moving at `speed` m/s
// towards the other fighter's head (or chest).
Screen punchingScreen(const World& w, std::uint32_t frame, int f, int hand, double speed, HitTarget at = HitTarget::Head) {
  Screen s = Screen::of(w);
  s.frame = frame;
  SeenFighter& a = s.fighters[static_cast<std::size_t>(f)];
  const Eigen::Vector3d to = s.fighters[static_cast<std::size_t>(1 - f)].point(at) - a.hand[static_cast<std::size_t>(hand)];
  a.hand_velocity[static_cast<std::size_t>(hand)] = speed * to.normalized();
  return s;
}

Screen quietScreen(const World& w, std::uint32_t frame) {
  Screen s = Screen::of(w);
  s.frame = frame;
  return s;
}

Model withDuckChance(double chance) {
  Model m = test::builtinModel();
  for (AiLevel& l : m.ai) l.duck_chance = chance;
  return m;
}

}  // namespace

TEST_CASE("the built-in AI levels 1 and 2 never duck, level 3 may", "[ai][duck]") {
  const Model& m = test::builtinModel();
  CHECK(m.ai[0].duck_chance == 0);
  CHECK(m.ai[1].duck_chance == 0);
  CHECK(m.ai[2].duck_chance > 0);
}

TEST_CASE("the AI ducks under a head punch it sees coming and rises once it has passed", "[ai][duck]") {
  const Model m = withDuckChance(1.0);
  World w(m);
  w.load(initialState(m, 0.8));
  AiDuck duck(m, 3, 7);
  duck.decide(quietScreen(w, 0).fighters[1], quietScreen(w, 0).fighters[0], 0, 0, 0);
  CHECK(duck.command() == 0);  // standing, nothing coming
  const Screen punch = punchingScreen(w, 1, 1, 0, 5.0);
  duck.decide(punch.fighters[1], punch.fighters[0], 1, 1, 0);
  CHECK(duck.command() == -1);
  CHECK(duck.headPunchesSeen() == 1);
  CHECK(duck.ducks() == 1);
  // Crouched now (as the state shows it), the fist gone: it stays down a few frames, then rises.
  MatchState s = w.save();
  s.fighters[0].crouch_pos = m.crouch.lower;
  w.load(s);
  int down = 0;
  std::uint32_t f = 2;
  for (; f < 30 && duck.command() < 0; ++f) {
    duck.decide(quietScreen(w, f).fighters[1], quietScreen(w, f).fighters[0], f, f, 0);
    down += duck.command() < 0;
  }
  CHECK(down >= 3);
  CHECK(duck.command() == 1);
  // Back at standing it holds still.
  s.fighters[0].crouch_pos = 0;
  w.load(s);
  duck.decide(quietScreen(w, f).fighters[1], quietScreen(w, f).fighters[0], f, f, 0);
  CHECK(duck.command() == 0);
}

TEST_CASE("the AI does not duck under a chest punch, a slow hand, or at a level without the chance", "[ai][duck]") {
  const Model m = withDuckChance(1.0);
  World w(m);
  w.load(initialState(m, 0.8));
  AiDuck duck(m, 3, 7);
  const Screen chest = punchingScreen(w, 0, 1, 0, 5.0, HitTarget::Chest);
  duck.decide(chest.fighters[1], chest.fighters[0], 0, 0, 0);
  CHECK(duck.command() == 0);
  const Screen slow = punchingScreen(w, 1, 1, 0, 0.3);
  duck.decide(slow.fighters[1], slow.fighters[0], 1, 1, 0);
  CHECK(duck.command() == 0);
  const Model never = withDuckChance(0.0);
  AiDuck off(never, 3, 7);
  const Screen punch = punchingScreen(w, 0, 1, 0, 5.0);
  off.decide(punch.fighters[1], punch.fighters[0], 0, 0, 0);
  CHECK(off.command() == 0);
  CHECK(off.headPunchesSeen() == 1);
  CHECK(off.ducks() == 0);
}

TEST_CASE("the duck chance is drawn once per punch from the seed", "[ai][duck]") {
  const Model m = withDuckChance(0.5);
  World w(m);
  w.load(initialState(m, 0.8));
  int ducked = 0, seen = 0;
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    AiDuck a(m, 3, seed), b(m, 3, seed);
    for (std::uint32_t f = 0; f < 3; ++f) {  // one punch seen for three frames: one decision
      const Screen punch = punchingScreen(w, f, 1, 1, 5.0);
      a.decide(punch.fighters[1], punch.fighters[0], f, f, 0);
      b.decide(punch.fighters[1], punch.fighters[0], f, f, 0);
      CHECK(a.command() == b.command());  // the same seed decides alike
    }
    CHECK(a.headPunchesSeen() == 1);
    seen += a.headPunchesSeen();
    ducked += a.ducks();
  }
  CHECK(seen == 40);
  CHECK(ducked > 8);
  CHECK(ducked < 32);
}

TEST_CASE("the AI commander at level 3 ducks under a punch in the world and its crouch goes down", "[ai][duck]") {
  const Model m = withDuckChance(1.0);
  World w(m);
  w.load(initialState(m, 0.8));
  AiCommander ai(m, 0, 3, 5);
  FighterTasks tasks{};
  double rail = 0;
  // Level 3 reacts one frame late: two frames of the fist flying at its head.
  for (std::uint32_t f = 0; f < 3; ++f) ai.decide(punchingScreen(w, f, 1, 1, 5.0), tasks, rail);
  CHECK(ai.crouch() == -1);
  CHECK(ai.duck().ducks() == 1);
  // Stepped with that command, the fighter goes down.
  Action a = Action::fromTargets(m.guardTargets(), {0.0, ai.crouch()});
  for (int i = 0; i < 6; ++i) w.step(a, Action::guard(m));
  CHECK(w.crouchPosition(0) < -0.1);
  // Level 1 of the built-in data sees the same punch and stays up.
  const Model& builtin = test::builtinModel();
  World standing(builtin);
  standing.load(initialState(builtin, 0.8));
  AiCommander low(builtin, 0, 1, 5);
  for (std::uint32_t f = 0; f < 20; ++f) low.decide(punchingScreen(standing, f, 1, 1, 5.0), tasks, rail);
  CHECK(low.crouch() == 0);
}
