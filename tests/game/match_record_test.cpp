// The match record file: round trip, replay of its action streams, refusal of damaged files.

#include "game/match_record.h"

#include <catch2/catch.hpp>

#include "../support.h"
#include "kumite/sim/errors.h"
#include "kumite/sim/scenario.h"
#include "kumite/sim/world.h"

using namespace kumite;

namespace {

MatchRecord sample(const Model& m, int frames) {
  MatchRecord r;
  r.model_hash = m.hash();
  r.simulation_hash = m.simulationHash();
  r.seed = 42;
  r.start_distance = 1.0;
  r.local_fighter = 1;
  r.names = {"host", "joiner"};
  r.input_delay = 3;
  r.hash_interval = 30;
  World w(m);
  w.load(initialState(m, 1.0));
  for (int f = 0; f < frames; ++f) {
    const auto frame = static_cast<std::uint32_t>(f);
    std::array<Action, 2> a{scenarioAction(m, Scenario::Random, 42, 0, frame), scenarioAction(m, Scenario::Random, 42, 1, frame)};
    for (Action& x : a) x.crouch = 0;  // version 1 predates the crouch
    r.actions.push_back(a);
    w.step(a[0], a[1]);
    if ((f + 1) % 30 == 0) r.checks.push_back({frame + 1, w.save().hash(m), w.save().hash(m), 0});
  }
  r.desyncs.push_back({30, "desync at frame 30: fighters[0].joint_vel: 1 value, max |diff| 1e-06"});
  const MatchState end = w.save();
  r.final_frame = end.frame;
  r.final_hash = end.hash(m);
  r.score = {end.fighters[0].score, end.fighters[1].score};
  r.result = end.result;
  r.end = RecordEnd::FrameLimit;
  r.agreed = true;
  r.reason = "stopped after frame 60";
  return r;
}

}  // namespace

TEST_CASE("a match record survives the file and replays to its final hash", "[record]") {
  const Model& m = test::builtinModel();
  const MatchRecord r = sample(m, 60);
  test::ScratchDir dir;
  r.save(dir.path() / "m.kmr");
  const MatchRecord back = MatchRecord::load(dir.path() / "m.kmr");
  CHECK(back == r);
  World w(m);
  w.load(initialState(m, back.start_distance));
  for (const auto& a : back.actions) w.step(a[0], a[1]);
  CHECK(w.save().hash(m) == back.final_hash);
}

TEST_CASE("damaged match records are refused with a reason", "[record]") {
  const Model& m = test::builtinModel();
  const auto bytes = sample(m, 5).toBytes();
  CHECK_THROWS_AS(MatchRecord::fromBytes(std::span(bytes).first(bytes.size() - 1)), DecodeError);
  auto wrong_version = bytes;
  wrong_version[4] = 99;
  CHECK_THROWS_WITH(MatchRecord::fromBytes(wrong_version), Catch::Contains("version 99"));
  auto wrong_magic = bytes;
  wrong_magic[0] = 'X';
  CHECK_THROWS_WITH(MatchRecord::fromBytes(wrong_magic), Catch::Contains("magic"));
  // A frame count far beyond the bytes is refused before anything is allocated for it.
  auto huge = bytes;
  const std::size_t count_at = 4 + 2 + 8 + 8 + 8 + 8 + 1 + (2 + 4) + (2 + 6) + 1 + 2;
  huge[count_at + 3] = 0x7f;
  CHECK_THROWS_WITH(MatchRecord::fromBytes(huge), Catch::Contains("does not fit"));
  CHECK_THROWS_AS(MatchRecord::load("/nonexistent/kumite.kmr"), std::runtime_error);
}
