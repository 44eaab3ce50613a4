#pragma once
// `kumite` with no subcommand: a local match against the AI in a window.

#include <functional>
#include <string>
#include <vector>

#include "kumite/game/session.h"

namespace kumite::client {

/// Runs the client with `args` (the command line without the program name) and returns the
/// exit code: 0 done, 1 a screenshot could not be written, 4 no display. Throws
/// app::UsageError for a bad command line or script and DataError for bad data, for main()
/// to report as it does for every mode.
int runClient(const std::vector<std::string>& args);

/// Shows a session made elsewhere (network play, spectating) in a window until it closes.
/// `window_args` are the window's own options (--size, --palette, --swap-buttons, --mute,
/// --no-hud, --script, --screenshot); `make` is called once the display and the sounds are
/// ready and returns the session, which the caller owns and may still use afterwards. When
/// `done` says so the window closes by itself, writing the --screenshot first. Returns 0, 1
/// when the screenshot could not be written, or 4 without a display; throws app::UsageError
/// for a bad option.
int runSessionWindow(const std::vector<std::string>& window_args, const std::function<Session&()>& make,
                     const std::string& opponent_name, const std::function<bool()>& done = {});

}  // namespace kumite::client
