// Match records as replays: the version-2 file, old and broken files, re-simulation, seeking,
// the instant replay and the replays folder.

#include <algorithm>
#include <catch2/catch.hpp>
#include <fstream>
#include <map>
#include <random>

#include "../support.h"
#include "game/instant_replay.h"
#include "game/match_recorder.h"
#include "game/record_file.h"
#include "game/replay_folder.h"
#include "game/replay_player.h"
#include "game/replay_timeline.h"
#include "game/replay_verify.h"
#include "kumite/game/local_session.h"
#include "kumite/game/replay_session.h"
#include "kumite/sim/hash.h"
#include "kumite/sim/scenario.h"
#include "kumite/sim/world.h"

using namespace kumite;

namespace {

// A scripted match of `frames` frames recorded as a window would record it, with tasks
// changing now and then so the record carries them.
Record scriptedRecord(const Model& m, int frames, std::uint64_t seed = 7) {
  RecorderSetup setup;
  setup.names = {"alice", "bob"};
  setup.seed = seed;
  setup.recorder = 0;
  MatchRecorder rec(m, setup);
  World w(m);
  w.load(initialState(m));
  rec.started(w.save(), 0.2, false);
  std::array<FighterTasks, 2> tasks{};
  for (int i = 0; i < frames && w.result() == MatchResult::Running; ++i) {
    const std::uint32_t f = w.frame();
    const std::array<Action, 2> a{scenarioAction(m, Scenario::Sparring, seed, 0, f),
                                  scenarioAction(m, Scenario::Sparring, seed, 1, f)};
    if (f % 40 == 0) tasks[0][f / 40 % 2] = Task::punch(HitTarget::Head, f);
    w.step(a[0], a[1]);
    rec.stepped(a, tasks, w.save());
    if (f == 100) rec.control(f + 1, 0.5, false);
  }
  rec.finish(RecordEnd::FrameLimit, true, "stopped");
  return rec.record();
}

// A version-1 record written by today's (version 1) writer: both action streams, the checks.
MatchRecord v1Record(const Model& m, int frames) {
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
  const MatchState end = w.save();
  r.final_frame = end.frame;
  r.final_hash = end.hash(m);
  r.score = {end.fighters[0].score, end.fighters[1].score};
  r.result = end.result;
  r.end = RecordEnd::FrameLimit;
  r.agreed = true;
  r.reason = "stopped after frame " + std::to_string(frames);
  return r;
}

std::vector<std::uint8_t> fileBytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string refusal(std::span<const std::uint8_t> bytes) {
  try {
    decodeRecord(bytes, "r.kmr");
  } catch (const RecordError& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST_CASE("a record survives its file and re-simulates to its final hash", "[replay]") {
  const Model& m = test::builtinModel();
  const Record r = scriptedRecord(m, 300);
  test::ScratchDir dir;
  saveRecord(dir.path() / "m.kmr", r);
  const Record back = loadRecord(dir.path() / "m.kmr");
  CHECK(back == r);
  CHECK(back.program_version == programVersion());
  CHECK(std::filesystem::directory_iterator(dir.path()) != std::filesystem::directory_iterator());
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    CHECK(e.path().filename() == "m.kmr");  // no temporary left
  const VerifyReport rep = verifyRecord(m, back);
  INFO(verifyText(rep, m));
  CHECK(rep.ok());
  CHECK(rep.frames == 300);
  CHECK(rep.hashes_checked == 10);
  REQUIRE(rep.end);
  CHECK(rep.final_state.hash(m) == rep.end->final_hash);
}

TEST_CASE("re-simulation says where a record first disagrees", "[replay]") {
  const Model& m = test::builtinModel();
  Record r = scriptedRecord(m, 300);
  for (StreamEntry& e : r.entries)
    if (auto* h = std::get_if<StreamHash>(&e); h && h->frame == 120) h->hash ^= 1;
  const VerifyReport rep = verifyRecord(m, r);
  CHECK_FALSE(rep.ok());
  REQUIRE_FALSE(rep.disagreements.empty());
  CHECK(rep.disagreements.front().frame == 120);
  CHECK_THAT(verifyText(rep, m), Catch::Contains("first disagreement at frame 120"));
  // A wrong action changes every state after it: the next hash disagrees, and the snapshot
  // after it names the fields.
  Record actions = scriptedRecord(m, 300);
  for (StreamEntry& e : actions.entries)
    if (auto* f = std::get_if<StreamFrames>(&e); f && f->first_frame == 30) f->frames[5].actions[0].target[3] += 3000;
  const VerifyReport rep2 = verifyRecord(m, actions);
  REQUIRE_FALSE(rep2.disagreements.empty());
  CHECK(rep2.disagreements.front().frame == 60);
  CHECK(rep2.disagreement_count == 1);  // the snapshot at frame 90 repairs it
  CHECK(rep2.end_matches);
  CHECK_FALSE(rep2.ok());
}

TEST_CASE("truncated, foreign and future-version records are refused with clear messages", "[replay]") {
  const Model& m = test::builtinModel();
  const std::vector<std::uint8_t> bytes = encodeRecord(scriptedRecord(m, 90));
  CHECK_THAT(refusal(std::span(bytes).first(bytes.size() / 2)), Catch::Contains("r.kmr: truncated"));
  CHECK_THAT(refusal(std::span(bytes).first(3)), Catch::Contains("truncated"));
  CHECK_THAT(refusal({}), Catch::Contains("empty file"));
  const std::string png = "\x89PNG\r\n\x1a\nrest of an image";
  CHECK_THAT(refusal(std::span(reinterpret_cast<const std::uint8_t*>(png.data()), png.size())),
             Catch::Contains("not a Kumite match record"));
  auto future = bytes;
  future[4] = 3;
  CHECK_THAT(refusal(future), Catch::Contains("record version 3 is newer than this build reads (1 to 2)"));
  auto damaged = bytes;
  damaged[bytes.size() / 2] ^= 0x40;
  CHECK_THAT(refusal(damaged), Catch::Contains("r.kmr"));
  auto flipped = bytes;
  flipped[bytes.size() - 20] ^= 0x01;  // inside the last entry's payload, where any value may be valid
  CHECK_THAT(refusal(flipped), Catch::Contains("r.kmr"));
  CHECK_THROWS_WITH(loadRecord("/nonexistent/k.kmr"), Catch::Contains("cannot read /nonexistent/k.kmr"));
}

TEST_CASE("a record of an older state layout is refused naming both state versions", "[replay]") {
  const Model& m = test::builtinModel();
  // As an older build wrote it: its states one layout version back, its model hash another.
  Record old = scriptedRecord(m, 120);
  old.program_version = "kumite 0.0.9";
  old.model_hash ^= 1;
  std::get<StreamHeader>(old.entries[0]).model_hash ^= 1;
  int snapshots = 0;
  for (StreamEntry& e : old.entries)
    if (auto* snap = std::get_if<StreamSnapshot>(&e)) {
      snap->state[4] = static_cast<std::uint8_t>(MatchState::kVersion - 1);
      ++snapshots;
    }
  REQUIRE(snapshots > 0);
  const std::string why = "its states are state version " + std::to_string(MatchState::kVersion - 1) + ", this build reads " +
                          std::to_string(MatchState::kVersion) + " (it was written by kumite 0.0.9, an older build)";
  CHECK_THROWS_WITH(ReplayTimeline(m, std::make_shared<const Record>(old)),
                    Catch::Contains(why) && Catch::Contains("another model"));
  CHECK_THAT(verifyRecord(m, old).error, Catch::Contains(why));
  // The same layout but other data: the model alone.
  Record other = scriptedRecord(m, 30);
  other.model_hash ^= 1;
  std::get<StreamHeader>(other.entries[0]).model_hash ^= 1;
  CHECK_THROWS_WITH(ReplayTimeline(m, std::make_shared<const Record>(other)),
                    Catch::Contains("another model") && !Catch::Contains("state version"));
}

TEST_CASE("a version-1 record written by the old writer still plays and verifies", "[replay]") {
  const Model& m = test::builtinModel();
  const MatchRecord v1 = v1Record(m, 150);
  test::ScratchDir dir;
  v1.save(dir.path() / "old.kmr");  // today's version-1 writer
  REQUIRE(fileBytes(dir.path() / "old.kmr")[4] == 1);
  const auto rec = std::make_shared<const Record>(loadRecord(dir.path() / "old.kmr"));
  CHECK(rec->version == 1);
  CHECK(rec->header().names[1] == "joiner");
  const VerifyReport rep = verifyRecord(m, *rec);
  INFO(verifyText(rep, m));
  CHECK(rep.ok());
  CHECK(rep.hashes_checked == 5);
  const auto timeline = std::make_shared<const ReplayTimeline>(m, rec);
  CHECK(timeline->startsFromHeader());
  ReplayPlayer player(m, timeline);
  while (player.step()) {
  }
  CHECK(player.current().frame == 150);
  CHECK(player.current().hash(m) == v1.final_hash);
}

TEST_CASE("a network match's record is the version-2 file with keyframes and the players' hashes", "[replay]") {
  const Model& m = test::builtinModel();
  MatchRecord v1 = v1Record(m, 200);
  // The states a peer kept at the keyframe frames as it played.
  std::map<std::uint32_t, MatchState> keys;
  World w(m);
  w.load(initialState(m, v1.start_distance));
  for (const auto& a : v1.actions) {
    w.step(a[0], a[1]);
    if (w.frame() % kRecordKeyframeInterval == 0) keys[w.frame()] = w.save();
  }
  const Record r = recordOfNetworkMatch(m, v1, keys);
  int snapshots = 0;
  for (const StreamEntry& e : r.entries) snapshots += std::holds_alternative<StreamSnapshot>(e);
  CHECK(snapshots == 3);  // frames 0, 90, 180
  CHECK(verifyRecord(m, r).ok());
  // The Hash entries are the ones the players compared: a wrong one there is found.
  v1.checks[2].peer ^= 4;  // the host's hash of frame 90, as the joiner received it
  const VerifyReport rep = verifyRecord(m, recordOfNetworkMatch(m, v1, keys));
  REQUIRE_FALSE(rep.disagreements.empty());
  CHECK(rep.disagreements.front().frame == 90);
}

TEST_CASE("seeking lands on the same state as playing to that frame", "[replay]") {
  const Model& m = test::builtinModel();
  const auto rec = std::make_shared<const Record>(scriptedRecord(m, 400));
  const auto timeline = std::make_shared<const ReplayTimeline>(m, rec);
  REQUIRE(timeline->keyframes().size() == 5);  // 0, 90, 180, 270, 360
  std::vector<std::vector<std::uint8_t>> played;
  ReplayPlayer player(m, timeline);
  played.push_back(player.current().toBytes(m));
  while (player.step()) played.push_back(player.current().toBytes(m));
  REQUIRE(played.size() == 401);
  std::mt19937 rng(3);
  for (int i = 0; i < 40; ++i) {
    const std::uint32_t f =
        i < 6 ? std::array<std::uint32_t, 6>{400, 0, 90, 89, 91, 360}[static_cast<std::size_t>(i)] : rng() % 401;
    player.seek(f);
    REQUIRE(player.current().frame == f);
    CHECK(player.current().toBytes(m) == played[f]);
    if (f < 400) {
      player.step();
      CHECK(player.current().toBytes(m) == played[f + 1]);
    }
  }
}

TEST_CASE("the replay session pauses, changes speed and seeks", "[replay]") {
  const Model& m = test::builtinModel();
  const auto timeline = std::make_shared<const ReplayTimeline>(m, std::make_shared<const Record>(scriptedRecord(m, 300)));
  ReplaySession s(m, timeline);
  CHECK(s.localFighter() == 0);
  CHECK(s.gameSpeed() == 1.0);
  s.update(10 * m.paper.dt);
  CHECK(s.current().frame == 10);
  s.setGameSpeed(4);
  s.update(10 * m.paper.dt);
  CHECK(s.current().frame == 50);
  s.setGameSpeed(99);
  CHECK(s.gameSpeed() == 4.0);
  s.setPaused(true);
  s.update(1.0);
  CHECK(s.current().frame == 50);
  s.seek(200);
  CHECK(s.current().frame == 200);
  CHECK(s.lastSeekMs() > 0);  // measured (kumite-bench seek times it; no timing target in a test)
  s.seek(100000);
  CHECK(s.current().frame == 300);
  s.restart();
  CHECK(s.current().frame == 0);
  // The recorded tasks come back with the frames.
  s.seek(45);
  CHECK(s.tasks()[0][1].kind == TaskKind::Punch);
}

TEST_CASE("the instant replay leaves the live match bit for bit as it was", "[replay][local]") {
  const Model& m = test::builtinModel();
  LocalSessionConfig c;
  c.player_is_ai = true;
  c.ai_level = 1;
  c.wall_clock_cap = false;
  c.threads = 1;
  c.seed = 5;
  const int before = 40, after = 20;
  // The reference: the same match without an instant replay.
  LocalSession reference(m, c);
  for (int i = 0; i < before + after; ++i) reference.stepBlocking();

  LocalSession live(m, c);
  MatchRecorder recorder(m, {});
  live.setObserver(&recorder);
  for (int i = 0; i < before; ++i) live.stepBlocking();
  const std::vector<std::uint8_t> bytes = live.current().toBytes(m), prev = live.previous().toBytes(m);
  InstantReplaySession shown(live, recorder);
  REQUIRE(shown.startReplay());
  CHECK(shown.replaying());
  CHECK(shown.current().frame == 0);  // 3 s back, but the match is only 40 frames old
  CHECK(shown.gameSpeed() == 1.0);
  std::uint32_t shown_last = 0;
  int updates = 0;
  for (; shown.replaying() && updates < 200; ++updates) {
    shown_last = shown.current().frame;
    shown.update(m.paper.dt);
    if (shown.replaying()) CHECK(shown.current().frame == shown_last + 1);  // 1.0x: one frame per 1/30 s
  }
  CHECK_FALSE(shown.replaying());
  CHECK(updates == before);
  CHECK(shown_last == before - 1);
  CHECK(live.current().toBytes(m) == bytes);
  CHECK(live.previous().toBytes(m) == prev);
  CHECK(shown.current().frame == before);
  for (int i = 0; i < after; ++i) live.stepBlocking();
  CHECK(live.current().toBytes(m) == reference.current().toBytes(m));
  live.setObserver(nullptr);
}

TEST_CASE("the instant replay shows the last 3 seconds of the record", "[replay]") {
  const Model& m = test::builtinModel();
  // A recorder fed by hand stands in for a long live match.
  MatchRecorder recorder(m, {});
  World w(m);
  w.load(initialState(m));
  recorder.started(w.save(), 1.0, false);
  for (std::uint32_t f = 0; f < 200; ++f) {
    const std::array<Action, 2> a{scenarioAction(m, Scenario::Random, 1, 0, f), scenarioAction(m, Scenario::Random, 1, 1, f)};
    w.step(a[0], a[1]);
    recorder.stepped(a, {}, w.save());
  }
  MatchRecorder none(m, {});
  ReplaySession other(m, std::make_shared<const ReplayTimeline>(m, std::make_shared<const Record>(scriptedRecord(m, 10))));
  InstantReplaySession nothing_yet(other, none);
  CHECK_FALSE(nothing_yet.startReplay());
  // The last 90 frames come from the record's newest frames (the batch not closed yet too).
  const auto timeline = std::make_shared<const ReplayTimeline>(m, std::make_shared<const Record>(recorder.record()));
  CHECK(timeline->lastFrame() == 200);
  ReplaySession live(m, timeline, {1.0, true, 0, 200});
  InstantReplaySession shown(live, recorder);
  REQUIRE(shown.startReplay());
  CHECK(shown.current().frame == 110);
  CHECK(shown.current().toBytes(m) == [&] {
    ReplayPlayer p(m, timeline);
    p.seek(110);
    return p.current().toBytes(m);
  }());
}

TEST_CASE("the replays folder keeps the last 20 matches", "[replay]") {
  const Model& m = test::builtinModel();
  test::ScratchDir dir;
  const Record r = scriptedRecord(m, 5);
  const std::filesystem::path folder = dir.path() / "replays";
  std::filesystem::path first, last;
  for (int i = 0; i < 23; ++i) {
    last = saveToReplayFolder(folder, r, std::time_t(1'800'000'000) + i * 60);
    if (i == 0) first = last;
  }
  const auto kept = listReplays(folder);
  CHECK(kept.size() == 20);
  CHECK(kept.front() == last);
  CHECK_FALSE(std::filesystem::exists(first));
  CHECK(loadRecord(kept.back()) == r);
  CHECK_THAT(replayFileName(0, {"a b/c", "AI level 2"}), Catch::Matches(R"(\d{8}-\d{6}-a-b-c-vs-AI-level-2\.kmr)"));
  // Two matches in one second get two files.
  const auto a = saveToReplayFolder(folder, r, 1'900'000'000), b = saveToReplayFolder(folder, r, 1'900'000'000);
  CHECK(a != b);
  // Where the folder is: XDG_DATA_HOME, else HOME/.local/share.
  const char* xdg = std::getenv("XDG_DATA_HOME");
  const std::string saved = xdg ? xdg : "";
  setenv("XDG_DATA_HOME", "/tmp/xdg-test", 1);
  CHECK(replayFolder() == std::filesystem::path("/tmp/xdg-test/kumite/replays"));
  setenv("XDG_DATA_HOME", "relative/path", 1);
  CHECK(replayFolder()->string().ends_with(".local/share/kumite/replays"));
  if (xdg)
    setenv("XDG_DATA_HOME", saved.c_str(), 1);
  else
    unsetenv("XDG_DATA_HOME");
}

TEST_CASE("a record that cannot be written leaves nothing behind", "[replay]") {
  const Model& m = test::builtinModel();
  test::ScratchDir dir;
  CHECK_THROWS_WITH(saveRecord(dir.path() / "no" / "such" / "m.kmr", scriptedRecord(m, 5)), Catch::Contains("m.kmr"));
  CHECK(std::filesystem::is_empty(dir.path()));
}

TEST_CASE("the match summary offers the three hardest hits to watch again", "[replay]") {
  const Model& m = test::builtinModel();
  // A scripted match played back stands in for the live match: it scores often.
  const auto timeline = std::make_shared<const ReplayTimeline>(m, std::make_shared<const Record>(scriptedRecord(m, 600)));
  ReplaySession live(m, timeline);
  MatchRecorder recorder(m, {});
  InstantReplaySession shown(live, recorder);
  recorder.started(live.current(), 1.0, false);
  std::vector<Hit> all;
  while (live.current().frame < live.lastFrame()) {
    const MatchState before = live.current();
    shown.update(m.paper.dt);
    for (const SessionEvent& e : shown.pollEvents())
      if (e.kind == SessionEvent::Kind::Hit) all.push_back(e.hit);
    // Record what the stand-in steps, as a backend would.
    for (const StreamEntry& e : timeline->entries())
      if (const auto* f = std::get_if<StreamFrames>(&e); f && before.frame >= f->first_frame && before.frame < f->endFrame())
        recorder.stepped(f->frames[before.frame - f->first_frame].actions, {}, live.current());
  }
  REQUIRE(all.size() >= 3);
  std::sort(all.begin(), all.end(), [](const Hit& a, const Hit& b) { return a.speed > b.speed; });
  REQUIRE(shown.hardestHits().size() == 3);
  for (std::size_t i = 0; i < 3; ++i) CHECK(shown.hardestHits()[i].speed == all[i].speed);
  REQUIRE(shown.replayHit(0));
  const std::uint32_t f = shown.hardestHits()[0].frame;
  CHECK(shown.current().frame == (f > 60 ? f - 60 : 0));
  int steps = 0;
  while (shown.replaying() && steps < 1000) {
    shown.update(m.paper.dt);
    ++steps;
  }
  CHECK(steps == static_cast<int>(std::min<std::uint32_t>(f + 30, live.lastFrame()) - (f > 60 ? f - 60 : 0)));
  CHECK_FALSE(shown.replayHit(3));
}
