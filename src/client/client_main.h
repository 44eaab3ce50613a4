#pragma once
// `kumite` with no subcommand: a local match against the AI in a window.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "client/menu.h"
#include "kumite/command_line.h"
#include "kumite/game/session.h"

namespace kumite::client {

/// Runs the client with `args` (the command line without the program name) and says how its
/// window ended (exit code 0 done, 1 a screenshot could not be written, 4 no display). Throws UsageError for a bad command line
/// or script and DataError for bad data, for main() to report as it does for every mode.
ModeEnd runClient(const std::vector<std::string>& args);

/// Shows a session made elsewhere (network play, spectating) in a window until it closes.
/// `window_args` are the window's own options (--size, --palette, --swap-buttons, --mute,
/// --no-hud, --script, --screenshot); `make` is called once the display and the sounds are
/// ready and returns the session, which the caller owns and may still use afterwards. When
/// `done` says so the window closes by itself, writing the --screenshot first. The exit code
/// is 0, 1 when the screenshot could not be written, or 4 without a display; throws UsageError
/// for a bad option. The window ends the match on the match summary, whose Save copies
/// `record_file` (the record the session writes when the match ends; empty: no Save) and
/// whose Menu asks the caller for the main menu (ModeEnd::menu).
ModeEnd runSessionWindow(const std::vector<std::string>& window_args, const std::function<Session&()>& make,
                         const std::string& opponent_name, const std::function<bool()>& done = {},
                         const std::filesystem::path& record_file = {});

/// `kumite` without a mode (menuFirst): the main menu in a window, then the chosen mode's
/// command line through `run_mode` (main's dispatcher), then the menu again when the mode
/// ends; with --script, one pass (the mode gets the rest of the script). Returns 0 when the
/// player quits, else the mode's exit code of a scripted run, or 4 without a display.
int runMenuLoop(const std::vector<std::string>& args, const std::function<int(const std::vector<std::string>&)>& run_mode);

/// Menu on the match summary of a window started from the command line (`kumite --ai 2`,
/// `kumite host`): the main menu with the window's own options (`end.menu`), the script
/// going on where the window left it, then as runMenuLoop.
int runMenuAfter(const ModeEnd& end, const std::function<int(const std::vector<std::string>&)>& run_mode);

/// The modes other parts of the game add to the main menu (spectate, replays).
std::vector<MenuMode> menuModes();

}  // namespace kumite::client
