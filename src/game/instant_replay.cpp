#include "game/instant_replay.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "game/replay_timeline.h"

namespace kumite {

InstantReplaySession::InstantReplaySession(Session& live, const MatchRecorder& recorder) : live_(live), recorder_(recorder) {}
InstantReplaySession::~InstantReplaySession() = default;

bool InstantReplaySession::startReplay() {
  const auto span = static_cast<std::uint32_t>(std::lround(kSeconds / live_.model().paper.dt));
  const std::uint32_t now = live_.current().frame;
  return startReplay(now > span ? now - span : 0, now);
}

bool InstantReplaySession::startReplay(std::uint32_t from, std::uint32_t to) {
  const MatchState& now = live_.current();
  if (!recorder_.hasMatch() || recorder_.framesStepped() == 0) {
    events_.push_back({SessionEvent::Kind::Message, {}, now.frame, "nothing to replay yet"});
    return false;
  }
  auto record = std::make_shared<const Record>(recorder_.record());
  timeline_ = std::make_shared<const ReplayTimeline>(live_.model(), record);
  to = std::clamp(to, timeline_->firstFrame(), timeline_->lastFrame());
  from = std::clamp(from, timeline_->firstFrame(), to);
  ReplaySessionConfig c;
  c.speed = 1.0;
  c.viewpoint = live_.localFighter();
  c.start_frame = from;
  replay_ = std::make_unique<ReplaySession>(live_.model(), timeline_, c);
  stop_at_ = to;
  events_.push_back({SessionEvent::Kind::Message,
                     {},
                     now.frame,
                     "instant replay: frames " + std::to_string(from) + " to " + std::to_string(to) + " at 1.0x"});
  return true;
}

bool InstantReplaySession::replayHit(std::size_t i) {
  if (i >= hardest_.size()) return false;
  const auto before = static_cast<std::uint32_t>(std::lround(2.0 / live_.model().paper.dt));
  const std::uint32_t f = hardest_[i].frame;
  return startReplay(f > before ? f - before : 0, f + before / 2);
}

void InstantReplaySession::stopReplay() {
  if (!replay_) return;
  replay_.reset();
  timeline_.reset();
  events_.push_back({SessionEvent::Kind::Message, {}, live_.current().frame, "back to the match"});
}

void InstantReplaySession::update(double wall_seconds) {
  if (replay_) {
    replay_->update(wall_seconds);
    for (SessionEvent& e : replay_->pollEvents())
      if (e.kind == SessionEvent::Kind::Hit) events_.push_back(std::move(e));  // the popups and sounds again
    if (replay_->current().frame >= std::min<std::int64_t>(stop_at_, replay_->lastFrame())) stopReplay();
    return;
  }
  live_.update(wall_seconds);
  if (auto_at_ >= 0 && live_.current().frame >= auto_at_) {
    auto_at_ = -1;
    startReplay();
  }
}

std::vector<SessionEvent> InstantReplaySession::pollEvents() {
  if (!replay_) {
    for (SessionEvent& e : live_.pollEvents()) {
      if (auto_ && e.kind == SessionEvent::Kind::Hit && e.hit.fighter == live_.localFighter())
        auto_at_ = e.frame + kAfterHitFrames;
      if (e.kind == SessionEvent::Kind::Hit) {
        hardest_.push_back(e.hit);
        std::stable_sort(hardest_.begin(), hardest_.end(), [](const Hit& a, const Hit& b) { return a.speed > b.speed; });
        if (hardest_.size() > 3) hardest_.pop_back();
      }
      if (e.kind == SessionEvent::Kind::MatchOver && auto_at_ >= 0) auto_at_ = live_.current().frame;  // the final hit too
      events_.push_back(std::move(e));
    }
  }
  return std::exchange(events_, {});
}

const MatchState& InstantReplaySession::current() const { return replay_ ? replay_->current() : live_.current(); }
const MatchState& InstantReplaySession::previous() const { return replay_ ? replay_->previous() : live_.previous(); }
double InstantReplaySession::blend() const { return replay_ ? replay_->blend() : live_.blend(); }
std::array<FighterTasks, 2> InstantReplaySession::tasks() const { return replay_ ? replay_->tasks() : live_.tasks(); }

void InstantReplaySession::setTask(int hand, const Task& task) {
  if (!replay_) live_.setTask(hand, task);
}
void InstantReplaySession::setRail(double fraction) {
  if (!replay_) live_.setRail(fraction);
}
void InstantReplaySession::setCrouch(double fraction) {
  if (!replay_) live_.setCrouch(fraction);
}
void InstantReplaySession::setPaused(bool p) {
  if (replay_)
    replay_->setPaused(p);
  else
    live_.setPaused(p);
}
bool InstantReplaySession::paused() const { return replay_ ? replay_->paused() : live_.paused(); }
void InstantReplaySession::setGameSpeed(double speed) {
  if (!replay_) live_.setGameSpeed(speed);
}
double InstantReplaySession::gameSpeed() const { return replay_ ? replay_->gameSpeed() : live_.gameSpeed(); }
void InstantReplaySession::restart() {
  replay_.reset();
  timeline_.reset();
  auto_at_ = -1;
  hardest_.clear();
  live_.restart();
}

}  // namespace kumite
