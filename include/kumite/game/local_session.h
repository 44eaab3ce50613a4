#pragma once
// The local backend of Session: both fighters in this process, the player's fighter driven
// by the player's tasks through its planner, the other by the AI commander through its own
// planner. Planning runs on worker threads; update() never waits for it.

#include <memory>
#include <optional>

#include "kumite/control/sparring.h"
#include "kumite/game/frame_observer.h"
#include "kumite/game/session.h"

namespace kumite {

/// How a local match is set up.
struct LocalSessionConfig {
  int local_fighter = 0;       ///< which fighter the player controls
  int ai_level = 2;            ///< the AI commander's difficulty, 1 (easiest) to 3
  int ai_level_second = 0;     ///< with player_is_ai: the other fighter's level (0: ai_level)
  std::uint64_t seed = 1;      ///< planner and AI seed
  double start_distance = 0;   ///< m (0: the model's)
  double game_speed = 0.2;     ///< fraction of real time (the paper's players preferred 0.2x)
  int threads = 0;             ///< planner worker threads (0: hardware concurrency)
  bool player_is_ai = false;   ///< the local fighter is also driven by an AI commander (demos, tests)
  bool wall_clock_cap = true;  ///< cap planning by wall time (live play); off: generations only (reproducible)
  bool side_by_side = true;    ///< with 2+ threads the two planners plan at once; off: one after the other on all of them
  bool share_workers =
      true;  ///< side by side: both planners' rollouts share one pool of all the threads; off: each has its own half
  std::optional<SparringOptions> sparring;  ///< practice: the opponent is this sparring partner, not the AI commander
};

/// A match against the AI in this process.
class LocalSession final : public Session {
 public:
  /// Starts a match for `model` (which must outlive the session).
  LocalSession(const Model& model, const LocalSessionConfig& config);
  ~LocalSession() override;

  void update(double wall_seconds) override;
  std::vector<SessionEvent> pollEvents() override;
  const Model& model() const override;
  const MatchState& current() const override;
  const MatchState& previous() const override;
  double blend() const override;
  int localFighter() const override;
  std::array<FighterTasks, 2> tasks() const override;
  SessionStatus status() const override;
  void setTask(int hand, const Task& task) override;
  void setRail(double fraction) override;
  void setCrouch(double fraction) override;
  void setPaused(bool paused) override;
  bool paused() const override;
  void setGameSpeed(double speed) override;
  double gameSpeed() const override;
  void restart() override;

  /// Blocks until the planners have finished the frame under way and steps it, ignoring the
  /// clock (tests and screenshots: deterministic progress). Returns false once the match is over.
  bool stepBlocking();
  /// Tells `observer` (null: nobody) about every start, stepped frame and speed or pause
  /// change from now on, starting with started() for the current state. It must outlive
  /// the session or be replaced first.
  void setObserver(FrameObserver* observer);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kumite
