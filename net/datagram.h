#pragma once
// Raw UDP datagrams beside ENet's traffic on the same socket: STUN queries and hole-punching
// probes. Addresses are IPv4 in host byte order, as match codes carry them.

#include <cstdint>
#include <string>
#include <vector>

namespace kumite::net {

/// An IPv4 address and UDP port.
struct UdpAddress {
  std::uint32_t ipv4 = 0;  ///< host byte order (1.2.3.4 is 0x01020304)
  std::uint16_t port = 0;

  /// "a.b.c.d:port".
  std::string text() const;
  friend bool operator==(const UdpAddress&, const UdpAddress&) = default;
};

/// One datagram, received from or to be sent to `peer`.
struct Datagram {
  UdpAddress peer;
  std::vector<std::uint8_t> bytes;
};

/// True for 127.0.0.0/8.
bool isLoopback(std::uint32_t ipv4);
/// True for the addresses a home router hands out or a carrier's NAT uses, which a friend
/// elsewhere cannot reach: RFC 1918, 100.64/10 (carrier-grade NAT), 169.254/16, loopback.
bool isPrivate(std::uint32_t ipv4);

}  // namespace kumite::net
