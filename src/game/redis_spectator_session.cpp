#include "kumite/game/redis_spectator_session.h"

#include <algorithm>
#include <chrono>
#include <mutex>
#include <utility>

#include "game/redis_reader.h"
#include "game/stream_follower.h"
#include "game/stream_sink.h"

namespace kumite {
namespace {

using Clock = std::chrono::steady_clock;
// More frames waiting than this (1.5 s of game time): step faster to catch up, so a
// spectator joining a finished or distant stream does not replay it all in real time.
constexpr std::uint32_t kCatchUpFrames = 45;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

struct RedisSpectatorSession::Impl {
  const Model& model;
  RedisSpectatorConfig config;
  RedisTarget target;
  std::mutex log_mutex;
  std::vector<std::string> log_lines;  ///< from the reader's thread
  std::unique_ptr<RedisReader> reader;
  StreamFollower follower;
  std::vector<SessionEvent> events;
  SessionStatus status;
  RedisSpectatorSummary sum;
  double accum = 0;
  bool ended = false;
  Clock::time_point started_at, last_progress;
  RedisReadState last_state = RedisReadState::Connecting;

  Impl(const Model& m, const RedisSpectatorConfig& c)
      : model(m), config(c), target(parseRedisUrl(c.url)), follower(m, c.from_start ? FollowFrom::Start : FollowFrom::Snapshot) {
    RedisReaderOptions o;
    o.from_start = c.from_start;
    o.stall_after = std::chrono::milliseconds(std::max(100, c.stall_ms));
    o.log = [this](const std::string& line) {
      const std::lock_guard lock(log_mutex);
      log_lines.push_back(line);
    };
    started_at = last_progress = Clock::now();
    reader = std::make_unique<RedisReader>(target, o);
    message("reading " + target.url() + (c.from_start ? " from the start" : " from its latest snapshot"));
  }

  void message(const std::string& text) { events.push_back({SessionEvent::Kind::Message, {}, follower.current().frame, text}); }

  void end(const std::string& code, const std::string& reason) {
    if (ended) return;
    ended = true;
    sum.end = code;
    sum.reason = reason;
    sum.seconds = sum.started ? since(started_at) : 0;
    sum.hashes_checked = follower.hashesChecked();
    sum.desyncs = follower.desyncs();
    const auto rs = reader->status();
    sum.entries = rs.entries;
    sum.refused = rs.refused;
    reader.reset();  // stops its thread: nothing more is read
  }

  void drainLog() {
    std::vector<std::string> lines;
    {
      const std::lock_guard lock(log_mutex);
      lines.swap(log_lines);
    }
    for (auto& l : lines) message(l);
  }

  void stepFrames(double wall_seconds) {
    if (follower.phase() != FollowPhase::Following) return;
    if (!sum.started) {
      sum.started = true;
      sum.first_frame = follower.current().frame;
      started_at = Clock::now();
      if (follower.header()) sum.names = follower.header()->names;
      message("watching " + sum.names[0] + " (host) against " + sum.names[1] + " from frame " + std::to_string(sum.first_frame));
    }
    if (follower.paused()) {
      accum = 0;
      return;
    }
    const double dt = model.paper.dt;
    accum += std::max(0.0, wall_seconds) * follower.gameSpeed();
    std::uint32_t extra = follower.framesBehind() > kCatchUpFrames ? follower.framesBehind() - kCatchUpFrames : 0;
    while (accum >= dt || extra > 0) {
      if (!follower.stepOne()) {
        accum = std::min(accum, dt);
        break;
      }
      if (accum >= dt)
        accum -= dt;
      else
        --extra;
    }
  }

  void update(double wall_seconds) {
    if (ended) return;
    // The state first: "ended" then means the End is among the entries polled next (the reader
    // queues it and says so at once), so a stream read whole at once is not taken for a lost one.
    const RedisReaderStatus rs = reader->status();
    const auto entries = reader->poll();
    if (!entries.empty()) last_progress = Clock::now();
    for (const auto& e : entries) {
      follower.push(e);
      if (config.copy) config.copy->put(e);
    }
    stepFrames(wall_seconds);
    for (auto& e : follower.pollEvents()) events.push_back(std::move(e));
    drainLog();
    if (rs.state != last_state) {
      if (rs.state == RedisReadState::Stalled) ++sum.stalls;
      if (rs.state == RedisReadState::Down) ++sum.outages;
      last_state = rs.state;
    }
    status.waiting =
        follower.phase() != FollowPhase::Following || rs.state == RedisReadState::Stalled || rs.state == RedisReadState::Down;
    status.stalls = sum.stalls;
    status.desyncs = follower.desyncs();
    status.spectating = true;
    status.watching_from = target.url();
    // The host's delay before it published is not in the stream: this counts from its newest frame.
    status.behind_live_s = follower.framesBehind() * model.paper.dt / std::max(0.01, follower.gameSpeed()) +
                           (rs.state == RedisReadState::Ended ? 0.0 : rs.idle_seconds);
    if (follower.header()) status.names = follower.header()->names;
    if (follower.phase() == FollowPhase::Failed) return end("refused", follower.error());
    if (rs.state == RedisReadState::Failed) return end("refused", rs.last_error);
    if (follower.finished() && follower.end()) {
      const StreamEnd& e = *follower.end();
      sum.complete = true;
      sum.agreed = e.agreed;
      message("the match is over: " + e.reason);
      return end(recordEndName(e.end), e.reason);
    }
    if (rs.state == RedisReadState::Ended && follower.framesBehind() == 0)
      return end("stream_lost", "the stream ended before its last frame could be shown (entries were lost)");
    if (config.timeout_ms > 0 && since(last_progress) * 1000 > config.timeout_ms)
      end("stream_lost", "nothing new on " + target.url() + " for " + std::to_string(config.timeout_ms / 1000) + " s (" +
                             redisReadStateName(rs.state) + (rs.last_error.empty() ? "" : ": " + rs.last_error) + ")");
  }
};

RedisSpectatorSession::RedisSpectatorSession(const Model& model, const RedisSpectatorConfig& config)
    : impl_(std::make_unique<Impl>(model, config)) {}
RedisSpectatorSession::~RedisSpectatorSession() = default;

void RedisSpectatorSession::update(double wall_seconds) { impl_->update(wall_seconds); }
std::vector<SessionEvent> RedisSpectatorSession::pollEvents() { return std::exchange(impl_->events, {}); }
const Model& RedisSpectatorSession::model() const { return impl_->model; }
const MatchState& RedisSpectatorSession::current() const { return impl_->follower.current(); }
const MatchState& RedisSpectatorSession::previous() const { return impl_->follower.previous(); }
double RedisSpectatorSession::blend() const { return std::clamp(impl_->accum / impl_->model.paper.dt, 0.0, 1.0); }
int RedisSpectatorSession::localFighter() const { return 0; }
std::array<FighterTasks, 2> RedisSpectatorSession::tasks() const { return impl_->follower.tasks(); }
SessionStatus RedisSpectatorSession::status() const { return impl_->status; }
void RedisSpectatorSession::setTask(int, const Task&) {}
void RedisSpectatorSession::setRail(double) {}
void RedisSpectatorSession::setCrouch(double) {}
void RedisSpectatorSession::setPaused(bool) { impl_->message("only the host can pause the match"); }
bool RedisSpectatorSession::paused() const { return impl_->follower.paused(); }
void RedisSpectatorSession::setGameSpeed(double) { impl_->message("only the host can change the game speed"); }
double RedisSpectatorSession::gameSpeed() const { return impl_->follower.gameSpeed(); }
void RedisSpectatorSession::restart() { impl_->message("a spectator cannot restart the match"); }
bool RedisSpectatorSession::finished() const { return impl_->ended; }
void RedisSpectatorSession::quit(const std::string& reason) { impl_->end("quit", reason); }

RedisSpectatorSummary RedisSpectatorSession::summary() const {
  RedisSpectatorSummary s = impl_->sum;
  if (!impl_->ended) {
    s.hashes_checked = impl_->follower.hashesChecked();
    s.desyncs = impl_->follower.desyncs();
    s.seconds = s.started ? since(impl_->started_at) : 0;
  }
  return s;
}

}  // namespace kumite
