#include "client/input_event.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <utility>

namespace kumite::client {

InputEvent InputEvent::mouse(InputKind kind, sf::Mouse::Button button, int x, int y, bool shift) {
  InputEvent e;
  e.kind = kind;
  e.button = button;
  e.x = x;
  e.y = y;
  e.shift = shift;
  return e;
}

InputEvent InputEvent::moveTo(int x, int y) {
  InputEvent e;
  e.kind = InputKind::MouseMove;
  e.x = x;
  e.y = y;
  return e;
}

InputEvent InputEvent::keyEvent(InputKind kind, sf::Keyboard::Key key, bool shift) {
  InputEvent e;
  e.kind = kind;
  e.key = key;
  e.shift = shift;
  return e;
}

std::optional<InputEvent> fromSfml(const sf::Event& ev) {
  const bool shift = sf::Keyboard::isKeyPressed(sf::Keyboard::LShift) || sf::Keyboard::isKeyPressed(sf::Keyboard::RShift);
  switch (ev.type) {
    case sf::Event::MouseButtonPressed:
      return InputEvent::mouse(InputKind::MouseDown, ev.mouseButton.button, ev.mouseButton.x, ev.mouseButton.y, shift);
    case sf::Event::MouseButtonReleased:
      return InputEvent::mouse(InputKind::MouseUp, ev.mouseButton.button, ev.mouseButton.x, ev.mouseButton.y, shift);
    case sf::Event::MouseMoved: return InputEvent::moveTo(ev.mouseMove.x, ev.mouseMove.y);
    case sf::Event::MouseWheelScrolled: {
      if (ev.mouseWheelScroll.wheel != sf::Mouse::VerticalWheel) return std::nullopt;
      InputEvent e = InputEvent::moveTo(ev.mouseWheelScroll.x, ev.mouseWheelScroll.y);
      e.kind = InputKind::Wheel;
      e.wheel = ev.mouseWheelScroll.delta;
      return e;
    }
    case sf::Event::KeyPressed: return InputEvent::keyEvent(InputKind::KeyDown, ev.key.code, ev.key.shift);
    case sf::Event::KeyReleased: return InputEvent::keyEvent(InputKind::KeyUp, ev.key.code, ev.key.shift);
    case sf::Event::LostFocus: {
      InputEvent e;
      e.kind = InputKind::FocusLost;
      return e;
    }
    case sf::Event::Resized: {
      InputEvent e;
      e.kind = InputKind::Resized;
      e.x = static_cast<int>(ev.size.width);
      e.y = static_cast<int>(ev.size.height);
      return e;
    }
    case sf::Event::Closed: {
      InputEvent e;
      e.kind = InputKind::Closed;
      return e;
    }
    default: return std::nullopt;
  }
}

std::optional<sf::Keyboard::Key> keyFromName(const std::string& name) {
  std::string n = name;
  std::transform(n.begin(), n.end(), n.begin(), [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  if (n.size() == 1 && n[0] >= 'A' && n[0] <= 'Z') return static_cast<sf::Keyboard::Key>(sf::Keyboard::A + (n[0] - 'A'));
  if (n.size() == 1 && n[0] >= '0' && n[0] <= '9') return static_cast<sf::Keyboard::Key>(sf::Keyboard::Num0 + (n[0] - '0'));
  if (n.size() >= 2 && n.size() <= 3 && n[0] == 'F' && std::all_of(n.begin() + 1, n.end(), ::isdigit)) {
    const int k = std::stoi(n.substr(1));
    if (k >= 1 && k <= 15) return static_cast<sf::Keyboard::Key>(sf::Keyboard::F1 + (k - 1));
  }
  static const std::array<std::pair<const char*, sf::Keyboard::Key>, 19> named{{
      {"ESC", sf::Keyboard::Escape},
      {"ESCAPE", sf::Keyboard::Escape},
      {"SPACE", sf::Keyboard::Space},
      {"ENTER", sf::Keyboard::Enter},
      {"UP", sf::Keyboard::Up},
      {"DOWN", sf::Keyboard::Down},
      {"LEFT", sf::Keyboard::Left},
      {"RIGHT", sf::Keyboard::Right},
      {"+", sf::Keyboard::Add},
      {"PLUS", sf::Keyboard::Add},
      {"-", sf::Keyboard::Subtract},
      {"MINUS", sf::Keyboard::Subtract},
      {"SHIFT", sf::Keyboard::LShift},
      {"TAB", sf::Keyboard::Tab},
      {"HOME", sf::Keyboard::Home},
      {"END", sf::Keyboard::End},
      {",", sf::Keyboard::Comma},
      {".", sf::Keyboard::Period},
      {"BACKSPACE", sf::Keyboard::Backspace},
  }};
  for (const auto& [k, v] : named)
    if (n == k) return v;
  return std::nullopt;
}

}  // namespace kumite::client
