#pragma once
// Writes what the window shows to a PNG, and where F12 puts it.

#include <SFML/Graphics/RenderWindow.hpp>
#include <ctime>
#include <filesystem>
#include <string>

namespace kumite::client {

/// Copies the window's back buffer (call after drawing, before display()) to `path` as a
/// PNG. Returns false, with SFML's message on stderr, if it cannot be written.
bool saveScreenshot(const sf::RenderWindow& window, const std::string& path);

/// The folder F12 screenshots go to: the user's pictures folder as `xdg-user-dir PICTURES`
/// names it (made if missing), else $HOME, else the current folder.
std::filesystem::path screenshotFolder();

/// A name in `folder` not taken yet, from the local time `now`:
/// kumite-YYYY-MM-DD-HHMMSS.png, then kumite-YYYY-MM-DD-HHMMSS-2.png, ...
std::filesystem::path screenshotPath(const std::filesystem::path& folder, std::time_t now);

}  // namespace kumite::client
