#pragma once
// The planning thread of a network peer (DESIGN.md, "Planning under input delay"). It plans
// only its own fighter, one frame at a time, for frame f + D while the match is at frame f:
// from the *predicted* state at f + D (the newest confirmed state stepped forward with its
// own already-planned actions and the opponent's known, then predicted, then held ones).
// When it falls behind it sends the previous best plan shifted (Planner::skip) instead, so
// a slow planner never stalls the match. The session thread only publishes inputs and takes
// results; it never waits for a plan.

#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "kumite/control/ai.h"
#include "kumite/control/planner.h"
#include "net/lockstep.h"

namespace kumite::net {

/// What a plan is made from; the session replaces it whenever something changes.
struct PlanInputs {
  MatchState confirmed;         ///< the newest confirmed state (frame c)
  ActionStream::View opponent;  ///< the opponent's actions from frame c on
  FighterTasks tasks;           ///< the player's tasks (ignored when an AI commands)
  BodyCommand body;             ///< the player's rail and crouch commands
  std::uint32_t cap = 0;        ///< plan frames up to this one (c + D)
  PlanBudget budget;
};

/// One planned frame.
struct PlannedFrame {
  FrameAction frame;     ///< the action, its predictions and the tasks it pursued
  FighterTasks tasks;    ///< those tasks at full precision
  PlanResult stats;      ///< the planner's figures (zero when skipped)
  bool skipped = false;  ///< behind schedule: the previous plan shifted was sent
  double ms = 0;         ///< wall time, prediction included
};

/// Steps `world` from `confirmed` to frame `target` (> confirmed.frame) with fighter
/// `fighter` doing own[frame] and the opponent opponent.guess(frame); returns the state.
/// With target <= confirmed.frame the world just holds `confirmed`.
MatchState predictState(World& world, const MatchState& confirmed, std::uint32_t target, int fighter,
                        const std::vector<Action>& own, const ActionStream::View& opponent);

/// The planning thread of one peer.
class PeerPlanner {
 public:
  /// Plans fighter `fighter` of `model` (which must outlive it) from frame own_prefill.frames
  /// on; `ai_level` 1-3 lets an AI commander give the tasks, 0 takes them from the inputs.
  PeerPlanner(const Model& model, int fighter, int ai_level, std::uint64_t seed, int threads, const Prefill& own_prefill);
  /// Stops the thread (after the frame under way).
  ~PeerPlanner();
  PeerPlanner(const PeerPlanner&) = delete;
  PeerPlanner& operator=(const PeerPlanner&) = delete;

  /// Replaces the inputs; planning goes on while the next frame is at most inputs.cap.
  void publish(PlanInputs inputs);
  /// The frames planned since the last call, in order.
  std::vector<PlannedFrame> take();

 private:
  void loop();
  PlannedFrame planOne(const PlanInputs& in);

  const Model& model_;
  int fighter_;
  TaskLifecycle lifecycle_;
  ThreadPool pool_;
  Planner planner_;
  std::unique_ptr<AiCommander> ai_;
  FighterTasks ai_tasks_{};
  BodyCommand ai_body_;
  World world_;              // the predicted state lives here
  std::vector<Action> own_;  // every own action so far, frame 0 first (the thread's copy)

  std::mutex mutex_;
  std::condition_variable wake_;
  PlanInputs inputs_;
  bool has_inputs_ = false, stop_ = false;
  std::vector<PlannedFrame> results_;
  std::thread thread_;  // last: starts after everything it uses
};

}  // namespace kumite::net
