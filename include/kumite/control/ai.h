#pragma once
// The AI commander: gives a fighter tasks the way a player would (the paper's players:
// stay close and attack, block with one hand and punch with the other, wait for an
// opening). Its planner then carries the tasks out.
//
// What it perceives is what a player perceives (DESIGN.md): the screen — every bone's
// position and velocity (control/screen.h) — with the opponent seen as it was the level's
// reaction time ago; its own body and its own tasks as they are now. It never sees the
// opponent's tasks: an incoming punch is a fist it sees moving fast towards its head or
// chest. Decisions are a deterministic function of the screens it has seen and its seed.

#include <array>
#include <cstdint>
#include <deque>

#include "kumite/control/ai_duck.h"
#include "kumite/control/screen.h"
#include "kumite/control/task.h"
#include "kumite/sim/world.h"

namespace kumite {

/// The AI commander's seed for fighter `fighter` in a match seeded `match_seed` (every
/// session derives it the same way, so a local and a network AI decide alike).
std::uint64_t aiSeed(std::uint64_t match_seed, int fighter);

/// A fist that stopped being a threat for more than this many frames and comes again is a new
/// punch: a new chance to block it (AiCommander) or to duck under it (AiDuck).
inline constexpr std::int64_t kNewPunchFrames = 3;

/// What the AI made of an opponent's fist on the screen it reacts to.
struct SeenThreat {
  bool incoming = false;               ///< the fist is closing fast on one of its targets
  HitTarget target = HitTarget::None;  ///< the one it closes on
  Eigen::Vector3d fist =
      Eigen::Vector3d::Zero();  ///< where the fist must be now (seen position carried forward by its seen velocity)
};

/// Reads fighter `me`'s danger from opponent hand `hand` on `seen` (the opponent as the AI
/// sees it), its own targets taken from `own` (now), `ahead_s` the time since `seen`: a fist
/// closing on its head or chest at 1 m/s or more, from within 0.8 m, on a line passing
/// within 0.3 m of it.
SeenThreat readThreat(const SeenFighter& seen, int hand, const SeenFighter& own, double ahead_s);

/// Commands one fighter at a difficulty level from the Model's [ai levelN] settings.
class AiCommander {
 public:
  /// Commands fighter `fighter` of `model` at `level` (1 to 3).
  AiCommander(const Model& model, int fighter, int level, std::uint64_t seed);

  /// Updates `tasks` and `rail` for the frame `world` is in, from its screen.
  void decide(const World& world, FighterTasks& tasks, double& rail);
  /// The same from the screen itself (World-free callers and tests). Call it once per frame,
  /// in order: it remembers the screens it has seen for its reaction time.
  void decide(const Screen& screen, FighterTasks& tasks, double& rail);
  /// The level's planner generations per frame.
  int generations() const;
  /// The difficulty level.
  int level() const { return level_; }
  /// How many incoming punches it has seen, and how many of those it decided to block.
  int punchesSeen() const { return seen_count_; }
  int punchesBlocked() const { return block_count_; }
  /// The crouch command its duck decided in the last decide() (control/ai_duck.h).
  double crouch() const { return duck_.command(); }
  /// Its duck decisions.
  const AiDuck& duck() const { return duck_; }

 private:
  const Model& model_;
  int fighter_;
  int level_;
  std::uint64_t seed_;
  TaskLifecycle lifecycle_;
  std::deque<Screen> history_;  // the last reaction_frames + 1 screens, oldest first
  std::uint32_t next_punch_frame_ = 0;
  bool stepping_in_ = false;                               // attacking: closing to strike_gap
  std::array<std::int64_t, 2> last_incoming_{-100, -100};  // per opponent hand: last seen frame its fist was incoming
  std::array<bool, 2> blocking_{};                         // per opponent hand: blocking its current punch
  int next_hand_ = 1;
  std::int64_t due_since_ = -1;  // frame its attack fell due (counter_wait counts from it), -1 not due
  int counter_hand_ = -1;        // the hand its step in counters with, -1 none
  bool strike_cover_ = false;    // this attack: the free hand covers while the other strikes
  int seen_count_ = 0, block_count_ = 0;
  AiDuck duck_;
};

}  // namespace kumite
