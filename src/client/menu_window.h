#pragma once
// The main menu in a window: draws the Menu, feeds it the mouse, the keyboard and --script
// input, and returns what the player chose.

#include <optional>
#include <string>
#include <vector>

#include "client/menu.h"
#include "client/script.h"

namespace kumite::client {

/// What the menu window ended with.
struct MenuResult {
  std::optional<std::vector<std::string>> mode;  ///< the chosen mode's command line; nullopt: quit
  std::uint32_t script_frames = 0;               ///< script frames the menu used (the mode runs the rest)
};

/// Opens the menu for the options `o` (the display must be available), runs `script`'s
/// commands one script frame per drawn frame (keys, clicks at pixels, screenshots, reports:
/// "menu page=P selected=N entry=LABEL value=V"), saves what the settings page changed and
/// the join addresses to `o.settings_file`, and returns the choice. `extra` modes are added
/// to the main page (spectate, replays).
MenuResult runMenu(const ClientOptions& o, const std::vector<ScriptCommand>& script, std::vector<MenuMode> extra = {});

}  // namespace kumite::client
