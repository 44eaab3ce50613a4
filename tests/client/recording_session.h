#pragma once
// A Session test double for the client's unit tests: a still match at its initial state that
// records every command it is given, so tests see exactly what the controls asked for.

#include <vector>

#include "kumite/game/session.h"

namespace kumite::test {

/// Records commands; never steps.
class RecordingSession final : public Session {
 public:
  /// A match for `model` at its initial state, the player controlling fighter `local`.
  RecordingSession(const Model& model, int local = 0);

  void update(double) override {}
  std::vector<SessionEvent> pollEvents() override { return {}; }
  const Model& model() const override { return model_; }
  const MatchState& current() const override { return state; }
  const MatchState& previous() const override { return state; }
  double blend() const override { return 1; }
  int localFighter() const override { return local_; }
  std::array<FighterTasks, 2> tasks() const override { return tasks_; }
  SessionStatus status() const override { return {}; }
  void setTask(int hand, const Task& task) override;
  void setRail(double fraction) override { rails.push_back(fraction); }
  void setCrouch(double fraction) override { crouches.push_back(fraction); }
  void setPaused(bool p) override { paused_ = p; }
  bool paused() const override { return paused_; }
  void setGameSpeed(double s) override { speed_ = s; }
  double gameSpeed() const override { return speed_; }
  void restart() override { ++restarts; }

  MatchState state;                            ///< what current() shows; tests may edit it
  std::vector<std::pair<int, Task>> task_log;  ///< every setTask call
  std::vector<double> rails;                   ///< every setRail call
  std::vector<double> crouches;                ///< every setCrouch call
  int restarts = 0;

 private:
  const Model& model_;
  int local_;
  std::array<FighterTasks, 2> tasks_{};
  bool paused_ = false;
  double speed_ = 0.2;
};

}  // namespace kumite::test
