// Raw datagrams on the ENet socket (STUN queries and probes go out and come back on the
// socket the match uses), beside a live ENet connection on the same socket, over 127.0.0.1.

#include <catch2/catch.hpp>
#include <chrono>

#include "net/hole_punch.h"
#include "net/stun.h"
#include "net/transport.h"

using namespace kumite::net;

TEST_CASE("transport: claimed datagrams go to takeDatagrams, ENet's traffic still flows", "[nat]") {
  Transport host = Transport::listen(0, [] {
    TransportConfig c;
    c.bind_address = "127.0.0.1";
    return c;
  }());
  Transport joiner = Transport::client();
  const auto is_probe = [](std::span<const std::uint8_t> b) { return decodeProbe(b).has_value() || looksLikeStun(b); };
  host.claimDatagrams(is_probe);
  joiner.claimDatagrams(is_probe);
  const UdpAddress host_address{0x7F000001u, host.port()};
  REQUIRE(joiner.sendDatagram({host_address, encodeProbe({false, 1, 2})}));
  joiner.connect({"127.0.0.1", host.port()});

  bool host_connected = false, joiner_connected = false;
  std::vector<Datagram> at_host, at_joiner;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  while (std::chrono::steady_clock::now() < end && !(host_connected && joiner_connected && !at_joiner.empty())) {
    for (const auto& e : host.service(5)) host_connected |= e.kind == TransportEvent::Kind::Connected;
    for (auto& d : host.takeDatagrams()) {
      if (const auto answer = answerProbe(d)) host.sendDatagram(*answer);
      at_host.push_back(std::move(d));
    }
    for (const auto& e : joiner.service(5)) joiner_connected |= e.kind == TransportEvent::Kind::Connected;
    for (auto& d : joiner.takeDatagrams()) at_joiner.push_back(std::move(d));
  }
  CHECK(host_connected);
  CHECK(joiner_connected);
  REQUIRE(at_host.size() == 1);
  CHECK(at_host[0].peer.ipv4 == 0x7F000001u);
  CHECK(at_host[0].peer.port == joiner.port());  // from the joiner's ENet socket
  REQUIRE(at_joiner.size() == 1);
  const auto answer = decodeProbe(at_joiner[0].bytes);
  REQUIRE(answer);
  CHECK(answer->answer);
  CHECK(answer->sent_us == 2);
  CHECK(at_joiner[0].peer == host_address);
}

TEST_CASE("transport: without a claim every datagram is ENet's (garbage is dropped by ENet)", "[nat]") {
  Transport host = Transport::listen(0, [] {
    TransportConfig c;
    c.bind_address = "127.0.0.1";
    return c;
  }());
  Transport other = Transport::client();
  other.sendDatagram({{0x7F000001u, host.port()}, encodeProbe({false, 1, 2})});
  for (int i = 0; i < 20; ++i) host.service(5);
  CHECK(host.takeDatagrams().empty());
  CHECK(host.totals().datagrams_in == 1);
}
