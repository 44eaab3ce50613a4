#include "client/screenshot.h"

#include <SFML/Graphics/Image.hpp>
#include <SFML/Graphics/Texture.hpp>
#include <cstdio>
#include <cstdlib>
#include <system_error>

namespace kumite::client {

bool saveScreenshot(const sf::RenderWindow& window, const std::string& path) {
  sf::Texture texture;
  const sf::Vector2u size = window.getSize();
  if (!texture.create(size.x, size.y)) return false;
  texture.update(window);
  return texture.copyToImage().saveToFile(path);
}

std::filesystem::path screenshotFolder() {
  std::error_code ec;
  // xdg-user-dir reads ~/.config/user-dirs.dirs (the folder's name is localised, e.g.
  // ~/Bilder) and prints $HOME when the user has none; missing program: no output.
  std::string pictures;
  if (std::FILE* p = popen("xdg-user-dir PICTURES 2>/dev/null", "r")) {
    char buf[4096];
    while (std::fgets(buf, sizeof buf, p)) pictures += buf;
    pclose(p);
  }
  while (!pictures.empty() && (pictures.back() == '\n' || pictures.back() == '\r')) pictures.pop_back();
  if (!pictures.empty() && pictures.front() == '/') {
    std::filesystem::create_directories(pictures, ec);
    if (std::filesystem::is_directory(pictures, ec)) return pictures;
  }
  const char* home = std::getenv("HOME");
  if (home && *home && std::filesystem::is_directory(home, ec)) return home;
  return std::filesystem::current_path(ec);
}

std::filesystem::path screenshotPath(const std::filesystem::path& folder, std::time_t now) {
  std::tm local{};
  localtime_r(&now, &local);
  char stamp[64];
  std::strftime(stamp, sizeof stamp, "kumite-%Y-%m-%d-%H%M%S", &local);
  std::error_code ec;
  for (int n = 1;; ++n) {
    std::filesystem::path p = folder / (std::string(stamp) + (n > 1 ? "-" + std::to_string(n) : "") + ".png");
    if (!std::filesystem::exists(p, ec)) return p;
  }
}

}  // namespace kumite::client
