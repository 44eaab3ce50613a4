#include "net/datagram.h"

#include "net/match_code.h"

namespace kumite::net {

std::string UdpAddress::text() const { return ipv4Text(ipv4) + ":" + std::to_string(port); }

bool isLoopback(std::uint32_t ipv4) { return (ipv4 >> 24) == 127; }

bool isPrivate(std::uint32_t ipv4) {
  const std::uint32_t a = ipv4;
  return (a >> 24) == 10 || (a >> 20) == ((172u << 4) | 1u) || (a >> 16) == ((192u << 8) | 168u) ||
         (a >> 22) == ((100u << 2) | 1u) || (a >> 16) == ((169u << 8) | 254u) || isLoopback(a) || a == 0;
}

}  // namespace kumite::net
