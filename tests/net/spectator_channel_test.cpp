// The spectator channel: what it sends, how acknowledgements move its lag, and the counting
// of messages a spectator may not send (each kind reported once).

#include "net/spectator_channel.h"

#include <catch2/catch.hpp>

using namespace kumite::net;

TEST_CASE("a spectator's lag is the age of its oldest unacknowledged payload", "[spectator]") {
  std::vector<Message> sent;
  SpectatorChannel ch(
      [&](const Message& m) {
        sent.push_back(m);
        return true;
      },
      "S", "127.0.0.1:1", 0.0);
  CHECK(ch.lagSeconds(5.0) == 0.0);
  REQUIRE(ch.send(StreamEncoding::Plain, {1, 2, 3}, 30, 1.0));
  REQUIRE(ch.send(StreamEncoding::Deflate, {4, 5}, 60, 2.0));
  REQUIRE(sent.size() == 2);
  CHECK(std::get<Stream>(sent[1]).encoding == StreamEncoding::Deflate);
  CHECK(ch.lagSeconds(4.0) == Approx(3.0));
  CHECK_FALSE(ch.receive(StreamAck{30, false}));
  CHECK(ch.lagSeconds(4.0) == Approx(2.0));
  CHECK(ch.receive(StreamAck{60, true}));  // it asks for a new snapshot
  CHECK(ch.allAcknowledged());
  ch.receive(StreamAck{9999, false});  // an ack of what was never sent moves nothing
  CHECK(ch.figures(4.0).acked_frame == 60);
  CHECK(ch.figures(4.0).payload_bytes == 3 + 6 + 2 + 6);
  CHECK(ch.figures(4.0).seconds == Approx(4.0));
}

TEST_CASE("what a spectator may not send is counted, each kind reported once", "[spectator]") {
  SpectatorChannel ch([](const Message&) { return true; }, "S", "a", 0.0);
  CHECK(ch.ignore(MessageType::Actions));
  CHECK_FALSE(ch.ignore(MessageType::Actions));
  CHECK(ch.ignore(MessageType::Control));
  CHECK(ch.figures(1).ignored == 3);
}
