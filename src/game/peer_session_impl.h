#pragma once
// The inside of PeerSession, shared by its two source files: peer_session.cpp (the pump, the
// handshake's outcome, planning, stepping, the opponent's messages) and peer_sync.cpp (hash
// checks, desync repair, the ending and the match record). Everything here runs on the
// caller's thread; only PeerPlanner has a thread of its own.

#include <chrono>
#include <deque>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "game/hash_checks.h"
#include "game/match_record.h"
#include "game/peer_link.h"
#include "game/peer_planner.h"
#include "kumite/game/peer_session.h"

namespace kumite {

using PeerClock = std::chrono::steady_clock;

/// Milliseconds since `t`.
inline double msSince(PeerClock::time_point t) {
  return std::chrono::duration<double, std::milli>(PeerClock::now() - t).count();
}

struct PeerSession::Impl {
  /// States kept for late hash requests, snapshots and the rollback to an agreed end.
  static constexpr std::size_t kRecentStates = 256;

  const Model& model;
  PeerSessionConfig config;
  const int me;  // 0 host, 1 joiner
  const TaskLifecycle lifecycle;
  std::unique_ptr<net::PeerLink> link;
  Phase phase = Phase::Connecting;
  std::vector<SessionEvent> events;
  PeerSummary sum;

  // The match, once the handshake is done.
  net::Welcome welcome;
  std::array<std::string, 2> names;
  std::uint64_t seed = 0;
  World world;
  MatchState cur, prev;
  std::deque<MatchState> recent;
  std::optional<net::ActionStream> own, opp;
  std::optional<net::OutQueue> out;
  std::optional<net::HashChecks> hashes;
  std::optional<net::ControlSchedule> schedule;
  std::optional<net::InputDelay> delay;
  std::unique_ptr<net::PeerPlanner> planner;
  FighterTasks tasks{}, planned_tasks{};
  double rail = 0;
  double accum = 0;
  bool inputs_dirty = false, ack_due = false, perturbed = false;
  PeerClock::time_point started_at, last_send{}, last_rate{};
  net::TransportTotals totals_at_start, totals_at_rate;
  std::optional<PeerClock::time_point> stall_since;
  double plan_ms = 0, plan_dev_ms = 0;  // smoothed planning time and its mean deviation
  std::set<std::uint32_t> hash_requests, sent_hashes;
  std::vector<MatchRecord::Desync> desyncs;
  std::optional<std::uint32_t> open_frame;
  PeerClock::time_point open_since;
  double correction_ms_sum = 0, correction_frames_sum = 0;
  SessionStatus status;
  PlannerStats planner_stats;

  // The ending.
  std::optional<std::uint32_t> end_frame;
  RecordEnd end_kind = RecordEnd::MatchOver;
  PeerClock::time_point ending_deadline, linger_until;
  bool leaving = false, record_saved = false;

  Impl(const Model& m, const PeerSessionConfig& c);

  double frameMs(double speed) const { return 1000.0 * model.paper.dt / std::max(0.01, speed); }
  double speedNow() const { return schedule ? schedule->at(cur.frame).game_speed : config.game_speed; }
  std::uint32_t hashInterval() const { return std::max<std::uint16_t>(1, welcome.hash_interval); }
  void message(std::string text) { event(SessionEvent::Kind::Message, std::move(text), cur.frame); }

  // peer_session.cpp
  void event(SessionEvent::Kind kind, std::string text, std::uint32_t frame = 0);
  const MatchState* stateAt(std::uint32_t frame) const;
  void remember(const MatchState& s);
  void start(const net::LinkEvent& e);
  void publishInputs();
  void takePlans();
  void sendActions();
  FighterTasks opponentTasks() const;
  void advanceClock(double wall_seconds);
  void endStall();
  bool stepOne();
  void perturb();
  void onActions(const net::Actions& a);
  void onControl(const net::Control& c);
  void onLinkEvent(const net::LinkEvent& e);
  void onMessage(const net::Message& m);
  void protocolError(const std::string& reason);
  void update(double wall_seconds);
  void refreshStatus();
  void quit(const std::string& reason);

  // peer_sync.cpp
  void hashFrame(const MatchState& s);
  void sendHash(std::uint32_t frame, std::uint64_t h);
  void judge();
  void onDesync(const net::HashEvent& ev);
  void logDesync(std::uint32_t frame, const std::string& text);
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
};

}  // namespace kumite
