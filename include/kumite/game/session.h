#pragma once
// The one interface through which the window, the headless runner and the tools drive a
// match (GGPO's backends behind one interface): local, peer, spectator, replay, synctest.
// The caller pumps it with update() and drains tagged events with pollEvents() (ENet's
// one-pump style); the window never knows which backend it shows.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "kumite/control/task.h"
#include "kumite/sim/match_state.h"
#include "kumite/sim/model.h"
#include "kumite/sim/world.h"

namespace kumite {

/// What happened since the last pollEvents().
struct SessionEvent {
  /// The kind of event.
  enum class Kind { Hit, MatchOver, DesyncDetected, DesyncCorrected, PeerLost, Message };
  Kind kind = Kind::Message;
  Hit hit;  ///< Kind::Hit
  std::uint32_t frame = 0;
  std::string text;  ///< human-readable detail (reason, fields that differed, ...)

  /// The event of a scoring hit, at the hit's frame.
  static SessionEvent ofHit(const Hit& h) {
    SessionEvent e;
    e.kind = Kind::Hit;
    e.hit = h;
    e.frame = h.frame;
    return e;
  }
};

/// Planner figures for the F3 overlay.
struct PlannerStats {
  double last_ms = 0;          ///< wall time of the last planning frame
  double budget_ms = 0;        ///< wall-clock cap (0: none, budget counted in generations)
  int generations = 0;         ///< generations completed in the last planning frame
  int generations_budget = 0;  ///< generations asked for
};

/// Network and timing status (network fields stay 0 for local play).
struct SessionStatus {
  bool waiting = false;  ///< waiting for the opponent's action
  int stalls = 0;        ///< frames that had to wait
  double rtt_ms = 0;
  int input_delay = 0;  ///< frames
  double bytes_in_per_s = 0;
  double bytes_out_per_s = 0;
  int desyncs = 0;
  PlannerStats planner;
  int spectators = 0;                ///< how many watch this match (network play)
  bool spectating = false;           ///< this program only watches
  double behind_live_s = 0;          ///< spectating: how far behind live the shown frame is, s
  std::array<std::string, 2> names;  ///< spectating or replaying: both players' names, fighter 0 first
  /// Spectating a Redis stream: its address; behind_live_s then counts from the stream's newest
  /// entry (the host's own delay is not in the stream). Empty: watching the host itself.
  std::string watching_from;
};

/// A running match as the player sees it.
class Session {
 public:
  virtual ~Session() = default;

  /// Lets `wall_seconds` of real time pass: steps the frames the game speed allows, services
  /// the network, collects planner results. Never blocks for long.
  virtual void update(double wall_seconds) = 0;
  /// The events since the last call.
  virtual std::vector<SessionEvent> pollEvents() = 0;

  /// The model of the match.
  virtual const Model& model() const = 0;
  /// The newest confirmed state.
  virtual const MatchState& current() const = 0;
  /// The state one frame before current() (equal to it at the start).
  virtual const MatchState& previous() const = 0;
  /// How far wall time has moved from previous() towards current(), in [0, 1], for
  /// interpolated drawing.
  virtual double blend() const = 0;
  /// Which fighter (0 or 1) this player controls.
  virtual int localFighter() const = 0;
  /// Both fighters' current tasks (the opponent's as last shared).
  virtual std::array<FighterTasks, 2> tasks() const = 0;
  /// Status for the HUD and the overlay.
  virtual SessionStatus status() const = 0;

  /// Gives the local fighter's hand `hand` (0 left, 1 right) a task.
  virtual void setTask(int hand, const Task& task) = 0;
  /// The local fighter's rail command in [-1, 1] (W/S).
  virtual void setRail(double fraction) = 0;
  /// The local fighter's crouch command in [-1, 1] (the duck key -1, the rise key +1); held
  /// like the rail command. Backends without a local fighter ignore it.
  virtual void setCrouch(double fraction) = 0;
  /// Pauses or resumes (the host's decision in network play).
  virtual void setPaused(bool paused) = 0;
  /// True while paused.
  virtual bool paused() const = 0;
  /// Sets the game speed (fraction of real time, 0.12 to 1.0).
  virtual void setGameSpeed(double speed) = 0;
  /// The game speed.
  virtual double gameSpeed() const = 0;
  /// Starts a new match (local play; a network backend may refuse).
  virtual void restart() = 0;
};

}  // namespace kumite
