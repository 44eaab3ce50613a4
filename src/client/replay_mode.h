#pragma once
// The replay window's own part (kumite replay FILE): the timeline bar (click or drag to
// seek), the seek keys, playback speeds up to 4x, the other fighter's tasks (both HUDs), a
// banner with the time and speed, and a free camera whose pivot W/S move.
//
// Keys: Space pause, Left/Right -/+5 s, ',' / '.' one frame back / forward (pausing),
// Home/End first/last frame, + / - and 1-8 speed (0.12 0.16 0.2 0.35 0.5 1 2 4), Tab the
// other fighter's side, W/S move the camera, F camera follows again; A/D, Up/Down, wheel,
// T/V/C as in a match.

#include <vector>

#include "client/hud.h"
#include "client/palette.h"
#include "client/window_mode.h"
#include "kumite/game/replay_session.h"

namespace kumite::client {

/// The playback speeds the keys step through, fractions of real time.
inline constexpr std::array<double, 8> kReplaySpeeds{0.12, 0.16, 0.2, 0.35, 0.5, 1.0, 2.0, 4.0};

/// Where the timeline bar is drawn and clicked, pixels.
struct TimelineBar {
  float x = 0, y = 0, width = 0, height = 0;
  /// The bar of a window of `viewport`'s size.
  static TimelineBar of(const Viewport& viewport);
  /// True if (px, py) is on the bar (with a few pixels of slack above and below).
  bool contains(double px, double py) const;
  /// The frame at pixel column `px` for frames first..last.
  std::uint32_t frameAt(double px, std::uint32_t first, std::uint32_t last) const;
};

/// The replay window's keys, bar and banner.
class ReplayMode final : public WindowMode {
 public:
  /// Drives `session` (which outlives the mode); `names` are the fighters'.
  ReplayMode(ReplaySession& session, const Palette& palette, std::array<std::string, 2> names);

  bool handle(const InputEvent& e, const Viewport& viewport) override;
  void tick(double wall_seconds) override;
  bool drive(double wall_seconds) override;
  std::uint32_t scriptClock(std::uint32_t) const override { return display_frames_; }
  void placeCamera(Eigen::Vector3d& pivot, Eigen::Vector3d& forward) override;
  void draw(sf::RenderTarget& target, const Viewport& viewport) override;
  std::string reportFields() const override;

  /// Wall time of the slowest seek so far, ms.
  double slowestSeekMs() const { return slowest_seek_ms_; }

 private:
  void seek(std::int64_t frame);
  void stepSpeed(int direction);

  ReplaySession& session_;
  Palette palette_;
  std::array<std::string, 2> names_;
  Hud hud_;  // for its font
  bool dragging_ = false;
  int move_ = 0;                                   // W/S held: +1 forward, -1 back
  Eigen::Vector3d pan_ = Eigen::Vector3d::Zero();  // the free camera's pivot offset, m
  Eigen::Vector3d forward_ = Eigen::Vector3d::UnitX();
  std::uint32_t display_frames_ = 0;
  double display_accum_ = 0;
  double slowest_seek_ms_ = 0;
  int seeks_ = 0;
};

}  // namespace kumite::client
