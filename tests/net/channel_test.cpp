// The player channel: what it sends, repeats and acknowledges, what it refuses from the other
// side, and the finished frames it hands over, with a recording Send and a hand-driven clock.

#include "net/channel.h"

#include <catch2/catch.hpp>

using namespace kumite;
using namespace kumite::net;

namespace {

FrameAction frameOf(std::uint32_t f, std::int16_t rail) {
  FrameAction a;
  a.frame = f;
  a.action.rail = rail;
  a.hud[0] = static_cast<std::uint8_t>(f);
  return a;
}

struct Wire {
  std::vector<Message> sent;
  Send send() {
    return [this](const Message& m) {
      sent.push_back(m);
      return true;
    };
  }
};

ChannelConfig config(int me, std::uint32_t prefill) {
  ChannelConfig c;
  c.local_fighter = me;
  c.prefill_frames = prefill;
  c.prefill[0].rail = 1;
  c.prefill[1].rail = 2;
  return c;
}

}  // namespace

TEST_CASE("the channel sends its backlog, repeats it when due and stops after the ack", "[channel]") {
  Wire w;
  PlayerChannel ch(w.send(), config(0, 2));
  ch.push(frameOf(2, 10));
  ch.push(frameOf(3, 11));
  ch.sendBacklog(0);
  REQUIRE(w.sent.size() == 1);
  CHECK(std::get<Actions>(w.sent[0]).frames.size() == 2);
  ch.pump(10, 33);  // too early for a repeat
  CHECK(w.sent.size() == 1);
  ch.pump(40, 33);
  REQUIRE(w.sent.size() == 2);
  CHECK(std::get<Actions>(w.sent[1]).frames.front().frame == 2);
  ch.receive(Ack{2});
  ch.pump(80, 33);
  REQUIRE(w.sent.size() == 3);
  CHECK(std::get<Actions>(w.sent[2]).frames.size() == 1);
  CHECK(std::get<Actions>(w.sent[2]).frames.front().frame == 3);
  ch.receive(Ack{99});  // an ack of frames never sent is ignored
  CHECK(ch.backlog() == 1);
  ch.receive(Ack{3});
  CHECK(ch.backlog() == 0);
  ch.pump(200, 33);
  CHECK(w.sent.size() == 3);
}

TEST_CASE("the channel hands over a frame once both actions are known, fighter 0 first", "[channel]") {
  Wire w;
  PlayerChannel ch(w.send(), config(1, 2));
  auto done = ch.takeFinished();
  REQUIRE(done.size() == 2);  // the prefill
  CHECK(done[0].actions[0].rail == 1);
  CHECK(done[0].actions[1].rail == 2);
  ch.push(frameOf(2, 20));
  CHECK(ch.takeFinished().empty());
  Actions a;
  a.frames = {frameOf(2, 30), frameOf(3, 31)};
  const auto in = ch.receive(a, 2);
  CHECK(in.error.empty());
  CHECK(in.fresh == 2);
  done = ch.takeFinished();
  REQUIRE(done.size() == 1);
  CHECK(done[0].frame == 2);
  CHECK(done[0].actions[0].rail == 30);  // the host's (remote) action
  CHECK(done[0].actions[1].rail == 20);
  CHECK(done[0].hud[0][0] == 2);
  ch.pump(0, 33);
  REQUIRE_FALSE(w.sent.empty());
  CHECK(std::get<Ack>(w.sent.back()).frame == 3);
  CHECK(ch.receive(a, 2).fresh == 0);  // repeats are duplicates
}

TEST_CASE("the channel refuses a changed action and one far ahead", "[channel]") {
  Wire w;
  PlayerChannel ch(w.send(), config(0, 0));
  Actions a;
  a.frames = {frameOf(0, 5)};
  REQUIRE(ch.receive(a, 0).error.empty());
  a.frames = {frameOf(0, 6)};
  CHECK_THAT(ch.receive(a, 0).error, Catch::Contains("changed its action for frame 0"));
  a.frames = {frameOf(500, 6)};
  CHECK_THAT(ch.receive(a, 0).error, Catch::Contains("far ahead"));
}
