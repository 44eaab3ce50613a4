#pragma once
// A sparring partner for practice: one behaviour of the AI commander at a time, so a player
// can work on one thing. Guard: it stands where it is, keeps its guard and does nothing else (a
// target to punch). Block: the AI commander's blocks and covers (at its best level), never a
// punch (punch past a defence). Punch: a straight punch at a set rate, alternating hands
// and head/chest, never a block (practise blocking). The distance is the AI's in all three.

#include <cstdint>
#include <optional>
#include <string>

#include "kumite/control/ai.h"

namespace kumite {

/// What a sparring partner does.
enum class SparringKind : std::uint8_t { Guard, Block, Punch };

/// A sparring partner's options (plain data: the menu and the command line set them).
struct SparringOptions {
  SparringKind kind = SparringKind::Guard;
  int punch_interval = 60;  ///< Punch: frames from one punch to the next (60 = 2 s of game time)
};

/// The name the command line and the menu use: guard, block, punch.
const char* sparringName(SparringKind kind);
/// The kind of `name`, or nullopt.
std::optional<SparringKind> sparringKindOf(const std::string& name);

/// Commands one fighter as a sparring partner.
class SparringCommander {
 public:
  /// Commands fighter `fighter` of `model` with `options`.
  SparringCommander(const Model& model, int fighter, SparringOptions options, std::uint64_t seed);

  /// As AiCommander::decide: updates `tasks` and `rail` for the frame `world` is in.
  void decide(const World& world, FighterTasks& tasks, double& rail);
  /// Planner generations per frame (the best AI level's: its blocks and punches land as planned).
  int generations() const { return ai_.generations(); }
  /// The options.
  const SparringOptions& options() const { return options_; }

 private:
  AiCommander ai_;  // gives the distance, and the blocks of Block
  SparringOptions options_;
  std::uint32_t next_punch_ = 0;
  int punches_ = 0;
};

}  // namespace kumite
