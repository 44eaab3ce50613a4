#pragma once
// The player's controls, the paper's middle-level control: left or right click on the
// opponent's head or chest punches it with the left or right hand; dragging one of your own
// hands moves it (the target follows the mouse in the plane facing the camera through the
// hand); clicking anywhere else places that hand's Move target there (the study's players
// asked to move hands by clicking instead of dragging); W/S step along the rail; F/E duck
// and rise (the crouch); A/D orbit the camera. Every input, a player's or a script's, arrives through handle().
//
// Mouse summary (buttons swap with --swap-buttons):
//   left/right click opponent's head or chest   Punch with the left/right hand
//   left/right click the opponent elsewhere     Move that hand to the point clicked (push, block)
//   left/right click empty space                Move that hand there, in the plane through the hand
//                                               facing the camera; hold and move to adjust
//   Shift + click anywhere                      Move there, never punch
//   drag your own hand (either button)          Move it along with the mouse
//   ... and release on the opponent's head/chest a curved Punch with that hand: the fist
//                                               follows the path drawn, then strikes
//   click your own hand without dragging        cancel its task (back to the guard)
//
// Clicks still set tasks while the match is paused with Space (not behind the Esc help), so
// a player can plan in a frozen moment; nothing is sent once the match is over.

#include <optional>
#include <vector>

#include "client/camera.h"
#include "client/input_event.h"
#include "client/picking.h"
#include "kumite/game/session.h"

namespace kumite::client {

/// Choices fixed at start.
struct ControlsConfig {
  bool swap_buttons = false;  ///< left button drives the right hand (a study player kept mixing them up)
};

/// What the controls ask of the window rather than of the match.
struct UiState {
  bool help = false;     ///< the Esc screen (the match is paused while it shows)
  bool overlay = false;  ///< the F3 performance overlay
  bool muted = false;
  bool quit = false;
  bool screenshot = false;  ///< F12 asked for a screenshot; the window clears it
  int restarts = 0;         ///< new matches started with R (the window resets what it counts per match)
};

/// A hand being dragged, or a Move target being placed, while a button is held.
struct HandDrag {
  int hand = 0;
  bool grabbed = false;                              ///< started on the hand itself (else: placing a target)
  bool moved = false;                                ///< the mouse has moved past the click tolerance
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  ///< where the hand is asked to go
  std::vector<Eigen::Vector3d> trail;  ///< grabbed: the mouse's path so far, in the plane through the hand facing the camera
};

/// The path of a curved punch drawn from `start` (the hand) through `trail` (points in the
/// plane facing the camera through the hand) to `end` (on the target): each trail point is
/// moved along its line of sight from `eye`, its depth along `forward` blended from the
/// hand's to the target's by its share of the trail's length, so the path looks on screen as
/// drawn and runs in depth from the hand to the target.
std::vector<Eigen::Vector3d> drawnPath(const Eigen::Vector3d& start, const std::vector<Eigen::Vector3d>& trail,
                                       const Eigen::Vector3d& end, const Eigen::Vector3d& eye, const Eigen::Vector3d& forward);

/// Turns input into Session commands and camera moves.
class Controls {
 public:
  /// Mouse travel (pixels) below which a press and release is a click, not a drag.
  static constexpr double kClickPixels = 4;
  /// A Move target is re-sent while dragging once it has moved this far (m).
  static constexpr double kResendMetres = 0.01;
  /// Camera orbit speed with A/D, rad per second of real time (it ignores the game speed).
  static constexpr double kOrbitRate = 1.75;
  /// Camera tilt speed with Up/Down, rad/s.
  static constexpr double kTiltRate = 1.0;

  /// Controls for `session`, moving `camera`, picking with `picker` (all outlive this).
  Controls(Session& session, Camera& camera, const Picker& picker, ControlsConfig config);

  /// Handles one event: the single path for real and scripted input.
  void handle(const InputEvent& e);
  /// Lets `wall_seconds` of real time pass: held keys turn the camera.
  void update(double wall_seconds);

  /// The window's size, for turning pixels into rays.
  void setViewport(const Viewport& v) { viewport_ = v; }
  /// The window's size.
  const Viewport& viewport() const { return viewport_; }
  /// Window-side state; the window may clear `screenshot`.
  UiState& ui() { return ui_; }
  /// Window-side state.
  const UiState& ui() const { return ui_; }
  /// The drag or placement under way, if any.
  const std::optional<HandDrag>& drag() const { return drag_; }
  /// The rail command last sent, in [-1, 1].
  double rail() const { return rail_; }
  /// The crouch command last sent, in [-1, 1] (-1 the duck key, +1 the rise key).
  double crouch() const { return crouch_; }
  /// The hand (0 left, 1 right) a mouse button drives, -1 for other buttons.
  int handForButton(sf::Mouse::Button button) const;
  /// The configuration.
  const ControlsConfig& config() const { return config_; }

 private:
  void mouseDown(const InputEvent& e);
  void mouseMove(const InputEvent& e);
  void mouseUp(const InputEvent& e);
  void key(sf::Keyboard::Key k, bool down);
  void sendRail();
  void sendCrouch();
  void sendMove(const Eigen::Vector3d& target, bool force);
  void togglePause(bool with_help);
  bool matchOver() const;
  Eigen::Vector3d reachable(int hand, const Eigen::Vector3d& target) const;

  Session& session_;
  Camera& camera_;
  const Picker& picker_;
  ControlsConfig config_;
  Viewport viewport_;
  UiState ui_;
  std::optional<HandDrag> drag_;
  sf::Mouse::Button drag_button_ = sf::Mouse::Left;
  Eigen::Vector2d press_pixel_ = Eigen::Vector2d::Zero();
  Eigen::Vector3d plane_point_ = Eigen::Vector3d::Zero(), plane_normal_ = Eigen::Vector3d::UnitX();
  Eigen::Vector3d anchor_ = Eigen::Vector3d::Zero();      // where the press met the plane
  Eigen::Vector3d hand_start_ = Eigen::Vector3d::Zero();  // the grabbed hand at the press
  std::optional<Eigen::Vector3d> last_sent_;
  bool forward_ = false, back_ = false, left_ = false, right_ = false, up_ = false, down_ = false;
  bool duck_ = false, rise_ = false;
  double rail_ = 0, crouch_ = 0;
};

}  // namespace kumite::client
