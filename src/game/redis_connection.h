#pragma once
// One connection to a Redis server (hiredis), with a timeout on connecting and on every
// command, so no caller can hang on a server that stalls or vanishes. Used by one thread;
// interrupt() is the one call another thread may make.

#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "game/redis_url.h"

struct redisContext;
struct redisReply;

namespace kumite {

/// Frees a hiredis reply.
struct RedisReplyFree {
  void operator()(redisReply* r) const;
};
/// A reply owned by the caller.
using RedisReply = std::unique_ptr<redisReply, RedisReplyFree>;

/// A connected hiredis context.
class RedisConnection {
 public:
  /// Connects to `target` within `timeout`; commands then time out after `command_timeout`.
  /// Returns nullptr and sets `error` (a sentence naming the server) on failure.
  static std::unique_ptr<RedisConnection> open(const RedisTarget& target, std::chrono::milliseconds timeout,
                                               std::chrono::milliseconds command_timeout, std::string& error);
  ~RedisConnection();
  RedisConnection(const RedisConnection&) = delete;
  RedisConnection& operator=(const RedisConnection&) = delete;

  /// Runs one command. Returns the reply (which may be a Redis error reply), or nullptr when
  /// the connection broke or timed out (error() says why; the connection is then unusable).
  RedisReply command(const std::vector<std::string_view>& args);
  /// Sends `commands` in one round trip and collects their replies in order; false (with
  /// error()) if the connection broke, in which case `replies` holds those that arrived.
  bool pipeline(const std::vector<std::vector<std::string_view>>& commands, std::vector<RedisReply>& replies);
  /// Changes the timeout of later commands.
  void setCommandTimeout(std::chrono::milliseconds timeout);
  /// Makes a command blocked in another thread return at once (as a broken connection).
  void interrupt();
  /// Why the last command failed.
  const std::string& error() const { return error_; }
  /// False once a command failed at the connection level.
  bool usable() const { return usable_; }

 private:
  RedisConnection(redisContext* ctx, std::string server);
  void broke(const std::string& during);

  redisContext* ctx_;
  std::string server_;
  std::string error_;
  bool usable_ = true;
  std::mutex fd_mutex_;  ///< guards the socket against interrupt() while closing it
};

/// The text of a reply for messages: the error or status string, or its type.
std::string describeReply(const redisReply* r);

}  // namespace kumite
