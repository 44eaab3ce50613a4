// The pure lockstep bookkeeping: action streams, the unacknowledged queue and its packets,
// the round-trip estimate, the input delay that follows it, and the host's control schedule.

#include <catch2/catch.hpp>

#include "net/lockstep.h"

using namespace kumite;
using namespace kumite::net;

namespace {

Action act(int v) {
  Action a;
  a.target[0] = static_cast<std::int16_t>(v);
  return a;
}

FrameAction frame(std::uint32_t f, int v, std::vector<Action> predicted = {}) {
  FrameAction fa;
  fa.frame = f;
  fa.action = act(v);
  fa.predicted = std::move(predicted);
  return fa;
}

}  // namespace

TEST_CASE("an action stream knows its prefill and takes frames only in order", "[lockstep]") {
  ActionStream s(Prefill{3, act(7)});
  CHECK(s.next() == 3);
  CHECK(s.has(2));
  CHECK_FALSE(s.has(3));
  CHECK(s.at(0) == act(7));
  CHECK(s.add(frame(4, 1)) == ActionStream::Added::Gap);  // frame 3 is still missing
  CHECK(s.next() == 3);
  CHECK(s.add(frame(3, 1)) == ActionStream::Added::New);
  CHECK(s.add(frame(4, 2)) == ActionStream::Added::New);
  CHECK(s.add(frame(3, 1)) == ActionStream::Added::Duplicate);  // a repeat in a later packet
  CHECK(s.add(frame(4, 9)) == ActionStream::Added::Conflict);   // the sender changed its mind
  CHECK(s.add(frame(1, 7)) == ActionStream::Added::Duplicate);  // the prefill counts as known
  CHECK(s.next() == 5);
  REQUIRE(s.newest());
  CHECK(s.newest()->frame == 4);
}

TEST_CASE("the opponent's guess: known, then its predictions, then the last one held", "[lockstep]") {
  ActionStream s(Prefill{2, act(5)});
  SECTION("before anything arrived the prefill's action is held") {
    const auto v = s.view(0);
    CHECK(v.guess(0) == act(5));
    CHECK(v.guess(10) == act(5));
  }
  SECTION("predictions cover the frames after the newest, then the last is held") {
    s.add(frame(2, 20, {act(21), act(22)}));
    const auto v = s.view(1);
    CHECK(v.guess(1) == act(5));
    CHECK(v.guess(2) == act(20));
    CHECK(v.guess(3) == act(21));
    CHECK(v.guess(4) == act(22));
    CHECK(v.guess(9) == act(22));
  }
  SECTION("without predictions the newest action is held") {
    s.add(frame(2, 20));
    CHECK(s.view(2).guess(6) == act(20));
  }
}

TEST_CASE("the out queue repeats every unacknowledged frame, oldest first, within the MTU", "[lockstep]") {
  OutQueue q(2);
  CHECK_FALSE(q.packet(1200));
  for (std::uint32_t f = 2; f < 6; ++f) q.push(frame(f, int(f), {act(100), act(101)}));
  auto p = q.packet(1200);
  REQUIRE(p);
  REQUIRE(p->frames.size() == 4);
  CHECK(p->frames.front().frame == 2);
  CHECK(p->frames.front().predicted.empty());       // only the newest carries predictions
  CHECK(p->frames.back().predicted.size() == 2);
  CHECK(encode(*p).size() == actionsBytes(4, 2));   // the size estimate is the encoded size
  q.ack(3);
  CHECK(q.size() == 2);
  CHECK(q.firstUnacked() == 4);
  q.ack(1);  // stale: ignored
  CHECK(q.size() == 2);
  p = q.packet(1200);
  REQUIRE(p);
  CHECK(p->frames.front().frame == 4);

  SECTION("a long backlog sends the oldest frames that fit, without predictions") {
    OutQueue big(0);
    for (std::uint32_t f = 0; f < 30; ++f) big.push(frame(f, 1, {act(1), act(2), act(3), act(4)}));
    const auto bp = big.packet(1200);
    REQUIRE(bp);
    CHECK(bp->frames.front().frame == 0);
    CHECK(encode(*bp).size() <= 1200);
    CHECK(bp->frames.size() < 30);
    CHECK(bp->frames.back().predicted.empty());
  }
}

TEST_CASE("the round-trip estimator smooths samples and keeps their range", "[lockstep]") {
  RttEstimator r;
  CHECK(r.smoothed() == 0);
  r.add(100);
  CHECK(r.smoothed() == 100);
  for (int i = 0; i < 50; ++i) r.add(200);
  CHECK(r.smoothed() == Approx(200).margin(1));
  CHECK(r.min() == 100);
  CHECK(r.max() == 200);
  CHECK(r.count() == 51);
  r.add(-5);  // nonsense is ignored
  CHECK(r.count() == 51);
}

TEST_CASE("the needed input delay covers round trip, jitter, planning and one repeat", "[lockstep]") {
  CHECK(neededDelay({0, 0, 0, 1000.0 / 30}) == 1);          // loopback, instant planning
  CHECK(neededDelay({1, 0.5, 20, 1000.0 / 30}) == 2);       // a LAN
  const int internet = neededDelay({200, 10, 0, 1000.0 / 30});
  CHECK(internet * 1000.0 / 30 >= 200);                      // the latency is covered
  CHECK(internet == 8);
  CHECK(neededDelay({200, 10, 0, 1000.0 / 30 / 0.2}) == 3);  // at 0.2x a frame lasts 167 ms
  CHECK(neededDelay({5000, 0, 0, 1000.0 / 30}) == kMaxInputDelay);
}

TEST_CASE("the input delay rises a frame at a time and falls only after a steady period", "[lockstep]") {
  InputDelay d(2, false, 3.0);
  d.update(5, 0.0);
  CHECK(d.frames() == 3);
  d.update(5, 0.1);
  d.update(5, 0.2);
  CHECK(d.frames() == 5);
  d.update(2, 1.0);
  CHECK(d.frames() == 5);  // jitter must not make it drop at once
  d.update(2, 3.9);
  CHECK(d.frames() == 5);
  d.update(2, 4.0);
  CHECK(d.frames() == 4);
  d.update(4, 4.1);         // back in line: the timer restarts
  d.update(2, 4.5);
  d.update(2, 7.4);
  CHECK(d.frames() == 4);
  d.update(2, 7.5);
  CHECK(d.frames() == 3);
  CHECK(d.min() == 2);
  CHECK(d.max() == 5);
  InputDelay fixed(6, true);
  fixed.update(1, 100);
  fixed.update(20, 200);
  CHECK(fixed.frames() == 6);
}

TEST_CASE("the control schedule applies the host's changes from their frames on", "[lockstep]") {
  ControlSchedule s(0.5f, false);
  s.add(Control{10, 0.25f, false});
  s.add(Control{20, 0.25f, true});
  CHECK(s.at(0).game_speed == 0.5f);
  CHECK(s.at(9).game_speed == 0.5f);
  CHECK(s.at(10).game_speed == 0.25f);
  CHECK_FALSE(s.at(19).paused);
  CHECK(s.at(20).paused);
  s.add(Control{15, 0.25f, false});  // a resume announced before the pause's frame cancels it
  CHECK_FALSE(s.at(30).paused);
  CHECK(s.latest().frame == 15);
  s.add(Control{0, 1.0f, false});
  CHECK(s.at(100).game_speed == 1.0f);
}
