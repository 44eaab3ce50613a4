#pragma once
// `kumite replay FILE`: plays a match record in a window, or (--headless) re-simulates it and
// checks every recorded hash.

#include <string>
#include <vector>

namespace kumite::app {

/// Runs `kumite replay` with `args` (starting with "replay"); returns the exit code.
int runReplay(const std::vector<std::string>& args);

}  // namespace kumite::app
