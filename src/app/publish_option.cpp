#include "publish_option.h"

#include <cstdio>

#include "cli.h"

namespace kumite::app {
namespace {

RedisTarget targetOf(const std::string& url) {
  try {
    return parseRedisUrl(url);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--publish: ") + e.what());
  }
}

}  // namespace

MatchPublisher::MatchPublisher(const std::string& url, const Model& model, const StreamHeader& header, const MatchState& start, bool quiet)
    : quiet_(quiet), builder_(model, header, start) {
  RedisPublisherOptions o;
  o.log = [quiet](const std::string& line) {
    if (!quiet) std::fprintf(stderr, "kumite: redis: %s\n", line.c_str());
  };
  publisher_ = std::make_unique<RedisPublisher>(targetOf(url), o);
  send();
}

void MatchPublisher::frame(const std::array<Action, 2>& actions, const std::array<FighterTasks, 2>& tasks, const MatchState& after) {
  builder_.addFrame(actions, tasks, after);
  send();
}

void MatchPublisher::send() { publisher_->publish(builder_.take()); }

void MatchPublisher::finish(const StreamEnd& end, std::chrono::milliseconds drain) {
  builder_.finish(end);
  send();
  const bool all = publisher_->flush(drain);
  const RedisPublisherStatus s = publisher_->status();
  publisher_->close(std::chrono::milliseconds(0));
  if (!quiet_ || !all)
    std::fprintf(stderr, "kumite: redis: %s %llu entries to %s%s\n", all ? "published" : "could not publish all entries:",
                 static_cast<unsigned long long>(s.sent), publisher_->target().url().c_str(),
                 all ? "" : (", " + std::to_string(s.queued) + " still queued, " + std::to_string(s.dropped) + " dropped").c_str());
}

}  // namespace kumite::app
