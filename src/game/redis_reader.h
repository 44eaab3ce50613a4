#pragma once
// Reads a match stream from Redis on its own thread: from the latest snapshot (XREVRANGE
// finds it; the header comes first from XRANGE) or from the start, then follows it with
// XREAD BLOCK. The caller polls decoded entries and never waits: every Redis call has a
// timeout, and a stream with nothing new says "stalled". Entries that do not decode are
// skipped, counted and logged once (a follower then waits for the next snapshot).

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "game/match_stream.h"
#include "game/redis_url.h"

namespace kumite {

class RedisConnection;

/// How a RedisReader behaves.
struct RedisReaderOptions {
  bool from_start = false;                      ///< frame 0 instead of the latest snapshot
  std::chrono::milliseconds block{250};         ///< XREAD BLOCK time (also how fast it stops)
  std::chrono::milliseconds stall_after{3000};  ///< nothing new for this long: "stalled"
  std::chrono::milliseconds connect_timeout{1000};
  std::chrono::milliseconds command_timeout{1000};  ///< on top of `block` for XREAD
  std::chrono::milliseconds retry_min{100};
  std::chrono::milliseconds retry_max{2000};
  std::size_t max_buffered = 20000;  ///< entries read but not polled; reading pauses beyond
  /// Where messages go (default: stderr, "kumite: redis: ..."); called on the reader's thread.
  std::function<void(const std::string&)> log;
};

/// Where a reader stands.
enum class RedisReadState {
  Connecting,  ///< first attempt under way
  Waiting,     ///< connected; the stream has no entries yet
  Reading,     ///< entries arrive
  Stalled,     ///< connected, but nothing new for stall_after
  Down,        ///< Redis unreachable or lost; retrying
  Ended,       ///< the End entry was read: nothing more will come
  Failed,      ///< the stream is not a Kumite match stream (last_error says why)
  Stopped,     ///< closed
};

/// "connecting", "waiting", "reading", "stalled", "down", "ended", "failed", "stopped".
const char* redisReadStateName(RedisReadState s);

/// A reader's figures.
struct RedisReaderStatus {
  RedisReadState state = RedisReadState::Connecting;
  std::uint64_t entries = 0;  ///< entries decoded
  std::uint64_t refused = 0;  ///< entries that did not decode
  std::string last_id;        ///< Redis id of the newest entry read
  double idle_seconds = 0;    ///< since the last entry arrived
  std::string last_error;
};

/// Reads one match stream from `target`.
class RedisReader {
 public:
  /// Starts the reading thread.
  RedisReader(RedisTarget target, RedisReaderOptions options = {});
  /// Stops the thread (within about `block`).
  ~RedisReader();
  RedisReader(const RedisReader&) = delete;
  RedisReader& operator=(const RedisReader&) = delete;

  /// The entries read since the last call, in stream order; never blocks on Redis.
  std::vector<StreamEntry> poll();
  /// The current figures (thread-safe).
  RedisReaderStatus status() const;
  /// Where it reads.
  const RedisTarget& target() const { return target_; }

 private:
  struct Raw {
    std::string id;
    std::string kind;
    std::string data;
  };
  void run();
  bool locate(RedisConnection& conn);
  bool readMore(RedisConnection& conn);
  void deliver(const Raw& raw);
  void setState(RedisReadState s);
  void checkStall();
  void markDown(const std::string& why);
  void sleepFor(std::chrono::milliseconds d);
  void log(const std::string& message);

  const RedisTarget target_;
  const RedisReaderOptions options_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<StreamEntry> out_;
  RedisReaderStatus status_;
  std::chrono::steady_clock::time_point last_entry_;
  std::string position_;  ///< XREAD after this id; empty until located
  bool stop_ = false;
  std::mutex conn_mutex_;
  RedisConnection* live_ = nullptr;
  std::thread thread_;
};

}  // namespace kumite
