// PortMapper against a NAT-PMP gateway played by this test on 127.0.0.1:5351 (the protocol's
// fixed port): the mapping, its renewal and its removal, all on loopback. UPnP discovery is
// off here: its SSDP multicast would leave the machine (the namespace tests run it against
// miniupnpd).

#include "net/port_mapping.h"

#include <arpa/inet.h>
#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <mutex>
#include <netinet/in.h>
#include <sys/socket.h>
#include <thread>
#include <unistd.h>
#include <vector>

using namespace kumite::net;
using namespace std::chrono_literals;

namespace {

// A NAT-PMP gateway (RFC 6886) on 127.0.0.1:5351 that maps every request and records it.
class FakeGateway {
 public:
  struct Request {
    int opcode;
    std::uint16_t private_port, public_port;
    std::uint32_t lifetime;
  };

  explicit FakeGateway(std::uint32_t public_ip) : public_ip_(public_ip) {
    fd_ = socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(5351);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    const int one = 1;
    setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    bound_ = bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
    timeval tv{0, 50000};
    setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    if (bound_) thread_ = std::thread([this] { serve(); });
  }
  ~FakeGateway() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    close(fd_);
  }
  bool bound() const { return bound_; }
  std::vector<Request> requests() {
    const std::lock_guard lock(mutex_);
    return requests_;
  }

 private:
  void serve() {
    while (!stop_) {
      std::uint8_t b[64];
      sockaddr_in from{};
      socklen_t len = sizeof from;
      const ssize_t n = recvfrom(fd_, b, sizeof b, 0, reinterpret_cast<sockaddr*>(&from), &len);
      if (n < 2 || b[0] != 0) continue;
      std::vector<std::uint8_t> out = {0, static_cast<std::uint8_t>(128 + b[1]), 0, 0, 0, 0, 0, 1};
      const auto put16 = [&](std::uint32_t v) {
        out.push_back(static_cast<std::uint8_t>(v >> 8));
        out.push_back(static_cast<std::uint8_t>(v));
      };
      if (b[1] == 0) {
        put16(public_ip_ >> 16);
        put16(public_ip_ & 0xffff);
      } else if (n >= 12) {
        Request r{b[1], static_cast<std::uint16_t>(b[4] << 8 | b[5]), static_cast<std::uint16_t>(b[6] << 8 | b[7]),
                  static_cast<std::uint32_t>(b[8]) << 24 | static_cast<std::uint32_t>(b[9]) << 16 |
                      static_cast<std::uint32_t>(b[10]) << 8 | b[11]};
        {
          const std::lock_guard lock(mutex_);
          requests_.push_back(r);
        }
        put16(r.private_port);
        put16(r.lifetime == 0 ? 0 : r.private_port);
        put16(r.lifetime >> 16);
        put16(r.lifetime & 0xffff);
      } else {
        continue;
      }
      sendto(fd_, out.data(), out.size(), 0, reinterpret_cast<sockaddr*>(&from), len);
    }
  }

  std::uint32_t public_ip_;
  int fd_ = -1;
  bool bound_ = false;
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::vector<Request> requests_;
  std::thread thread_;
};

bool waitFor(const PortMapper& m, MappingState s, std::chrono::milliseconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (m.state() != s && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(10ms);
  return m.state() == s;
}

}  // namespace

TEST_CASE("port mapping: NAT-PMP maps, renews at half the lease, and removes at the end", "[nat]") {
  FakeGateway gateway(0x0B4D0102u);
  REQUIRE(gateway.bound());
  PortMappingConfig c;
  c.port = 40777;
  c.lease = 2s;
  c.upnp = false;
  c.natpmp_gateway = 0x7F000001u;
  std::vector<std::string> lines;
  {
    PortMapper mapper(c);
    REQUIRE(waitFor(mapper, MappingState::Mapped, 3s));
    CHECK(mapper.protocol() == MappingProtocol::NatPmp);
    REQUIRE(mapper.publicAddress());
    CHECK(mapper.publicAddress()->text() == "11.77.1.2:40777");
    std::this_thread::sleep_for(1300ms);  // past half the lease: one renewal
    lines = mapper.takeLines();
    mapper.remove();
    CHECK(mapper.state() == MappingState::Removed);
    mapper.remove();  // again: nothing more happens
    for (const auto& l : mapper.takeLines()) lines.push_back(l);
  }
  const auto requests = gateway.requests();
  REQUIRE(requests.size() == 3);
  CHECK(requests[0].opcode == 1);  // UDP
  CHECK(requests[0].private_port == 40777);
  CHECK(requests[0].lifetime == 2);
  CHECK(requests[1].lifetime == 2);  // the renewal
  CHECK(requests[2].lifetime == 0);  // the removal
  REQUIRE(lines.size() == 2);
  CHECK_THAT(lines[0], Catch::Contains("NAT-PMP: gateway 127.0.0.1 forwards UDP 11.77.1.2:40777"));
  CHECK_THAT(lines[1], Catch::Contains("removed the forwarding of UDP 40777"));
}

TEST_CASE("port mapping: a gateway that never answers fails in the discovery time, with the reason", "[nat]") {
  PortMappingConfig c;
  c.port = 40778;
  c.upnp = false;
  c.natpmp_gateway = 0x7F000001u;  // nothing listens on 127.0.0.1:5351 in this test
  c.discovery = 500ms;
  const auto start = std::chrono::steady_clock::now();
  PortMapper mapper(c);
  REQUIRE(waitFor(mapper, MappingState::Failed, 3s));
  CHECK(std::chrono::steady_clock::now() - start < 2s);
  const auto lines = mapper.takeLines();
  REQUIRE(lines.size() == 1);
  // A closed loopback port answers with ICMP: libnatpmp reports that as a receive error;
  // a silent one times out. Either way the line names the gateway.
  CHECK_THAT(lines[0], Catch::Contains("NAT-PMP: gateway 127.0.0.1"));
  CHECK_FALSE(mapper.publicAddress());
}
