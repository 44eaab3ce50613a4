#include "client/menu_window.h"

#include <SFML/Graphics/Font.hpp>
#include <SFML/Graphics/RectangleShape.hpp>
#include <SFML/Graphics/RenderWindow.hpp>
#include <SFML/Graphics/Text.hpp>
#include <SFML/System/Err.hpp>
#include <SFML/System/Sleep.hpp>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "client/font_lookup.h"
#include "client/input_event.h"
#include "client/palette.h"
#include "client/screenshot.h"
#include "client/settings_file.h"
#include "game/replay_folder.h"

namespace kumite::client {
namespace {

// Layout in pixels of a 720-line window, scaled with the height.
constexpr float kTitleY = 70, kFirstRowY = 190, kRowH = 52, kRowW = 640;

sf::Color sfColour(const Rgb& c, sf::Uint8 alpha = 255) { return sf::Color(c.r, c.g, c.b, alpha); }

const char* pageName(Menu::Page p) {
  switch (p) {
    case Menu::Page::Main: return "main";
    case Menu::Page::Join: return "join";
    case Menu::Page::Spectate: return "spectate";
    case Menu::Page::Replays: return "replays";
    case Menu::Page::Settings: return "settings";
  }
  return "?";
}

class MenuWindow {
 public:
  MenuWindow(const ClientOptions& o, std::vector<MenuMode> extra)
      : menu_(o, std::move(extra), replayFolder() ? replayList(*replayFolder()) : std::vector<std::filesystem::path>{}),
        palette_(palette(o.palette)) {
    const auto file = findFont(FontRole::Regular);
    const auto bold = findFont(FontRole::Bold);
    if (!file || !font_.loadFromFile(file->string()))
      throw std::runtime_error("no scalable font found by fontconfig (install fonts-dejavu-core)");
    if (!bold || !bold_.loadFromFile(bold->string())) bold_ = font_;
    std::ostringstream log;  // SFML's context warnings under Xvfb, as in the game window
    std::streambuf* old = sf::err().rdbuf(log.rdbuf());
    if (o.fullscreen)
      window_.create(sf::VideoMode::getDesktopMode(), "Kumite", sf::Style::Fullscreen);
    else
      window_.create(sf::VideoMode(o.size.width, o.size.height), "Kumite",
                     sf::Style::Titlebar | sf::Style::Close | sf::Style::Resize);
    sf::err().rdbuf(old);
    window_.setVerticalSyncEnabled(true);
  }

  Menu& menu() { return menu_; }

  float scale() const { return std::max(0.6f, float(window_.getSize().y) / 720.f); }

  // The entry under window pixel (x, y), or -1.
  int entryAt(int x, int y) const {
    const float s = scale(), w = kRowW * s, left = (float(window_.getSize().x) - w) / 2;
    if (float(x) < left || float(x) > left + w) return -1;
    const float row = (float(y) - kFirstRowY * s) / (kRowH * s);
    if (row < 0) return -1;
    const int i = static_cast<int>(row);
    return i < static_cast<int>(menu_.entries().size()) ? i : -1;
  }

  // The centre of entry `i`, for scripted clicks ("click left X Y" at these pixels).
  void handle(const sf::Event& ev) {
    switch (ev.type) {
      case sf::Event::Closed: closed_ = true; break;
      case sf::Event::KeyPressed: menu_.key(ev.key.code); break;
      case sf::Event::TextEntered:
        if (ev.text.unicode >= 32 && ev.text.unicode < 127) menu_.type(std::string(1, static_cast<char>(ev.text.unicode)));
        break;
      case sf::Event::MouseMoved: menu_.select(entryAt(ev.mouseMove.x, ev.mouseMove.y)); break;
      case sf::Event::MouseButtonPressed:
        if (ev.mouseButton.button == sf::Mouse::Left) menu_.activate(entryAt(ev.mouseButton.x, ev.mouseButton.y));
        break;
      case sf::Event::Resized: window_.setView(sf::View(sf::FloatRect(0, 0, float(ev.size.width), float(ev.size.height)))); break;
      default: break;
    }
  }

  // A scripted command: keys (a letter or digit key also types it, as the keyboard would),
  // clicks at pixels, screenshots, reports.
  void run(const ScriptCommand& c) {
    switch (c.kind) {
      case ScriptCommand::Kind::Key:
        if (!c.down && !c.press) return;
        menu_.key(c.key);
        if (const std::string n = keyName(c.key); n.size() == 1 && std::isalnum(static_cast<unsigned char>(n[0])))
          menu_.type(std::string(1, static_cast<char>(std::tolower(static_cast<unsigned char>(n[0])))));
        return;
      case ScriptCommand::Kind::Click:
        if (c.target == ClickTarget::Pixel) menu_.activate(entryAt(c.x, c.y));
        return;
      case ScriptCommand::Kind::Screenshot:
        draw();
        if (!saveScreenshot(window_, c.path)) std::fprintf(stderr, "kumite: cannot write the screenshot %s\n", c.path.c_str());
        return;
      case ScriptCommand::Kind::Report: {
        const auto e = menu_.entries();
        const auto& sel = e[static_cast<std::size_t>(menu_.selected())];
        std::printf("menu page=%s selected=%d entry=%s value=%s\n", pageName(menu_.page()), menu_.selected(),
                    underscores(sel.label).c_str(), underscores(sel.value).c_str());
        std::fflush(stdout);
        return;
      }
      case ScriptCommand::Kind::Quit: closed_ = true; return;
      default: return;
    }
  }

  bool closed() const { return closed_ || !window_.isOpen(); }
  bool pollEvents() {
    sf::Event ev;
    while (window_.pollEvent(ev)) handle(ev);
    return !closed();
  }

  void draw() {
    const float s = scale(), W = float(window_.getSize().x), H = float(window_.getSize().y);
    window_.clear(sfColour(palette_.sky_bottom));
    sf::RectangleShape band({W, H * 0.42f});
    band.setFillColor(sfColour(palette_.sky_top));
    window_.draw(band);
    text(menu_.title(), W / 2, kTitleY * s, unsigned(54 * s), palette_.text, true);
    const auto entries = menu_.entries();
    const float w = kRowW * s, left = (W - w) / 2;
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const float y = (kFirstRowY + kRowH * float(i)) * s;
      const bool sel = static_cast<int>(i) == menu_.selected();
      sf::RectangleShape row({w, kRowH * s - 6 * s});
      row.setPosition(left, y);
      row.setFillColor(sel ? sfColour(palette_.player, 230) : sf::Color(10, 12, 20, 170));
      window_.draw(row);
      const Rgb ink = sel ? Rgb{20, 20, 28} : palette_.text;
      text(entries[i].label, left + 24 * s, y + 10 * s, unsigned(24 * s), ink, sel, 0);
      if (!entries[i].value.empty()) {
        const bool adjustable = sel && menu_.page() != Menu::Page::Join;
        text(adjustable ? "<  " + entries[i].value + "  >" : entries[i].value, left + w - 24 * s, y + 12 * s, unsigned(21 * s),
             ink, false, 1);
      }
    }
    text("Up/Down choose   Left/Right change   Enter select   Esc back", W / 2, H - 48 * s, unsigned(16 * s), Rgb{190, 194, 204},
         false);
  }

  void show() {
    draw();
    window_.display();
  }

 private:
  static std::string underscores(std::string s) {
    for (char& c : s)
      if (c == ' ') c = '_';
    return s.empty() ? "-" : s;
  }

  void text(const std::string& s, float x, float y, unsigned size, const Rgb& c, bool bold, float align = 0.5f) {
    sf::Text t(sf::String::fromUtf8(s.begin(), s.end()), bold ? bold_ : font_, size);
    t.setFillColor(sfColour(c));
    t.setPosition(std::round(x - t.getLocalBounds().width * align), std::round(y));
    window_.draw(t);
  }

  Menu menu_;
  Palette palette_;
  sf::Font font_, bold_;
  sf::RenderWindow window_;
  bool closed_ = false;
};

}  // namespace

MenuResult runMenu(const ClientOptions& o, const std::vector<ScriptCommand>& script, std::vector<MenuMode> extra) {
  MenuWindow w(o, std::move(extra));
  MenuResult result;
  std::size_t next = 0;
  // One script frame per drawn frame: the menu has no match clock, and a frame count keeps
  // scripted runs exact.
  for (std::uint32_t frame = 0; !w.menu().done() && !w.closed(); ++frame) {
    if (!w.pollEvents()) break;
    while (next < script.size() && script[next].frame <= frame && !w.menu().done() && !w.closed()) w.run(script[next++]);
    result.script_frames = frame + 1;
    w.show();
    if (script.empty()) continue;  // vsync paces a real menu; under Xvfb scripted runs go flat out
    sf::sleep(sf::milliseconds(2));
  }
  result.mode = w.menu().choice();
  if (const auto changes = w.menu().settingChanges(); !changes.empty() && !o.settings_file.empty()) {
    try {
      saveSettings(o.settings_file, changes);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "kumite: settings not saved: %s\n", e.what());
    }
  }
  if (result.mode) {
    std::string line = "menu: kumite";
    for (const auto& a : *result.mode) line += " " + a;
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);
  }
  return result;
}

}  // namespace kumite::client
