#pragma once
// The inside of PeerSession, in its two phases. While connecting there is only the link and
// the start state to show (PeerConnecting); once the handshake is done the match phase
// (PeerMatch) is built whole from its outcome: the lockstep channel, the hash checks, the
// control schedule, the input delay and the planner all exist from its first line, so none
// of them is an optional standing for "not connected yet". PeerSession's public methods
// delegate to whichever phase is current.
//
// Files: peer_session.cpp (the phases and the public methods), peer_match.cpp (the pump,
// planning, stepping, the opponent's messages), peer_sync.cpp (hash checks, desync repair,
// the ending and the match record). Everything here runs on the caller's thread; only
// PeerPlanner has a thread of its own.

#include <algorithm>
#include <chrono>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <variant>
#include <vector>

#include "game/hash_checks.h"
#include "game/match_record.h"
#include "game/peer_link.h"
#include "game/peer_planner.h"
#include "game/record_file.h"
#include "game/spectator_hub.h"
#include "kumite/game/peer_session.h"
#include "net/channel.h"

namespace kumite {

using PeerClock = std::chrono::steady_clock;

/// Milliseconds since `t`.
inline double msSince(PeerClock::time_point t) { return std::chrono::duration<double, std::milli>(PeerClock::now() - t).count(); }

/// Generations a frame's plan gets: --generations, else the AI level's, else the paper's.
inline int planGenerations(const Model& m, const PeerSessionConfig& c) {
  if (c.generations > 0) return c.generations;
  if (c.ai_level > 0) return m.ai[static_cast<std::size_t>(std::clamp(c.ai_level, 1, 3) - 1)].generations;
  return m.paper.n_cmaes_updates;
}

/// What both phases share: the settings, the connection and what the caller is told.
struct PeerContext {
  const Model& model;
  PeerSessionConfig config;
  const int me;  // 0 host, 1 joiner
  std::unique_ptr<net::PeerLink> link;
  std::vector<SessionEvent> events;
  PeerSummary sum;
  double plan_ms = 0;                 // the warm-up plan's time, then the match's smoothed figure
  std::unique_ptr<SpectatorHub> hub;  // the host's spectators (a joiner never has any)
  const PeerClock::time_point born = PeerClock::now();

  PeerContext(const Model& m, const PeerSessionConfig& c) : model(m), config(c), me(c.host ? 0 : 1) {}
  /// Seconds since the session began (the spectator hub's clock).
  double nowS() const { return std::chrono::duration<double>(PeerClock::now() - born).count(); }
  /// Hands a spectator's link event to the hub; false for any other event.
  bool onSpectatorEvent(const net::LinkEvent& e);
  /// Lets the hub release and send what is due; its lines become messages.
  void pumpSpectators(std::uint32_t frame);
  /// The hub's figures in the summary.
  void fillSpectatorSummary();
  /// Wall time of a frame at `speed`, ms.
  double frameMs(double speed) const { return 1000.0 * model.paper.dt / std::max(0.01, speed); }
  /// Queues an event for pollEvents().
  void event(SessionEvent::Kind kind, std::string text, std::uint32_t frame = 0);
};

/// The connecting phase: the handshake is under way.
struct PeerConnecting {
  MatchState start;      // shown while waiting
  FighterTasks tasks{};  // what the player set meanwhile, handed to the match
  BodyCommand body;      // the rail and crouch commands set meanwhile
  bool ended = false;    // refused, unreachable or quit before the match began
  SessionStatus status;
};

/// The match phase: from the handshake's Started event to the end.
class PeerMatch {
 public:
  /// States kept for late hash requests, snapshots and the rollback to an agreed end.
  static constexpr std::size_t kRecentStates = 256;

  /// Starts the match the handshake `started` agreed on; `waiting` is what the player set
  /// while connecting.
  PeerMatch(PeerContext& ctx, const net::LinkEvent& started, const PeerConnecting& waiting);

  /// One pump: services the link, then everything else due.
  void update(double wall_seconds);
  /// Handles one event of the link.
  void onLinkEvent(const net::LinkEvent& e);
  /// The part of a pump after the link's events: plans, the clock, resends, the ending.
  void advance(double wall_seconds);
  void quit(const std::string& reason);
  void setTask(int hand, const Task& task);
  void setRail(double fraction);
  void setCrouch(double fraction);
  void setPaused(bool paused);
  void setGameSpeed(double speed);

  PeerSession::Phase phase() const { return phase_; }
  const MatchState& current() const { return cur_; }
  const MatchState& previous() const { return prev_; }
  double blend() const { return std::clamp(accum_ / ctx_.model.paper.dt, 0.0, 1.0); }
  std::array<FighterTasks, 2> tasks() const;
  const SessionStatus& status() const { return status_; }
  bool paused() const { return schedule_.at(cur_.frame).paused; }
  double speedNow() const { return schedule_.at(cur_.frame).game_speed; }
  /// Brings the running figures into ctx.sum (already final once the match ended).
  void refreshSummary();

 private:
  std::uint32_t hashInterval() const { return std::max<std::uint16_t>(1, welcome_.hash_interval); }
  void message(std::string text) { ctx_.event(SessionEvent::Kind::Message, std::move(text), cur_.frame); }
  net::Send sender();

  // peer_match.cpp
  const MatchState* stateAt(std::uint32_t frame) const;
  void remember(const MatchState& s);
  void keepInRecord(const MatchState& s);
  void publishInputs();
  void takePlans();
  void takeFinished();
  FighterTasks opponentTasks() const;
  void advanceClock(double wall_seconds);
  void endStall();
  bool stepOne();
  void perturb();
  void onActions(const net::Actions& a);
  void onControl(const net::Control& c);
  void onMessage(const net::Message& m);
  /// Both players' tasks of a finished frame, as the HUD bytes sent with it say.
  std::array<FighterTasks, 2> hudTasksOf(const net::FinishedFrame& f) const;
  void protocolError(const std::string& reason);
  void refreshStatus();

  // peer_sync.cpp
  void hashFrame(const MatchState& s);
  void sendHash(std::uint32_t frame, std::uint64_t h);
  void judge();
  void onDesync(const net::HashEvent& ev);
  void logDesync(std::uint32_t frame, const std::string& text);
  void dumpState(const MatchState& s, const std::string& whose);
  void sendSnapshot(std::uint32_t frame);
  void recordCorrection(std::uint32_t frame, const std::string& how);
  void onHostCorrected(const net::HashEvent& ev);
  void onStateHash(const net::StateHash& h);
  void onSnapshot(const net::Snapshot& snap);
  void onBye(const net::Bye& b);
  void beginEnding(RecordEnd kind, const std::string& reason);
  void keepEndingAlive();
  void maybeConclude();
  void finish(RecordEnd kind, const std::string& reason, bool agreed, SessionEvent::Kind event_kind);
  void fillSummary();
  void saveRecord();

  PeerContext& ctx_;
  const PeerSessionConfig& config_;
  const Model& model_;
  const int me_;
  const TaskLifecycle lifecycle_;
  net::PeerLink& link_;
  PeerSession::Phase phase_ = PeerSession::Phase::Playing;

  const net::Welcome welcome_;
  std::array<std::string, 2> names_;
  const std::uint64_t seed_;
  World world_;
  MatchState cur_, prev_;
  std::deque<MatchState> recent_;
  net::PlayerChannel channel_;
  std::vector<net::FinishedFrame> finished_;  // every finished frame, frame 0 first
  net::HashChecks hashes_;
  net::ControlSchedule schedule_;
  net::InputDelay delay_;
  std::unique_ptr<net::PeerPlanner> planner_;
  FighterTasks tasks_{}, planned_tasks_{};
  BodyCommand body_;
  double accum_ = 0;
  bool inputs_dirty_ = true, perturbed_ = false;
  PeerClock::time_point started_at_, last_rate_;
  net::TransportTotals totals_at_start_, totals_at_rate_;
  std::optional<PeerClock::time_point> stall_since_;
  double plan_dev_ms_ = 0;  // mean deviation of the smoothed planning time (ctx.plan_ms)
  std::set<std::uint32_t> hash_requests_, sent_hashes_;
  std::vector<MatchRecord::Desync> desyncs_;
  std::map<std::uint32_t, MatchState> keyframes_;  // with --record: the states the record's keyframes and corrections hold
  std::optional<std::uint32_t> open_frame_;
  PeerClock::time_point open_since_;
  double correction_ms_sum_ = 0, correction_frames_sum_ = 0;
  SessionStatus status_;
  PlannerStats planner_stats_;

  // The ending.
  std::optional<std::uint32_t> end_frame_;
  RecordEnd end_kind_ = RecordEnd::MatchOver;
  PeerClock::time_point ending_deadline_, linger_until_;
  bool leaving_ = false, record_saved_ = false;
};

struct PeerSession::Impl {
  PeerContext ctx;
  std::variant<PeerConnecting, PeerMatch> stage;
  std::optional<PeerClock::time_point> drain_until;  // after the match: how long spectators are waited for

  Impl(const Model& m, const PeerSessionConfig& c);
  void update(double wall_seconds);
  void quit(const std::string& reason);
  PeerSession::Phase phase() const;
  /// The match, once the handshake is done.
  PeerMatch* match() { return std::get_if<PeerMatch>(&stage); }
  const PeerMatch* match() const { return std::get_if<PeerMatch>(&stage); }

 private:
  void onConnectingEvent(PeerConnecting& c, const net::LinkEvent& e);
};

}  // namespace kumite
