#pragma once
// `kumite spectate HOST[:PORT]`: watch a match another program hosts, in a window or headless
// (following it to its end and printing the players' final line).

#include <string>
#include <vector>

#include "kumite/command_line.h"

namespace kumite::app {

/// Runs `args` (starting with "spectate"); returns how it ended, with the exit code: 0 the match was watched to
/// its end, 5 the host refused or could not be reached, 6 the host went away before the end,
/// 130 interrupted; 4 no display for a window.
ModeEnd runSpectate(const std::vector<std::string>& args);

}  // namespace kumite::app
