#include "kumite/game/replay_session.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "game/replay_player.h"

namespace kumite {

ReplaySession::ReplaySession(const Model& model, const std::shared_ptr<const ReplayTimeline>& timeline,
                             const ReplaySessionConfig& config)
    : model_(model),
      player_(std::make_unique<ReplayPlayer>(model, timeline)),
      speed_(std::clamp(config.speed, kMinSpeed, kMaxSpeed)),
      paused_(config.paused),
      viewpoint_(config.viewpoint == 0 || config.viewpoint == 1 ? config.viewpoint : std::max(0, timeline->recorder())) {
  if (config.start_frame >= 0) seek(config.start_frame);
}

ReplaySession::~ReplaySession() = default;

void ReplaySession::update(double wall_seconds) {
  if (paused_ || player_->atEnd()) {
    accum_ = 0;
    return;
  }
  const double dt = model_.paper.dt;
  accum_ += std::max(0.0, wall_seconds) * speed_;
  // At 4x a slow display frame may owe several frames; never more than a second's worth.
  // (The tolerance keeps 4 x dt / 4 from falling a rounding error short of a frame.)
  for (int n = 0; accum_ >= dt * (1 - 1e-9) && n < 120; ++n) {
    accum_ -= dt;
    if (!player_->step()) break;
    for (SessionEvent& e : player_->pollEvents()) events_.push_back(std::move(e));
  }
  accum_ = std::clamp(accum_, 0.0, dt);
  if (player_->atEnd()) accum_ = 0;
}

std::vector<SessionEvent> ReplaySession::pollEvents() { return std::exchange(events_, {}); }
const Model& ReplaySession::model() const { return model_; }
const MatchState& ReplaySession::current() const { return player_->current(); }
const MatchState& ReplaySession::previous() const { return player_->previous(); }
double ReplaySession::blend() const { return std::clamp(accum_ / model_.paper.dt, 0.0, 1.0); }
int ReplaySession::localFighter() const { return viewpoint_; }
std::array<FighterTasks, 2> ReplaySession::tasks() const { return player_->tasks(); }

SessionStatus ReplaySession::status() const {
  SessionStatus st;
  st.names = timeline().header().names;  // the HUD names both players, never "YOU"
  return st;
}

void ReplaySession::setTask(int, const Task&) {}
void ReplaySession::setRail(double) {}
void ReplaySession::setCrouch(double) {}
void ReplaySession::setPaused(bool p) { paused_ = p; }
bool ReplaySession::paused() const { return paused_; }
void ReplaySession::setGameSpeed(double speed) {
  if (!std::isnan(speed)) speed_ = std::clamp(speed, kMinSpeed, kMaxSpeed);
}
double ReplaySession::gameSpeed() const { return speed_; }
void ReplaySession::restart() { seek(firstFrame()); }

void ReplaySession::seek(std::int64_t frame) {
  const auto t0 = std::chrono::steady_clock::now();
  player_->seek(static_cast<std::uint32_t>(std::clamp<std::int64_t>(frame, firstFrame(), lastFrame())));
  last_seek_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  accum_ = 0;
  events_.clear();
}

std::uint32_t ReplaySession::firstFrame() const { return player_->timeline().firstFrame(); }
std::uint32_t ReplaySession::lastFrame() const { return player_->timeline().lastFrame(); }
void ReplaySession::setViewpoint(int f) {
  if (f == 0 || f == 1) viewpoint_ = f;
}
double ReplaySession::recordedSpeed() const { return player_->recordedSpeed(); }
const ReplayTimeline& ReplaySession::timeline() const { return player_->timeline(); }

}  // namespace kumite
