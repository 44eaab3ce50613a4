#pragma once
// Which key does what. Every key the game uses is an action with a name (the settings file's
// [keys] section and --keys.NAME use it) and default keys (QWERTY); a player on AZERTY or
// Dvorak binds the actions to other keys. Translation happens before Controls sees a key:
// a bound key becomes the action's default key, so Controls keeps one meaning per key.

#include <SFML/Window/Keyboard.hpp>
#include <string>
#include <vector>

namespace kumite::client {

/// One thing a key does.
struct KeyAction {
  std::string name;                         ///< e.g. "forward"
  std::string what;                         ///< e.g. "step forward on the rail"
  std::vector<sf::Keyboard::Key> defaults;  ///< the first is the one Controls understands
};

/// Every action the game's keys have, in the order the help lists them.
const std::vector<KeyAction>& keyActions();

/// The name scripts and the settings file use for `key` ("W", "F11", "Esc", "Space", "+"); "?" if none.
std::string keyName(sf::Keyboard::Key key);

/// The keys bound to each action.
class KeyBindings {
 public:
  /// The defaults.
  KeyBindings();
  /// Binds `action` to the key named `key` (keyFromName) alone: its default keys stop doing
  /// it. Throws std::invalid_argument naming the action or the key when either is unknown.
  void bind(const std::string& action, const std::string& key);
  /// "" when no key does two things, else e.g. "Q is bound to both orbit-left and quit".
  std::string conflict() const;
  /// What Controls should see for `physical`: the default key of the action bound to it;
  /// Unknown for a default key whose action was bound elsewhere; other keys unchanged.
  sf::Keyboard::Key translate(sf::Keyboard::Key physical) const;
  /// The keys of `action` (empty for an unknown name).
  std::vector<sf::Keyboard::Key> keysOf(const std::string& action) const;

 private:
  std::vector<std::vector<sf::Keyboard::Key>> keys_;  // per keyActions() entry
};

}  // namespace kumite::client
