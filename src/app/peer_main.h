#pragma once
// `kumite host` and `kumite join HOST[:PORT]`: internet play, in a window or headless with an
// AI at the controls (bots, tests).

#include <string>
#include <vector>

#include "kumite/command_line.h"

namespace kumite::app {

/// Runs `args` (starting with "host" or "join"); returns how it ended, with the exit code: 0
/// the match ended and both peers agreed on its final state, 5 the handshake failed (refused,
/// unreachable), 6 the match ended by a fault (opponent lost, left, or sent something
/// invalid), 130 interrupted; 4 no display for a window.
ModeEnd runPeer(const std::vector<std::string>& args);

}  // namespace kumite::app
