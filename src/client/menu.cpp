#include "client/menu.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <iterator>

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

// The main page's fixed entries before the extra modes (then Settings and Quit).
enum MainEntry { kPlay = 0, kPractice, kTutorial, kHost, kJoin, kSpectate, kReplays, kExtraFirst };

// The sparring partners the Practice entry offers (Left/Right): kind and seconds between punches.
struct PracticeChoice {
  const char* kind;
  const char* every;  // --punch-every (punch only)
  const char* label;
};
constexpr PracticeChoice kPractices[] = {{"guard", "", "partner guards"},
                                         {"block", "", "partner blocks"},
                                         {"punch", "1", "partner punches every 1 s"},
                                         {"punch", "2", "partner punches every 2 s"},
                                         {"punch", "4", "partner punches every 4 s"}};
constexpr int kPracticeCount = static_cast<int>(std::size(kPractices));

}  // namespace

Menu::Menu(const ClientOptions& o, std::vector<MenuMode> extra, std::vector<std::filesystem::path> replays)
    : extra_(std::move(extra)),
      replays_(std::move(replays)),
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
      fullscreen_(o.fullscreen),
      replay_hits_(o.replay_hits) {}

std::string Menu::title() const {
  switch (page_) {
    case Page::Main: return "KUMITE";
    case Page::Join: return "JOIN A MATCH";
    case Page::Spectate: return "WATCH A MATCH";
    case Page::Replays: return "REPLAYS";
    case Page::Settings: return "SETTINGS";
  }
  return "";
}

std::vector<Menu::Entry> Menu::entries() const {
  std::vector<Entry> e;
  switch (page_) {
    case Page::Main:
      e.push_back({"Play against the AI", "level " + std::to_string(ai_level_)});
      e.push_back({"Practice", kPractices[practice_].label});
      e.push_back({"Tutorial", ""});
      e.push_back({"Host a match", "port " + port_text_});
      e.push_back({"Join a match", ""});
      e.push_back({"Watch a match", ""});
      e.push_back({"Replays", std::to_string(replays_.size()) + (replays_.size() == 1 ? " record" : " records")});
      for (const auto& m : extra_) e.push_back({m.label, ""});
      e.push_back({"Settings", ""});
      e.push_back({"Quit", ""});
      break;
    case Page::Join:
    case Page::Spectate:
      e.push_back({"Address",
                   address_.empty() ? (page_ == Page::Join ? "type HOST[:PORT]" : "type HOST[:PORT] or redis://...") : address_});
      for (const auto& h : recent_) e.push_back({h, "used before"});
      e.push_back({"Back", ""});
      break;
    case Page::Replays:
      for (const auto& r : replays_) {
        std::string name = r.stem().string();
        if (name.size() > 44) name = name.substr(0, 43) + "\xE2\x80\xA6";
        e.push_back({name, r.parent_path().filename() == "saved" ? "saved" : ""});
      }
      e.push_back({"Back", ""});
      break;
    case Page::Settings:
      e.push_back({"Game speed", speedText(speed_)});
      e.push_back({"AI level", std::to_string(setting_ai_)});
      e.push_back({"Palette", paletteName(palette_)});
      e.push_back({"Swap mouse buttons", swap_ ? "on" : "off"});
      e.push_back({"Volume", std::to_string(volume_) + "%"});
      e.push_back({"Fullscreen", fullscreen_ ? "on" : "off"});
      e.push_back({"Replay my scoring hits", replay_hits_ ? "on" : "off"});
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
      if (addressPage() && !address_.empty()) address_.pop_back();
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
    if (addressPage()) {
      // Host names, IPv4 and [IPv6]:port: letters, digits and . - : [ ]; a spectator's redis:// URL also '/'
      if ((std::isalnum(u) || c == '.' || c == '-' || c == ':' || c == '[' || c == ']' ||
           (c == '/' && page_ == Page::Spectate)) &&
          address_.size() < kMaxAddress) {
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
    if (selected_ == kPractice) practice_ = (practice_ + direction + kPracticeCount) % kPracticeCount;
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
    case 6: replay_hits_ = !replay_hits_; break;
    default: break;
  }
  if (selected_ == 1) ai_level_ = setting_ai_;
}

void Menu::remember(const std::string& address) {
  std::erase(recent_, address);
  recent_.insert(recent_.begin(), address);
  if (recent_.size() > kRecentHosts) recent_.resize(kRecentHosts);
}

void Menu::join(const std::string& address) {
  if (address.empty()) return;
  choice_ = std::vector<std::string>{page_ == Page::Spectate ? "spectate" : "join", address};
  remember(address);
  done_ = true;
}

void Menu::choose() {
  const int n = static_cast<int>(entries().size());
  if (page_ == Page::Replays) {
    if (selected_ == n - 1) {
      page_ = Page::Main;
      selected_ = kReplays;
    } else {
      choice_ = std::vector<std::string>{"replay", replays_[static_cast<std::size_t>(selected_)].string()};
      done_ = true;
    }
    return;
  }
  if (addressPage()) {
    if (selected_ == n - 1) {
      selected_ = page_ == Page::Join ? kJoin : kSpectate;
      page_ = Page::Main;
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
  const int extra_first = kExtraFirst, settings = extra_first + static_cast<int>(extra_.size());
  if (selected_ == kPlay) {
    choice_ = std::vector<std::string>{"--ai", std::to_string(ai_level_)};
    done_ = true;
  } else if (selected_ == kPractice) {
    const PracticeChoice& p = kPractices[practice_];
    choice_ = std::vector<std::string>{"--practice", p.kind};
    if (*p.every) choice_->insert(choice_->end(), {"--punch-every", p.every});
    done_ = true;
  } else if (selected_ == kTutorial) {
    choice_ = std::vector<std::string>{"--tutorial"};
    done_ = true;
  } else if (selected_ == kSpectate) {
    page_ = Page::Spectate;
    selected_ = 0;
  } else if (selected_ == kReplays) {
    page_ = Page::Replays;
    selected_ = 0;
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
  if (replay_hits_ != start_.replay_hits) c.emplace_back("replay-hits", replay_hits_ ? "true" : "false");
  if (recent_ != start_.recent_hosts) {
    std::string hosts;
    for (const auto& h : recent_) hosts += (hosts.empty() ? "" : " ") + h;
    c.emplace_back("recent-hosts", hosts);
  }
  return c;
}

std::vector<std::string> Menu::recentHosts() const { return recent_; }

std::vector<std::filesystem::path> replayList(const std::filesystem::path& folder, std::size_t limit) {
  std::vector<std::filesystem::path> all;
  for (const auto& dir : {folder, folder / "saved"}) {
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(dir, ec))
      if (e.is_regular_file(ec) && e.path().extension() == ".kmr") all.push_back(e.path());
  }
  // Newest first by the file's time: the kept matches' names start with the time, the saved ones' need not.
  std::vector<std::pair<std::filesystem::file_time_type, std::filesystem::path>> dated;
  for (const auto& p : all) {
    std::error_code ec;
    dated.emplace_back(std::filesystem::last_write_time(p, ec), p);
  }
  std::sort(dated.begin(), dated.end(),
            [](const auto& a, const auto& b) { return a.first != b.first ? a.first > b.first : a.second > b.second; });
  std::vector<std::filesystem::path> out;
  for (std::size_t i = 0; i < dated.size() && i < limit; ++i) out.push_back(dated[i].second);
  return out;
}

namespace {

// The options that name a mode (so no menu first); `value`: the next word is its value.
struct ModeOption {
  const char* name;
  bool value;
};
constexpr ModeOption kModeOptions[] = {{"--headless", false},  {"--help", false},    {"-h", false},        {"--ai", true},
                                       {"--seed", true},       {"--distance", true}, {"--speed", true},    {"--frames", true},
                                       {"--screenshot", true}, {"--practice", true}, {"--tutorial", false}};

// The local match's own options that name no mode, and the menu's hand-over of the script.
constexpr ModeOption kMatchOptions[] = {{"--record", true}, {"--punch-every", true}, {"--script-start", true}};

template <std::size_t N>
const ModeOption* optionIn(const ModeOption (&list)[N], const std::string& arg) {
  const std::string name = arg.substr(0, arg.find('='));
  for (const ModeOption& m : list)
    if (name == m.name) return &m;
  return nullptr;
}

}  // namespace

bool menuFirst(const std::vector<std::string>& args) {
  return std::none_of(args.begin(), args.end(), [](const std::string& a) { return optionIn(kModeOptions, a) != nullptr; });
}

std::vector<std::string> windowArgs(const std::vector<std::string>& args) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const ModeOption* m = optionIn(kModeOptions, args[i]);
    if (!m) m = optionIn(kMatchOptions, args[i]);
    if (!m)
      out.push_back(args[i]);
    else if (m->value && args[i].find('=') == std::string::npos)
      ++i;  // its value goes too
  }
  return out;
}

}  // namespace kumite::client
