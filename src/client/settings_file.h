#pragma once
// The player's settings file, $XDG_CONFIG_HOME/kumite/kumite.conf: the window's options as
// "name = value" lines (the same names as the command line, which overrides them), key
// bindings in a [keys] section. Read at every start; the window writes back what the player
// changes in it (game speed, fullscreen, window size), keeping every other line as it was.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace kumite::client {

/// $XDG_CONFIG_HOME/kumite/kumite.conf, or ~/.config/kumite/kumite.conf when XDG_CONFIG_HOME
/// is unset or not absolute (the XDG base directory rules); empty without either.
std::filesystem::path settingsPath();

/// Sets each (name, value) of `changes` in the file's top section (before any [section]),
/// replacing the line that sets it or adding one, and keeps every other line. Makes the file
/// and its folder when missing. Writes a temporary file and renames it over the old one, so
/// a crash never leaves half a file. Throws std::runtime_error naming the path on failure.
void saveSettings(const std::filesystem::path& path, const std::vector<std::pair<std::string, std::string>>& changes);

}  // namespace kumite::client
