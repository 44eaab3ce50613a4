#include "client/settings_file.h"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace kumite::client {
namespace {

constexpr const char* kHeader =
    "# Kumite's settings, read at every start; command-line options override them.\n"
    "# Names as on the command line (kumite --help): speed, ai, palette, swap-buttons, volume,\n"
    "# mute, fullscreen, size, replay-hits. The game writes speed, fullscreen and size back when you change\n"
    "# them in the window. Key bindings go in a [keys] section, e.g. for AZERTY:\n"
    "#   [keys]\n"
    "#   forward = Z\n"
    "#   orbit-left = Q\n"
    "#   quit = X\n";

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

}  // namespace

std::filesystem::path settingsPath() {
  const char* xdg = std::getenv("XDG_CONFIG_HOME");
  if (xdg && *xdg == '/') return std::filesystem::path(xdg) / "kumite" / "kumite.conf";
  const char* home = std::getenv("HOME");
  if (home && *home) return std::filesystem::path(home) / ".config" / "kumite" / "kumite.conf";
  return {};
}

void saveSettings(const std::filesystem::path& path, const std::vector<std::pair<std::string, std::string>>& changes) {
  std::vector<std::string> lines;
  if (std::ifstream in(path); in) {
    for (std::string line; std::getline(in, line);) lines.push_back(line);
  } else {
    std::istringstream header(kHeader);
    for (std::string line; std::getline(header, line);) lines.push_back(line);
  }
  // The top section ends at the first "[section]" line.
  std::size_t top_end = 0;
  while (top_end < lines.size() && trim(lines[top_end]).rfind('[', 0) != 0) ++top_end;
  for (const auto& [name, value] : changes) {
    const std::string line = name + " = " + value;
    bool replaced = false;
    for (std::size_t i = 0; i < top_end; ++i) {
      const std::string t = trim(lines[i]);
      const auto eq = t.find('=');
      if (t.empty() || t[0] == '#' || eq == std::string::npos || trim(t.substr(0, eq)) != name) continue;
      lines[i] = line;
      replaced = true;
    }
    if (!replaced) lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(top_end++), line);
  }
  std::error_code ec;
  std::filesystem::create_directories(path.parent_path(), ec);
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    for (const auto& l : lines) out << l << "\n";
    out.flush();
    if (!out) throw std::runtime_error("cannot write the settings file " + tmp.string());
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("cannot replace the settings file " + path.string() + ": " + ec.message());
}

}  // namespace kumite::client
