#pragma once
// The HUD's lines for weakened arms (kumite/sim/arm_hits.h): which of a fighter's arms are
// weak after a hard hit on them, or still recovering after their own scoring hit, and for how
// long still, drawn under its score.

#include <cstdint>
#include <string>

#include "kumite/sim/match_state.h"
#include "kumite/sim/model.h"

namespace kumite::client {

/// "left arm weak 1.2 s", "right arm weak 0.3 s", "arms weak 1.4 s / 0.2 s" (left / right),
/// or "" when both arms of `f` have their full strength at frame `frame`; `dt` s per frame.
std::string weakArmsLabel(const FighterState& f, std::uint32_t frame, double dt);

/// The same for the arms still recovering their torque after their hand's scoring hit
/// ([score] recovery_torque): "right arm recovering 1.6 s", "arms recovering 0.9 s / 1.8 s", or "".
std::string recoveringArmsLabel(const ScoreParams& rules, const FighterState& f, std::uint32_t frame, double dt);

}  // namespace kumite::client
