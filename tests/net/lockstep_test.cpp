// The pure lockstep bookkeeping: action streams, the unacknowledged queue and its packets,
// the round-trip estimate, the input delay that follows it, and the host's control schedule.

#include "net/lockstep.h"

#include <catch2/catch.hpp>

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
  CHECK(p->frames.front().predicted.empty());  // only the newest carries predictions
  CHECK(p->frames.back().predicted.size() == 2);
  CHECK(encode(*p).size() == actionsBytes(4, 2));  // the size estimate is the encoded size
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
  CHECK(neededDelay({0, 0, 0, 1000.0 / 30}) == 1);     // loopback, instant planning
  CHECK(neededDelay({1, 0.5, 20, 1000.0 / 30}) == 2);  // a LAN
  const int internet = neededDelay({200, 10, 0, 1000.0 / 30});
  CHECK(internet * 1000.0 / 30 >= 200);  // the latency is covered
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
  d.update(3, 2.0);
  d.update(2, 3.9);
  CHECK(d.frames() == 5);
  d.update(2, 4.0);
  CHECK(d.frames() == 3);  // down to the most the period needed, in one go
  d.update(3, 4.1);        // back in line: the timer restarts
  d.update(2, 4.5);
  d.update(2, 7.4);
  CHECK(d.frames() == 3);
  d.update(2, 7.5);
  CHECK(d.frames() == 2);
  CHECK(d.min() == 2);
  CHECK(d.max() == 5);
  InputDelay fixed(6, true);
  fixed.update(1, 100);
  fixed.update(20, 200);
  CHECK(fixed.frames() == 6);
}

TEST_CASE("after a long stall the input delay is back within a second of the path recovering", "[lockstep]") {
  // 30 frames needed during a stall, 2 again once it is over: the delay follows in one step
  // after the default period (it used to fall a frame per 3 s: 84 s from 30 to 2).
  InputDelay d(2, false);
  double t = 0;
  for (int i = 0; i < 40; ++i, t += 1.0 / 30) d.update(30, t);
  CHECK(d.frames() == 30);
  const double over = t;
  while (d.frames() > 3 && t < over + 10) {
    d.update(2, t);
    t += 1.0 / 30;
  }
  CHECK(d.frames() == 2);
  CHECK(t - over <= 1.1);
}

TEST_CASE("round trips that only echo a stall are left out of the estimate", "[lockstep]") {
  // Pings every 250 ms; the opponent stops for 3 s, then answers the 12 queued Pings at once.
  RttEstimator r;
  double now = 0;
  for (int i = 0; i < 20; ++i, now += 250) r.add(1.0, now);
  now += 3000;
  for (int k = 0; k < 12; ++k) r.add(3000.0 - 250 * k, now + 0.01 * k);
  CHECK(r.stale() == 11);    // the first one arrives 3 s after the previous: it waits
  CHECK(r.max() == 3000.0);  // the range still shows the stall
  for (int i = 0; i < 12; ++i, now += 250) r.add(1.0, now + 250);
  CHECK(r.stale() == 12);                        // and the next sample does not confirm it
  CHECK(r.smoothed() + 2 * r.deviation() < 60);  // 3 s later: a LAN's delay again
  // A real change of the path is followed: samples that keep their spacing are taken.
  RttEstimator s;
  now = 0;
  for (int i = 0; i < 10; ++i, now += 250) s.add(10.0, now);
  for (int i = 0; i < 20; ++i, now += 250) s.add(400.0, now);
  CHECK(s.stale() == 0);
  CHECK(s.smoothed() > 350);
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
