// The ENet transport on 127.0.0.1: connecting, reliable and unreliable packets, the two ways a
// connection ends (closed, timed out), and HOST[:PORT] parsing. Every listener binds port 0,
// so tests running in parallel never collide, and every wait has a deadline.

#include "net/transport.h"

#include <arpa/inet.h>
#include <catch2/catch.hpp>
#include <chrono>
#include <functional>
#include <netinet/in.h>
#include <optional>
#include <sys/socket.h>
#include <unistd.h>

using namespace kumite::net;
using Clock = std::chrono::steady_clock;
using Kind = TransportEvent::Kind;

namespace {

// A transport with everything service() reported.
struct Side {
  Transport t;
  std::vector<TransportEvent> events;

  void pump(int timeout_ms) {
    for (auto& e : t.service(timeout_ms)) events.push_back(std::move(e));
  }
  const TransportEvent* find(Kind kind, std::size_t from = 0) const {
    for (std::size_t i = from; i < events.size(); ++i)
      if (events[i].kind == kind) return &events[i];
    return nullptr;
  }
  std::vector<const TransportEvent*> received(std::uint8_t channel) const {
    std::vector<const TransportEvent*> out;
    for (const auto& e : events)
      if (e.kind == Kind::Received && e.channel == channel) out.push_back(&e);
    return out;
  }
};

// Services every side in turn until `done` or the deadline; true if `done`.
bool pumpUntil(const std::vector<Side*>& sides, const std::function<bool()>& done,
               std::chrono::milliseconds deadline = std::chrono::seconds(3)) {
  const auto end = Clock::now() + deadline;
  while (Clock::now() < end) {
    for (Side* s : sides) s->pump(2);
    if (done()) return true;
  }
  return false;
}

TransportConfig loopback(std::uint32_t timeout_ms = 2000) {
  TransportConfig c;
  c.bind_address = "127.0.0.1";
  c.timeout_ms = timeout_ms;
  c.ping_interval_ms = 50;
  return c;
}

// A listening host and a client connected to it.
struct Pair {
  Side host;
  Side client;
  PeerId host_side = 0;    // the client, as the host names it
  PeerId client_side = 0;  // the host, as the client names it

  explicit Pair(const TransportConfig& c) : host{Transport::listen(0, c), {}}, client{Transport::client(c), {}} {
    REQUIRE(host.t.port() != 0);
    client_side = client.t.connect({"127.0.0.1", host.t.port()});
    REQUIRE(pumpUntil({&host, &client}, [&] { return host.find(Kind::Connected) && client.find(Kind::Connected); }));
    host_side = host.find(Kind::Connected)->peer;
    REQUIRE(client.find(Kind::Connected)->peer == client_side);
  }
};

std::vector<std::uint8_t> payload(std::size_t n, int seed) {
  std::vector<std::uint8_t> b(n);
  for (std::size_t i = 0; i < n; ++i) b[i] = static_cast<std::uint8_t>(i * 31 + static_cast<std::size_t>(seed));
  return b;
}

}  // namespace

TEST_CASE("two transports connect on 127.0.0.1 and exchange reliable and unreliable packets", "[transport]") {
  Pair p(loopback());
  CHECK(p.host.find(Kind::Connected)->address.rfind("127.0.0.1:", 0) == 0);
  CHECK(p.client.find(Kind::Connected)->address == "127.0.0.1:" + std::to_string(p.host.t.port()));

  for (int i = 0; i < 20; ++i) REQUIRE(p.client.t.send(p.client_side, 0, payload(10 + i, i), true));
  for (int i = 0; i < 5; ++i) REQUIRE(p.host.t.send(p.host_side, 1, payload(8, 100 + i), false));
  for (int i = 0; i < 5; ++i) REQUIRE(p.client.t.send(p.client_side, 1, payload(8, 200 + i), false));
  const auto big = payload(20000, 7);  // fragmented by ENet, reassembled whole
  REQUIRE(p.host.t.send(p.host_side, 0, big, true));

  REQUIRE(pumpUntil({&p.host, &p.client}, [&] {
    return p.host.received(0).size() == 20 && p.host.received(1).size() == 5 && p.client.received(1).size() == 5 &&
           p.client.received(0).size() == 1;
  }));
  const auto reliable = p.host.received(0);
  for (int i = 0; i < 20; ++i) {
    CHECK(reliable[static_cast<std::size_t>(i)]->peer == p.host_side);
    CHECK(reliable[static_cast<std::size_t>(i)]->bytes == payload(10 + static_cast<std::size_t>(i), i));  // in order
  }
  CHECK(p.client.received(1)[4]->bytes == payload(8, 104));
  CHECK(p.host.received(1)[0]->bytes == payload(8, 200));
  CHECK(p.client.received(0)[0]->bytes == big);

  const auto info = p.client.t.peer(p.client_side);
  REQUIRE(info);
  CHECK(info->connected);
  CHECK(info->bytes_sent == 20 * 10 + 190 + 5 * 8);
  CHECK(info->bytes_received == 5 * 8 + 20000);
  CHECK(info->rtt_ms >= 0);
  CHECK(p.client.t.totals().bytes_out > info->bytes_sent);  // ENet headers on top of the payload
  CHECK(p.host.t.totals().bytes_in > 0);
  CHECK(p.host.t.totals().datagrams_in > 0);
  CHECK(p.host.t.peers() == std::vector<PeerId>{p.host_side});
}

TEST_CASE("send refuses unknown peers, missing channels and oversize packets", "[transport]") {
  Pair p(loopback());
  CHECK_FALSE(p.client.t.send(p.client_side + 100, 0, payload(4, 0), true));
  CHECK_FALSE(p.client.t.send(p.client_side, 2, payload(4, 0), true));
  CHECK_FALSE(p.client.t.send(p.client_side, 0, payload(64 * 1024 + 1, 0), true));
  CHECK(p.client.t.send(p.client_side, 0, payload(std::size_t{64} * 1024, 0), true));
  CHECK_FALSE(p.client.t.peer(p.client_side + 100));
}

TEST_CASE("destroying a transport is seen as a closed connection", "[transport]") {
  std::optional<Pair> p(std::in_place, loopback());
  Side& host = p->host;
  const PeerId gone = p->host_side;
  p->client.t = Transport::client(loopback());  // destroys the connected client transport
  REQUIRE(pumpUntil({&host}, [&] { return host.find(Kind::Disconnected) != nullptr; }));
  const TransportEvent* e = host.find(Kind::Disconnected);
  CHECK(e->peer == gone);
  CHECK(e->reason == DisconnectReason::Closed);
  CHECK_FALSE(host.t.peer(gone));
}

TEST_CASE("disconnect() closes the connection on both sides", "[transport]") {
  Pair p(loopback());
  REQUIRE(p.client.t.send(p.client_side, 0, payload(3, 1), true));
  p.client.t.disconnect(p.client_side);
  CHECK_FALSE(p.client.t.send(p.client_side, 0, payload(3, 2), true));
  REQUIRE(pumpUntil({&p.host, &p.client}, [&] { return p.host.find(Kind::Disconnected) && p.client.find(Kind::Disconnected); }));
  CHECK(p.host.received(0).size() == 1);  // the packet queued before disconnect() still arrived
  CHECK(p.host.find(Kind::Disconnected)->reason == DisconnectReason::Closed);
  CHECK(p.client.find(Kind::Disconnected)->reason == DisconnectReason::Closed);
  CHECK(p.client.find(Kind::Disconnected)->peer == p.client_side);

  // Connecting again gives fresh ids on both sides, though ENet reuses its peer slots.
  const std::size_t seen = p.host.events.size();
  const PeerId again = p.client.t.connect({"127.0.0.1", p.host.t.port()});
  CHECK(again != p.client_side);
  REQUIRE(pumpUntil({&p.host, &p.client}, [&] { return p.host.find(Kind::Connected, seen) != nullptr; }));
  CHECK(p.host.find(Kind::Connected, seen)->peer != p.host_side);
}

TEST_CASE("a peer that stops servicing times out", "[transport]") {
  Pair p(loopback(300));
  const auto start = Clock::now();
  // Only the host is serviced from now on: the client's socket stays open but never answers.
  REQUIRE(pumpUntil({&p.host}, [&] { return p.host.find(Kind::Disconnected) != nullptr; }));
  const double waited = std::chrono::duration<double>(Clock::now() - start).count();
  CHECK(p.host.find(Kind::Disconnected)->reason == DisconnectReason::Timeout);
  CHECK(p.host.find(Kind::Disconnected)->peer == p.host_side);
  CHECK(waited >= 0.25);
  CHECK(waited < 2.0);
}

TEST_CASE("a connect nobody answers ends in a timeout", "[transport]") {
  // A bound UDP socket that never reads: the port is taken, so nothing else can answer.
  const int silent = ::socket(AF_INET, SOCK_DGRAM, 0);
  REQUIRE(silent >= 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  REQUIRE(::bind(silent, reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0);
  socklen_t len = sizeof a;
  REQUIRE(::getsockname(silent, reinterpret_cast<sockaddr*>(&a), &len) == 0);

  Side client{Transport::client(loopback(300)), {}};
  const PeerId id = client.t.connect({"127.0.0.1", ntohs(a.sin_port)});
  REQUIRE(pumpUntil({&client}, [&] { return client.find(Kind::Disconnected) != nullptr; }));
  CHECK(client.find(Kind::Disconnected)->peer == id);
  CHECK(client.find(Kind::Disconnected)->reason == DisconnectReason::Timeout);
  CHECK_FALSE(client.find(Kind::Connected));
  ::close(silent);
}

TEST_CASE("connect() refuses when every peer slot is in use", "[transport]") {
  TransportConfig c = loopback();
  c.max_peers = 1;
  Transport host = Transport::listen(0, loopback());
  Transport client = Transport::client(c);
  const PeerId first = client.connect({"127.0.0.1", host.port()});
  CHECK_THROWS_AS(client.connect({"127.0.0.1", host.port()}), NetError);
  Transport other = Transport::client(loopback());
  const PeerId a = other.connect({"127.0.0.1", host.port()});
  CHECK(first != 0);
  CHECK(a != 0);
  CHECK(other.peers() == std::vector<PeerId>{a});
}

TEST_CASE("listening on a port in use or a foreign address fails with a NetError", "[transport]") {
  Transport host = Transport::listen(0, loopback());
  CHECK_THROWS_AS(Transport::listen(host.port(), loopback()), NetError);
  TransportConfig foreign = loopback();
  foreign.bind_address = "192.0.2.1";  // TEST-NET-1: never a local address
  CHECK_THROWS_WITH(Transport::listen(0, foreign), Catch::Contains("cannot listen on 192.0.2.1"));
  TransportConfig none = loopback();
  none.max_peers = 0;
  CHECK_THROWS_AS(Transport::client(none), std::invalid_argument);
}

TEST_CASE("HOST:PORT parses, with the default port when none is given, and clear errors", "[transport]") {
  CHECK(parseEndpoint("example.org") == Endpoint{"example.org", 7777});
  CHECK(parseEndpoint("10.0.0.2:1234") == Endpoint{"10.0.0.2", 1234});
  CHECK(parseEndpoint("localhost", 9000) == Endpoint{"localhost", 9000});
  CHECK(parseEndpoint("h:65535").port == 65535);
  CHECK(parseEndpoint("h:1").text() == "h:1");
  CHECK_THROWS_WITH(parseEndpoint(""), Catch::Contains("empty address"));
  CHECK_THROWS_WITH(parseEndpoint("h:"), Catch::Contains("missing port"));
  CHECK_THROWS_WITH(parseEndpoint(":80"), Catch::Contains("missing host"));
  CHECK_THROWS_WITH(parseEndpoint("h:0"), Catch::Contains("port must be 1 to 65535"));
  CHECK_THROWS_WITH(parseEndpoint("h:65536"), Catch::Contains("port must be 1 to 65535"));
  CHECK_THROWS_WITH(parseEndpoint("h:123456"), Catch::Contains("port must be 1 to 65535"));
  CHECK_THROWS_WITH(parseEndpoint("h:12a"), Catch::Contains("'h:12a': port '12a' is not a number"));
  CHECK_THROWS_WITH(parseEndpoint("h:-1"), Catch::Contains("not a number"));
  CHECK_THROWS_WITH(parseEndpoint("::1"), Catch::Contains("IPv6"));
  CHECK_THROWS_WITH(parseEndpoint("[::1]:80"), Catch::Contains("IPv6"));
  CHECK_THROWS_WITH(parseEndpoint("bad host"), Catch::Contains("letters, digits"));
}
