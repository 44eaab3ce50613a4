#pragma once
// The command line of `kumite` with no subcommand: a local match against the AI in a window.
// Parsing is pure (no window, no display), so the tests check every rule without X.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "client/palette.h"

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
  bool hud = true;                  ///< false: draw the scene alone (--no-hud)
  std::string screenshot;           ///< write a PNG here after the frames (empty: none)
  std::optional<long long> frames;  ///< step this many frames deterministically, then exit
  std::string script;               ///< synthetic input events (empty: none)
  std::string record;               ///< also save the match record here (empty: only the replays folder)
  bool replay_hits = false;         ///< an instant replay after each of the player's scoring hits
  std::optional<std::string> data;  ///< --data DIR
  std::string help_text;            ///< the option list, for --help
};

/// Parses `args` (the command line without the program name). Throws app::UsageError for
/// unknown options and values out of range, with a message naming the option.
ClientOptions parseClientOptions(const std::vector<std::string>& args);

/// Parses "WxH" (e.g. "1280x720"); nullopt unless both are in 320..7680.
std::optional<WindowSize> parseWindowSize(const std::string& text);

}  // namespace kumite::client
