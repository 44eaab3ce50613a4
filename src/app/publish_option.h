#pragma once
// `kumite --headless --publish redis://HOST[:PORT]/MATCH`: a match as it is played, cut into
// match stream entries (StreamBuilder) and appended to a Redis stream (StreamOutputs) without
// ever making the match wait; at the end, what is still queued gets a bounded time to go out.

#include <array>
#include <memory>
#include <string>

#include "game/stream_builder.h"
#include "stream_outputs.h"

namespace kumite::app {

/// Publishes one match to Redis.
class MatchPublisher {
 public:
  /// Starts publishing the match of `header` from `start` to `url` (throws UsageError for a
  /// malformed address); log lines go to stderr unless `quiet`.
  MatchPublisher(const std::string& url, const Model& model, const StreamHeader& header, const MatchState& start, bool quiet);
  /// Adds one confirmed frame.
  void frame(const std::array<Action, 2>& actions, const std::array<FighterTasks, 2>& tasks, const MatchState& after);
  /// Ends the stream with `end` and gives the queue up to `drain` to reach Redis; says on
  /// stderr what could not be sent.
  void finish(const StreamEnd& end, std::chrono::milliseconds drain = std::chrono::milliseconds(3000));

 private:
  void send();
  StreamBuilder builder_;
  StreamOutputs out_;
};

}  // namespace kumite::app
