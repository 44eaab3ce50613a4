// PeerSession: the lockstep loop of one peer. The caller's thread (update()) owns the link,
// the authoritative World and all bookkeeping; the planning thread (PeerPlanner) plans this
// peer's fighter ahead of it. Per update(): service the link (handshake, opponent's actions,
// acks, hashes, snapshots, control, goodbyes), take finished plans and send them, step at
// most one frame when the clock and both actions allow, then repeat unacknowledged actions
// and acks as they fall due. Hash checks, desync repair and the ending are in peer_sync.cpp.

#include "kumite/game/peer_session.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include "game/peer_session_impl.h"

namespace kumite {
namespace {

using Clock = PeerClock;
using namespace std::chrono_literals;

constexpr std::size_t kActionsBudgetBytes = 1200;  // an Actions packet stays under ENet's ~1400-byte MTU
constexpr double kMinResendMs = 20;                // repeat unacknowledged actions at most this often
constexpr std::uint32_t kMaxFramesAhead = 128;     // an opponent's action further ahead is a protocol error
constexpr double kPerturbation = 1e-6;             // rad/s, --debug-perturb's ε

// Generations a frame's plan gets: --generations, else the AI level's, else the paper's.
int generationsFor(const Model& m, const PeerSessionConfig& c) {
  if (c.generations > 0) return c.generations;
  if (c.ai_level > 0) return m.ai[static_cast<std::size_t>(std::clamp(c.ai_level, 1, 3) - 1)].generations;
  return m.paper.n_cmaes_updates;
}

// One throwaway planning frame, timed: the first input delay must cover planning as well as
// the round trip, or the first second of the match stalls while the delay catches up.
double warmUpPlanMs(const Model& m, const PeerSessionConfig& c, int fighter, double wall_cap_ms) {
  ThreadPool pool(c.threads);
  Planner planner(m, fighter, pool, 1);
  PlanBudget budget;
  budget.generations = generationsFor(m, c);
  budget.wall_cap_ms = wall_cap_ms;
  return planner.plan(initialState(m, c.host ? c.start_distance : 0), FighterTasks{}, 0, {}, budget).ms;
}

}  // namespace

PeerSession::Impl::Impl(const Model& m, const PeerSessionConfig& c)
    : model(m),
      config(c),
      me(c.host ? 0 : 1),
      lifecycle(m),
      world(m) {
  cur = initialState(model, c.host ? c.start_distance : 0);
  prev = cur;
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
  lc.frame_ms = frameMs(lc.welcome.game_speed);
  plan_ms = warmUpPlanMs(m, c, me, 0.7 * lc.frame_ms);
  lc.plan_ms = plan_ms;
  lc.timeout_ms = c.timeout_ms;
  link = std::make_unique<net::PeerLink>(lc);
  names[static_cast<std::size_t>(me)] = c.name;
  status.waiting = true;
  if (c.host) message("waiting for a joiner on UDP port " + std::to_string(link->port()));
  else message("connecting to " + lc.join.text());
}

void PeerSession::Impl::event(SessionEvent::Kind kind, std::string text, std::uint32_t frame) {
  SessionEvent e;
  e.kind = kind;
  e.frame = frame;
  e.text = std::move(text);
  events.push_back(std::move(e));
}

const MatchState* PeerSession::Impl::stateAt(std::uint32_t frame) const {
  for (auto it = recent.rbegin(); it != recent.rend(); ++it)
    if (it->frame == frame) return &*it;
  return nullptr;
}

void PeerSession::Impl::remember(const MatchState& s) {
  while (!recent.empty() && recent.back().frame >= s.frame) recent.pop_back();  // a replay rewrites history
  recent.push_back(s);
  while (recent.size() > kRecentStates) recent.pop_front();
}

void PeerSession::Impl::start(const net::LinkEvent& e) {
  welcome = e.welcome;
  names[static_cast<std::size_t>(1 - me)] = e.hello.name;
  sum.opponent_name = e.hello.name;
  sum.opponent_address = link->opponentAddress();
  seed = config.host ? config.seed : welcome.seed;
  cur = initialState(model, welcome.start_distance);
  prev = cur;
  world.load(cur);
  recent = {cur};
  const std::uint32_t d0 = welcome.input_delay;
  own.emplace(net::Prefill{d0, cur.fighters[static_cast<std::size_t>(me)].action});
  opp.emplace(net::Prefill{d0, cur.fighters[static_cast<std::size_t>(1 - me)].action});
  out.emplace(d0);
  hashes.emplace(config.host);
  schedule.emplace(welcome.game_speed, welcome.paused);
  // The joiner's own delay starts where its own figures put it, never below the common start.
  const net::RttEstimator& rtt = link->rtt();
  const int own_start = std::max(int(d0), net::neededDelay({rtt.smoothed(), rtt.deviation(), plan_ms, frameMs(welcome.game_speed)}));
  delay.emplace(config.input_delay > 0 ? config.input_delay : own_start, config.input_delay > 0);
  planner = std::make_unique<net::PeerPlanner>(model, me, config.ai_level, seed, config.threads,
                                               net::Prefill{d0, cur.fighters[static_cast<std::size_t>(me)].action});
  started_at = last_rate = Clock::now();
  totals_at_start = totals_at_rate = link->totals();
  sum.started = true;
  sum.input_delay_initial = delay->frames();
  phase = Phase::Playing;
  status.waiting = false;
  message("match started: " + names[0] + " (host) against " + names[1] + ", input delay " + std::to_string(d0) +
          " frames, hash check every " + std::to_string(hashInterval()) + " frames");
  if (config.perturb_frame == 0) perturb();
  hashFrame(cur);
  inputs_dirty = true;
}

void PeerSession::Impl::publishInputs() {
  if (!planner || !inputs_dirty) return;
  inputs_dirty = false;
  net::PlanInputs in;
  in.confirmed = cur;
  in.opponent = opp->view(cur.frame);
  in.tasks = tasks;
  in.rail = rail;
  in.cap = cur.frame + static_cast<std::uint32_t>(delay->frames());
  in.budget.generations = generationsFor(model, config);
  // Network play is never reproducible run to run (packet timing decides what is known),
  // so a wall-clock cap costs nothing and keeps the planner near one frame of work.
  in.budget.wall_cap_ms = 0.7 * frameMs(speedNow());
  planner_stats.generations_budget = in.budget.generations;
  planner_stats.budget_ms = in.budget.wall_cap_ms;
  planner->publish(std::move(in));
}

void PeerSession::Impl::takePlans() {
  if (!planner) return;
  bool fresh = false;
  for (net::PlannedFrame& r : planner->take()) {
    if (own->add(r.frame) != net::ActionStream::Added::New) continue;  // cannot happen: the thread plans in order
    planned_tasks = r.tasks;
    if (r.skipped) {
      ++sum.skips;
    } else {
      ++sum.plans;
      plan_dev_ms += (std::abs(r.ms - plan_ms) - plan_dev_ms) / 4;
      plan_ms += (r.ms - plan_ms) / 8;
      sum.plan_ms_mean += (r.ms - sum.plan_ms_mean) / sum.plans;
      planner_stats.last_ms = r.ms;
      planner_stats.generations = r.stats.generations;
    }
    out->push(std::move(r.frame));
    fresh = true;
  }
  if (fresh) sendActions();
}

void PeerSession::Impl::sendActions() {
  if (const auto packet = out->packet(kActionsBudgetBytes)) link->send(*packet);
  last_send = Clock::now();
}

FighterTasks PeerSession::Impl::opponentTasks() const {
  FighterTasks t{};
  if (opp && opp->newest())
    for (std::size_t h = 0; h < 2; ++h) t[h] = opp->newest()->tasks[h].toTask();
  return t;
}

void PeerSession::Impl::advanceClock(double wall_seconds) {
  const net::Control ctl = schedule->at(cur.frame);
  if (ctl.paused) {
    accum = 0;
    endStall();
    return;
  }
  const double dt = model.paper.dt;
  accum += std::max(0.0, wall_seconds) * ctl.game_speed;
  if (accum < dt) return;
  if (!stepOne()) {
    // Hold the frame (counted once per wait) until both actions are here.
    accum = dt;
    if (!stall_since) {
      stall_since = Clock::now();
      ++sum.stalls;
    }
    status.waiting = true;
    return;
  }
  endStall();
  accum = std::min(accum - dt, dt);  // never more than one frame ahead of the clock
}

void PeerSession::Impl::endStall() {
  if (stall_since) sum.stall_ms += msSince(*stall_since);
  stall_since.reset();
  status.waiting = false;
}

bool PeerSession::Impl::stepOne() {
  const std::uint32_t f = cur.frame;
  if (!own->has(f) || !opp->has(f)) return false;
  const Action& a0 = me == 0 ? own->at(f) : opp->at(f);
  const Action& a1 = me == 0 ? opp->at(f) : own->at(f);
  const FrameEvents ev = world.step(a0, a1);
  prev = cur;
  cur = world.save();
  if (config.perturb_frame >= 0 && cur.frame == static_cast<std::uint64_t>(config.perturb_frame)) perturb();
  remember(cur);
  for (const Hit& h : ev.hits) events.push_back(SessionEvent::ofHit(h));
  hashFrame(cur);
  lifecycle.expire(tasks, cur.fighters[static_cast<std::size_t>(me)], own->next());
  const net::RttEstimator& rtt = link->rtt();
  const int needed = net::neededDelay({rtt.smoothed(), rtt.deviation(), plan_ms + plan_dev_ms, frameMs(speedNow())});
  delay->update(needed, std::chrono::duration<double>(Clock::now() - started_at).count());
  inputs_dirty = true;
  if (cur.result != MatchResult::Running) beginEnding(RecordEnd::MatchOver, "the match is over");
  else if (config.stop_frame > 0 && cur.frame >= config.stop_frame)
    beginEnding(RecordEnd::FrameLimit, "stopped after frame " + std::to_string(cur.frame));
  return true;
}

void PeerSession::Impl::perturb() {
  if (perturbed) return;
  perturbed = true;
  cur.fighters[0].joint_vel[0] += kPerturbation;
  world.load(cur);
  message("debug: added " + std::to_string(kPerturbation) + " rad/s to fighter 0's first joint velocity at frame " +
          std::to_string(cur.frame));
}

void PeerSession::Impl::onActions(const net::Actions& a) {
  bool fresh = false;
  for (const net::FrameAction& f : a.frames) {
    if (f.frame > cur.frame + kMaxFramesAhead)
      return protocolError("the opponent sent an action for frame " + std::to_string(f.frame) + ", far ahead of frame " +
                           std::to_string(cur.frame));
    const auto added = opp->add(f);
    if (added == net::ActionStream::Added::Conflict)
      return protocolError("the opponent changed its action for frame " + std::to_string(f.frame));
    fresh |= added == net::ActionStream::Added::New;
  }
  ack_due = true;
  inputs_dirty |= fresh;
  if (fresh) keepEndingAlive();
}

void PeerSession::Impl::onControl(const net::Control& c) {
  if (config.host) return message("ignored a game-speed change from the joiner (the host decides)");
  const net::Control before = schedule->latest();
  schedule->add(c);
  if (c.paused != before.paused) message(c.paused ? "the host pauses the match" : "the host resumes the match");
  else message("the host sets the game speed to " + std::to_string(c.game_speed).substr(0, 4));
  inputs_dirty = true;
}

void PeerSession::Impl::onLinkEvent(const net::LinkEvent& e) {
  using K = net::LinkEvent::Kind;
  switch (e.kind) {
    case K::Log: message(e.text); break;
    case K::Started: start(e); break;
    case K::Received: onMessage(e.message); break;
    case K::Refused:
      sum.end = "refused";
      sum.reason = "refused by the host: " + e.text;
      message(sum.reason);
      phase = Phase::Ended;
      break;
    case K::Failed:
      sum.end = "failed";
      sum.reason = e.text;
      message(e.text);
      phase = Phase::Ended;
      break;
    case K::Lost: finish(RecordEnd::PeerLost, e.text, false, SessionEvent::Kind::PeerLost); break;
    case K::ProtocolError: finish(RecordEnd::ProtocolError, e.text, false, SessionEvent::Kind::PeerLost); break;
  }
}

void PeerSession::Impl::onMessage(const net::Message& m) {
  if (phase != Phase::Playing && phase != Phase::Ending) return;
  if (const auto* a = std::get_if<net::Actions>(&m)) onActions(*a);
  else if (const auto* ack = std::get_if<net::Ack>(&m)) {
    if (ack->frame < own->next()) out->ack(ack->frame);
  } else if (const auto* h = std::get_if<net::StateHash>(&m)) onStateHash(*h);
  else if (const auto* s = std::get_if<net::Snapshot>(&m)) onSnapshot(*s);
  else if (const auto* c = std::get_if<net::Control>(&m)) onControl(*c);
  else if (const auto* b = std::get_if<net::Bye>(&m)) onBye(*b);
}

void PeerSession::Impl::protocolError(const std::string& reason) {
  link->leave(net::ByeCode::ProtocolError, reason);
  finish(RecordEnd::ProtocolError, reason, false, SessionEvent::Kind::PeerLost);
}

void PeerSession::Impl::update(double wall_seconds) {
  if (phase == Phase::Ended) return;
  for (const net::LinkEvent& e : link->service(0)) {
    onLinkEvent(e);
    if (phase == Phase::Ended) return;
  }
  if (leaving) {
    if (link->closed() || Clock::now() >= linger_until) phase = Phase::Ended;
    link->flush();
    return;
  }
  if (phase == Phase::Connecting) return link->flush();
  takePlans();
  if (phase == Phase::Playing) advanceClock(wall_seconds);
  if (phase == Phase::Ending && Clock::now() >= ending_deadline) {
    link->leave(net::ByeCode::MatchOver, sum.reason);
    finish(end_kind, sum.reason + " (the opponent never confirmed the final state)", false, SessionEvent::Kind::MatchOver);
    return;
  }
  if (leaving) return;
  // A new action goes out every frame with the backlog in it; only a frame without one
  // (a stall, a pause, the end) needs a repeat of its own.
  if (out->size() > 0 && msSince(last_send) >= std::max(kMinResendMs, frameMs(speedNow()))) sendActions();
  if (ack_due && opp->next() > 0) {
    link->send(net::Ack{opp->next() - 1});
    ack_due = false;
  }
  publishInputs();
  refreshStatus();
  link->flush();
}

void PeerSession::Impl::refreshStatus() {
  const auto now = Clock::now();
  if (now - last_rate >= 1s) {
    const auto t = link->totals();
    const double s = std::chrono::duration<double>(now - last_rate).count();
    status.bytes_in_per_s = double(t.bytes_in - totals_at_rate.bytes_in) / s;
    status.bytes_out_per_s = double(t.bytes_out - totals_at_rate.bytes_out) / s;
    totals_at_rate = t;
    last_rate = now;
  }
  status.stalls = sum.stalls;
  status.rtt_ms = link->rtt().smoothed();
  status.input_delay = delay->frames();
  status.desyncs = hashes->detected();
  status.planner = planner_stats;
}

void PeerSession::Impl::quit(const std::string& reason) {
  if (leaving || phase == Phase::Ended) return;
  link->leave(net::ByeCode::Quit, reason);
  if (phase == Phase::Connecting) {
    sum.end = "quit";
    sum.reason = reason;
    phase = Phase::Ended;
    return;
  }
  finish(RecordEnd::Quit, reason, false, SessionEvent::Kind::Message);
}

PeerSession::PeerSession(const Model& model, const PeerSessionConfig& config) : impl_(std::make_unique<Impl>(model, config)) {}

PeerSession::~PeerSession() {
  Impl& s = *impl_;
  s.quit("the player left");
  // Give the goodbye a moment to leave before the transport closes.
  const auto until = Clock::now() + 200ms;
  while (!s.link->closed() && Clock::now() < until) s.link->service(5);
}

void PeerSession::update(double wall_seconds) { impl_->update(wall_seconds); }
std::vector<SessionEvent> PeerSession::pollEvents() { return std::exchange(impl_->events, {}); }
const Model& PeerSession::model() const { return impl_->model; }
const MatchState& PeerSession::current() const { return impl_->cur; }
const MatchState& PeerSession::previous() const { return impl_->prev; }
double PeerSession::blend() const { return std::clamp(impl_->accum / impl_->model.paper.dt, 0.0, 1.0); }
int PeerSession::localFighter() const { return impl_->me; }

std::array<FighterTasks, 2> PeerSession::tasks() const {
  const Impl& s = *impl_;
  std::array<FighterTasks, 2> t{};
  t[static_cast<std::size_t>(s.me)] = s.config.ai_level > 0 ? s.planned_tasks : s.tasks;
  t[static_cast<std::size_t>(1 - s.me)] = s.opponentTasks();
  return t;
}

SessionStatus PeerSession::status() const { return impl_->status; }

void PeerSession::setTask(int hand, const Task& task) {
  Impl& s = *impl_;
  if (hand < 0 || hand > 1 || s.config.ai_level > 0) return;
  // The session stamps the start: the task can first shape the frame the planner takes up
  // next, so its τ_MaxTask starts there.
  s.tasks[static_cast<std::size_t>(hand)] = TaskLifecycle::given(task, s.own ? s.own->next() : s.cur.frame);
  s.inputs_dirty = true;
}

void PeerSession::setRail(double fraction) {
  Impl& s = *impl_;
  if (std::isnan(fraction)) fraction = 0;
  s.rail = std::clamp(fraction, -1.0, 1.0);
  s.inputs_dirty = true;
}

void PeerSession::setPaused(bool p) {
  Impl& s = *impl_;
  if (!s.schedule || s.phase != Phase::Playing) return;
  if (!s.config.host) return s.message("the host pauses and resumes the match");
  net::Control c = s.schedule->at(s.cur.frame);
  if (c.paused == p) return;
  // A pause is announced for a frame the joiner cannot have stepped yet (it lacks our action
  // for it); a resume takes effect at once, where both stand still.
  c.frame = p ? std::max(s.cur.frame + static_cast<std::uint32_t>(s.delay->frames()) + 1, s.own->next()) : s.cur.frame;
  c.paused = p;
  s.schedule->add(c);
  s.link->send(c);
}

bool PeerSession::paused() const { return impl_->schedule && impl_->schedule->at(impl_->cur.frame).paused; }

void PeerSession::setGameSpeed(double speed) {
  Impl& s = *impl_;
  if (!s.schedule || s.phase != Phase::Playing || std::isnan(speed)) return;
  if (!s.config.host) return s.message("the host sets the game speed");
  net::Control c;
  c.frame = std::max(s.cur.frame + static_cast<std::uint32_t>(s.delay->frames()) + 1, s.own->next());
  c.game_speed = static_cast<float>(std::clamp(speed, 0.12, 1.0));
  c.paused = s.schedule->at(c.frame).paused;
  s.schedule->add(c);
  s.link->send(c);
  s.inputs_dirty = true;
}

double PeerSession::gameSpeed() const { return impl_->speedNow(); }
void PeerSession::restart() { impl_->message("a network match cannot be restarted"); }
PeerSession::Phase PeerSession::phase() const { return impl_->phase; }
void PeerSession::quit(const std::string& reason) { impl_->quit(reason); }
std::uint16_t PeerSession::listeningPort() const { return impl_->link->port(); }

PeerSummary PeerSession::summary() const {
  Impl& s = *impl_;
  if (!s.leaving && s.phase != Phase::Ended && s.own) s.fillSummary();
  return s.sum;
}

}  // namespace kumite
