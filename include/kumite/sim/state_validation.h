#pragma once
// The range checks of a decoded MatchState: bytes from the network (the host's snapshots),
// from match records or from a text dump must hold values a simulation could have produced.
// NaN and infinities are refused in every field, and every field has a range: generous
// (a real match never comes near the edges) but tight enough that Bullet is never handed
// absurd numbers.

#include <string>

#include "kumite/sim/match_state.h"
#include "kumite/sim/model.h"

namespace kumite {

/// Throws DecodeError "<what>: <field key> = <value> ..." for the first field out of range.
/// The ranges, per field:
///  - frame ≤ 10^9; start distance in (0, 20] m; result a known value;
///  - rail position within the rail's limits ± 1 m; rail velocity |v| ≤ 20 × speed_max;
///  - crouch position within the crouch limits, its velocity |v| ≤ its speed_max, its command
///    within ±Action::kCrouchScale;
///  - ball joints: unit quaternions (±1e-6); hinges: the joint limits ± π;
///  - joint velocities |v| ≤ 2 × max_joint_speed (Bullet clamps them at max_joint_speed);
///  - action targets within the joint limits ± 1 rad; rail command within ±Action::kRailScale;
///  - hands: touching 0/1, last hit frame −1 to frame, last hit points ≤ points_max,
///    last hit target a known value;
///  - score 0 to points_to_win + 2 × substeps × points_max (the last frame's hits on top of the win);
///    hits ≤ 2 × substeps × (frame + 1).
void validateState(const MatchState& s, const Model& model, const std::string& what);

}  // namespace kumite
