#include "game/redis_publisher.h"

#include <algorithm>
#include <hiredis/hiredis.h>
#include <iostream>

#include "game/redis_connection.h"

namespace kumite {
namespace {

constexpr std::size_t kBatch = 64;  // XADDs per round trip

}  // namespace

const char* redisLinkStateName(RedisLinkState s) {
  switch (s) {
    case RedisLinkState::Connecting: return "connecting";
    case RedisLinkState::Up: return "up";
    case RedisLinkState::Down: return "down";
    case RedisLinkState::Stopped: return "stopped";
  }
  return "?";
}

RedisPublisher::RedisPublisher(RedisTarget target, RedisPublisherOptions options)
    : target_(std::move(target)), options_(std::move(options)) {
  thread_ = std::thread([this] { run(); });
}

RedisPublisher::~RedisPublisher() { close(); }

void RedisPublisher::publish(const StreamEntry& entry) {
  Item item{kindOf(entry), frameOf(entry), encodeStreamEntry(entry)};
  {
    const std::lock_guard lock(mutex_);
    if (stopping_) return;
    if (item.kind == StreamKind::Header) header_ = item;
    while (queue_.size() >= std::max<std::size_t>(options_.max_queued, 1)) {
      queue_.pop_front();
      ++status_.dropped;
    }
    queue_.push_back(std::move(item));
    status_.queued = queue_.size();
  }
  wake_.notify_one();
}

void RedisPublisher::publish(const std::vector<StreamEntry>& entries) {
  for (const auto& e : entries) publish(e);
}

bool RedisPublisher::flush(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  return drained_.wait_for(lock, timeout, [&] { return queue_.empty() && in_flight_ == 0; });
}

void RedisPublisher::close(std::chrono::milliseconds drain) {
  const auto deadline = std::chrono::steady_clock::now() + drain;
  {
    const std::lock_guard lock(mutex_);
    if (!thread_.joinable()) return;
    stopping_ = true;
    drain_deadline_ = deadline;
  }
  wake_.notify_all();
  {
    std::unique_lock lock(mutex_);
    drained_.wait_until(lock, deadline,
                        [&] { return (queue_.empty() && in_flight_ == 0) || status_.state == RedisLinkState::Stopped; });
  }
  {
    // Past the deadline a command may still wait for a stalled server: cut it short.
    const std::lock_guard lock(conn_mutex_);
    if (live_) live_->interrupt();
  }
  wake_.notify_all();
  thread_.join();
}

RedisPublisherStatus RedisPublisher::status() const {
  const std::lock_guard lock(mutex_);
  return status_;
}

void RedisPublisher::log(const std::string& text) {
  if (options_.log)
    options_.log(text);
  else
    std::cerr << "kumite: redis: " << text << '\n';
}

void RedisPublisher::waitBackoff(std::chrono::milliseconds d) {
  std::unique_lock lock(mutex_);
  const auto until =
      std::min(std::chrono::steady_clock::now() + d, stopping_ ? drain_deadline_ : std::chrono::steady_clock::time_point::max());
  wake_.wait_until(lock, until, [&] { return stopping_ && std::chrono::steady_clock::now() >= drain_deadline_; });
}

void RedisPublisher::markDown(const std::string& why) {
  bool first = false;
  {
    const std::lock_guard lock(mutex_);
    first = status_.state != RedisLinkState::Down;
    if (first) ++status_.outages;
    status_.state = RedisLinkState::Down;
    status_.last_error = why;
  }
  if (first) log(why + "; the match goes on, publishing to " + target_.url() + " is retried");
}

// Puts the header back at the front of the queue when the stream on the server lacks it:
// a fresh stream, or one lost with a Redis restarted without persistence.
bool RedisPublisher::prepareStream(RedisConnection& conn) {
  const RedisReply len = conn.command({"XLEN", target_.key()});
  if (!len) return false;
  if (len->type != REDIS_REPLY_INTEGER) {
    markDown("Redis at " + target_.host + ":" + std::to_string(target_.port) + " refused XLEN " + target_.key() + ": " +
             describeReply(len.get()));
    return false;
  }
  const std::lock_guard lock(mutex_);
  const bool header_first = !queue_.empty() && queue_.front().kind == StreamKind::Header;
  if (header_ && !header_first && (len->integer == 0 || !header_sent_)) queue_.push_front(*header_);
  status_.queued = queue_.size();
  return true;
}

bool RedisPublisher::sendBatch(RedisConnection& conn, std::vector<Item>& batch) {
  const std::string key = target_.key();
  std::vector<std::string> frames;
  frames.reserve(batch.size());
  std::vector<std::vector<std::string_view>> commands;
  for (const Item& item : batch) {
    frames.push_back(std::to_string(item.frame));
    commands.push_back({"XADD", key, "*", "kind", streamKindName(item.kind), "frame", frames.back(), "data",
                        std::string_view(reinterpret_cast<const char*>(item.bytes.data()), item.bytes.size())});
  }
  std::vector<RedisReply> replies;
  const bool ok = conn.pipeline(commands, replies);
  std::size_t done = 0;
  std::string refused;
  for (; done < replies.size(); ++done) {
    if (replies[done]->type == REDIS_REPLY_ERROR) {
      refused = describeReply(replies[done].get());
      break;
    }
    if (batch[done].kind == StreamKind::Header) {
      const std::lock_guard lock(mutex_);
      header_sent_ = true;
    }
  }
  {
    const std::lock_guard lock(mutex_);
    status_.sent += done;
  }
  batch.erase(batch.begin(), batch.begin() + static_cast<std::ptrdiff_t>(done));
  if (!refused.empty()) {
    markDown("Redis at " + target_.host + ":" + std::to_string(target_.port) + " refused XADD " + key + ": " + refused);
    return false;
  }
  if (!ok) markDown(conn.error());
  return ok;
}

void RedisPublisher::run() {
  std::unique_ptr<RedisConnection> conn;
  auto backoff = options_.retry_min;
  const auto drop = [&] {
    const std::lock_guard lock(conn_mutex_);
    live_ = nullptr;
    conn.reset();
  };
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (stopping_ && (queue_.empty() || std::chrono::steady_clock::now() >= drain_deadline_)) break;
    }
    if (!conn) {
      std::string error;
      auto fresh = RedisConnection::open(target_, options_.connect_timeout, options_.command_timeout, error);
      if (!fresh) {
        markDown(error);
        waitBackoff(backoff);
        backoff = std::min(backoff * 2, options_.retry_max);
        continue;
      }
      {
        const std::lock_guard lock(conn_mutex_);
        conn = std::move(fresh);
        live_ = conn.get();
      }
      if (!prepareStream(*conn)) {
        if (!conn->usable()) markDown(conn->error());
        drop();
        waitBackoff(backoff);
        backoff = std::min(backoff * 2, options_.retry_max);
        continue;
      }
      bool was_down = false;
      std::size_t queued = 0;
      std::uint64_t dropped = 0;
      {
        const std::lock_guard lock(mutex_);
        was_down = status_.state == RedisLinkState::Down;
        status_.state = RedisLinkState::Up;
        queued = queue_.size();
        dropped = status_.dropped;
      }
      if (was_down)
        log("publishing to " + target_.url() + " again (" + std::to_string(queued) + " entries queued meanwhile, " +
            std::to_string(dropped) + " dropped)");
      backoff = options_.retry_min;
    }
    std::vector<Item> batch;
    {
      const std::lock_guard lock(mutex_);
      while (!queue_.empty() && batch.size() < kBatch) {
        batch.push_back(std::move(queue_.front()));
        queue_.pop_front();
      }
      in_flight_ = batch.size();
    }
    const bool ok = sendBatch(*conn, batch);
    {
      const std::lock_guard lock(mutex_);
      // What was not acknowledged goes back to the front, in order, to be sent again.
      for (auto it = batch.rbegin(); it != batch.rend(); ++it) queue_.push_front(std::move(*it));
      while (queue_.size() > std::max<std::size_t>(options_.max_queued, 1)) {
        queue_.pop_front();
        ++status_.dropped;
      }
      in_flight_ = 0;
      status_.queued = queue_.size();
    }
    drained_.notify_all();
    if (!ok) {
      drop();
      waitBackoff(backoff);
      backoff = std::min(backoff * 2, options_.retry_max);
    }
  }
  drop();
  {
    const std::lock_guard lock(mutex_);
    status_.state = RedisLinkState::Stopped;
  }
  drained_.notify_all();
}

}  // namespace kumite
