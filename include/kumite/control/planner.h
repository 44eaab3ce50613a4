#pragma once
// The low-level controller (the paper's Method, "Low-Level Controller"): every frame, a
// few generations of rolling-horizon CMA-ES over the plan's 51 parameters, each candidate
// scored by simulating the horizon on a private World, with the paper's population
// seeding. One Planner per fighter; the CMA-ES state carries over from frame to frame.
// The opponent's motion is simulated once per frame and followed by every candidate's
// rollout (World's track fighter) unless the [rollouts] configuration says opponent = simulate.

#include <cstdint>
#include <memory>
#include <vector>

#include "kumite/control/costs.h"
#include "kumite/control/plan.h"
#include "kumite/control/task.h"
#include "kumite/control/thread_pool.h"
#include "kumite/sim/world.h"

namespace kumite {

/// How much planning one frame gets.
struct PlanBudget {
  int generations = 4;     ///< CMA-ES generations (the paper: n_CMA-ES Updates)
  double wall_cap_ms = 0;  ///< stop after the generation that crosses this (0: no cap)
};

/// What a planning frame produced.
struct PlanResult {
  Action action;          ///< the best plan's first action
  double cost = 0;        ///< the best plan's mean state cost
  int generations = 0;    ///< generations completed
  int rollouts = 0;       ///< candidates simulated
  int exploded = 0;       ///< candidates that exploded (worst fitness)
  double ms = 0;          ///< wall time
  double physics_ms = 0;  ///< summed over workers: time inside World::step
};

/// Rolling-horizon CMA-ES controller of one fighter.
class Planner {
 public:
  /// A planner for fighter `fighter` of `model` (which must outlive it), running rollouts
  /// on `pool`; `seed` fixes every random number it draws.
  Planner(const Model& model, int fighter, ThreadPool& pool, std::uint64_t seed);
  ~Planner();
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  /// Plans fighter's action for frame state.frame. `tasks` are the fighter's tasks, `body`
  /// its rail and crouch commands (held over the horizon: the rollouts move and crouch as
  /// the player does), `opponent` the opponent's predicted actions for the next frames (then
  /// its last one is held; empty: it holds its current action).
  PlanResult plan(const MatchState& state, const FighterTasks& tasks, BodyCommand body, const std::vector<Action>& opponent,
                  const PlanBudget& budget);
  /// The deadline was missed: advance without planning (the previous best plan shifted).
  Action skip(const MatchState& state, BodyCommand body);
  /// The actions the current best plan implies for the next `frames` frames (what the
  /// opponent's planner may see: the first τ_OpponentHorizon of the plan, exactly: the last
  /// of opponentFrames() entries is the plan at τ_OpponentHorizon, held from then on).
  std::vector<Action> prediction(int frames, BodyCommand body) const;
  /// Frames covered by τ_OpponentHorizon.
  int opponentFrames() const;
  /// The best plan found last.
  const Plan& best() const;
  /// CMA-ES's step size after the last planning frame (one for both arms, in units of
  /// σ_Pose / σ_time); 0 before the first.
  double stepSize() const;
  /// Forgets the plan and the CMA-ES state (a new match).
  void reset();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kumite
