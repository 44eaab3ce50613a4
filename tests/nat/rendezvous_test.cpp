// Rendezvous on 127.0.0.1: a STUN server played by the test, a host and a joiner that learn
// their addresses, exchange match codes, punch and connect ENet over the opened path.

#include "net/rendezvous.h"

#include <arpa/inet.h>
#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <netinet/in.h>
#include <sys/socket.h>
#include <thread>
#include <unistd.h>

#include "net/stun.h"
#include "net/transport.h"

using namespace kumite::net;
using namespace std::chrono_literals;

namespace {

// A STUN server on a free loopback port: answers every Binding request with its source.
class LoopbackStun {
 public:
  LoopbackStun() {
    fd_ = socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    REQUIRE(bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0);
    socklen_t len = sizeof a;
    getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
    timeval tv{0, 20000};
    setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    thread_ = std::thread([this] {
      while (!stop_) {
        std::uint8_t b[512];
        sockaddr_in from{};
        socklen_t n = sizeof from;
        const ssize_t got = recvfrom(fd_, b, sizeof b, 0, reinterpret_cast<sockaddr*>(&from), &n);
        if (got < 20) continue;
        ++requests_;
        std::array<std::uint8_t, 12> t{};
        std::copy(b + 8, b + 20, t.begin());
        const auto out = encodeStunBindingResponse(t, {ntohl(from.sin_addr.s_addr), ntohs(from.sin_port)});
        sendto(fd_, out.data(), out.size(), 0, reinterpret_cast<sockaddr*>(&from), n);
      }
    });
  }
  ~LoopbackStun() {
    stop_ = true;
    thread_.join();
    close(fd_);
  }
  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }
  int requests() const { return requests_; }

 private:
  int fd_ = -1;
  std::uint16_t port_ = 0;
  std::atomic<bool> stop_{false};
  std::atomic<int> requests_{0};
  std::thread thread_;
};

TransportConfig loopback() {
  TransportConfig c;
  c.bind_address = "127.0.0.1";
  return c;
}

struct Side {
  Transport transport;
  Rendezvous rendezvous;
  std::vector<RendezvousEvent> events;
  bool connected = false;

  Side(Transport t, const RendezvousConfig& c) : transport(std::move(t)), rendezvous(c, transport) {}
  void pump() {
    for (const auto& e : transport.service(2)) connected |= e.kind == TransportEvent::Kind::Connected;
    for (auto& e : rendezvous.service(transport)) {
      if (e.kind == RendezvousEvent::Kind::Connect) transport.connect(e.to);
      events.push_back(std::move(e));
    }
  }
  bool has(RendezvousEvent::Kind k) const {
    for (const auto& e : events)
      if (e.kind == k) return true;
    return false;
  }
  std::string text() const {
    std::string all;
    for (const auto& e : events) all += e.text + "\n";
    return all;
  }
};

template <class Done>
void pumpUntil(std::initializer_list<Side*> sides, Done done, std::chrono::milliseconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (!done() && std::chrono::steady_clock::now() < end)
    for (Side* s : sides) s->pump();
}

}  // namespace

TEST_CASE("rendezvous: codes from STUN, a punch both ways, ENet over the path", "[nat]") {
  LoopbackStun stun;
  RendezvousConfig hc;
  hc.host = true;
  hc.stun_server = stun.address();
  hc.seed = 1;
  Side host(Transport::listen(0, loopback()), hc);
  pumpUntil(
      {&host}, [&] { return !host.rendezvous.code().empty(); }, 3s);
  INFO(host.text());
  REQUIRE_FALSE(host.rendezvous.code().empty());
  const MatchCode host_code = parseMatchCode(host.rendezvous.code());
  CHECK(host_code.side == CodeSide::Host);
  CHECK(host_code.ipv4 == 0x7F000001u);
  CHECK(host_code.port == host.transport.port());
  CHECK_THAT(host.text(), Catch::Contains("kumite join " + host.rendezvous.code() + " --code-out"));

  // The joiner with the host's code: probes, and the host (no --peer) answers at once.
  RendezvousConfig jc;
  jc.host = false;
  jc.stun_server = stun.address();
  jc.peer = host_code;
  jc.seed = 2;
  Side joiner(Transport::client(), jc);
  pumpUntil(
      {&host, &joiner}, [&] { return joiner.connected && !joiner.rendezvous.code().empty(); }, 5s);
  INFO(joiner.text());
  CHECK(joiner.has(RendezvousEvent::Kind::Code));
  CHECK(joiner.has(RendezvousEvent::Kind::Connect));
  CHECK(joiner.connected);
  CHECK_THAT(joiner.text(), Catch::Contains("path open from local UDP port"));
  CHECK_THAT(joiner.text(), Catch::Contains("round trip"));
  const MatchCode joiner_code = parseMatchCode(joiner.rendezvous.code());
  CHECK(joiner_code.side == CodeSide::Joiner);
  CHECK(joiner_code.port == joiner.transport.port());
  CHECK(stun.requests() >= 2);
}

TEST_CASE("rendezvous: a host with --peer probes the joiner's code until its path opens", "[nat]") {
  // The joiner's side here is a plain transport that answers probes, standing where a
  // joiner's socket would be.
  Transport joiner = Transport::listen(0, loopback());
  RendezvousConfig hc;
  hc.host = true;
  hc.peer = MatchCode{CodeSide::Joiner, false, 0x7F000001u, joiner.port()};
  hc.seed = 3;
  Side host(Transport::listen(0, loopback()), hc);
  RendezvousConfig answering;  // everything off: it only answers probes
  Rendezvous responder(answering, joiner);
  std::vector<RendezvousEvent> seen;
  pumpUntil(
      {&host},
      [&] {
        joiner.service(1);
        responder.service(joiner);
        return host.text().find("path open") != std::string::npos;
      },
      3s);
  INFO(host.text());
  CHECK_THAT(host.text(), Catch::Contains("path open from local UDP port " + std::to_string(host.transport.port()) +
                                          " to the joiner at 127.0.0.1:" + std::to_string(joiner.port())));
  CHECK_FALSE(host.has(RendezvousEvent::Kind::Connect));  // the host waits for the joiner's connection
}

TEST_CASE("rendezvous: symmetric NATs on both sides fail at once, saying what will work", "[nat]") {
  LoopbackStun stun;
  // Loopback is no NAT, so the "symmetric" verdict comes from the peer's code alone here:
  // the host's own STUN result is unknown, and the punch runs to its timeout.
  RendezvousConfig hc;
  hc.host = true;
  hc.peer = MatchCode{CodeSide::Joiner, true, 0x7F000001u, 9};  // nobody there
  hc.punch_timeout = 1500ms;
  hc.seed = 4;
  Side host(Transport::listen(0, loopback()), hc);
  const auto start = std::chrono::steady_clock::now();
  pumpUntil(
      {&host}, [&] { return host.has(RendezvousEvent::Kind::Failed); }, 4s);
  const auto took = std::chrono::steady_clock::now() - start;
  INFO(host.text());
  REQUIRE(host.has(RendezvousEvent::Kind::Failed));
  CHECK(took < 2500ms);
  CHECK_THAT(host.text(), Catch::Contains("no path to the joiner at 127.0.0.1:9 after 2 s"));
  CHECK_THAT(host.text(), Catch::Contains("What will work"));
}

TEST_CASE("rendezvous: a joiner whose STUN server is silent says --code-out cannot work", "[nat]") {
  LoopbackStun stun;
  const std::string silent = "127.0.0.1:9";  // the discard port: nothing answers
  RendezvousConfig jc;
  jc.host = false;
  jc.stun_server = silent;
  jc.stun_timeout = 800ms;
  jc.peer = MatchCode{CodeSide::Host, false, 0x7F000001u, 9};
  Side joiner(Transport::client(), jc);
  pumpUntil(
      {&joiner}, [&] { return joiner.has(RendezvousEvent::Kind::Failed); }, 3s);
  INFO(joiner.text());
  REQUIRE(joiner.has(RendezvousEvent::Kind::Failed));
  CHECK_THAT(joiner.text(), Catch::Contains("did not answer in 800 ms"));
  CHECK_THAT(joiner.text(), Catch::Contains("--code-out needs a STUN server"));
}
