#pragma once
// The command line of `kumite` with no subcommand: a local match against the AI in a window,
// over the player's settings file. Parsing is pure (no window, no display), so the tests
// check every rule without X.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "client/key_bindings.h"
#include "client/palette.h"
#include "kumite/control/sparring.h"

namespace kumite::client {

/// Window size in pixels.
struct WindowSize {
  unsigned width = 1280;
  unsigned height = 720;
};

/// Everything the options decide.
struct ClientOptions {
  bool help = false;
  int ai_level = 2;  ///< 1 (easiest) to 3
  std::uint64_t seed = 1;
  double distance = 0;        ///< m between the fighters at the start (0: the model's)
  double speed = 0.2;         ///< game speed, fraction of real time
  bool swap_buttons = false;  ///< left button drives the right hand and vice versa
  PaletteKind palette = PaletteKind::Standard;
  WindowSize size;
  bool mute = false;
  int volume = 100;         ///< sound volume, 0-100 %
  bool fullscreen = false;  ///< start fullscreen (F11 switches)
  KeyBindings keys;
  std::vector<std::string> recent_hosts;    ///< join addresses used last, newest first (settings file only)
  std::filesystem::path settings_file;      ///< where the settings were read from (and changes go); empty: none
  bool hud = true;                          ///< false: draw the scene alone (--no-hud)
  std::string screenshot;                   ///< write a PNG here after the frames (empty: none)
  std::optional<long long> frames;          ///< step this many frames deterministically, then exit
  std::string script;                       ///< synthetic input events (empty: none)
  std::uint32_t script_start = 0;           ///< --script-start: the script's frame that is this run's frame 0
  std::string record;                       ///< also save the match record here (empty: only the replays folder)
  bool replay_hits = false;                 ///< an instant replay after each of the player's scoring hits
  std::optional<SparringOptions> practice;  ///< --practice KIND: a round against a sparring partner that nothing ends
  double punch_every = 2;                   ///< --punch-every: s of game time between the punching partner's punches
  bool tutorial = false;                    ///< --tutorial: the steps that teach the controls
  std::optional<std::string> data;          ///< --data DIR
  std::string help_text;                    ///< the option list, for --help
};

/// Parses `args` (the command line without the program name) over the settings file
/// `settings` (settings_file.h; none when empty or missing): the command line wins. Throws
/// UsageError for unknown options and values out of range, with a message naming the
/// option and, for the file's, the file.
ClientOptions parseClientOptions(const std::vector<std::string>& args, const std::filesystem::path& settings = {});

/// Parses "WxH" (e.g. "1280x720"); nullopt unless both are in 320..7680.
std::optional<WindowSize> parseWindowSize(const std::string& text);

}  // namespace kumite::client
