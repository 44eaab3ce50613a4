// FighterTrack: one World records a fighter's motion, another plays it back with that fighter
// out of the dynamics.

#include <catch2/catch.hpp>
#include <memory>

#include "../support.h"
#include "kumite/sim/scenario.h"
#include "kumite/sim/world.h"
#include "strike.h"

using namespace kumite;

namespace {

// Steps `frames` frames of the random scenario from `w`'s state; the states after each frame.
std::vector<MatchState> runRandom(World& w, int frames, std::uint64_t seed) {
  std::vector<MatchState> out;
  for (int i = 0; i < frames; ++i) {
    const std::uint32_t f = w.frame();
    w.step(scenarioAction(w.model(), Scenario::Random, seed, 0, f), scenarioAction(w.model(), Scenario::Random, seed, 1, f));
    out.push_back(w.save());
  }
  return out;
}

// Fighter `fighter`'s track over `frames` frames of the random scenario `seed` from `start`.
std::shared_ptr<const FighterTrack> randomTrack(const Model& m, const MatchState& start, int fighter, int frames,
                                                std::uint64_t seed) {
  World rec(m);
  rec.load(start);
  rec.recordTrack(fighter);
  runRandom(rec, frames, seed);
  return std::make_shared<const FighterTrack>(rec.takeTrack());
}

// The same rail and joint coordinates, bit for bit.
bool samePhysics(const FighterState& a, const FighterState& b) {
  return a.rail_pos == b.rail_pos && a.rail_vel == b.rail_vel && a.joint_pos == b.joint_pos && a.joint_vel == b.joint_vel;
}

}  // namespace

TEST_CASE("a recorded track holds one entry per substep plus the start", "[track]") {
  const Model& m = test::builtinModel();
  World w(m);
  w.load(initialState(m, 2.0));
  w.recordTrack(1);
  runRandom(w, 7, 3);
  const FighterTrack t = w.takeTrack();
  CHECK(t.fighter == 1);
  CHECK(t.substeps == m.physics.substeps);
  CHECK(t.first_frame == 0);
  CHECK(t.entries() == 1 + 7 * m.physics.substeps);
  // Recording stopped: more steps add nothing, and a new recording starts afresh.
  runRandom(w, 2, 3);
  w.recordTrack(1);
  CHECK(w.takeTrack().entries() == 1);
}

TEST_CASE("a track fighter follows its recorded motion bit for bit", "[track]") {
  const Model& m = test::builtinModel();
  const MatchState start = initialState(m, 2.0);  // far apart: no contact between the fighters
  World rec(m);
  rec.load(start);
  rec.recordTrack(1);
  const std::vector<MatchState> truth = runRandom(rec, 40, 11);
  auto track = std::make_shared<const FighterTrack>(rec.takeTrack());

  World follow(m, 1);
  follow.load(start);
  follow.followTrack(track);
  const std::vector<MatchState> got = runRandom(follow, 40, 11);
  for (std::size_t i = 0; i < truth.size(); ++i) {
    INFO("frame " << i);
    REQUIRE(samePhysics(got[i].fighters[1], truth[i].fighters[1]));
    // Fighter 0 never touched fighter 1, so it moves as it did with fighter 1 simulated.
    CHECK(got[i].fighters[0].joint_pos.size() == truth[i].fighters[0].joint_pos.size());
    for (std::size_t k = 0; k < truth[i].fighters[0].joint_pos.size(); ++k)
      CHECK(got[i].fighters[0].joint_pos[k] == Approx(truth[i].fighters[0].joint_pos[k]).margin(1e-9));
  }
  // Past its end the track holds its last entry.
  const MatchState last = follow.save();
  runRandom(follow, 3, 11);
  CHECK(samePhysics(follow.save().fighters[1], last.fighters[1]));
}

TEST_CASE("a punch on a track fighter scores and stops, and does not push it", "[track]") {
  const Model& m = test::builtinModel();
  const MatchState strike = test::strikeState(m, HitTarget::Head, 5.0);
  // Fighter 1's motion alone: the same state with fighter 0 far back on its rail.
  MatchState alone = strike;
  alone.fighters[0].rail_pos -= 0.8;
  alone.fighters[0].rail_vel = 0;
  alone.fighters[0].action.rail = 0;
  World rec(m);
  rec.load(alone);
  rec.recordTrack(1);
  std::vector<MatchState> truth;
  for (int i = 0; i < 3; ++i) {
    const MatchState s = rec.save();
    rec.step(s.fighters[0].action, s.fighters[1].action);
    truth.push_back(rec.save());
  }
  auto track = std::make_shared<const FighterTrack>(rec.takeTrack());

  World follow(m, 1);
  follow.load(strike);
  follow.followTrack(track);
  std::vector<Hit> hits;
  // Three frames: the hit, and the hand held off the head (it then bounces on: the head does
  // not give way as a simulated one would).
  for (int i = 0; i < 3; ++i) {
    const MatchState s = follow.save();
    const FrameEvents ev = follow.step(s.fighters[0].action, s.fighters[1].action);
    hits.insert(hits.end(), ev.hits.begin(), ev.hits.end());
    REQUIRE(samePhysics(follow.save().fighters[1], truth[static_cast<std::size_t>(i)].fighters[1]));
    const double gap = capsuleDistance(follow.boneCapsule(0, m.hand[1]), follow.boneCapsule(1, m.head));
    CHECK(gap > -0.03);  // the hand stops at the head instead of passing into it
  }
  REQUIRE(hits.size() == 1);
  CHECK(hits[0].fighter == 0);
  CHECK(hits[0].target == HitTarget::Head);
  CHECK(hits[0].speed > 3.0);
  CHECK(follow.score(0) == hits[0].points);
}

TEST_CASE("a track fighter pushes what it runs into with its own speed", "[track]") {
  const Model& m = test::builtinModel();
  // Fighter 0's hand 3 cm from fighter 1's head, both at rest; fighter 1 then steps in at
  // full rail speed and its head runs into the hand.
  MatchState s = test::strikeState(m, HitTarget::Head, 0.0);
  s.fighters[0].action.rail = 0;
  s.fighters[1].rail_vel = m.rail.speed_max;
  s.fighters[1].action.rail = Action::kRailScale;
  MatchState alone = s;
  alone.fighters[0].rail_pos -= 0.8;
  World rec(m);
  rec.load(alone);
  rec.recordTrack(1);
  for (int i = 0; i < 4; ++i) rec.step(alone.fighters[0].action, alone.fighters[1].action);
  auto track = std::make_shared<const FighterTrack>(rec.takeTrack());

  World follow(m, 1);
  follow.load(s);
  follow.followTrack(track);
  double fastest = 0;  // the hand's speed away from fighter 1 (world -x: fighter 1 faces -x)
  for (int i = 0; i < 4; ++i) {
    follow.step(s.fighters[0].action, s.fighters[1].action);
    fastest = std::max(fastest, -follow.boneVelocity(0, m.hand[1]).linear.x());
  }
  // Moving with the track's velocity the head carries the hand along at about its own speed;
  // a motionless obstacle only pushes it out of the overlap (measured: 0.43 m/s, against 1.36).
  CHECK(fastest > 0.6 * m.rail.speed_max);
}

TEST_CASE("two worlds following one track compute the same bytes", "[track]") {
  const Model& m = test::builtinModel();
  const MatchState start = initialState(m, 0.8);  // in reach: the fighters touch
  const auto track = randomTrack(m, start, 0, 30, 5);
  std::vector<std::vector<std::uint8_t>> bytes;
  for (int run = 0; run < 2; ++run) {
    World follow(m, 0);
    if (run == 1) runRandom(follow, 13, 99);  // a different history first
    follow.load(start);
    follow.followTrack(track);
    runRandom(follow, 30, 5);
    bytes.push_back(follow.save().toBytes(m));
  }
  CHECK(bytes[0] == bytes[1]);
}

TEST_CASE("following a track again from the same state gives the same frames as the first time", "[track]") {
  // The second pass places the track fighter from what the first computed at each entry
  // (World's placement cache); the first computes it. Everything a rollout reads must agree
  // bit for bit: the state, the hits, the track fighter's bones and their velocities.
  const Model& m = test::builtinModel();
  const MatchState start = initialState(m, 0.8);  // in reach: the fighters touch
  const auto track = randomTrack(m, start, 1, 12, 7);
  struct Seen {
    std::vector<std::uint8_t> bytes;
    std::vector<double> numbers;  // hits, then the track fighter's head and hand: centres and velocities
  };
  auto pass = [&](World& w) {
    std::vector<Seen> out;
    w.load(start);
    for (int i = 0; i < 14; ++i) {  // two frames past the track's end: its last entry held
      const std::uint32_t f = w.frame();
      const FrameEvents ev = w.step(scenarioAction(m, Scenario::Random, 21, 0, f), scenarioAction(m, Scenario::Random, 21, 1, f));
      Seen s;
      s.bytes = w.save().toBytes(m);
      for (const Hit& h : ev.hits) s.numbers.insert(s.numbers.end(), {double(h.fighter), double(h.hand), h.speed});
      for (int bone : {m.head, m.hand[0]}) {
        const Eigen::Vector3d c = w.boneCenter(1, bone);
        const BoneVelocity v = w.boneVelocity(1, bone);
        s.numbers.insert(s.numbers.end(), {c.x(), c.y(), c.z(), v.linear.x(), v.linear.y(), v.linear.z(), v.angular.x(),
                                           v.angular.y(), v.angular.z()});
      }
      out.push_back(s);
    }
    return out;
  };
  World fresh(m, 1), reused(m, 1);
  fresh.followTrack(track);
  reused.followTrack(track);
  const std::vector<Seen> computed = pass(fresh);
  pass(reused);
  const std::vector<Seen> copied = pass(reused);
  REQUIRE(computed.size() == copied.size());
  for (std::size_t i = 0; i < computed.size(); ++i) {
    INFO("frame " << i);
    CHECK(computed[i].bytes == copied[i].bytes);
    CHECK(computed[i].numbers == copied[i].numbers);
  }
  // A new track drops the cached placements: following another track from the same state
  // matches a world that never followed the first.
  const auto other = randomTrack(m, start, 1, 12, 8);
  World only_other(m, 1);
  only_other.followTrack(other);
  reused.followTrack(other);
  // Where the last pass left it (placed from the cache), the track fighter still moves as the
  // world that computed the same frames has it.
  for (int bone : {m.head, m.hand[1]}) {
    CHECK(reused.boneVelocity(1, bone).linear == fresh.boneVelocity(1, bone).linear);
    CHECK(reused.boneVelocity(1, bone).angular == fresh.boneVelocity(1, bone).angular);
    CHECK(reused.boneCenter(1, bone) == fresh.boneCenter(1, bone));
  }
  const std::vector<Seen> a = pass(only_other), b = pass(reused);
  for (std::size_t i = 0; i < a.size(); ++i) {
    INFO("frame " << i << " of the other track");
    CHECK(a[i].bytes == b[i].bytes);
    CHECK(a[i].numbers == b[i].numbers);
  }
}

TEST_CASE("followTrack refuses tracks that do not fit the world", "[track]") {
  const Model& m = test::builtinModel();
  CHECK_THROWS_AS(World(m, 2), std::invalid_argument);
  World rec(m);
  rec.recordTrack(1);
  rec.step(Action::guard(m), Action::guard(m));
  auto track = std::make_shared<const FighterTrack>(rec.takeTrack());
  World both(m);
  CHECK_THROWS_WITH(both.followTrack(track), Catch::Contains("no track fighter"));
  World other(m, 0);
  CHECK_THROWS_WITH(other.followTrack(track), Catch::Contains("fighter 1's"));
  Model coarse = m;
  coarse.physics.substeps = m.physics.substeps + 1;
  World wrong(coarse, 1);
  CHECK_THROWS_WITH(wrong.followTrack(track), Catch::Contains("substeps"));
  World ok(m, 1);
  CHECK_NOTHROW(ok.followTrack(track));
  CHECK_NOTHROW(ok.followTrack(nullptr));
}

namespace {

// Hits scored in 3 frames from `strike`, with fighter `tracked` following the motion it has
// there alone (the other fighter 0.8 m back), in a World with or without only the needed pairs.
std::vector<Hit> hitsWithTrack(const Model& m, const MatchState& strike, int tracked, bool needed_pairs) {
  MatchState alone = strike;
  FighterState& other = alone.fighters[static_cast<std::size_t>(1 - tracked)];
  other.rail_pos -= 0.8;
  other.rail_vel = 0;
  other.action.rail = 0;
  World rec(m);
  rec.load(alone);
  rec.recordTrack(tracked);
  for (int i = 0; i < 3; ++i) {
    const MatchState s = rec.save();
    rec.step(s.fighters[0].action, s.fighters[1].action);
  }
  World follow(m, WorldDef{tracked, needed_pairs});
  follow.load(strike);
  follow.followTrack(std::make_shared<const FighterTrack>(rec.takeTrack()));
  std::vector<Hit> hits;
  for (int i = 0; i < 3; ++i) {
    const MatchState s = follow.save();
    const FrameEvents ev = follow.step(s.fighters[0].action, s.fighters[1].action);
    hits.insert(hits.end(), ev.hits.begin(), ev.hits.end());
  }
  return hits;
}

}  // namespace

TEST_CASE(
    "with only the needed pairs the planning fighter's punch still lands on the track, the track's punch on its head no longer",
    "[track]") {
  const Model& m = test::builtinModel();
  const MatchState strike = test::strikeState(m, HitTarget::Head, 5.0);  // fighter 0's right hand 3 cm from fighter 1's head
  // Fighter 1 on the track, fighter 0 planning: its arm against the track is a needed pair.
  const std::vector<Hit> all = hitsWithTrack(m, strike, 1, false), needed = hitsWithTrack(m, strike, 1, true);
  REQUIRE(all.size() == 1);
  REQUIRE(needed.size() == 1);
  CHECK(needed[0].speed == all[0].speed);
  // Fighter 0's punch on the track, fighter 1 planning: the track against its head is not.
  CHECK(hitsWithTrack(m, strike, 0, false).size() == 1);
  CHECK(hitsWithTrack(m, strike, 0, true).empty());
  CHECK_THROWS_AS(World(m, WorldDef{-1, true}), std::invalid_argument);
}
