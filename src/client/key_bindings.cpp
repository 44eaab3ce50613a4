#include "client/key_bindings.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "client/game_speed.h"
#include "client/input_event.h"

namespace kumite::client {

const std::vector<KeyAction>& keyActions() {
  static const std::vector<KeyAction> kActions = [] {
    using Key = sf::Keyboard;
    std::vector<KeyAction> a = {
        {"forward", "step forward on the rail", {Key::W}},
        {"back", "step back on the rail", {Key::S}},
        {"duck", "duck: lower the pelvis while held", {Key::F}},
        {"rise", "rise: raise the pelvis back while held", {Key::E}},
        {"orbit-left", "turn the camera left", {Key::A}},
        {"orbit-right", "turn the camera right", {Key::D}},
        {"tilt-up", "tilt the camera up", {Key::Up}},
        {"tilt-down", "tilt the camera down", {Key::Down}},
        {"controls", "pause and show the controls", {Key::Escape}},
        {"pause", "pause or resume", {Key::Space}},
        {"top-view", "top view", {Key::T}},
        {"side-view", "side view", {Key::V}},
        {"orbit-view", "orbit view", {Key::C}},
        {"slower", "game speed down a step", {Key::Subtract, Key::Hyphen}},
        {"faster", "game speed up a step", {Key::Add, Key::Equal}},
        {"mute", "sound on or off", {Key::M}},
        {"overlay", "frame, planner and network numbers", {Key::F3}},
        {"fullscreen", "fullscreen on or off", {Key::F11}},
        {"screenshot", "screenshot to the pictures folder", {Key::F12}},
        {"restart", "new match (from the pause or end screen)", {Key::R}},
        {"quit", "quit (from the pause or end screen)", {Key::Q}},
    };
    // One action per game-speed step, named by its number key.
    for (std::size_t i = 0; i < kGameSpeeds.size(); ++i) {
      char what[48];
      std::snprintf(what, sizeof what, "game speed %gx", kGameSpeeds[i]);
      const int n = static_cast<int>(i) + 1;
      a.push_back(
          {"speed-" + std::to_string(n), what, {static_cast<Key::Key>(Key::Num0 + n), static_cast<Key::Key>(Key::Numpad0 + n)}});
    }
    return a;
  }();
  return kActions;
}

std::string keyName(sf::Keyboard::Key key) {
  using Key = sf::Keyboard;
  if (key >= Key::A && key <= Key::Z) return std::string(1, static_cast<char>('A' + (key - Key::A)));
  if (key >= Key::Num0 && key <= Key::Num9) return std::string(1, static_cast<char>('0' + (key - Key::Num0)));
  if (key >= Key::F1 && key <= Key::F15) return "F" + std::to_string(1 + (key - Key::F1));
  switch (key) {
    case Key::Escape: return "Esc";
    case Key::Space: return "Space";
    case Key::Enter: return "Enter";
    case Key::Up: return "Up";
    case Key::Down: return "Down";
    case Key::Left: return "Left";
    case Key::Right: return "Right";
    case Key::Add: return "+";
    case Key::Subtract: return "-";
    case Key::Tab: return "Tab";
    default: return "?";
  }
}

KeyBindings::KeyBindings() {
  for (const auto& a : keyActions()) keys_.push_back(a.defaults);
}

void KeyBindings::bind(const std::string& action, const std::string& key) {
  const auto& actions = keyActions();
  const auto it = std::find_if(actions.begin(), actions.end(), [&](const KeyAction& a) { return a.name == action; });
  if (it == actions.end()) throw std::invalid_argument("no key action '" + action + "'");
  const auto k = keyFromName(key);
  if (!k)
    throw std::invalid_argument("'" + key +
                                "' (key names: A-Z, 0-9, F1-F15, Esc, Space, Enter, Up, Down, Left, Right, Tab, +, -)");
  keys_[static_cast<std::size_t>(it - actions.begin())] = {*k};
}

std::string KeyBindings::conflict() const {
  const auto& actions = keyActions();
  for (std::size_t i = 0; i < keys_.size(); ++i)
    for (std::size_t j = i + 1; j < keys_.size(); ++j)
      for (const auto k : keys_[i])
        if (std::find(keys_[j].begin(), keys_[j].end(), k) != keys_[j].end())
          return keyName(k) + " is bound to both " + actions[i].name + " and " + actions[j].name;
  return "";
}

sf::Keyboard::Key KeyBindings::translate(sf::Keyboard::Key physical) const {
  const auto& actions = keyActions();
  for (std::size_t i = 0; i < keys_.size(); ++i)
    if (std::find(keys_[i].begin(), keys_[i].end(), physical) != keys_[i].end()) return actions[i].defaults.front();
  for (const auto& a : actions)
    if (std::find(a.defaults.begin(), a.defaults.end(), physical) != a.defaults.end()) return sf::Keyboard::Unknown;
  return physical;
}

std::vector<sf::Keyboard::Key> KeyBindings::keysOf(const std::string& action) const {
  const auto& actions = keyActions();
  for (std::size_t i = 0; i < actions.size(); ++i)
    if (actions[i].name == action) return keys_[i];
  return {};
}

}  // namespace kumite::client
