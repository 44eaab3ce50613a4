// StreamFollower with a real World: following a recorded AI match from its start or from a
// snapshot mid-match reaches the match's own final hash; a wrong hash is reported as a
// desync and the next snapshot repairs it; lost frames wait for a snapshot.

#include "game/stream_follower.h"

#include <catch2/catch.hpp>

#include "../support.h"
#include "kumite/sim/hash.h"
#include "recorded_match.h"

using namespace kumite;

namespace {

constexpr int kFrames = 300;
constexpr std::uint64_t kSeed = 5;
// Snapshots at 0, 90, 180, 270; hashes every 30 frames; batches of 15.
const StreamBuilderConfig kConfig{15, 90};

// The seeded random scenario: fast, so every test can record its own.
const test::RecordedMatch& match() { return test::recordedMatch(test::MatchSource::Random, kFrames, kSeed, kConfig); }

std::vector<SessionEvent> eventsOf(StreamFollower& f, SessionEvent::Kind kind) {
  std::vector<SessionEvent> out;
  for (auto& e : f.pollEvents())
    if (e.kind == kind) out.push_back(e);
  return out;
}

int count(const std::vector<SessionEvent>& events, SessionEvent::Kind kind) {
  return static_cast<int>(std::count_if(events.begin(), events.end(), [&](const SessionEvent& e) { return e.kind == kind; }));
}

void pushAll(StreamFollower& f, const std::vector<StreamEntry>& entries) {
  for (const auto& e : entries) f.push(e);
}

std::string finalLine(const MatchState& s) {
  return "frame=" + std::to_string(s.frame) + " hash=" + hashHex(s.hash(test::builtinModel())) +
         " score=" + std::to_string(s.fighters[0].score) + ":" + std::to_string(s.fighters[1].score);
}

}  // namespace

TEST_CASE("the recorded match has the shape a StreamBuilder gives it", "[follower]") {
  const auto& m = match();
  REQUIRE(m.final_state.frame == kFrames);
  REQUIRE(std::holds_alternative<StreamHeader>(m.entries.front()));
  REQUIRE(std::holds_alternative<StreamEnd>(m.entries.back()));
  int snapshots = 0, hashes = 0;
  std::uint32_t next = 0;
  for (const auto& e : m.entries) {
    if (std::holds_alternative<StreamSnapshot>(e)) ++snapshots;
    if (std::holds_alternative<StreamHash>(e)) ++hashes;
    if (const auto* f = std::get_if<StreamFrames>(&e)) {
      CHECK(f->first_frame == next);
      CHECK(f->frames.size() <= 15);
      next = f->endFrame();
    }
    CHECK(decodeStreamEntry(encodeStreamEntry(e)) == e);  // every real entry survives the codec
  }
  CHECK(next == kFrames);
  CHECK(snapshots == 4);  // frames 0, 90, 180, 270
  CHECK(hashes == kFrames / 30);
}

TEST_CASE("following a recorded match from its start reaches the match's final hash", "[follower]") {
  const auto& m = match();
  StreamFollower f(test::builtinModel(), FollowFrom::Start);
  CHECK(f.phase() == FollowPhase::AwaitingHeader);
  pushAll(f, m.entries);
  CHECK(f.phase() == FollowPhase::Following);
  CHECK(f.current().frame == 0);
  CHECK(f.newestFrame() == kFrames);
  CHECK(f.framesBehind() == kFrames);
  CHECK(f.stepAvailable() == kFrames);
  CHECK(f.finished());
  CHECK(f.current() == m.final_state);
  CHECK(f.current().hash(test::builtinModel()) == m.final_hash);
  CHECK(f.previous().frame == kFrames - 1);
  CHECK(f.hashesChecked() == kFrames / 30);
  CHECK(f.desyncs() == 0);
  const auto events = f.pollEvents();
  CHECK(count(events, SessionEvent::Kind::DesyncDetected) == 0);
  const auto over =
      std::find_if(events.begin(), events.end(), [](const SessionEvent& e) { return e.kind == SessionEvent::Kind::MatchOver; });
  REQUIRE(over != events.end());
  CHECK(over->text == finalLine(m.final_state));
  CHECK(count(events, SessionEvent::Kind::Hit) == m.final_state.fighters[0].hits + m.final_state.fighters[1].hits);
  CHECK_FALSE(f.stepOne());
}

TEST_CASE("following a recorded match from a mid-match snapshot reaches the same final hash", "[follower]") {
  const auto& m = match();
  StreamFollower f(test::builtinModel(), FollowFrom::Snapshot);
  // A late reader: the header, then everything from the snapshot at frame 180 on.
  f.push(m.entries.front());
  CHECK(f.phase() == FollowPhase::AwaitingSnapshot);
  bool started = false;
  for (const auto& e : m.entries) {
    if (const auto* s = std::get_if<StreamSnapshot>(&e); s && s->frame == 180) started = true;
    if (started) f.push(e);
  }
  REQUIRE(f.phase() == FollowPhase::Following);
  CHECK(f.stepAvailable() == kFrames - 180);
  CHECK(f.finished());
  CHECK(f.current().hash(test::builtinModel()) == m.final_hash);
  CHECK(f.hashesChecked() == (kFrames - 180) / 30);  // 210, 240, 270, 300
  CHECK(f.desyncs() == 0);
}

TEST_CASE("following a recorded AI match from its start and from a mid-match snapshot reaches its final hash", "[follower]") {
  // A real local match: both fighters planned by CMA-ES, commanded by the AI (90 frames: the
  // planner costs about 0.1 s of CPU per frame).
  const auto& m = test::recordedMatch(test::MatchSource::Ai, 90, 11, {15, 45});
  REQUIRE(m.final_state.frame == 90);
  SECTION("from the start") {
    StreamFollower f(test::builtinModel(), FollowFrom::Start);
    pushAll(f, m.entries);
    CHECK(f.stepAvailable() == 90);
    CHECK(f.finished());
    CHECK(f.current() == m.final_state);
    CHECK(f.hashesChecked() == 3);
    CHECK(f.desyncs() == 0);
  }
  SECTION("from the snapshot at frame 45") {
    StreamFollower f(test::builtinModel(), FollowFrom::Snapshot);
    f.push(m.entries.front());
    bool started = false;
    for (const auto& e : m.entries) {
      if (const auto* s = std::get_if<StreamSnapshot>(&e); s && s->frame == 45) started = true;
      if (started) f.push(e);
    }
    CHECK(f.stepAvailable() == 45);
    CHECK(f.finished());
    CHECK(f.current().hash(test::builtinModel()) == m.final_hash);
    CHECK(f.desyncs() == 0);
  }
}

TEST_CASE("a follower stepping while entries arrive keeps its place and says how far behind it is", "[follower]") {
  const auto& m = match();
  StreamFollower f(test::builtinModel(), FollowFrom::Snapshot);
  std::uint32_t stepped = 0;
  for (const auto& e : m.entries) {
    f.push(e);
    if (f.phase() == FollowPhase::Following) {
      const std::uint32_t behind = f.framesBehind();
      CHECK(f.newestFrame() == f.current().frame + behind);
      stepped += static_cast<std::uint32_t>(f.stepAvailable(behind > 5 ? behind - 5 : 0));  // lag five frames
    }
  }
  stepped += static_cast<std::uint32_t>(f.stepAvailable());
  CHECK(stepped == kFrames);
  CHECK(f.finished());
  CHECK(f.current().hash(test::builtinModel()) == m.final_hash);
  CHECK(f.desyncs() == 0);
}

TEST_CASE("a wrong stream hash is reported as a desync and the next snapshot repairs it", "[follower]") {
  const auto& m = match();
  SECTION("the follower's own state drifted: the snapshot replaces it") {
    // Change one action of frame 40: the follower's state leaves the players' from there.
    auto entries = m.entries;
    for (auto& e : entries)
      if (auto* f = std::get_if<StreamFrames>(&e); f && f->first_frame <= 40 && 40 < f->endFrame())
        f->frames[40 - f->first_frame].actions[0].target[3] += 2000;
    StreamFollower f(test::builtinModel(), FollowFrom::Start);
    pushAll(f, entries);
    f.stepAvailable(60);
    auto detected = eventsOf(f, SessionEvent::Kind::DesyncDetected);
    REQUIRE(detected.size() == 1);
    CHECK(detected[0].frame == 60);
    CHECK_THAT(detected[0].text, Catch::Contains("desync at frame 60"));
    CHECK(f.desynced());
    f.stepAvailable(30);  // frame 90: the snapshot differs and replaces the state
    const auto events = f.pollEvents();
    CHECK(count(events, SessionEvent::Kind::DesyncDetected) == 0);  // one report until repaired
    CHECK(count(events, SessionEvent::Kind::DesyncCorrected) == 1);
    CHECK_FALSE(f.desynced());
    f.stepAvailable();
    CHECK(f.finished());
    CHECK(f.current().hash(test::builtinModel()) == m.final_hash);
    CHECK(f.desyncs() == 2);  // the hashes of frames 60 and 90
  }
  SECTION("the stream's hash is wrong: reported, and the snapshot that agrees clears it") {
    auto entries = m.entries;
    for (auto& e : entries)
      if (auto* h = std::get_if<StreamHash>(&e); h && h->frame == 120) h->hash ^= 1;
    StreamFollower f(test::builtinModel(), FollowFrom::Start);
    pushAll(f, entries);
    f.stepAvailable(120);
    CHECK(eventsOf(f, SessionEvent::Kind::DesyncDetected).size() == 1);
    f.stepAvailable(60);
    CHECK(eventsOf(f, SessionEvent::Kind::DesyncCorrected).size() == 1);
    f.stepAvailable();
    CHECK(f.current().hash(test::builtinModel()) == m.final_hash);
    CHECK(f.desyncs() == 1);
  }
}

TEST_CASE("a snapshot that arrives after its frame was stepped repairs by replaying the frames since", "[follower]") {
  const auto& m = match();
  auto entries = m.entries;
  for (auto& e : entries)
    if (auto* f = std::get_if<StreamFrames>(&e); f && f->first_frame <= 40 && 40 < f->endFrame())
      f->frames[40 - f->first_frame].actions[1].rail = 1000;
  // Hold the snapshot of frame 90 back until frame 120 is stepped.
  StreamSnapshot late;
  StreamFollower f(test::builtinModel(), FollowFrom::Start);
  for (const auto& e : entries) {
    if (const auto* s = std::get_if<StreamSnapshot>(&e); s && s->frame == 90) {
      late = *s;
      continue;
    }
    f.push(e);
  }
  f.stepAvailable(120);
  REQUIRE(f.desynced());
  f.pollEvents();
  f.push(late);
  CHECK(eventsOf(f, SessionEvent::Kind::DesyncCorrected).size() == 1);
  CHECK(f.current().frame == 120);
  CHECK_FALSE(f.desynced());
  f.stepAvailable();
  CHECK(f.current().hash(test::builtinModel()) == m.final_hash);
}

TEST_CASE("frames lost from the stream make the follower wait for the next snapshot", "[follower]") {
  const auto& m = match();
  StreamFollower f(test::builtinModel(), FollowFrom::Start);
  for (const auto& e : m.entries) {
    if (const auto* fr = std::get_if<StreamFrames>(&e); fr && fr->first_frame == 105) continue;  // lost
    f.push(e);
    f.stepAvailable();
  }
  const auto events = f.pollEvents();
  CHECK(std::any_of(events.begin(), events.end(), [](const SessionEvent& e) {
    return e.kind == SessionEvent::Kind::Message && e.text.find("frames 105 to 119 are missing") != std::string::npos;
  }));
  CHECK(f.finished());
  CHECK(f.current().hash(test::builtinModel()) == m.final_hash);
}

TEST_CASE("a follower refuses the stream of another model and snapshots that do not decode", "[follower]") {
  const auto& m = match();
  SECTION("another model") {
    StreamHeader h = std::get<StreamHeader>(m.entries.front());
    h.model_hash ^= 1;
    StreamFollower f(test::builtinModel(), FollowFrom::Start);
    f.push(h);
    CHECK(f.phase() == FollowPhase::Failed);
    CHECK_THAT(f.error(), Catch::Contains("--data"));
    pushAll(f, m.entries);
    CHECK_FALSE(f.stepOne());
  }
  SECTION("a snapshot of garbage bytes and one whose frame is not its own") {
    StreamFollower f(test::builtinModel(), FollowFrom::Snapshot);
    f.push(m.entries.front());
    StreamSnapshot bad{5, {'K', 'M', 'S', 'T', 1, 2, 3}};
    f.push(bad);
    StreamSnapshot other = snapshotOf(m.final_state, test::builtinModel());
    other.frame = 7;
    f.push(other);
    CHECK(f.phase() == FollowPhase::AwaitingSnapshot);
    const auto messages = eventsOf(f, SessionEvent::Kind::Message);
    REQUIRE(messages.size() == 2);
    CHECK_THAT(messages[0].text, Catch::Contains("refused"));
    CHECK_THAT(messages[1].text, Catch::Contains("holds frame 300"));
  }
  SECTION("entries before the header") {
    StreamFollower f(test::builtinModel(), FollowFrom::Snapshot);
    for (std::size_t i = 1; i < m.entries.size(); ++i) f.push(m.entries[i]);
    CHECK(f.phase() == FollowPhase::AwaitingHeader);
    CHECK_FALSE(f.stepOne());
  }
}

TEST_CASE("a follower applies the host's game speed and pause from their frame on", "[follower]") {
  const auto& m = match();
  StreamFollower f(test::builtinModel(), FollowFrom::Start);
  f.push(m.entries.front());
  CHECK(f.gameSpeed() == 1.0);
  StreamFrames first15;
  for (const auto& e : m.entries)
    if (const auto* fr = std::get_if<StreamFrames>(&e); fr && fr->first_frame == 0) first15 = *fr;
  f.push(first15);
  f.push(StreamControl{10, 0.25f, true});
  f.stepAvailable(9);
  CHECK(f.gameSpeed() == 1.0);
  CHECK_FALSE(f.paused());
  f.stepOne();
  CHECK(f.current().frame == 10);
  CHECK(f.gameSpeed() == 0.25);
  CHECK(f.paused());
  CHECK(f.tasks() == first15.frames[9].tasks);
}
