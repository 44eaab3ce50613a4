// The network conditioner, in-process on 127.0.0.1: loss, latency, jitter, duplication and
// reordering act on datagrams as configured, replies reach the right client, and a seed
// always gives the same decisions. Every socket binds port 0; every wait has a deadline.

#include <arpa/inet.h>
#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <netinet/in.h>
#include <optional>
#include <poll.h>
#include <set>
#include <sys/socket.h>
#include <thread>
#include <unistd.h>

#include "net/transport.h"
#include "tools/netcond/conditioner.h"

using namespace kumite::netcond;
using Clock = std::chrono::steady_clock;

namespace {

// A UDP socket on 127.0.0.1 with an ephemeral port.
class Udp {
 public:
  Udp() {
    fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    REQUIRE(fd_ >= 0);
    const int size = 1 << 20;
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &size, sizeof size);
    sockaddr_in a = loopback(0);
    REQUIRE(::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0);
    socklen_t len = sizeof a;
    REQUIRE(::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) == 0);
    port_ = ntohs(a.sin_port);
  }
  ~Udp() { ::close(fd_); }
  Udp(const Udp&) = delete;
  Udp& operator=(const Udp&) = delete;

  std::uint16_t port() const { return port_; }

  void sendTo(std::uint16_t port, const std::vector<std::uint8_t>& bytes) const {
    const sockaddr_in to = loopback(port);
    const ssize_t sent = ::sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
    REQUIRE(sent == static_cast<ssize_t>(bytes.size()));
  }

  struct Datagram {
    std::vector<std::uint8_t> bytes;
    std::uint16_t from_port;
    Clock::time_point at;
  };
  /// The next datagram, or nothing after `timeout_ms`.
  std::optional<Datagram> receive(int timeout_ms) const {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) return std::nullopt;
    std::vector<std::uint8_t> b(2048);
    sockaddr_in from{};
    socklen_t len = sizeof from;
    const ssize_t n = ::recvfrom(fd_, b.data(), b.size(), 0, reinterpret_cast<sockaddr*>(&from), &len);
    if (n < 0) return std::nullopt;
    b.resize(static_cast<std::size_t>(n));
    return Datagram{std::move(b), ntohs(from.sin_port), Clock::now()};
  }
  /// Every datagram until none came for `quiet_ms`.
  std::vector<Datagram> drain(int quiet_ms) const {
    std::vector<Datagram> out;
    while (auto d = receive(quiet_ms)) out.push_back(std::move(*d));
    return out;
  }

 private:
  static sockaddr_in loopback(std::uint16_t port) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    return a;
  }
  int fd_ = -1;
  std::uint16_t port_ = 0;
};

// The proxy, polled on its own thread until stop().
class ProxyThread {
 public:
  ProxyThread(std::uint16_t target, const Faults& faults)
      : proxy_(config(target, faults)), thread_([this] {
          while (!stop_) proxy_.poll(5);
        }) {}
  ~ProxyThread() { stop(); }
  std::uint16_t port() const { return proxy_.port(); }
  /// Stops the thread and returns the proxy's counts.
  ProxyStats stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    return proxy_.stats();
  }

 private:
  static ProxyConfig config(std::uint16_t target, const Faults& faults) {
    ProxyConfig c;
    c.forward_port = target;
    c.faults = faults;
    return c;
  }
  Conditioner proxy_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

std::vector<std::uint8_t> indexed(std::uint32_t i, std::uint8_t tag = 0) {
  const auto byte = [&](int k) { return static_cast<std::uint8_t>(i >> (8 * k)); };
  return {byte(0), byte(1), byte(2), byte(3), tag};
}
std::uint32_t indexOf(const std::vector<std::uint8_t>& b) {
  REQUIRE(b.size() >= 4);
  return std::uint32_t{b[0]} | std::uint32_t{b[1]} << 8 | std::uint32_t{b[2]} << 16 | std::uint32_t{b[3]} << 24;
}

// Sends datagrams 0..n-1 through a proxy with `faults` to a fresh server, in small bursts so
// no socket buffer overflows; returns the indices that arrived, in arrival order, and the stats.
std::pair<std::vector<std::uint32_t>, ProxyStats> sendThrough(const Faults& faults, std::uint32_t n) {
  Udp server, client;
  ProxyThread proxy(server.port(), faults);
  std::vector<std::uint32_t> got;
  for (std::uint32_t i = 0; i < n; i += 50) {
    for (std::uint32_t k = i; k < std::min(n, i + 50); ++k) client.sendTo(proxy.port(), indexed(k));
    for (const auto& d : server.drain(15)) got.push_back(indexOf(d.bytes));
  }
  // A generous last wait: a busy machine may hold the proxy thread back for a while.
  for (const auto& d : server.drain(250)) got.push_back(indexOf(d.bytes));
  return {got, proxy.stop()};
}

// |x - n p| within `sigmas` binomial standard deviations.
bool withinBinomial(std::uint64_t x, std::uint64_t n, double p, double sigmas = 4.5) {
  const double sd = std::sqrt(double(n) * p * (1 - p));
  return std::abs(double(x) - double(n) * p) <= sigmas * sd;
}

}  // namespace

TEST_CASE("the fault model gives the same decisions for the same seed", "[netcond]") {
  Faults f;
  f.loss = 0.3;
  f.duplicate = 0.1;
  f.reorder = 0.2;
  f.latency_ms = 40;
  f.jitter_ms = 10;
  f.seed = 99;
  FaultModel a(f), b(f);
  Faults g = f;
  g.seed = 100;
  FaultModel c(g);
  int differ = 0;
  for (int i = 0; i < 10000; ++i) {
    const Direction d = i % 3 ? Direction::ToServer : Direction::ToClient;
    const Decision da = a.next(d);
    REQUIRE(da == b.next(d));
    differ += !(da == c.next(d));
  }
  CHECK(differ > 1000);

  // One direction's stream does not depend on the other's traffic.
  FaultModel only_server(f), mixed(f);
  for (int i = 0; i < 1000; ++i) {
    mixed.next(Direction::ToClient);
    REQUIRE(only_server.next(Direction::ToServer) == mixed.next(Direction::ToServer));
  }
}

TEST_CASE("the fault model's frequencies and delays match the faults", "[netcond]") {
  Faults f;
  f.loss = 0.3;
  f.duplicate = 0.25;
  f.reorder = 0.1;
  f.reorder_delay_ms = 30;
  f.latency_ms = 50;
  f.jitter_ms = 20;
  FaultModel m(f);
  const int n = 100000;
  std::uint64_t dropped = 0, duplicated = 0, reordered = 0, forwarded = 0;
  double delay_sum = 0;
  for (int i = 0; i < n; ++i) {
    const Decision d = m.next(Direction::ToServer);
    if (d.drop) {
      ++dropped;
      continue;
    }
    ++forwarded;
    duplicated += d.duplicate;
    reordered += d.reorder;
    const double ms = double(d.delay_us) / 1000 - (d.reorder ? 30 : 0);
    REQUIRE(ms >= 30 - 1e-3);
    REQUIRE(ms <= 70 + 1e-3);
    delay_sum += ms;
  }
  CHECK(withinBinomial(dropped, n, 0.3));
  CHECK(withinBinomial(duplicated, forwarded, 0.25));
  CHECK(withinBinomial(reordered, forwarded, 0.1));
  CHECK(delay_sum / double(forwarded) == Approx(50).margin(0.5));

  Faults none;
  FaultModel clean(none);
  for (int i = 0; i < 1000; ++i) REQUIRE(clean.next(Direction::ToClient) == Decision{});
}

TEST_CASE("with loss 0.3 about 30% of datagrams are dropped, exactly those the seed picks", "[netcond]") {
  Faults f;
  f.loss = 0.3;
  f.seed = 12345;
  const std::uint32_t n = 1000;
  const auto [got, stats] = sendThrough(f, n);

  std::vector<std::uint32_t> expected;
  FaultModel model(f);
  for (std::uint32_t i = 0; i < n; ++i)
    if (!model.next(Direction::ToServer).drop) expected.push_back(i);
  CHECK(got == expected);
  CHECK(withinBinomial(n - got.size(), n, 0.3));
  CHECK(stats.to_server.in == n);
  CHECK(stats.to_server.dropped == n - got.size());
  CHECK(stats.to_server.out == got.size());
  CHECK(stats.clients == 1);
}

TEST_CASE("the same seed drops the same datagrams through the proxy, another seed others", "[netcond]") {
  Faults f;
  f.loss = 0.3;
  f.seed = 7;
  const auto first = sendThrough(f, 300).first;
  const auto second = sendThrough(f, 300).first;
  f.seed = 8;
  const auto other = sendThrough(f, 300).first;
  CHECK(first == second);
  CHECK(first != other);
}

TEST_CASE("latency delays every datagram both ways, jitter spreads the delay", "[netcond]") {
  Udp server, client;
  Faults f;
  f.latency_ms = 80;
  ProxyThread proxy(server.port(), f);
  for (std::uint32_t i = 0; i < 4; ++i) {
    const auto sent = Clock::now();
    client.sendTo(proxy.port(), indexed(i));
    const auto there = server.receive(1000);
    REQUIRE(there);
    server.sendTo(there->from_port, there->bytes);  // echo to the proxy's upstream socket
    const auto back = client.receive(1000);
    REQUIRE(back);
    CHECK(back->from_port == proxy.port());
    CHECK(indexOf(back->bytes) == i);
    const double out_ms = std::chrono::duration<double, std::milli>(there->at - sent).count();
    const double in_ms = std::chrono::duration<double, std::milli>(back->at - there->at).count();
    CHECK(out_ms >= 79.9);
    CHECK(out_ms < 80 + 100);
    CHECK(in_ms >= 79.9);
    CHECK(in_ms < 80 + 100);
  }
  const ProxyStats stats = proxy.stop();
  CHECK(stats.to_server.out == 4);
  CHECK(stats.to_client.out == 4);
  CHECK(stats.meanDelayMs() >= 80);
  CHECK(stats.meanDelayMs() < 80 + 100);

  Udp server2, client2;
  Faults j;
  j.latency_ms = 50;
  j.jitter_ms = 20;
  j.seed = 3;
  ProxyThread jittery(server2.port(), j);
  const auto sent = Clock::now();
  for (std::uint32_t i = 0; i < 30; ++i) client2.sendTo(jittery.port(), indexed(i));
  const auto got = server2.drain(250);
  REQUIRE(got.size() == 30);
  double lo = 1e9, hi = 0;
  for (const auto& d : got) {
    const double ms = std::chrono::duration<double, std::milli>(d.at - sent).count();
    lo = std::min(lo, ms);
    hi = std::max(hi, ms);
  }
  CHECK(lo >= 29.9);
  CHECK(hi < 70 + 100);
  CHECK(hi - lo > 10);  // 30 uniform draws over ±20 ms spread out
}

TEST_CASE("duplication sends datagrams twice", "[netcond]") {
  Faults all;
  all.duplicate = 1.0;
  const auto [twice, stats] = sendThrough(all, 100);
  CHECK(twice.size() == 200);
  std::multiset<std::uint32_t> counts(twice.begin(), twice.end());
  for (std::uint32_t i = 0; i < 100; ++i) CHECK(counts.count(i) == 2);
  CHECK(stats.to_server.duplicated == 100);
  CHECK(stats.to_server.out == 200);

  Faults some;
  some.duplicate = 0.5;
  some.seed = 5;
  const std::uint32_t n = 400;
  const auto [got, some_stats] = sendThrough(some, n);
  CHECK(got.size() == n + some_stats.to_server.duplicated);
  CHECK(withinBinomial(some_stats.to_server.duplicated, n, 0.5));
  CHECK(std::set<std::uint32_t>(got.begin(), got.end()).size() == n);
}

TEST_CASE("reordering holds the chosen datagrams back", "[netcond]") {
  Udp server, client;
  Faults f;
  f.reorder = 0.3;
  f.reorder_delay_ms = 100;
  f.seed = 11;
  ProxyThread proxy(server.port(), f);
  const std::uint32_t n = 60;
  for (std::uint32_t i = 0; i < n; ++i) {
    client.sendTo(proxy.port(), indexed(i));
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const auto got = server.drain(250);
  const ProxyStats stats = proxy.stop();
  REQUIRE(got.size() == n);
  FaultModel model(f);
  std::set<std::uint32_t> held;
  for (std::uint32_t i = 0; i < n; ++i)
    if (model.next(Direction::ToServer).reorder) held.insert(i);
  CHECK(stats.to_server.reordered == held.size());
  REQUIRE(!held.empty());
  // Each held-back datagram arrives after the next datagram that was not held back.
  std::vector<std::size_t> position(n);
  for (std::size_t k = 0; k < got.size(); ++k) position[indexOf(got[k].bytes)] = k;
  for (std::uint32_t i : held)
    for (std::uint32_t j = i + 1; j < n; ++j)
      if (!held.contains(j)) {
        CHECK(position[i] > position[j]);
        break;
      }
}

TEST_CASE("replies go back to the client that asked, for two clients", "[netcond]") {
  Udp server, a, b;
  ProxyThread proxy(server.port(), Faults{});
  for (std::uint32_t i = 0; i < 10; ++i) {
    a.sendTo(proxy.port(), indexed(i, 'a'));
    b.sendTo(proxy.port(), indexed(i, 'b'));
  }
  const auto at_server = server.drain(250);
  REQUIRE(at_server.size() == 20);
  std::set<std::uint16_t> upstream_ports;
  for (const auto& d : at_server) {
    upstream_ports.insert(d.from_port);
    server.sendTo(d.from_port, d.bytes);
  }
  CHECK(upstream_ports.size() == 2);  // one upstream socket per client
  const auto to_a = a.drain(250), to_b = b.drain(250);
  REQUIRE(to_a.size() == 10);
  REQUIRE(to_b.size() == 10);
  for (const auto& d : to_a) CHECK(d.bytes[4] == 'a');
  for (const auto& d : to_b) CHECK(d.bytes[4] == 'b');
  const ProxyStats stats = proxy.stop();
  CHECK(stats.clients == 2);
  CHECK(stats.to_client.in == 20);
}

TEST_CASE("invalid faults and targets are refused", "[netcond]") {
  Faults f;
  CHECK(f.problem().empty());
  f.loss = 1.5;
  CHECK(f.problem() == "loss must be a probability in [0, 1]");
  f.loss = std::nan("");
  CHECK_FALSE(f.problem().empty());
  f = Faults{};
  f.latency_ms = -1;
  CHECK_FALSE(f.problem().empty());
  ProxyConfig c;
  c.forward_port = 9;
  c.faults = f;
  CHECK_THROWS_AS(Conditioner(c), std::invalid_argument);
  c.faults = Faults{};
  c.forward_port = 0;
  CHECK_THROWS_AS(Conditioner(c), std::invalid_argument);
  c.forward_port = 9;
  c.listen_address = "192.0.2.1";
  CHECK_THROWS_WITH(Conditioner(c), Catch::Contains("cannot listen on 192.0.2.1"));
}

TEST_CASE("ENet's reliable packets get through the conditioner's loss, delay and duplication", "[netcond]") {
  using kumite::net::Transport;
  using kumite::net::TransportEvent;
  kumite::net::TransportConfig c;
  c.bind_address = "127.0.0.1";
  Transport host = Transport::listen(0, c);
  Faults f;
  f.loss = 0.1;
  f.latency_ms = 10;
  f.jitter_ms = 5;
  f.duplicate = 0.05;
  f.seed = 2024;
  ProxyThread proxy(host.port(), f);
  Transport client = Transport::client(c);
  const auto to_host = client.connect({"127.0.0.1", proxy.port()});

  std::vector<std::vector<std::uint8_t>> got;
  bool connected = false;
  std::uint32_t sent = 0;
  const auto end = Clock::now() + std::chrono::seconds(8);
  while (got.size() < 30 && Clock::now() < end) {
    for (const auto& e : client.service(2)) connected |= e.kind == TransportEvent::Kind::Connected;
    if (connected && sent < 30 && client.send(to_host, 0, indexed(sent), true)) ++sent;
    for (auto& e : host.service(2))
      if (e.kind == TransportEvent::Kind::Received) got.push_back(std::move(e.bytes));
  }
  REQUIRE(got.size() == 30);
  for (std::uint32_t i = 0; i < 30; ++i) CHECK(indexOf(got[i]) == i);  // once each, in order
  const ProxyStats stats = proxy.stop();
  CHECK(stats.to_server.dropped + stats.to_client.dropped > 0);
}
