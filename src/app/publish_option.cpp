#include "publish_option.h"

namespace kumite::app {

MatchPublisher::MatchPublisher(const std::string& url, const Model& model, const StreamHeader& header, const MatchState& start,
                               bool quiet)
    : builder_(model, header, start), out_(model, StreamOutputsConfig::publishing(url, "kumite", quiet)) {
  send();
}

void MatchPublisher::frame(const std::array<Action, 2>& actions, const std::array<FighterTasks, 2>& tasks,
                           const MatchState& after) {
  builder_.addFrame(actions, tasks, after);
  send();
}

void MatchPublisher::send() {
  for (const StreamEntry& e : builder_.take()) out_.put(e);
}

void MatchPublisher::finish(const StreamEnd& end, std::chrono::milliseconds drain) {
  builder_.finish(end);
  send();
  out_.finish(drain);
}

}  // namespace kumite::app
