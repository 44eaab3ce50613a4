// The Redis fan-out against real redis-server processes on 127.0.0.1 (RedisServer): a match
// published to a primary is followed on its replica to the match's final hash, from the
// latest snapshot and from the start; Redis killed mid-publish never blocks the publisher,
// which reports it and resumes when Redis is back; readers say "stalled", "down", and refuse
// what is not a Kumite stream. Every wait is bounded.

#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <mutex>
#include <thread>

#include "../stream/recorded_match.h"
#include "../support.h"
#include "game/redis_publisher.h"
#include "game/redis_reader.h"
#include "game/stream_follower.h"
#include "redis_fixture.h"

using namespace kumite;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

constexpr int kFrames = 300;
const StreamBuilderConfig kConfig{15, 90};  // snapshots at 0, 90, 180, 270

const test::RecordedMatch& match() { return test::recordedMatch(test::MatchSource::Random, kFrames, 21, kConfig); }

// Messages a publisher or reader logged, for the test to read.
struct LogSink {
  std::mutex mutex;
  std::vector<std::string> lines;
  std::function<void(const std::string&)> fn() {
    return [this](const std::string& s) {
      const std::lock_guard lock(mutex);
      lines.push_back(s);
    };
  }
  int count(const std::string& part) {
    const std::lock_guard lock(mutex);
    return static_cast<int>(
        std::count_if(lines.begin(), lines.end(), [&](const std::string& l) { return l.find(part) != std::string::npos; }));
  }
};

// Waits until `done()` or `timeout`; true if done.
template <typename F>
bool waitFor(F done, std::chrono::milliseconds timeout) {
  const auto until = Clock::now() + timeout;
  while (!done()) {
    if (Clock::now() >= until) return false;
    std::this_thread::sleep_for(10ms);
  }
  return true;
}

// Feeds what `reader` reads into `follower`, stepping as it goes, until the follower has
// finished or `timeout` passes.
void follow(RedisReader& reader, StreamFollower& follower, std::chrono::milliseconds timeout) {
  waitFor(
      [&] {
        for (const auto& e : reader.poll()) follower.push(e);
        follower.stepAvailable();
        return follower.finished() || follower.phase() == FollowPhase::Failed;
      },
      timeout);
}

RedisReaderOptions readerOptions(bool from_start, LogSink* sink = nullptr) {
  RedisReaderOptions o;
  o.from_start = from_start;
  o.block = 100ms;
  o.stall_after = 700ms;
  if (sink) o.log = sink->fn();
  return o;
}

RedisPublisherOptions publisherOptions(LogSink& sink) {
  RedisPublisherOptions o;
  o.connect_timeout = 300ms;
  o.command_timeout = 500ms;
  o.retry_min = 50ms;
  o.retry_max = 400ms;
  o.log = sink.fn();
  return o;
}

}  // namespace

TEST_CASE("a match published to a Redis primary is followed on its replica to the match's final hash", "[redis]") {
  const auto& m = match();
  test::RedisServer primary;
  test::RedisServer replica(primary.port());
  const RedisTarget on_primary = parseRedisUrl(primary.url("m1")), on_replica = parseRedisUrl(replica.url("m1"));
  LogSink sink;

  // A spectator waiting on the replica before the match starts follows it from frame 0.
  RedisReader early(on_replica, readerOptions(true));
  StreamFollower early_follower(test::builtinModel(), FollowFrom::Start);
  {
    RedisPublisher pub(on_primary, publisherOptions(sink));
    // Publish the first half, let a late spectator join from the latest snapshot, then the rest.
    const std::size_t half = m.entries.size() / 2;
    for (std::size_t i = 0; i < half; ++i) pub.publish(m.entries[i]);
    REQUIRE(pub.flush(5s));
    REQUIRE(waitFor([&] { return early.status().entries >= half; }, 5s));
    for (std::size_t i = half; i < m.entries.size(); ++i) pub.publish(m.entries[i]);
    REQUIRE(pub.flush(5s));
    const auto st = pub.status();
    CHECK(st.state == RedisLinkState::Up);
    CHECK(st.sent == m.entries.size());
    CHECK(st.dropped == 0);
    CHECK(st.outages == 0);
  }
  follow(early, early_follower, 10s);
  CHECK(early_follower.finished());
  CHECK(early_follower.current().hash(test::builtinModel()) == m.final_hash);
  CHECK(early_follower.desyncs() == 0);
  CHECK(early.status().state == RedisReadState::Ended);

  SECTION("from the latest snapshot") {
    RedisReader late(on_replica, readerOptions(false));
    REQUIRE(waitFor([&] { return late.status().entries >= 2; }, 5s));
    const auto first = late.poll();
    REQUIRE(first.size() >= 2);
    CHECK(std::holds_alternative<StreamHeader>(first[0]));
    REQUIRE(std::holds_alternative<StreamSnapshot>(first[1]));
    CHECK(std::get<StreamSnapshot>(first[1]).frame == 270);  // the latest one
    StreamFollower f(test::builtinModel(), FollowFrom::Snapshot);
    for (const auto& e : first) f.push(e);
    follow(late, f, 10s);
    CHECK(f.finished());
    CHECK(f.current().hash(test::builtinModel()) == m.final_hash);
    CHECK(f.current().frame == kFrames);
  }
  SECTION("from the start") {
    RedisReader start(on_replica, readerOptions(true));
    StreamFollower f(test::builtinModel(), FollowFrom::Start);
    follow(start, f, 10s);
    CHECK(f.finished());
    CHECK(f.current() == m.final_state);
    CHECK(f.hashesChecked() == kFrames / 30);
  }
  SECTION("redis-cli shows the kind and frame of every entry") {
    const std::string out = replica.cli("XRANGE kumite:m1 - + COUNT 3");
    CHECK_THAT(out,
               Catch::Contains("kind") && Catch::Contains("header") && Catch::Contains("snapshot") && Catch::Contains("frame"));
  }
}

TEST_CASE("Redis killed mid-publish never blocks the publisher, which reports it and resumes when Redis is back", "[redis]") {
  const auto& m = match();
  test::RedisServer server;
  LogSink sink;
  const RedisTarget target = parseRedisUrl(server.url("m2"));
  RedisPublisher pub(target, publisherOptions(sink));
  const std::size_t kill_at = m.entries.size() / 3, back_at = 2 * m.entries.size() / 3;
  auto slowest = Clock::duration::zero();
  for (std::size_t i = 0; i < m.entries.size(); ++i) {
    if (i == kill_at) {
      REQUIRE(pub.flush(5s));
      server.kill();
    }
    if (i == back_at) {
      // The match went on meanwhile; the publisher must have noticed and said so once.
      REQUIRE(waitFor([&] { return pub.status().state == RedisLinkState::Down; }, 5s));
      CHECK(sink.count("the match goes on") == 1);
      CHECK(pub.status().queued > 0);
      server.restart();
    }
    const auto t0 = Clock::now();
    pub.publish(m.entries[i]);
    slowest = std::max(slowest, Clock::now() - t0);
    std::this_thread::sleep_for(5ms);  // entries arrive over time, as in a match
  }
  // publish() only queues: even with Redis gone it returns at once (a blocking call would
  // take the connect or command timeout, 300-500 ms here).
  CHECK(slowest < 50ms);
  REQUIRE(pub.flush(10s));
  const auto st = pub.status();
  CHECK(st.state == RedisLinkState::Up);
  CHECK(st.outages == 1);
  CHECK(st.dropped == 0);
  CHECK(sink.count("again") == 1);
  // The restarted Redis lost the stream (no persistence): the publisher gave it the header
  // again, so a spectator can join from the latest snapshot and end with the final hash.
  RedisReader reader(target, readerOptions(false));
  StreamFollower f(test::builtinModel(), FollowFrom::Snapshot);
  follow(reader, f, 10s);
  CHECK(f.finished());
  CHECK(f.current().hash(test::builtinModel()) == m.final_hash);
}

TEST_CASE("a Redis reader follows through an outage and says when the stream stalls", "[redis]") {
  const auto& m = match();
  test::RedisServer server;
  LogSink pub_log, read_log;
  const RedisTarget target = parseRedisUrl(server.url("m3"));
  RedisPublisher pub(target, publisherOptions(pub_log));
  RedisReader reader(target, readerOptions(true, &read_log));
  StreamFollower f(test::builtinModel(), FollowFrom::Start);
  const auto pump = [&] {
    for (const auto& e : reader.poll()) f.push(e);
    f.stepAvailable();
  };
  const std::size_t pause_at = m.entries.size() / 2;
  for (std::size_t i = 0; i < pause_at; ++i) pub.publish(m.entries[i]);
  REQUIRE(pub.flush(5s));
  // Nothing new for longer than stall_after: the reader says the stream stalled.
  CHECK(waitFor(
      [&] {
        pump();
        return reader.status().state == RedisReadState::Stalled;
      },
      5s));
  CHECK(read_log.count("stalled") == 1);
  const std::uint32_t stalled_at = f.current().frame;
  CHECK(stalled_at > 0);
  // The server goes away: the reader reports it and retries; the caller keeps polling freely.
  server.kill();
  CHECK(waitFor(
      [&] {
        pump();
        return reader.status().state == RedisReadState::Down;
      },
      5s));
  server.restart();
  for (std::size_t i = pause_at; i < m.entries.size(); ++i) pub.publish(m.entries[i]);
  REQUIRE(pub.flush(10s));
  // The restarted server holds the header again and the rest of the match (with its
  // snapshots); the follower resumes at the next snapshot after the frames it missed.
  CHECK(waitFor(
      [&] {
        pump();
        return f.finished();
      },
      10s));
  CHECK(f.current().hash(test::builtinModel()) == m.final_hash);
  CHECK(read_log.count("again") >= 1);
}

TEST_CASE("a Redis reader and publisher with no server never block their caller", "[redis]") {
  const std::uint16_t port = test::freeLoopbackPort();  // nothing listens there
  const RedisTarget target = parseRedisUrl("redis://127.0.0.1:" + std::to_string(port) + "/none");
  LogSink sink;
  const auto t0 = Clock::now();
  {
    RedisReader reader(target, readerOptions(false, &sink));
    RedisPublisher pub(target, publisherOptions(sink));
    for (const auto& e : match().entries) pub.publish(e);
    CHECK(reader.poll().empty());
    CHECK(
        waitFor([&] { return reader.status().state == RedisReadState::Down && pub.status().state == RedisLinkState::Down; }, 5s));
    CHECK_FALSE(pub.flush(200ms));
    pub.close(300ms);
    CHECK(pub.status().state == RedisLinkState::Stopped);
  }
  CHECK(Clock::now() - t0 < 8s);
  CHECK(sink.count("the match goes on") == 1);
  CHECK(sink.count("retrying") >= 1);
}

TEST_CASE("a Redis publisher pointed at a replica reports that it refuses writes", "[redis]") {
  test::RedisServer primary;
  test::RedisServer replica(primary.port());
  LogSink sink;
  RedisPublisher pub(parseRedisUrl(replica.url("m4")), publisherOptions(sink));
  pub.publish(match().entries.front());
  CHECK(waitFor([&] { return pub.status().state == RedisLinkState::Down; }, 5s));
  CHECK_THAT(pub.status().last_error, Catch::Contains("READONLY"));
}

TEST_CASE("a Redis reader refuses a stream that is not a Kumite match and skips entries that do not decode", "[redis]") {
  test::RedisServer server;
  LogSink sink;
  SECTION("not a match stream") {
    server.cli("XADD kumite:other '*' hello world");
    RedisReader reader(parseRedisUrl(server.url("other")), readerOptions(false, &sink));
    CHECK(waitFor([&] { return reader.status().state == RedisReadState::Failed; }, 5s));
    CHECK_THAT(reader.status().last_error, Catch::Contains("does not start with a Kumite match header"));
  }
  SECTION("a garbage entry among good ones") {
    const auto& m = match();
    const RedisTarget target = parseRedisUrl(server.url("m5"));
    LogSink pub_log;
    RedisPublisher pub(target, publisherOptions(pub_log));
    for (std::size_t i = 0; i < 5; ++i) pub.publish(m.entries[i]);
    REQUIRE(pub.flush(5s));
    server.cli("XADD kumite:m5 '*' kind frames frame 1 data garbage");
    for (std::size_t i = 5; i < m.entries.size(); ++i) pub.publish(m.entries[i]);
    REQUIRE(pub.flush(5s));
    RedisReader reader(target, readerOptions(true, &sink));
    CHECK(waitFor([&] { return reader.status().state == RedisReadState::Ended; }, 5s));
    CHECK(reader.status().refused == 1);
    CHECK(reader.status().entries == m.entries.size());
    CHECK(sink.count("was skipped") == 1);
  }
}
