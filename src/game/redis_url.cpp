#include "game/redis_url.h"

#include <stdexcept>

#include "net/endpoint.h"

namespace kumite {
namespace {

constexpr std::string_view kScheme = "redis://";

[[noreturn]] void refuse(std::string_view text, const std::string& problem) {
  throw std::invalid_argument("'" + std::string(text) + "': " + problem + " (expected redis://HOST[:PORT]/MATCH)");
}

bool matchChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
}

}  // namespace

std::string RedisTarget::url() const { return std::string(kScheme) + host + ":" + std::to_string(port) + "/" + match; }

bool isRedisUrl(std::string_view text) { return text.substr(0, kScheme.size()) == kScheme; }

RedisTarget parseRedisUrl(std::string_view text) {
  if (!isRedisUrl(text)) refuse(text, "not a redis:// address");
  const std::string_view rest = text.substr(kScheme.size());
  if (rest.find('@') != std::string_view::npos) refuse(text, "user names and passwords are not supported");
  if (rest.find_first_of("?#") != std::string_view::npos) refuse(text, "options after the match name are not supported");
  const std::size_t slash = rest.find('/');
  if (slash == std::string_view::npos) refuse(text, "the match name is missing");
  const std::string_view server = rest.substr(0, slash), match = rest.substr(slash + 1);
  if (server.empty()) refuse(text, "the host is missing");
  if (match.empty()) refuse(text, "the match name is missing");
  if (match.size() > kMaxRedisMatchName) refuse(text, "the match name is longer than 64 characters");
  for (char c : match)
    if (!matchChar(c)) refuse(text, "the match name may hold only letters, digits, '_', '-' and '.'");
  RedisTarget t;
  try {
    const net::Endpoint e = net::parseEndpoint(server, kDefaultRedisPort);
    t.host = e.host;
    t.port = e.port;
  } catch (const std::invalid_argument& e) {
    refuse(text, e.what());
  }
  t.match = std::string(match);
  return t;
}

}  // namespace kumite
