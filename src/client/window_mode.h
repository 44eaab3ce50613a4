#pragma once
// A window mode adds keys, drawing and its own time-keeping to the game window, which never
// learns what it is: the replay window's timeline and seek keys, the local window's
// instant replay. The window gives it every input first and lets it draw over the HUD.

#include <Eigen/Core>
#include <SFML/Graphics/RenderTarget.hpp>
#include <cstdint>
#include <string>

#include "client/camera.h"
#include "client/input_event.h"

namespace kumite::client {

/// What a mode adds to the window.
class WindowMode {
 public:
  virtual ~WindowMode() = default;
  /// Sees every input before the controls; true if it used it (the controls never see it).
  virtual bool handle(const InputEvent& e, const Viewport& viewport) = 0;
  /// Real time passes (play()): `wall_seconds` of it, before the session is updated.
  virtual void tick(double wall_seconds) { (void)wall_seconds; }
  /// Stepped runs (runFrames): one display frame of `wall_seconds` passes. Returns true if the
  /// mode moved the match itself, so the window does not step its local session.
  virtual bool drive(double wall_seconds) {
    (void)wall_seconds;
    return false;
  }
  /// The script clock, given the window's (the frame shown plus the frames that passed while
  /// the match stood still). A mode that shows other frames than the match's keeps its own:
  /// a replay seeks back and forth, so its scripts count display frames.
  virtual std::uint32_t scriptClock(std::uint32_t window_clock) const { return window_clock; }
  /// May move the camera's pivot and forward direction (a free camera).
  virtual void placeCamera(Eigen::Vector3d& pivot, Eigen::Vector3d& forward) {
    (void)pivot;
    (void)forward;
  }
  /// Draws over the HUD (pixel coordinates, 1:1 view).
  virtual void draw(sf::RenderTarget& target, const Viewport& viewport) = 0;
  /// Extra " name=value" fields at the end of the script's report line.
  virtual std::string reportFields() const { return ""; }
};

}  // namespace kumite::client
