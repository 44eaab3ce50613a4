#include "client/menu.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

#include "client/game_speed.h"

namespace kumite::client {
namespace {

constexpr int kDefaultPort = 7777;  // the network layer's default (net/endpoint.h)
constexpr std::size_t kRecentHosts = 5;
constexpr std::size_t kMaxAddress = 253 + 6;  // a DNS name and ":PORT"

std::string speedText(double s) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%gx", s);
  return buf;
}

// The main page's fixed entries around the extra modes.
enum MainEntry { kPlay = 0, kHost = 1, kJoin = 2 };

}  // namespace

Menu::Menu(const ClientOptions& o, std::vector<MenuMode> extra)
    : extra_(std::move(extra)),
      ai_level_(o.ai_level),
      port_(kDefaultPort),
      port_text_(std::to_string(kDefaultPort)),
      recent_(o.recent_hosts),
      start_(o),
      speed_(o.speed),
      setting_ai_(o.ai_level),
      palette_(o.palette),
      swap_(o.swap_buttons),
      volume_(o.volume),
      fullscreen_(o.fullscreen) {}

std::string Menu::title() const {
  switch (page_) {
    case Page::Main: return "KUMITE";
    case Page::Join: return "JOIN A MATCH";
    case Page::Settings: return "SETTINGS";
  }
  return "";
}

std::vector<Menu::Entry> Menu::entries() const {
  std::vector<Entry> e;
  switch (page_) {
    case Page::Main:
      e.push_back({"Play against the AI", "level " + std::to_string(ai_level_)});
      e.push_back({"Host a match", "port " + port_text_});
      e.push_back({"Join a match", ""});
      for (const auto& m : extra_) e.push_back({m.label, ""});
      e.push_back({"Settings", ""});
      e.push_back({"Quit", ""});
      break;
    case Page::Join:
      e.push_back({"Address", address_.empty() ? "type HOST[:PORT]" : address_});
      for (const auto& h : recent_) e.push_back({h, "used before"});
      e.push_back({"Back", ""});
      break;
    case Page::Settings:
      e.push_back({"Game speed", speedText(speed_)});
      e.push_back({"AI level", std::to_string(setting_ai_)});
      e.push_back({"Palette", paletteName(palette_)});
      e.push_back({"Swap mouse buttons", swap_ ? "on" : "off"});
      e.push_back({"Volume", std::to_string(volume_) + "%"});
      e.push_back({"Fullscreen", fullscreen_ ? "on" : "off"});
      e.push_back({"Back", ""});
      break;
  }
  return e;
}

void Menu::select(int index) {
  if (index >= 0 && index < static_cast<int>(entries().size())) selected_ = index;
}

void Menu::activate(int index) {
  if (index < 0 || index >= static_cast<int>(entries().size())) return;
  selected_ = index;
  choose();
}

void Menu::key(sf::Keyboard::Key k) {
  const int n = static_cast<int>(entries().size());
  switch (k) {
    case sf::Keyboard::Up: selected_ = (selected_ + n - 1) % n; break;
    case sf::Keyboard::Down: selected_ = (selected_ + 1) % n; break;
    case sf::Keyboard::Left: change(-1); break;
    case sf::Keyboard::Right: change(+1); break;
    case sf::Keyboard::Enter: choose(); break;
    case sf::Keyboard::Escape:
      if (page_ == Page::Main) {
        done_ = true;  // quit
      } else {
        page_ = Page::Main;
        selected_ = 0;
      }
      break;
    case sf::Keyboard::Backspace:
      if (page_ == Page::Join && !address_.empty()) address_.pop_back();
      if (page_ == Page::Main && selected_ == kHost && !port_text_.empty()) {
        port_text_.pop_back();
        port_ = port_text_.empty() ? 0 : std::stoi(port_text_);
      }
      break;
    default: break;
  }
}

void Menu::type(const std::string& text) {
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (page_ == Page::Join) {
      // Host names, IPv4 and [IPv6]:port: letters, digits and . - : [ ]
      if ((std::isalnum(u) || c == '.' || c == '-' || c == ':' || c == '[' || c == ']') && address_.size() < kMaxAddress) {
        address_ += c;
        selected_ = 0;
      }
    } else if (page_ == Page::Main && selected_ == kHost && std::isdigit(u) && port_text_.size() < 5) {
      port_text_ += c;
    }
  }
  if (page_ == Page::Main) port_ = port_text_.empty() ? 0 : std::stoi(port_text_);
}

void Menu::change(int direction) {
  if (page_ == Page::Main) {
    if (selected_ == kPlay) ai_level_ = std::clamp(ai_level_ + direction, 1, 3);
    if (selected_ == kHost) {
      port_ = std::clamp(port_ + direction, 1, 65535);
      port_text_ = std::to_string(port_);
    }
    return;
  }
  if (page_ != Page::Settings) return;
  switch (selected_) {
    case 0: speed_ = stepSpeed(speed_, direction); break;
    case 1: setting_ai_ = std::clamp(setting_ai_ + direction, 1, 3); break;
    case 2: palette_ = palette_ == PaletteKind::Standard ? PaletteKind::Colorblind : PaletteKind::Standard; break;
    case 3: swap_ = !swap_; break;
    case 4: volume_ = std::clamp(volume_ + 10 * direction, 0, 100); break;
    case 5: fullscreen_ = !fullscreen_; break;
    default: break;
  }
  if (selected_ == 1) ai_level_ = setting_ai_;
}

void Menu::join(const std::string& address) {
  if (address.empty()) return;
  choice_ = std::vector<std::string>{"join", address};
  std::erase(recent_, address);
  recent_.insert(recent_.begin(), address);
  if (recent_.size() > kRecentHosts) recent_.resize(kRecentHosts);
  done_ = true;
}

void Menu::choose() {
  const int n = static_cast<int>(entries().size());
  if (page_ == Page::Join) {
    if (selected_ == n - 1) {
      page_ = Page::Main;
      selected_ = kJoin;
    } else if (selected_ == 0) {
      join(address_);
    } else {
      join(recent_[static_cast<std::size_t>(selected_ - 1)]);
    }
    return;
  }
  if (page_ == Page::Settings) {
    if (selected_ == n - 1) {
      page_ = Page::Main;
      selected_ = static_cast<int>(entries().size()) - 2;  // back on "Settings"
    } else {
      change(+1);
    }
    return;
  }
  const int extra_first = kJoin + 1, settings = extra_first + static_cast<int>(extra_.size());
  if (selected_ == kPlay) {
    choice_ = std::vector<std::string>{"--ai", std::to_string(ai_level_)};
    done_ = true;
  } else if (selected_ == kHost) {
    if (port_ < 1 || port_ > 65535) return;  // an empty port field chooses nothing
    choice_ = std::vector<std::string>{"host", "--port", std::to_string(port_)};
    done_ = true;
  } else if (selected_ == kJoin) {
    page_ = Page::Join;
    selected_ = 0;
  } else if (selected_ < settings) {
    choice_ = extra_[static_cast<std::size_t>(selected_ - extra_first)].args;
    done_ = true;
  } else if (selected_ == settings) {
    page_ = Page::Settings;
    selected_ = 0;
  } else {
    done_ = true;  // Quit
  }
}

std::vector<std::pair<std::string, std::string>> Menu::settingChanges() const {
  std::vector<std::pair<std::string, std::string>> c;
  if (std::abs(speed_ - start_.speed) > 1e-9) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%g", speed_);
    c.emplace_back("speed", buf);
  }
  if (setting_ai_ != start_.ai_level) c.emplace_back("ai", std::to_string(setting_ai_));
  if (palette_ != start_.palette) c.emplace_back("palette", paletteName(palette_));
  if (swap_ != start_.swap_buttons) c.emplace_back("swap-buttons", swap_ ? "true" : "false");
  if (volume_ != start_.volume) c.emplace_back("volume", std::to_string(volume_));
  if (fullscreen_ != start_.fullscreen) c.emplace_back("fullscreen", fullscreen_ ? "true" : "false");
  if (recent_ != start_.recent_hosts) {
    std::string hosts;
    for (const auto& h : recent_) hosts += (hosts.empty() ? "" : " ") + h;
    c.emplace_back("recent-hosts", hosts);
  }
  return c;
}

std::vector<std::string> Menu::recentHosts() const { return recent_; }

bool menuFirst(const std::vector<std::string>& args) {
  static const char* const kModeOptions[] = {"--headless", "--help", "-h", "--ai", "--seed", "--distance", "--speed", "--frames",
                                             "--screenshot"};
  for (const auto& a : args) {
    const std::string name = a.substr(0, a.find('='));
    for (const char* m : kModeOptions)
      if (name == m) return false;
  }
  return true;
}

}  // namespace kumite::client
