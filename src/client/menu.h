#pragma once
// The main menu's state, without a window (menu_window.h draws it): pages of entries, the
// selection, the values the player sets on them, and what was finally chosen, which is the
// command line of a mode ("--ai 2", "host --port 7777", "join HOST"), so the menu starts
// exactly what the command line would. Keys and clicks come in as calls, so the tests drive
// every path without X.

#include <SFML/Window/Keyboard.hpp>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "client/client_options.h"

namespace kumite::client {

/// A mode another part of the game adds to the main menu (spectate, replays): its label and
/// the command line it runs.
struct MenuMode {
  std::string label;
  std::vector<std::string> args;
};

/// The main menu.
class Menu {
 public:
  /// Which page shows.
  enum class Page { Main, Join, Spectate, Replays, Settings };
  /// One line of a page: a label and, for entries with a value, the value ("level 2").
  struct Entry {
    std::string label;
    std::string value;
  };

  /// Starts on the main page with the values of `o` (the settings file's and the command
  /// line's); `extra` modes are listed after Replays; `replays` are the records the Replays
  /// page lists (newest first; replayList()).
  Menu(const ClientOptions& o, std::vector<MenuMode> extra = {}, std::vector<std::filesystem::path> replays = {});

  /// A key: Up/Down select, Left/Right change the selected value, Enter chooses, Esc goes
  /// back (quits from the main page), Backspace deletes from the field being typed.
  void key(sf::Keyboard::Key k);
  /// Typed text: the join or spectate page's address field, or the port while Host is selected.
  void type(const std::string& text);
  /// Selects entry `index` of the page (mouse hover); out of range: nothing.
  void select(int index);
  /// Selects and chooses entry `index` (mouse click).
  void activate(int index);

  /// The page showing.
  Page page() const { return page_; }
  /// The page's title.
  std::string title() const;
  /// The page's entries.
  std::vector<Entry> entries() const;
  /// The selected entry.
  int selected() const { return selected_; }
  /// The join page's address as typed.
  const std::string& address() const { return address_; }

  /// True once the player chose a mode or quit.
  bool done() const { return done_; }
  /// The chosen mode's command line (what follows "kumite"); nullopt for Quit.
  const std::optional<std::vector<std::string>>& choice() const { return choice_; }
  /// The settings the player changed on the settings page, as settings-file lines.
  std::vector<std::pair<std::string, std::string>> settingChanges() const;
  /// The join addresses to remember, newest first (the chosen one leads).
  std::vector<std::string> recentHosts() const;

 private:
  void change(int direction);
  void choose();
  void join(const std::string& address);
  void remember(const std::string& address);
  bool addressPage() const { return page_ == Page::Join || page_ == Page::Spectate; }

  Page page_ = Page::Main;
  int selected_ = 0;
  std::vector<MenuMode> extra_;
  std::vector<std::filesystem::path> replays_;
  int ai_level_;
  int practice_ = 0;  // which sparring partner (kPractice in menu.cpp)
  int port_;
  std::string port_text_;
  std::string address_;
  std::vector<std::string> recent_;
  // The settings page's values, and where they started.
  ClientOptions start_;
  double speed_;
  int setting_ai_;
  PaletteKind palette_;
  bool swap_;
  int volume_;
  bool fullscreen_;
  bool replay_hits_;  // the instant replay after each of the player's scoring hits
  bool done_ = false;
  std::optional<std::vector<std::string>> choice_;
};

/// The records the Replays page lists: the newest `limit` of `folder` (the kept matches) and
/// of its saved/ folder (the match summary's Save), newest first.
std::vector<std::filesystem::path> replayList(const std::filesystem::path& folder, std::size_t limit = 8);

/// True when `args` (no subcommand) name no mode: no --headless, --help, --ai, --seed,
/// --distance, --speed, --frames, --screenshot, --practice or --tutorial. Then `kumite` opens the main menu.
bool menuFirst(const std::vector<std::string>& args);

/// `args` without the options that name a mode (those menuFirst looks for) or belong to the
/// local match (--record, --punch-every), with their values, and without --script-start: the
/// window's own options (--size, --mute, --data, --script...), for the main menu that a match
/// started from the command line goes back to.
std::vector<std::string> windowArgs(const std::vector<std::string>& args);

}  // namespace kumite::client
