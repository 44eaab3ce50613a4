#pragma once
// What differs between two MatchStates, field by field (fighter, bone or joint, quantity,
// both values), largest first: for desync logs, kumite-desync diff and the sync test. Also
// the size of a drift in the world's terms (how far apart the bodies are, in mm and mm/s).

#include <string>
#include <vector>

#include "kumite/sim/match_state.h"
#include "kumite/sim/model.h"
#include "kumite/sim/state_fields.h"

namespace kumite {

/// One field that differs.
struct FieldDifference {
  StateField field;  ///< the field, with its value in the first state
  double other = 0;  ///< its value in the second state
  /// |other - value|.
  double size() const;
};

/// Every field where `a` and `b` differ, ordered: the whole-number fields first (frame,
/// result, score, hits, hands, action targets: exact facts), then the real ones by size,
/// largest first. States of different joint layouts compare their common fields and report
/// the rest as a difference of "f<i>.joint_pos.count"/"joint_vel.count".
std::vector<FieldDifference> stateDifferences(const MatchState& a, const MatchState& b, const Model& model);

/// One line about a difference: "f1.upper_arm_r.vel.y (fighter 1, upper_arm_r, angular
/// velocity y): 0.25 vs 0.2500001 (diff 1e-07 rad/s)".
std::string describeDifference(const FieldDifference& d);

/// Readable lines about the differences of `a` and `b`, largest first, at most `max_lines`
/// of them (then one line "... and N more fields").
std::vector<std::string> describeDifferences(const MatchState& a, const MatchState& b, const Model& model,
                                             std::size_t max_lines = 8);

/// How far apart two states put the bodies: the largest distance between the same bone's
/// centre of mass in both, and the largest difference of its velocity (world frame).
struct DriftSize {
  double position_mm = 0;
  double velocity_mm_s = 0;
  std::string position_where;  ///< "fighter 1 hand_r"
  std::string velocity_where;
};

/// The drift between `a` and `b` (each loaded into a World of `model`).
DriftSize driftSize(const MatchState& a, const MatchState& b, const Model& model);

}  // namespace kumite
