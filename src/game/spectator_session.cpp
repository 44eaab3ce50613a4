// SpectatorSession: a PeerLink in the spectator's role and a StreamFollower. The link does
// the handshake and hands over the host's messages; Stream payloads become entries for the
// follower; the session steps the follower's frames at the game speed (catching up when the
// host's batches pile up), acknowledges what it holds, and asks for a snapshot when a host
// hash disagrees with its state.

#include "kumite/game/spectator_session.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include "game/peer_link.h"
#include "game/stream_follower.h"
#include "game/stream_payload.h"
#include "game/stream_sink.h"

namespace kumite {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

constexpr auto kAckInterval = 100ms;          // acknowledgements keep the host's bound of this spectator fresh
constexpr std::uint32_t kCatchUpFrames = 45;  // more frames waiting than this: step faster to catch up

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

struct SpectatorSession::Impl {
  const Model& model;
  SpectatorSessionConfig config;
  std::unique_ptr<net::PeerLink> link;
  StreamFollower follower;
  Phase phase = Phase::Connecting;
  std::vector<SessionEvent> events;
  SpectatorSummary sum;
  double accum = 0;
  double delay_s = 0;
  int spectators = 0;
  bool first_frame_set = false;
  Clock::time_point started_at, last_ack{}, last_rate;
  net::TransportTotals totals_at_start, totals_at_rate;
  SessionStatus status;
  std::uint64_t behind_samples = 0;
  bool asked_resync = false;

  Impl(const Model& m, const SpectatorSessionConfig& c) : model(m), config(c), follower(m, FollowFrom::Snapshot) {
    net::LinkConfig lc;
    lc.host = false;
    lc.role = net::Role::Spectator;
    lc.join = {c.host_address, c.host_port};
    lc.name = c.name;
    lc.model_hash = m.hash();
    lc.timeout_ms = c.timeout_ms;
    link = std::make_unique<net::PeerLink>(lc);
    status.waiting = true;
    status.spectating = true;
    message("connecting to " + lc.join.text() + " to watch");
  }

  void message(std::string text) {
    SessionEvent e;
    e.kind = SessionEvent::Kind::Message;
    e.frame = follower.current().frame;
    e.text = std::move(text);
    events.push_back(std::move(e));
  }

  void end(const std::string& end_name, const std::string& reason) {
    if (phase == Phase::Ended) return;
    sum.end = end_name;
    sum.reason = reason;
    fillSummary();
    phase = Phase::Ended;
  }

  void onLinkEvent(const net::LinkEvent& e) {
    using K = net::LinkEvent::Kind;
    switch (e.kind) {
      case K::Log: message(e.text); break;
      case K::Started:
        phase = Phase::Watching;
        sum.started = true;
        started_at = last_rate = Clock::now();
        totals_at_start = totals_at_rate = link->totals();
        message("watching " + e.hello.name + "'s match");
        break;
      case K::Received: onMessage(e.message); break;
      case K::Refused:
        message("refused by the host: " + e.text);
        end("refused", "refused by the host: " + e.text);
        break;
      case K::Failed:
        message(e.text);
        end("failed", e.text);
        break;
      case K::Lost:
      case K::ProtocolError:
        // Whatever arrived is still shown to its end before the session says the host is gone.
        while (follower.stepOne()) {
        }
        drainFollower();
        if (follower.finished()) return finishWatching();
        message("the host is gone: " + e.text);
        end("host_lost", e.text);
        break;
      case K::SpectatorJoined:
      case K::SpectatorMessage:
      case K::SpectatorLeft: break;  // only a host has spectators
    }
  }

  void onMessage(const net::Message& m) {
    if (const auto* s = std::get_if<net::Stream>(&m)) {
      try {
        const StreamEntry entry = unpackStreamEntry(s->encoding, s->payload);
        if (std::holds_alternative<StreamSnapshot>(entry)) {
          ++sum.snapshots;
          asked_resync = false;
        }
        if (const auto* h = std::get_if<StreamHeader>(&entry)) sum.names = h->names;
        follower.push(entry);
        if (config.copy) config.copy->put(entry);
      } catch (const DecodeError& err) {
        link->leave(net::ByeCode::ProtocolError, std::string("could not decode your stream: ") + err.what());
        message(std::string("the host sent an undecodable stream entry: ") + err.what());
        end("protocol_error", std::string("the host sent an undecodable stream entry: ") + err.what());
      }
    } else if (const auto* a = std::get_if<net::Audience>(&m)) {
      spectators = a->spectators;
      delay_s = a->delay_ms / 1000.0;
    } else if (const auto* b = std::get_if<net::Bye>(&m)) {
      message("the host left: " + b->reason);
    }
  }

  void drainFollower() {
    for (SessionEvent& e : follower.pollEvents()) {
      if (e.kind == SessionEvent::Kind::DesyncDetected && !asked_resync) {
        asked_resync = true;
        sendAck();  // with the resync flag: the host answers with a snapshot
      }
      events.push_back(std::move(e));
    }
    if (follower.phase() == FollowPhase::Failed && phase != Phase::Ended) {
      message("cannot follow the match: " + follower.error());
      link->leave(net::ByeCode::ProtocolError, follower.error());
      end("protocol_error", follower.error());
    }
  }

  void sendAck() {
    last_ack = Clock::now();
    link->send(net::StreamAck{follower.newestFrame(), follower.desynced()});
  }

  void stepFrames(double wall_seconds) {
    if (follower.phase() != FollowPhase::Following) return;
    if (!first_frame_set) {
      first_frame_set = true;
      sum.first_frame = follower.current().frame;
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
      sampleBehind();
    }
  }

  double behindSeconds() const {
    const double speed = std::max(0.01, follower.gameSpeed());
    return delay_s + follower.framesBehind() * model.paper.dt / speed;
  }

  void sampleBehind() {
    const double b = behindSeconds();
    ++behind_samples;
    sum.behind_s_mean += (b - sum.behind_s_mean) / double(behind_samples);
    sum.behind_s_max = std::max(sum.behind_s_max, b);
  }

  void finishWatching() {
    const auto& e = *follower.end();
    sum.complete = true;
    sum.agreed = e.agreed;
    message("the match is over: " + e.reason);
    link->leave(net::ByeCode::Quit, "watched to the end");
    end(recordEndName(e.end), e.reason);
  }

  void update(double wall_seconds) {
    if (phase == Phase::Ended) return;
    for (const net::LinkEvent& e : link->service(0)) {
      onLinkEvent(e);
      if (phase == Phase::Ended) return;
    }
    if (phase == Phase::Connecting) return link->flush();
    stepFrames(wall_seconds);
    drainFollower();
    if (phase == Phase::Ended) return;
    if (follower.finished() && follower.end()) return finishWatching();
    if (Clock::now() - last_ack >= kAckInterval) sendAck();
    refreshStatus();
    link->flush();
  }

  void refreshStatus() {
    const auto now = Clock::now();
    if (now - last_rate >= 1s) {
      const auto t = link->totals();
      const double s = std::chrono::duration<double>(now - last_rate).count();
      status.bytes_in_per_s = double(t.bytes_in - totals_at_rate.bytes_in) / s;
      status.bytes_out_per_s = double(t.bytes_out - totals_at_rate.bytes_out) / s;
      totals_at_rate = t;
      last_rate = now;
    }
    status.waiting = follower.phase() != FollowPhase::Following;
    status.rtt_ms = link->rtt().smoothed();
    status.desyncs = follower.desyncs();
    status.spectators = spectators;
    status.behind_live_s = behindSeconds();
    status.names = sum.names;
  }

  void fillSummary() {
    if (!sum.started) return;
    const auto t = link->totals();
    sum.seconds = since(started_at);
    sum.bytes_in = t.bytes_in - totals_at_start.bytes_in;
    sum.bytes_out = t.bytes_out - totals_at_start.bytes_out;
    sum.bytes_in_per_s = sum.seconds > 0 ? double(sum.bytes_in) / sum.seconds : 0;
    sum.bytes_out_per_s = sum.seconds > 0 ? double(sum.bytes_out) / sum.seconds : 0;
    sum.hashes_checked = follower.hashesChecked();
    sum.desyncs = follower.desyncs();
  }
};

SpectatorSession::SpectatorSession(const Model& model, const SpectatorSessionConfig& config)
    : impl_(std::make_unique<Impl>(model, config)) {}

SpectatorSession::~SpectatorSession() {
  Impl& s = *impl_;
  quit("the spectator left");
  const auto until = Clock::now() + 200ms;
  while (!s.link->closed() && Clock::now() < until) s.link->service(5);
}

void SpectatorSession::update(double wall_seconds) { impl_->update(wall_seconds); }
std::vector<SessionEvent> SpectatorSession::pollEvents() { return std::exchange(impl_->events, {}); }
const Model& SpectatorSession::model() const { return impl_->model; }
const MatchState& SpectatorSession::current() const { return impl_->follower.current(); }
const MatchState& SpectatorSession::previous() const { return impl_->follower.previous(); }
double SpectatorSession::blend() const { return std::clamp(impl_->accum / impl_->model.paper.dt, 0.0, 1.0); }
int SpectatorSession::localFighter() const { return 0; }
std::array<FighterTasks, 2> SpectatorSession::tasks() const { return impl_->follower.tasks(); }
SessionStatus SpectatorSession::status() const { return impl_->status; }
void SpectatorSession::setTask(int, const Task&) {}
void SpectatorSession::setRail(double) {}
void SpectatorSession::setCrouch(double) {}
void SpectatorSession::setPaused(bool) { impl_->message("the host pauses and resumes the match; a spectator only watches"); }
bool SpectatorSession::paused() const { return impl_->follower.paused(); }
void SpectatorSession::setGameSpeed(double) { impl_->message("the host sets the game speed; a spectator only watches"); }
double SpectatorSession::gameSpeed() const { return impl_->follower.gameSpeed(); }
void SpectatorSession::restart() { impl_->message("a watched match cannot be restarted"); }
SpectatorSession::Phase SpectatorSession::phase() const { return impl_->phase; }

void SpectatorSession::quit(const std::string& reason) {
  Impl& s = *impl_;
  if (s.phase == Phase::Ended) return;
  s.link->leave(net::ByeCode::Quit, reason);
  s.end("quit", reason);
}

SpectatorSummary SpectatorSession::summary() const {
  Impl& s = *impl_;
  if (s.phase != Phase::Ended) s.fillSummary();
  return s.sum;
}

}  // namespace kumite
