#include "game/redis_reader.h"

#include <algorithm>
#include <hiredis/hiredis.h>
#include <iostream>
#include <optional>
#include <span>

#include "game/redis_connection.h"

namespace kumite {
namespace {

constexpr std::size_t kReadCount = 256;  // entries per XREAD
constexpr std::size_t kPageCount = 64;   // entries per XREVRANGE page looking for a snapshot
constexpr int kMaxPages = 2000;          // give up looking after this many entries' worth

std::string text(const redisReply* r) { return std::string(r->str, r->len); }

// One entry of an XRANGE/XREAD reply, [id, [field, value, ...]], with its kind and data;
// nullopt if the reply does not have that shape.
std::optional<std::array<std::string, 3>> parseEntry(const redisReply* e) {
  if (!e || e->type != REDIS_REPLY_ARRAY || e->elements != 2) return std::nullopt;
  const redisReply* id = e->element[0];
  const redisReply* fields = e->element[1];
  if (id->type != REDIS_REPLY_STRING || fields->type != REDIS_REPLY_ARRAY || fields->elements % 2 != 0) return std::nullopt;
  std::array<std::string, 3> out{text(id), "", ""};
  for (std::size_t i = 0; i + 1 < fields->elements; i += 2) {
    const redisReply* f = fields->element[i];
    const redisReply* v = fields->element[i + 1];
    if (f->type != REDIS_REPLY_STRING || v->type != REDIS_REPLY_STRING) return std::nullopt;
    const std::string name = text(f);
    if (name == "kind")
      out[1] = text(v);
    else if (name == "data")
      out[2] = text(v);
  }
  return out;
}

}  // namespace

const char* redisReadStateName(RedisReadState s) {
  switch (s) {
    case RedisReadState::Connecting: return "connecting";
    case RedisReadState::Waiting: return "waiting";
    case RedisReadState::Reading: return "reading";
    case RedisReadState::Stalled: return "stalled";
    case RedisReadState::Down: return "down";
    case RedisReadState::Ended: return "ended";
    case RedisReadState::Failed: return "failed";
    case RedisReadState::Stopped: return "stopped";
  }
  return "?";
}

RedisReader::RedisReader(RedisTarget target, RedisReaderOptions options)
    : target_(std::move(target)), options_(std::move(options)), last_entry_(std::chrono::steady_clock::now()) {
  thread_ = std::thread([this] { run(); });
}

RedisReader::~RedisReader() {
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  {
    const std::lock_guard lock(conn_mutex_);
    if (live_) live_->interrupt();
  }
  thread_.join();
}

std::vector<StreamEntry> RedisReader::poll() {
  std::vector<StreamEntry> out;
  {
    const std::lock_guard lock(mutex_);
    out.assign(std::make_move_iterator(out_.begin()), std::make_move_iterator(out_.end()));
    out_.clear();
  }
  wake_.notify_all();  // reading may have paused on a full buffer
  return out;
}

RedisReaderStatus RedisReader::status() const {
  const std::lock_guard lock(mutex_);
  RedisReaderStatus s = status_;
  s.idle_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - last_entry_).count();
  return s;
}

void RedisReader::log(const std::string& message) {
  if (options_.log)
    options_.log(message);
  else
    std::cerr << "kumite: redis: " << message << '\n';
}

void RedisReader::setState(RedisReadState s) {
  const std::lock_guard lock(mutex_);
  status_.state = s;
}

void RedisReader::markDown(const std::string& why) {
  bool first = false;
  {
    const std::lock_guard lock(mutex_);
    first = status_.state != RedisReadState::Down;
    status_.state = RedisReadState::Down;
    status_.last_error = why;
  }
  if (first) log(why + "; retrying");
}

void RedisReader::checkStall() {
  bool stalled = false;
  {
    const std::lock_guard lock(mutex_);
    const bool idle = std::chrono::steady_clock::now() - last_entry_ > options_.stall_after;
    stalled = idle && status_.state == RedisReadState::Reading;
    if (stalled) status_.state = RedisReadState::Stalled;
  }
  if (stalled)
    log("the stream " + target_.key() + " stalled: nothing new for " +
        std::to_string(std::chrono::duration_cast<std::chrono::seconds>(options_.stall_after).count()) + " s");
}

void RedisReader::sleepFor(std::chrono::milliseconds d) {
  std::unique_lock lock(mutex_);
  wake_.wait_for(lock, d, [&] { return stop_; });
}

void RedisReader::deliver(const Raw& raw) {
  StreamEntry entry;
  try {
    entry = decodeStreamEntry(std::span(reinterpret_cast<const std::uint8_t*>(raw.data.data()), raw.data.size()));
  } catch (const DecodeError& e) {
    bool first = false;
    {
      const std::lock_guard lock(mutex_);
      first = status_.refused++ == 0;
      status_.last_id = raw.id;
    }
    if (first) log("entry " + raw.id + " of " + target_.key() + " was skipped: " + e.what());
    return;
  }
  const bool end = std::holds_alternative<StreamEnd>(entry);
  bool resumed = false;
  {
    const std::lock_guard lock(mutex_);
    out_.push_back(std::move(entry));
    ++status_.entries;
    status_.last_id = raw.id;
    last_entry_ = std::chrono::steady_clock::now();
    resumed = status_.state == RedisReadState::Stalled;
    status_.state = end ? RedisReadState::Ended : RedisReadState::Reading;
  }
  if (resumed) log("the stream " + target_.key() + " moves again");
}

// Finds where to start: the header, then (unless from the start) the latest snapshot.
bool RedisReader::locate(RedisConnection& conn) {
  const std::string key = target_.key();
  if (options_.from_start) {
    position_ = "0-0";  // XREAD from here returns the header first (and waits for a stream not there yet)
    return true;
  }
  const RedisReply first = conn.command({"XRANGE", key, "-", "+", "COUNT", "1"});
  if (!first) return false;
  if (first->type != REDIS_REPLY_ARRAY) {
    markDown("Redis refused XRANGE " + key + ": " + describeReply(first.get()));
    return false;
  }
  if (first->elements == 0) {
    setState(RedisReadState::Waiting);
    sleepFor(options_.block);
    return true;  // connected, nothing there yet; position_ stays empty
  }
  const auto header = parseEntry(first->element[0]);
  if (!header || (*header)[1] != streamKindName(StreamKind::Header)) {
    const std::string why = "the stream " + key + " does not start with a Kumite match header";
    {
      const std::lock_guard lock(mutex_);
      status_.state = RedisReadState::Failed;
      status_.last_error = why;
    }
    log(why);
    return true;
  }
  std::string end = "+";
  for (int page = 0; page < kMaxPages; ++page) {
    const std::string count = std::to_string(kPageCount);
    const RedisReply r = conn.command({"XREVRANGE", key, end, "-", "COUNT", count});
    if (!r) return false;
    if (r->type != REDIS_REPLY_ARRAY) {
      markDown("Redis refused XREVRANGE " + key + ": " + describeReply(r.get()));
      return false;
    }
    for (std::size_t i = 0; i < r->elements; ++i) {
      const auto e = parseEntry(r->element[i]);
      if (!e) continue;
      if ((*e)[1] == streamKindName(StreamKind::Snapshot)) {
        deliver({(*header)[0], (*header)[1], (*header)[2]});
        deliver({(*e)[0], (*e)[1], (*e)[2]});
        position_ = (*e)[0];
        return true;
      }
      end = "(" + (*e)[0];
    }
    if (r->elements < kPageCount) break;  // reached the start
  }
  // No snapshot at all: follow from the header.
  deliver({(*header)[0], (*header)[1], (*header)[2]});
  position_ = (*header)[0];
  return true;
}

bool RedisReader::readMore(RedisConnection& conn) {
  const std::string key = target_.key();
  const std::string count = std::to_string(kReadCount), block = std::to_string(options_.block.count());
  const RedisReply r = conn.command({"XREAD", "COUNT", count, "BLOCK", block, "STREAMS", key, position_});
  if (!r) return false;
  if (r->type == REDIS_REPLY_NIL) return true;  // nothing new within `block`
  if (r->type != REDIS_REPLY_ARRAY || r->elements != 1 || r->element[0]->type != REDIS_REPLY_ARRAY ||
      r->element[0]->elements != 2 || r->element[0]->element[1]->type != REDIS_REPLY_ARRAY) {
    markDown("Redis answered XREAD " + key + " with " + describeReply(r.get()));
    return false;
  }
  const redisReply* entries = r->element[0]->element[1];
  for (std::size_t i = 0; i < entries->elements; ++i) {
    const auto e = parseEntry(entries->element[i]);
    if (!e) {
      markDown("Redis answered XREAD " + key + " with a malformed entry");
      return false;
    }
    position_ = (*e)[0];
    deliver({(*e)[0], (*e)[1], (*e)[2]});
    if (status().state == RedisReadState::Ended) break;
  }
  return true;
}

void RedisReader::run() {
  std::unique_ptr<RedisConnection> conn;
  auto backoff = options_.retry_min;
  const auto stopping = [&] {
    const std::lock_guard lock(mutex_);
    return stop_;
  };
  while (!stopping()) {
    const RedisReadState state = status().state;
    if (state == RedisReadState::Ended || state == RedisReadState::Failed) break;
    if (!conn) {
      std::string error;
      auto fresh = RedisConnection::open(target_, options_.connect_timeout, options_.block + options_.command_timeout, error);
      if (!fresh) {
        markDown(error);
        sleepFor(backoff);
        backoff = std::min(backoff * 2, options_.retry_max);
        continue;
      }
      bool was_down = false;
      {
        const std::lock_guard lock(conn_mutex_);
        conn = std::move(fresh);
        live_ = conn.get();
      }
      {
        const std::lock_guard lock(mutex_);
        was_down = status_.state == RedisReadState::Down;
        if (status_.state == RedisReadState::Connecting || was_down) status_.state = RedisReadState::Waiting;
      }
      if (was_down) log("reading " + target_.url() + " again");
      backoff = options_.retry_min;
    }
    bool ok = true;
    {
      std::unique_lock lock(mutex_);
      if (out_.size() >= options_.max_buffered) {
        wake_.wait_for(lock, options_.block, [&] { return stop_ || out_.size() < options_.max_buffered; });
        continue;
      }
    }
    if (position_.empty())
      ok = locate(*conn);
    else
      ok = readMore(*conn);
    if (ok) checkStall();
    if (!ok) {
      if (!conn->usable()) markDown(conn->error());
      {
        const std::lock_guard lock(conn_mutex_);
        live_ = nullptr;
        conn.reset();
      }
      sleepFor(backoff);
      backoff = std::min(backoff * 2, options_.retry_max);
    }
  }
  {
    const std::lock_guard lock(conn_mutex_);
    live_ = nullptr;
    conn.reset();
  }
  const std::lock_guard lock(mutex_);
  if (status_.state != RedisReadState::Ended && status_.state != RedisReadState::Failed) status_.state = RedisReadState::Stopped;
}

}  // namespace kumite
