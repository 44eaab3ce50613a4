#pragma once
// "redis://HOST[:PORT]/MATCH": where a match stream lives in Redis, as `--publish` and
// `kumite spectate` take it.

#include <cstdint>
#include <string>
#include <string_view>

namespace kumite {

/// Redis's own default port.
inline constexpr std::uint16_t kDefaultRedisPort = 6379;
/// Longest match name.
inline constexpr std::size_t kMaxRedisMatchName = 64;

/// A Redis server and the match stream on it.
struct RedisTarget {
  std::string host;  ///< host name or IPv4 address
  std::uint16_t port = kDefaultRedisPort;
  std::string match;  ///< 1..64 of [A-Za-z0-9_.-]

  /// The stream's key: "kumite:" + match (what `redis-cli XRANGE` takes).
  std::string key() const { return "kumite:" + match; }
  /// "redis://host:port/match".
  std::string url() const;

  friend bool operator==(const RedisTarget&, const RedisTarget&) = default;
};

/// True if `text` starts with "redis://" (a command line argument meant as a RedisTarget).
bool isRedisUrl(std::string_view text);

/// Parses "redis://HOST[:PORT]/MATCH". Throws std::invalid_argument naming the text and the
/// problem, e.g. "'redis://127.0.0.1:6379': the match name is missing (redis://HOST[:PORT]/MATCH)".
RedisTarget parseRedisUrl(std::string_view text);

}  // namespace kumite
