#pragma once
// The HUD's line for weakened arms (the arm-hit rule, kumite/sim/arm_hits.h): which of a
// fighter's arms are weak after a hard hit, and for how long still, drawn under its score.

#include <cstdint>
#include <string>

#include "kumite/sim/match_state.h"

namespace kumite::client {

/// "left arm weak 1.2 s", "right arm weak 0.3 s", "arms weak 1.4 s / 0.2 s" (left / right),
/// or "" when both arms of `f` have their full strength at frame `frame`; `dt` s per frame.
std::string weakArmsLabel(const FighterState& f, std::uint32_t frame, double dt);

}  // namespace kumite::client
