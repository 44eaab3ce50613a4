// PeerMatch: the lockstep loop of one peer once the handshake is done. The caller's thread
// (update()) owns the link, the authoritative World and all bookkeeping; the planning thread
// (PeerPlanner) plans this peer's fighter ahead of it. Per update(): service the link (the
// opponent's actions, acks, hashes, snapshots, control, goodbyes), take finished plans and
// queue them on the channel, step at most one frame when the clock and both actions allow,
// then let the channel repeat unacknowledged actions and acknowledge as they fall due. Hash
// checks, desync repair and the ending are in peer_sync.cpp.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <utility>

#include "game/hud_tasks.h"
#include "game/peer_session_impl.h"

namespace kumite {
namespace {

using Clock = PeerClock;
using namespace std::chrono_literals;

constexpr double kMinResendMs = 20;     // repeat unacknowledged actions at most this often
constexpr double kPerturbation = 1e-6;  // rad/s, --debug-perturb's ε

net::ChannelConfig channelConfig(int me, const net::Welcome& w, const MatchState& start) {
  net::ChannelConfig c;
  c.local_fighter = me;
  c.prefill_frames = w.input_delay;
  c.prefill = {start.fighters[0].action, start.fighters[1].action};
  return c;
}

double nowMs() { return std::chrono::duration<double, std::milli>(Clock::now().time_since_epoch()).count(); }

}  // namespace

PeerMatch::PeerMatch(PeerContext& ctx, const net::LinkEvent& started, const PeerConnecting& waiting)
    : ctx_(ctx),
      config_(ctx.config),
      model_(ctx.model),
      me_(ctx.me),
      lifecycle_(ctx.model),
      link_(*ctx.link),
      welcome_(started.welcome),
      seed_(ctx.config.host ? ctx.config.seed : started.welcome.seed),
      world_(ctx.model),
      cur_(initialState(ctx.model, started.welcome.start_distance)),
      prev_(cur_),
      recent_{cur_},
      channel_(sender(), channelConfig(ctx.me, started.welcome, cur_)),
      hashes_(ctx.config.host),
      schedule_(started.welcome.game_speed, started.welcome.paused),
      // The joiner's own delay starts where its own figures put it, never below the common start.
      delay_(config_.input_delay > 0 ? config_.input_delay
                                     : std::max(int(started.welcome.input_delay),
                                                net::neededDelay({ctx.link->rtt().smoothed(), ctx.link->rtt().deviation(),
                                                                  ctx.plan_ms, ctx.frameMs(started.welcome.game_speed)})),
             config_.input_delay > 0),
      tasks_(waiting.tasks),
      body_(waiting.body) {
  const std::uint32_t d0 = welcome_.input_delay;
  names_[static_cast<std::size_t>(me_)] = config_.name;
  names_[static_cast<std::size_t>(1 - me_)] = started.hello.name;
  ctx_.sum.opponent_name = started.hello.name;
  ctx_.sum.opponent_address = link_.opponentAddress();
  world_.load(cur_);
  planner_ = std::make_unique<net::PeerPlanner>(model_, me_, config_.ai_level, seed_, config_.threads,
                                                net::Prefill{d0, cur_.fighters[static_cast<std::size_t>(me_)].action});
  started_at_ = last_rate_ = Clock::now();
  totals_at_start_ = totals_at_rate_ = link_.totals();
  ctx_.sum.started = true;
  ctx_.sum.input_delay_initial = delay_.frames();
  message("match started: " + names_[0] + " (host) against " + names_[1] + ", input delay " + std::to_string(d0) +
          " frames, hash check every " + std::to_string(hashInterval()) + " frames");
  perturb();
  StreamHeader header;
  header.program_version = "kumite";
  header.model_hash = model_.hash();
  header.seed = seed_;
  header.start_distance = welcome_.start_distance;
  header.names = names_;
  header.hash_interval = welcome_.hash_interval;
  header.input_delay = welcome_.input_delay;
  header.game_speed = welcome_.game_speed;
  header.paused = welcome_.paused;
  ctx_.hub->start(header, cur_, ctx_.nowS());
  takeFinished();
  hashFrame(cur_);
}

net::Send PeerMatch::sender() {
  return [this](const net::Message& m) { return link_.send(m); };
}

const MatchState* PeerMatch::stateAt(std::uint32_t frame) const {
  for (auto it = recent_.rbegin(); it != recent_.rend(); ++it)
    if (it->frame == frame) return &*it;
  return nullptr;
}

void PeerMatch::remember(const MatchState& s) {
  while (!recent_.empty() && recent_.back().frame >= s.frame) recent_.pop_back();  // a replay rewrites history
  recent_.push_back(s);
  while (recent_.size() > kRecentStates) recent_.pop_front();
  if (s.frame % kRecordKeyframeInterval == 0) keepInRecord(s);
}

// The record's snapshots: the keyframes, and the host's state of every correction, so that a
// re-simulation follows the match through its desyncs as the joiner did.
void PeerMatch::keepInRecord(const MatchState& s) {
  if (!config_.record_path.empty() || !config_.replay_folder.empty()) keyframes_[s.frame] = s;
}

void PeerMatch::publishInputs() {
  if (!inputs_dirty_) return;
  inputs_dirty_ = false;
  net::PlanInputs in;
  in.confirmed = cur_;
  in.opponent = channel_.remote().view(cur_.frame);
  in.tasks = tasks_;
  in.body = body_;
  in.cap = cur_.frame + static_cast<std::uint32_t>(delay_.frames());
  in.budget.generations = planGenerations(model_, config_);
  // Network play is never reproducible run to run (packet timing decides what is known),
  // so a wall-clock cap costs nothing and keeps the planner near one frame of work.
  in.budget.wall_cap_ms = 0.7 * ctx_.frameMs(speedNow());
  planner_stats_.generations_budget = in.budget.generations;
  planner_stats_.budget_ms = in.budget.wall_cap_ms;
  planner_->publish(std::move(in));
}

void PeerMatch::takePlans() {
  bool fresh = false;
  for (net::PlannedFrame& r : planner_->take()) {
    planned_tasks_ = r.tasks;
    if (r.skipped) {
      ++ctx_.sum.skips;
    } else {
      ++ctx_.sum.plans;
      plan_dev_ms_ += (std::abs(r.ms - ctx_.plan_ms) - plan_dev_ms_) / 4;
      ctx_.plan_ms += (r.ms - ctx_.plan_ms) / 8;
      ctx_.sum.plan_ms_mean += (r.ms - ctx_.sum.plan_ms_mean) / ctx_.sum.plans;
      planner_stats_.last_ms = r.ms;
      planner_stats_.generations = r.stats.generations;
    }
    channel_.push(std::move(r.frame));
    fresh = true;
  }
  if (fresh) {
    channel_.sendBacklog(nowMs());
    takeFinished();
  }
}

void PeerMatch::takeFinished() {
  for (net::FinishedFrame& f : channel_.takeFinished()) finished_.push_back(std::move(f));
}

std::array<FighterTasks, 2> PeerMatch::hudTasksOf(const net::FinishedFrame& f) const {
  std::array<FighterTasks, 2> t{};
  for (std::size_t k = 0; k < 2; ++k) {
    try {
      t[k] = decodeHudTasks(f.hud[k]);
    } catch (const DecodeError&) {
      // cannot happen: onActions refused the frame
    }
  }
  return t;
}

FighterTasks PeerMatch::opponentTasks() const {
  const auto& newest = channel_.remote().newest();
  if (!newest) return FighterTasks{};
  try {
    return decodeHudTasks(newest->hud);
  } catch (const DecodeError&) {
    return FighterTasks{};  // cannot happen: onActions refused the frame
  }
}

void PeerMatch::advanceClock(double wall_seconds) {
  const net::Control ctl = schedule_.at(cur_.frame);
  if (ctl.paused) {
    accum_ = 0;
    endStall();
    return;
  }
  const double dt = model_.paper.dt;
  accum_ += std::max(0.0, wall_seconds) * ctl.game_speed;
  if (accum_ < dt) return;
  if (!stepOne()) {
    // Hold the frame (counted once per wait) until both actions are here.
    accum_ = dt;
    if (!stall_since_) {
      stall_since_ = Clock::now();
      ++ctx_.sum.stalls;
    }
    status_.waiting = true;
    return;
  }
  endStall();
  accum_ = std::min(accum_ - dt, dt);  // never more than one frame ahead of the clock
}

void PeerMatch::endStall() {
  if (stall_since_) ctx_.sum.stall_ms += msSince(*stall_since_);
  stall_since_.reset();
  status_.waiting = false;
}

bool PeerMatch::stepOne() {
  const std::uint32_t f = cur_.frame;
  if (f >= finished_.size()) return false;
  const auto& a = finished_[f].actions;
  const FrameEvents ev = world_.step(a[0], a[1]);
  prev_ = cur_;
  cur_ = world_.save();
  perturb();
  remember(cur_);
  ctx_.hub->played(a, hudTasksOf(finished_[f]), cur_, ctx_.nowS());
  for (const Hit& h : ev.hits) ctx_.events.push_back(SessionEvent::ofHit(h));
  hashFrame(cur_);
  lifecycle_.expire(tasks_, cur_.fighters[static_cast<std::size_t>(me_)], channel_.local().next());
  const net::RttEstimator& rtt = link_.rtt();
  const int needed = net::neededDelay({rtt.smoothed(), rtt.deviation(), ctx_.plan_ms + plan_dev_ms_, ctx_.frameMs(speedNow())});
  delay_.update(needed, std::chrono::duration<double>(Clock::now() - started_at_).count());
  inputs_dirty_ = true;
  if (cur_.result != MatchResult::Running)
    beginEnding(RecordEnd::MatchOver, "the match is over");
  else if (config_.stop_frame > 0 && cur_.frame >= config_.stop_frame)
    beginEnding(RecordEnd::FrameLimit, "stopped after frame " + std::to_string(cur_.frame));
  return true;
}

// The debug drifts due right after this frame (--debug-perturb): the state is changed and
// reloaded, as if this peer's simulation had computed another value.
void PeerMatch::perturb() {
  bool changed = false;
  if (!perturbed_ && config_.perturb_frame >= 0 && cur_.frame == static_cast<std::uint64_t>(config_.perturb_frame)) {
    perturbed_ = true;
    cur_.fighters[0].joint_vel[0] += kPerturbation;
    message("debug: added " + std::to_string(kPerturbation) + " rad/s to fighter 0's first joint velocity at frame " +
            std::to_string(cur_.frame));
    changed = true;
  }
  for (const FieldPerturbation& p : config_.perturbations) {
    if (p.frame != static_cast<std::int64_t>(cur_.frame)) continue;
    const StateField f = perturbStateField(cur_, model_, p.key, p.eps);
    char buf[200];
    std::snprintf(buf, sizeof buf, "debug: added %g to %s at frame %u (now %.17g)", p.eps, p.key.c_str(), cur_.frame, f.value);
    message(buf);
    changed = true;
  }
  if (changed) world_.load(cur_);
}

void PeerMatch::onActions(const net::Actions& a) {
  // The HUD bytes are the game layer's to check: a bad one is a protocol error like a bad action.
  for (const net::FrameAction& f : a.frames) {
    try {
      decodeHudTasks(f.hud);
    } catch (const DecodeError& e) {
      return protocolError("the opponent sent undecodable data: frame " + std::to_string(f.frame) + ": " + e.what());
    }
  }
  const net::PlayerChannel::Intake in = channel_.receive(a, cur_.frame);
  if (!in.error.empty()) return protocolError(in.error);
  inputs_dirty_ |= in.fresh > 0;
  if (in.fresh > 0) {
    takeFinished();
    keepEndingAlive();
  }
}

void PeerMatch::onControl(const net::Control& c) {
  if (config_.host) return message("ignored a game-speed change from the joiner (the host decides)");
  const net::Control before = schedule_.latest();
  schedule_.add(c);
  if (c.paused != before.paused)
    message(c.paused ? "the host pauses the match" : "the host resumes the match");
  else
    message("the host sets the game speed to " + std::to_string(c.game_speed).substr(0, 4));
  inputs_dirty_ = true;
}

void PeerMatch::onLinkEvent(const net::LinkEvent& e) {
  using K = net::LinkEvent::Kind;
  switch (e.kind) {
    case K::Log: message(e.text); break;
    case K::Started: break;  // the handshake happens once
    case K::Received: onMessage(e.message); break;
    case K::Refused:
    case K::Failed: finish(RecordEnd::PeerLost, e.text, false, SessionEvent::Kind::PeerLost); break;
    case K::Lost: finish(RecordEnd::PeerLost, e.text, false, SessionEvent::Kind::PeerLost); break;
    case K::ProtocolError: finish(RecordEnd::ProtocolError, e.text, false, SessionEvent::Kind::PeerLost); break;
    case K::SpectatorJoined:
    case K::SpectatorMessage:
    case K::SpectatorLeft: ctx_.onSpectatorEvent(e); break;
  }
}

void PeerMatch::onMessage(const net::Message& m) {
  if (phase_ != PeerSession::Phase::Playing && phase_ != PeerSession::Phase::Ending) return;
  if (const auto* a = std::get_if<net::Actions>(&m))
    onActions(*a);
  else if (const auto* ack = std::get_if<net::Ack>(&m))
    channel_.receive(*ack);
  else if (const auto* h = std::get_if<net::StateHash>(&m))
    onStateHash(*h);
  else if (const auto* s = std::get_if<net::Snapshot>(&m))
    onSnapshot(*s);
  else if (const auto* c = std::get_if<net::Control>(&m))
    onControl(*c);
  else if (const auto* b = std::get_if<net::Bye>(&m))
    onBye(*b);
  else if (const auto* au = std::get_if<net::Audience>(&m)) {
    if (!config_.host) status_.spectators = au->spectators;
  }
}

void PeerMatch::protocolError(const std::string& reason) {
  link_.leave(net::ByeCode::ProtocolError, reason);
  finish(RecordEnd::ProtocolError, reason, false, SessionEvent::Kind::PeerLost);
}

void PeerMatch::update(double wall_seconds) {
  if (phase_ == PeerSession::Phase::Ended) return;
  for (const net::LinkEvent& e : link_.service(0)) {
    onLinkEvent(e);
    if (phase_ == PeerSession::Phase::Ended) return;
  }
  advance(wall_seconds);
}

void PeerMatch::advance(double wall_seconds) {
  if (leaving_) {
    if (link_.closed() || Clock::now() >= linger_until_) phase_ = PeerSession::Phase::Ended;
    link_.flush();
    return;
  }
  takePlans();
  if (phase_ == PeerSession::Phase::Playing) advanceClock(wall_seconds);
  if (phase_ == PeerSession::Phase::Ending && Clock::now() >= ending_deadline_) {
    link_.leave(net::ByeCode::MatchOver, ctx_.sum.reason);
    finish(end_kind_, ctx_.sum.reason + " (the opponent never confirmed the final state)", false, SessionEvent::Kind::MatchOver);
    return;
  }
  if (leaving_) return;
  channel_.pump(nowMs(), std::max(kMinResendMs, ctx_.frameMs(speedNow())));
  publishInputs();
  refreshStatus();
  link_.flush();
}

void PeerMatch::refreshStatus() {
  const auto now = Clock::now();
  if (now - last_rate_ >= 1s) {
    const auto t = link_.totals();
    const double s = std::chrono::duration<double>(now - last_rate_).count();
    status_.bytes_in_per_s = double(t.bytes_in - totals_at_rate_.bytes_in) / s;
    status_.bytes_out_per_s = double(t.bytes_out - totals_at_rate_.bytes_out) / s;
    totals_at_rate_ = t;
    last_rate_ = now;
  }
  status_.stalls = ctx_.sum.stalls;
  status_.rtt_ms = link_.rtt().smoothed();
  status_.input_delay = delay_.frames();
  status_.desyncs = hashes_.detected();
  status_.planner = planner_stats_;
  if (config_.host) status_.spectators = ctx_.hub->count();
}

void PeerMatch::quit(const std::string& reason) {
  if (leaving_ || phase_ == PeerSession::Phase::Ended) return;
  link_.leave(net::ByeCode::Quit, reason);
  finish(RecordEnd::Quit, reason, false, SessionEvent::Kind::Message);
}

std::array<FighterTasks, 2> PeerMatch::tasks() const {
  std::array<FighterTasks, 2> t{};
  t[static_cast<std::size_t>(me_)] = config_.ai_level > 0 ? planned_tasks_ : tasks_;
  t[static_cast<std::size_t>(1 - me_)] = opponentTasks();
  return t;
}

void PeerMatch::setTask(int hand, const Task& task) {
  if (hand < 0 || hand > 1 || config_.ai_level > 0) return;
  // The session stamps the start: the task can first shape the frame the planner takes up
  // next, so its τ_MaxTask starts there.
  tasks_[static_cast<std::size_t>(hand)] = TaskLifecycle::given(task, channel_.local().next());
  inputs_dirty_ = true;
}

void PeerMatch::setRail(double fraction) {
  body_.rail = fraction;
  inputs_dirty_ = true;
}

void PeerMatch::setCrouch(double fraction) {
  body_.crouch = fraction;
  inputs_dirty_ = true;
}

void PeerMatch::setPaused(bool p) {
  if (phase_ != PeerSession::Phase::Playing) return;
  if (!config_.host) return message("the host pauses and resumes the match");
  net::Control c = schedule_.at(cur_.frame);
  if (c.paused == p) return;
  // A pause is announced for a frame the joiner cannot have stepped yet (it lacks our action
  // for it); a resume takes effect at once, where both stand still.
  c.frame = p ? std::max(cur_.frame + static_cast<std::uint32_t>(delay_.frames()) + 1, channel_.local().next()) : cur_.frame;
  c.paused = p;
  schedule_.add(c);
  link_.send(c);
  ctx_.hub->control({c.frame, c.game_speed, c.paused}, ctx_.nowS());
}

void PeerMatch::setGameSpeed(double speed) {
  if (phase_ != PeerSession::Phase::Playing || std::isnan(speed)) return;
  if (!config_.host) return message("the host sets the game speed");
  net::Control c;
  c.frame = std::max(cur_.frame + static_cast<std::uint32_t>(delay_.frames()) + 1, channel_.local().next());
  c.game_speed = static_cast<float>(std::clamp(speed, 0.12, 1.0));
  c.paused = schedule_.at(c.frame).paused;
  schedule_.add(c);
  link_.send(c);
  ctx_.hub->control({c.frame, c.game_speed, c.paused}, ctx_.nowS());
  inputs_dirty_ = true;
}

void PeerMatch::refreshSummary() {
  if (!leaving_ && phase_ != PeerSession::Phase::Ended) fillSummary();
}

}  // namespace kumite
