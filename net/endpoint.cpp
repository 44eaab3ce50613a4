#include "net/endpoint.h"

#include <cctype>
#include <stdexcept>

namespace kumite::net {

Endpoint parseEndpoint(std::string_view text, std::uint16_t default_port) {
  const auto fail = [&](const std::string& problem) { throw std::invalid_argument("'" + std::string(text) + "': " + problem); };
  if (text.empty()) fail("empty address (expected HOST or HOST:PORT)");
  if (text.find(':') != text.rfind(':') || text.front() == '[')
    fail("IPv6 addresses are not supported (ENet speaks IPv4): use an IPv4 address or a host name");
  Endpoint e;
  e.port = default_port;
  const std::size_t colon = text.find(':');
  e.host = std::string(text.substr(0, colon));
  if (colon != std::string_view::npos) {
    const std::string_view port = text.substr(colon + 1);
    if (port.empty()) fail("missing port after ':'");
    if (port.size() > 5) fail("port must be 1 to 65535");
    unsigned long v = 0;
    for (char c : port) {
      if (!std::isdigit(static_cast<unsigned char>(c))) fail("port '" + std::string(port) + "' is not a number");
      v = v * 10 + static_cast<unsigned long>(c - '0');
    }
    if (v < 1 || v > 65535) fail("port must be 1 to 65535");
    e.port = static_cast<std::uint16_t>(v);
  }
  if (e.host.empty()) fail("missing host before ':'");
  if (e.host.size() > 253) fail("host name longer than 253 characters");
  for (char c : e.host)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '.')
      fail("host may hold only letters, digits, '-' and '.'");
  return e;
}

}  // namespace kumite::net
