#pragma once
// The local window's instant replay ("watch it at normal speed"): key I replays the last
// 3 s of game time at 1.0x from the recorded frames (I or Esc again: back at once), then the
// match resumes where it stood. With --replay-hits it also starts after each of the
// player's own scoring hits. When the match is over, F5-F7 replay its three hardest hits the
// same way (the match summary lists them and its buttons press those keys). A banner says that what shows is a replay.

#include "client/hud.h"
#include "client/palette.h"
#include "client/window_mode.h"
#include "game/instant_replay.h"

namespace kumite::client {

/// The instant replay's key and banner.
class InstantReplayMode final : public WindowMode {
 public:
  /// Works on `session` (which outlives the mode).
  InstantReplayMode(InstantReplaySession& session, const Palette& palette);

  bool handle(const InputEvent& e, const Viewport& viewport) override;
  bool drive(double wall_seconds) override;
  std::uint32_t scriptClock(std::uint32_t window_clock) const override;
  void draw(sf::RenderTarget& target, const Viewport& viewport) override;
  std::string reportFields() const override;

 private:
  InstantReplaySession& session_;
  Palette palette_;
  Hud hud_;  // for its font
  int replays_ = 0;
  std::uint32_t replayed_frames_ = 0;  // display frames spent in instant replays (they count on the script clock)
};

}  // namespace kumite::client
