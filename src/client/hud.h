#pragma once
// The 2D layer over the scene, drawn with SFML: both scores, the hands' tasks, game speed,
// points popping up at hits, the hit flash, the pause/help and match-over screens, "waiting
// for opponent", and the F3 overlay. Text uses DejaVu Sans (Debian's fonts-dejavu-core), or
// whichever sans font fontconfig finds without it (font_lookup.h).

#include <SFML/Graphics/Font.hpp>
#include <SFML/Graphics/RenderTarget.hpp>
#include <array>
#include <string>
#include <vector>

#include "client/camera.h"
#include "client/palette.h"
#include "kumite/control/task.h"
#include "kumite/game/session.h"

namespace kumite::client {

/// A points popup placed on screen.
struct ScreenPopup {
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  int points = 0;  ///< 0: "blocked"
  Rgb colour;
  double alpha = 1;
};

/// Timing of the window's own frames, for the overlay.
struct FrameTiming {
  double frame_ms = 0;  ///< smoothed wall time per drawn frame
};

/// Everything one HUD frame shows.
struct HudInput {
  /// The parts every frame has; the rest keep their defaults until set.
  HudInput(const Viewport& v, const Palette& p, const MatchState& s) : viewport(v), palette(p), state(s) {}

  Viewport viewport;
  const Palette& palette;
  const MatchState& state;  ///< the newest confirmed state (scores, result)
  int local = 0;
  ScoreParams score_rules;  ///< the match's scoring rules (points to win; the arms' recovery under the panels)
  std::string round_label;  ///< over the scores instead of "first to N" (empty: that)
  std::string opponent_name = "AI";
  FighterTasks local_tasks{};
  double game_speed = 0.2;
  bool paused = false;
  bool help = false;
  bool overlay = false;
  bool muted = false;  ///< M pressed
  bool sound = true;   ///< an audio device plays (false: --mute or none)
  bool swap_buttons = false;
  SessionStatus status;
  FrameTiming timing;
  std::vector<ScreenPopup> popups;
  double flash = 0;
  std::vector<std::string> notices;     ///< recent session messages (desync, peer lost)
  bool network = false;                 ///< a network match: the round trip and input delay are shown
  bool desync_corrected = false;        ///< a desync was corrected a moment ago: a warning is shown
  std::array<FighterTasks, 2> tasks{};  ///< spectating: both players' tasks (status.spectating)
  bool summary = false;                 ///< the match summary shows over the HUD: no result screen of its own
};

/// The HUD's fonts and drawing.
class Hud {
 public:
  /// Loads the fonts; without any, hasFont() is false and the window refuses to start.
  Hud();
  /// True if text can be drawn.
  bool hasFont() const { return has_font_; }
  /// Draws `in` with SFML onto `target` (its view must map pixels 1:1).
  void draw(sf::RenderTarget& target, const HudInput& in) const;
  /// Draws one line of text in the HUD's font (`align` 0 left, 0.5 centred, 1 right).
  void label(sf::RenderTarget& target, const std::string& s, float x, float y, unsigned size, const Rgb& c, bool bold = false,
             float align = 0) const {
    text(target, s, x, y, size, c, bold, align);
  }

 private:
  void text(sf::RenderTarget& t, const std::string& s, float x, float y, unsigned size, const Rgb& c, bool bold = false,
            float align = 0, double alpha = 1, bool mono = false) const;
  void scorePanel(sf::RenderTarget& t, const HudInput& in, int fighter, bool right) const;
  void centrePanel(sf::RenderTarget& t, const HudInput& in, float w, float h, float& x, float& y) const;
  void helpScreen(sf::RenderTarget& t, const HudInput& in) const;
  void matchOverScreen(sf::RenderTarget& t, const HudInput& in) const;
  void overlay(sf::RenderTarget& t, const HudInput& in) const;
  void networkLine(sf::RenderTarget& t, const HudInput& in) const;
  void warning(sf::RenderTarget& t, const HudInput& in, const std::string& s, float y) const;

  sf::Font regular_, bold_, mono_;
  bool has_font_ = false, has_bold_ = false, has_mono_ = false;
};

/// How a task reads in the HUD ("punch head", "move", "guard").
std::string taskLabel(const Task& task);

}  // namespace kumite::client
