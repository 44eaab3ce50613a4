#pragma once
// The AI's duck: when the AI commander crouches under a punch. Like the rest of the AI it
// decides from what a player sees (control/screen.h): a fist it sees closing on its head
// (readThreat in control/ai.h), never the opponent's tasks. Per punch it ducks with the
// level's duck_chance ([ai levelN] in data/params.kv), independently of blocking; it stays
// down while the fist keeps coming and for a few frames after, then rises to standing.

#include <array>
#include <cstdint>

#include "kumite/control/screen.h"
#include "kumite/sim/model.h"

namespace kumite {

/// The duck decision of one AI fighter, frame by frame.
class AiDuck {
 public:
  /// For an AI at `level` (1 to 3) of `model`, random choices drawn from `seed`.
  AiDuck(const Model& model, int level, std::uint64_t seed);

  /// Decides the crouch command for `frame` from the opponent as seen at `seen_frame`
  /// (`seen`, `ahead_s` seconds old) and its own body now (`own`). Call it once per frame.
  void decide(const SeenFighter& seen, const SeenFighter& own, std::uint32_t seen_frame, std::uint32_t frame, double ahead_s);
  /// The crouch command decided last: -1 ducking, +1 rising back to standing, 0 standing.
  double command() const { return command_; }
  /// How many head punches it has seen coming, and under how many it decided to duck.
  int headPunchesSeen() const { return seen_count_; }
  int ducks() const { return duck_count_; }

 private:
  const Model& model_;
  double chance_;
  std::uint64_t seed_;
  double standing_z_;                                      // the pelvis centre's height standing, m
  std::array<std::int64_t, 2> last_incoming_{-100, -100};  // per opponent hand: last seen frame its fist came at the head
  std::array<bool, 2> ducking_{};                          // per opponent hand: ducking under its current punch
  std::int64_t down_until_ = -1;                           // stays down up to this frame
  std::int64_t last_frame_ = -1;
  double command_ = 0;
  int seen_count_ = 0, duck_count_ = 0;
};

}  // namespace kumite
