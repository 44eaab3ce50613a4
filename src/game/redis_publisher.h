#pragma once
// Appends a match stream to a Redis stream (XADD), on its own thread, so that the match
// never waits for Redis: publish() only queues. If Redis is down or goes away, the match goes
// on: the publisher logs it once, retries with back-off, reports its state, and sends what
// it queued meanwhile when Redis is back (a full queue drops its oldest entries; readers
// then wait for the next snapshot). A stream found empty after a reconnect (a Redis restarted
// without persistence) gets the header again first, so readers can still start.
//
// Each Redis entry has the fields `kind` (streamKindName), `frame` (decimal) and `data` (the
// encoded entry), so `redis-cli XRANGE kumite:MATCH - +` is readable.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "game/match_stream.h"
#include "game/redis_url.h"

namespace kumite {

class RedisConnection;

/// How a RedisPublisher behaves.
struct RedisPublisherOptions {
  std::size_t max_queued = 8192;  ///< entries held while Redis is away
  std::chrono::milliseconds connect_timeout{1000};
  std::chrono::milliseconds command_timeout{1000};
  std::chrono::milliseconds retry_min{100};  ///< first back-off, doubled up to retry_max
  std::chrono::milliseconds retry_max{2000};
  /// Where messages go (default: stderr, "kumite: redis: ..."); called on the publisher's thread.
  std::function<void(const std::string&)> log;
};

/// Where a publisher stands.
enum class RedisLinkState {
  Connecting,  ///< first attempt under way
  Up,          ///< connected; entries go out as they come
  Down,        ///< Redis unreachable or lost; retrying, entries queue
  Stopped,     ///< closed
};

/// "connecting", "up", "down", "stopped".
const char* redisLinkStateName(RedisLinkState s);

/// A publisher's figures.
struct RedisPublisherStatus {
  RedisLinkState state = RedisLinkState::Connecting;
  std::uint64_t sent = 0;     ///< entries Redis acknowledged
  std::uint64_t queued = 0;   ///< entries waiting
  std::uint64_t dropped = 0;  ///< entries lost to a full queue
  std::uint64_t outages = 0;  ///< times the link went down
  std::string last_error;     ///< why it is (or last was) down
};

/// Publishes one match stream to `target`.
class RedisPublisher {
 public:
  /// Starts the publishing thread (it connects in the background).
  RedisPublisher(RedisTarget target, RedisPublisherOptions options = {});
  /// Sends what is queued for at most `drain` (default 2 s), then stops.
  ~RedisPublisher();
  RedisPublisher(const RedisPublisher&) = delete;
  RedisPublisher& operator=(const RedisPublisher&) = delete;

  /// Queues `entry`; never blocks on Redis. Throws std::invalid_argument for an entry the
  /// codec refuses (a caller's bug).
  void publish(const StreamEntry& entry);
  /// Queues every entry of `entries`, in order.
  void publish(const std::vector<StreamEntry>& entries);
  /// Waits until everything queued so far was sent, at most `timeout`; true if it was.
  bool flush(std::chrono::milliseconds timeout);
  /// Sends what is queued for at most `drain`, then stops the thread (idempotent).
  void close(std::chrono::milliseconds drain = std::chrono::milliseconds(2000));
  /// The current figures (thread-safe).
  RedisPublisherStatus status() const;
  /// Where it publishes.
  const RedisTarget& target() const { return target_; }

 private:
  struct Item {
    StreamKind kind;
    std::uint32_t frame;
    std::vector<std::uint8_t> bytes;
  };
  void run();
  bool sendBatch(RedisConnection& conn, std::vector<Item>& batch);
  void log(const std::string& text);
  void waitBackoff(std::chrono::milliseconds d);
  void markDown(const std::string& why);
  bool prepareStream(RedisConnection& conn);

  const RedisTarget target_;
  const RedisPublisherOptions options_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;     ///< entries queued, or stop
  std::condition_variable drained_;  ///< queue emptied
  std::deque<Item> queue_;
  std::optional<Item> header_;  ///< re-sent first to a stream found empty
  bool header_sent_ = false;
  std::size_t in_flight_ = 0;  ///< taken from the queue, not acknowledged yet
  bool stopping_ = false;
  std::chrono::steady_clock::time_point drain_deadline_;
  RedisPublisherStatus status_;
  std::mutex conn_mutex_;
  RedisConnection* live_ = nullptr;  ///< the thread's connection, for close() to interrupt
  std::thread thread_;
};

}  // namespace kumite
