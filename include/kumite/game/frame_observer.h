#pragma once
// What a Session backend tells whoever records its match (the match recorder, the instant
// replay): each start, each stepped frame with both actions and both players' tasks, and the
// game-speed and pause changes. Called on the thread that steps the match, right after the
// change; an observer must not call back into the session.

#include <array>
#include <cstdint>

#include "kumite/control/task.h"
#include "kumite/sim/action.h"
#include "kumite/sim/match_state.h"

namespace kumite {

/// Receives a match as it is played.
class FrameObserver {
 public:
  virtual ~FrameObserver() = default;
  /// A match starts (or restarts) at `state`, with this game speed and pause.
  virtual void started(const MatchState& state, double game_speed, bool paused) = 0;
  /// A frame was stepped with `actions` ([0] fighter 0's) while the players' tasks were
  /// `tasks`; `after` is the new state.
  virtual void stepped(const std::array<Action, 2>& actions, const std::array<FighterTasks, 2>& tasks,
                       const MatchState& after) = 0;
  /// The game speed or pause changed, in force from `frame` on.
  virtual void control(std::uint32_t frame, double game_speed, bool paused) = 0;
};

}  // namespace kumite
