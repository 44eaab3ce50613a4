// PeerSession: its two phases and the public methods, which delegate to the current one.
// The connecting phase services the link until the handshake ends; its Started event builds
// the match phase (peer_match.cpp) in place of the connecting one.

#include "kumite/game/peer_session.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <utility>

#include "game/peer_session_impl.h"

namespace kumite {
namespace {

using Clock = PeerClock;
using namespace std::chrono_literals;

// One throwaway planning frame, timed: the first input delay must cover planning as well as
// the round trip, or the first second of the match stalls while the delay catches up.
double warmUpPlanMs(const Model& m, const PeerSessionConfig& c, int fighter, double wall_cap_ms) {
  ThreadPool pool(c.threads);
  Planner planner(m, fighter, pool, 1);
  PlanBudget budget;
  budget.generations = planGenerations(m, c);
  budget.wall_cap_ms = wall_cap_ms;
  return planner.plan(initialState(m, c.host ? c.start_distance : 0), FighterTasks{}, 0, {}, budget).ms;
}

PeerConnecting connecting(const Model& m, const PeerSessionConfig& c) {
  PeerConnecting w;
  w.start = initialState(m, c.host ? c.start_distance : 0);
  w.status.waiting = true;
  return w;
}

}  // namespace

void PeerContext::event(SessionEvent::Kind kind, std::string text, std::uint32_t frame) {
  SessionEvent e;
  e.kind = kind;
  e.frame = frame;
  e.text = std::move(text);
  events.push_back(std::move(e));
}

PeerSession::Impl::Impl(const Model& m, const PeerSessionConfig& c) : ctx(m, c), stage(connecting(m, c)) {
  net::LinkConfig lc;
  lc.host = c.host;
  lc.bind_address = c.bind_address;
  lc.port = c.port;
  lc.join = {c.join_address, c.join_port};
  lc.name = c.name;
  lc.model_hash = m.hash();
  lc.seed = c.seed;
  lc.start_distance = c.start_distance;
  lc.welcome.input_delay = static_cast<std::uint8_t>(std::clamp(c.input_delay, 0, int(net::kMaxInputDelay)));
  lc.welcome.hash_interval = static_cast<std::uint16_t>(std::clamp(c.hash_interval, 1, 0xffff));
  lc.welcome.game_speed = static_cast<float>(std::clamp(c.game_speed, 0.12, 1.0));
  lc.frame_ms = ctx.frameMs(lc.welcome.game_speed);
  ctx.plan_ms = warmUpPlanMs(m, c, ctx.me, 0.7 * lc.frame_ms);
  lc.plan_ms = ctx.plan_ms;
  lc.timeout_ms = c.timeout_ms;
  lc.rendezvous.host = c.host;
  lc.rendezvous.port_mapping = c.port_mapping;
  lc.rendezvous.stun_server = c.stun_server;
  if (!c.peer_code.empty()) lc.rendezvous.peer = net::parseMatchCode(c.peer_code);
  lc.rendezvous.punch_timeout = std::chrono::milliseconds(c.punch_timeout_ms);
  lc.rendezvous.late_log = c.late_log;
  lc.rendezvous.seed = std::random_device{}() ^ (std::uint64_t{std::random_device{}()} << 32);  // ids strangers cannot guess
  lc.max_spectators = c.host ? c.max_spectators : 0;
  ctx.link = std::make_unique<net::PeerLink>(lc);
  SpectatorHubConfig hc;
  hc.delay_s = std::max(0.0, c.spectator_delay);
  net::PeerLink& link = *ctx.link;
  ctx.hub = std::make_unique<SpectatorHub>(
      m, hc,
      [&link](net::PeerId id, const net::Message& msg) { return id == 0 ? link.send(msg) : link.sendToSpectator(id, msg); },
      [&link](net::PeerId id, const std::string& why) { link.dropSpectator(id, why); });
  if (c.host) ctx.hub->setSink(c.delayed_stream);
  if (c.host)
    ctx.event(SessionEvent::Kind::Message, "waiting for a joiner on UDP port " + std::to_string(ctx.link->port()));
  else if (lc.rendezvous.peer)
    ctx.event(SessionEvent::Kind::Message, "probing the host at " + lc.join.text() + " to open a path through the routers");
  else
    ctx.event(SessionEvent::Kind::Message, "connecting to " + lc.join.text());
}

bool PeerContext::onSpectatorEvent(const net::LinkEvent& e) {
  using K = net::LinkEvent::Kind;
  switch (e.kind) {
    case K::SpectatorJoined: hub->join(e.peer, e.hello.name, e.text, nowS()); return true;
    case K::SpectatorMessage: hub->onMessage(e.peer, e.message, nowS()); return true;
    case K::SpectatorLeft: hub->leave(e.peer, e.text, nowS()); return true;
    default: return false;
  }
}

void PeerContext::pumpSpectators(std::uint32_t frame) {
  hub->pump(nowS());
  for (std::string& line : hub->takeLog()) event(SessionEvent::Kind::Message, std::move(line), frame);
}

void PeerContext::fillSpectatorSummary() {
  const SpectatorTotals t = hub->totals(nowS());
  sum.spectators_served = t.served;
  sum.spectators_most = t.most_at_once;
  sum.spectators_dropped = t.dropped;
  sum.spectator_ignored = t.ignored;
  sum.spectator_resyncs = t.resyncs;
  sum.spectators.clear();
  for (const net::SpectatorFigures& f : t.finished)
    sum.spectators.push_back(
        {f.name, f.address, f.seconds, f.seconds > 0 ? double(f.payload_bytes) / f.seconds : 0.0, f.snapshots, f.ignored});
}

void PeerSession::Impl::onConnectingEvent(PeerConnecting& c, const net::LinkEvent& e) {
  using K = net::LinkEvent::Kind;
  if (ctx.onSpectatorEvent(e)) return;
  const auto end = [&](std::string end_name, std::string reason) {
    ctx.sum.end = std::move(end_name);
    ctx.sum.reason = std::move(reason);
    ctx.event(SessionEvent::Kind::Message, ctx.sum.reason);
    c.ended = true;
  };
  switch (e.kind) {
    case K::Log: ctx.event(SessionEvent::Kind::Message, e.text); break;
    case K::Started: {
      const PeerConnecting waiting = c;           // NOLINT(performance-unnecessary-copy-initialization): the emplace destroys c
      stage.emplace<PeerMatch>(ctx, e, waiting);  // `c` is gone from here on
      break;
    }
    case K::Received: break;  // nothing is played yet
    case K::Refused: end("refused", "refused by the host: " + e.text); break;
    case K::Failed: end("failed", e.text); break;
    case K::Lost: end(recordEndName(RecordEnd::PeerLost), e.text); break;
    case K::ProtocolError: end(recordEndName(RecordEnd::ProtocolError), e.text); break;
    default: break;
  }
}

void PeerSession::Impl::update(double wall_seconds) {
  if (PeerMatch* m = match()) {
    if (m->phase() != Phase::Ended) {
      m->update(wall_seconds);
    } else {
      // The match is over but spectators may still be owed its last delayed seconds.
      for (const net::LinkEvent& e : ctx.link->service(0)) ctx.onSpectatorEvent(e);
      ctx.link->flush();
    }
    ctx.pumpSpectators(m->current().frame);
    if (m->phase() == Phase::Ended && !drain_until)
      drain_until = Clock::now() + std::chrono::milliseconds(static_cast<int>(1000 * (ctx.hub->delaySeconds() + 5)));
    return;
  }
  auto& c = std::get<PeerConnecting>(stage);
  if (c.ended) return;
  ctx.pumpSpectators(c.start.frame);
  const std::vector<net::LinkEvent> events = ctx.link->service(0);
  for (std::size_t i = 0; i < events.size(); ++i) {
    onConnectingEvent(c, events[i]);
    if (PeerMatch* m = match()) {  // the rest of this pump is the match's
      for (++i; i < events.size() && m->phase() != Phase::Ended; ++i) m->onLinkEvent(events[i]);
      if (m->phase() != Phase::Ended) m->advance(wall_seconds);
      return;
    }
    if (c.ended) return;
  }
  ctx.link->flush();
}

void PeerSession::Impl::quit(const std::string& reason) {
  if (PeerMatch* m = match()) return m->quit(reason);
  auto& c = std::get<PeerConnecting>(stage);
  if (c.ended) return;
  ctx.link->leave(net::ByeCode::Quit, reason);
  ctx.sum.end = "quit";
  ctx.sum.reason = reason;
  c.ended = true;
}

PeerSession::Phase PeerSession::Impl::phase() const {
  if (const PeerMatch* m = match()) {
    // Ended only once the spectators have the end too (or waiting for them is over).
    if (m->phase() == Phase::Ended && !ctx.hub->drained() && (!drain_until || Clock::now() < *drain_until)) return Phase::Ending;
    return m->phase();
  }
  return std::get<PeerConnecting>(stage).ended ? Phase::Ended : Phase::Connecting;
}

PeerSession::PeerSession(const Model& model, const PeerSessionConfig& config) : impl_(std::make_unique<Impl>(model, config)) {}

PeerSession::~PeerSession() {
  // A destructor must not throw (that ends the program): leaving is best effort here, and a
  // failure to write the record or to send the goodbye is only reported.
  try {
    Impl& s = *impl_;
    s.quit("the player left");
    // Give the goodbye a moment to leave before the transport closes.
    const auto until = Clock::now() + 200ms;
    while (!s.ctx.link->closed() && Clock::now() < until) s.ctx.link->service(5);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kumite: leaving the match: %s\n", e.what());
  }
}

void PeerSession::update(double wall_seconds) { impl_->update(wall_seconds); }
std::vector<SessionEvent> PeerSession::pollEvents() { return std::exchange(impl_->ctx.events, {}); }
const Model& PeerSession::model() const { return impl_->ctx.model; }

const MatchState& PeerSession::current() const {
  if (const PeerMatch* m = impl_->match()) return m->current();
  return std::get<PeerConnecting>(impl_->stage).start;
}

const MatchState& PeerSession::previous() const {
  if (const PeerMatch* m = impl_->match()) return m->previous();
  return std::get<PeerConnecting>(impl_->stage).start;
}

double PeerSession::blend() const {
  const PeerMatch* m = impl_->match();
  return m ? m->blend() : 0.0;
}

int PeerSession::localFighter() const { return impl_->ctx.me; }

std::array<FighterTasks, 2> PeerSession::tasks() const {
  if (const PeerMatch* m = impl_->match()) return m->tasks();
  std::array<FighterTasks, 2> t{};
  if (impl_->ctx.config.ai_level == 0) t[static_cast<std::size_t>(impl_->ctx.me)] = std::get<PeerConnecting>(impl_->stage).tasks;
  return t;
}

SessionStatus PeerSession::status() const {
  if (const PeerMatch* m = impl_->match()) return m->status();
  return std::get<PeerConnecting>(impl_->stage).status;
}

void PeerSession::setTask(int hand, const Task& task) {
  if (PeerMatch* m = impl_->match()) return m->setTask(hand, task);
  if (hand < 0 || hand > 1 || impl_->ctx.config.ai_level > 0) return;
  std::get<PeerConnecting>(impl_->stage).tasks[static_cast<std::size_t>(hand)] = task;
}

void PeerSession::setRail(double fraction) {
  if (std::isnan(fraction)) fraction = 0;
  fraction = std::clamp(fraction, -1.0, 1.0);
  if (PeerMatch* m = impl_->match()) return m->setRail(fraction);
  std::get<PeerConnecting>(impl_->stage).body.rail = fraction;
}

void PeerSession::setCrouch(double fraction) {
  if (std::isnan(fraction)) fraction = 0;
  fraction = std::clamp(fraction, -1.0, 1.0);
  if (PeerMatch* m = impl_->match()) return m->setCrouch(fraction);
  std::get<PeerConnecting>(impl_->stage).body.crouch = fraction;
}

void PeerSession::setPaused(bool p) {
  if (PeerMatch* m = impl_->match()) m->setPaused(p);
}

bool PeerSession::paused() const {
  const PeerMatch* m = impl_->match();
  return m && m->paused();
}

void PeerSession::setGameSpeed(double speed) {
  if (PeerMatch* m = impl_->match()) m->setGameSpeed(speed);
}

double PeerSession::gameSpeed() const {
  const PeerMatch* m = impl_->match();
  return m ? m->speedNow() : impl_->ctx.config.game_speed;
}

void PeerSession::restart() {
  impl_->ctx.event(SessionEvent::Kind::Message, "a network match cannot be restarted", current().frame);
}
PeerSession::Phase PeerSession::phase() const { return impl_->phase(); }
void PeerSession::quit(const std::string& reason) { impl_->quit(reason); }
std::uint16_t PeerSession::listeningPort() const { return impl_->ctx.link->port(); }

PeerSummary PeerSession::summary() const {
  if (PeerMatch* m = impl_->match()) m->refreshSummary();
  impl_->ctx.fillSpectatorSummary();
  return impl_->ctx.sum;
}

}  // namespace kumite
