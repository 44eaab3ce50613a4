// The host's PeerLink against a raw ENet client on 127.0.0.1 (port 0): what it makes of a
// connection that probes before its Hello, and of one that says nothing.

#include "game/peer_link.h"

#include <catch2/catch.hpp>
#include <chrono>

#include "../support.h"

using namespace kumite;
using namespace kumite::net;
using Clock = std::chrono::steady_clock;

namespace {

LinkConfig hostConfig(int timeout_ms) {
  LinkConfig c;
  c.host = true;
  c.bind_address = "127.0.0.1";
  c.port = 0;
  c.name = "H";
  c.model_hash = test::builtinModel().hash();
  c.timeout_ms = timeout_ms;
  return c;
}

// A raw client connected to `host`, and everything both sides reported.
struct Probe {
  PeerLink& host;
  Transport client = Transport::client();
  PeerId peer = 0;
  std::vector<LinkEvent> host_events;
  std::vector<TransportEvent> client_events;

  explicit Probe(PeerLink& h) : host(h) {
    Endpoint to;
    to.host = "127.0.0.1";
    to.port = host.port();
    peer = client.connect(to);
    REQUIRE(pumpUntil(3.0, [&] { return find(TransportEvent::Kind::Connected); }));
  }

  void pump() {
    for (auto& e : host.service(1)) host_events.push_back(std::move(e));
    for (auto& e : client.service(1)) client_events.push_back(std::move(e));
  }
  template <class Done>
  bool pumpUntil(double seconds, Done done) {
    const auto end = Clock::now() + std::chrono::duration<double>(seconds);
    while (Clock::now() < end) {
      pump();
      if (done()) return true;
    }
    return false;
  }
  bool find(TransportEvent::Kind kind) const {
    for (const auto& e : client_events)
      if (e.kind == kind) return true;
    return false;
  }
  // A message of type T the client received from the host.
  template <class T>
  bool received() const {
    for (const auto& e : client_events)
      if (e.kind == TransportEvent::Kind::Received && std::holds_alternative<T>(decode(e.bytes))) return true;
    return false;
  }
  bool hostLogged(const std::string& text) const {
    for (const auto& e : host_events)
      if (e.text.find(text) != std::string::npos) return true;
    return false;
  }
  void send(const Message& m, bool reliable) {
    client.send(peer, reliable ? kReliableChannel : kFastChannel, encode(m), reliable);
  }
};

}  // namespace

TEST_CASE("a joiner whose Ping overtakes its Hello is answered, not dropped", "[link]") {
  PeerLink host(hostConfig(3000));
  Probe p(host);
  // On a lossy path the unreliable probe can arrive before the reliable Hello.
  p.send(Ping{1, 0}, false);
  p.send(Pong{1, 0}, false);
  p.pumpUntil(0.3, [] { return false; });
  Hello hello;
  hello.name = "J";
  hello.model_hash = test::builtinModel().hash();
  p.send(hello, true);
  REQUIRE(p.pumpUntil(3.0, [&] { return p.received<Hello>(); }));
  CHECK_FALSE(p.find(TransportEvent::Kind::Disconnected));
  CHECK(p.hostLogged("player 'J' joined"));
  CHECK_FALSE(p.hostLogged("dropped"));
}

TEST_CASE("a stranger's Actions before its Hello still get it dropped", "[link]") {
  PeerLink host(hostConfig(3000));
  Probe p(host);
  Actions a;
  a.frames.push_back(FrameAction{});
  p.send(a, false);
  REQUIRE(p.pumpUntil(3.0, [&] { return p.find(TransportEvent::Kind::Disconnected); }));
  CHECK(p.hostLogged("sent Actions before its Hello"));
}

TEST_CASE("a connection that says no Hello within the timeout is dropped", "[link]") {
  PeerLink host(hostConfig(400));
  Probe p(host);
  const auto t0 = Clock::now();
  REQUIRE(p.pumpUntil(4.0, [&] { return p.find(TransportEvent::Kind::Disconnected); }));
  const double waited = std::chrono::duration<double>(Clock::now() - t0).count();
  CHECK(waited > 0.3);
  CHECK(p.hostLogged("said no Hello in 400 ms"));
}
