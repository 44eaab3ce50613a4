#include "client/controls.h"

#include <cmath>

#include "client/game_speed.h"
#include "kumite/control/punch_path.h"

namespace kumite::client {

std::vector<Eigen::Vector3d> drawnPath(const Eigen::Vector3d& start, const std::vector<Eigen::Vector3d>& trail,
                                       const Eigen::Vector3d& end, const Eigen::Vector3d& eye, const Eigen::Vector3d& forward) {
  std::vector<Eigen::Vector3d> out{start};
  double length = 0;
  for (std::size_t i = 0; i < trail.size(); ++i) length += (trail[i] - (i ? trail[i - 1] : start)).norm();
  const double d0 = (start - eye).dot(forward), d1 = (end - eye).dot(forward);
  double along = 0;
  for (std::size_t i = 0; i < trail.size(); ++i) {
    along += (trail[i] - (i ? trail[i - 1] : start)).norm();
    const double depth = (trail[i] - eye).dot(forward);
    const double want = d0 + (d1 - d0) * (length > 0 ? along / length : 1.0);
    out.push_back(depth > 1e-6 ? Eigen::Vector3d(eye + (trail[i] - eye) * (want / depth)) : trail[i]);
  }
  out.push_back(end);
  return out;
}

Controls::Controls(Session& session, Camera& camera, const Picker& picker, ControlsConfig config)
    : session_(session), camera_(camera), picker_(picker), config_(config) {}

int Controls::handForButton(sf::Mouse::Button button) const {
  int hand = button == sf::Mouse::Left ? 0 : button == sf::Mouse::Right ? 1 : -1;
  if (hand >= 0 && config_.swap_buttons) hand = 1 - hand;
  return hand;
}

bool Controls::matchOver() const { return session_.current().result != MatchResult::Running; }

Eigen::Vector3d Controls::reachable(int hand, const Eigen::Vector3d& target) const {
  const World& w = picker_.world();
  return clampToReach(target, shoulderPosition(w, picker_.local(), hand), armReach(w.model(), hand));
}

void Controls::handle(const InputEvent& e) {
  switch (e.kind) {
    case InputKind::MouseDown: mouseDown(e); break;
    case InputKind::MouseMove: mouseMove(e); break;
    case InputKind::MouseUp: mouseUp(e); break;
    case InputKind::Wheel: camera_.zoom(std::pow(0.9, double(e.wheel))); break;
    case InputKind::KeyDown: key(e.key, true); break;
    case InputKind::KeyUp: key(e.key, false); break;
    case InputKind::FocusLost:
      // Keys released while another window has the focus never arrive: let go of all.
      forward_ = back_ = left_ = right_ = up_ = down_ = duck_ = rise_ = false;
      sendRail();
      sendCrouch();
      drag_.reset();
      break;
    case InputKind::Resized: viewport_ = {std::max(1, e.x), std::max(1, e.y)}; break;
    case InputKind::Closed: ui_.quit = true; break;
  }
}

void Controls::mouseDown(const InputEvent& e) {
  if (ui_.help || matchOver() || drag_) return;
  const int hand = handForButton(e.button);
  const Eigen::Vector2d pixel(e.x, e.y);
  const Pick p = picker_.pickAt(camera_, viewport_, pixel);
  const Ray ray = camera_.ray(pixel, viewport_);
  const World& w = picker_.world();
  press_pixel_ = pixel;
  plane_normal_ = camera_.forward();
  last_sent_.reset();

  if (!e.shift && p.kind == PickKind::OwnHand) {
    // Grab: nothing is sent until the mouse moves (a click without a drag cancels the task).
    drag_ = HandDrag{p.hand, true, false, w.handPosition(picker_.local(), p.hand), {}};
    drag_button_ = e.button;
    hand_start_ = plane_point_ = drag_->target;
    anchor_ = rayPlane(ray, plane_point_, plane_normal_);
    return;
  }
  if (hand < 0) return;
  if (!e.shift && (p.kind == PickKind::OpponentHead || p.kind == PickKind::OpponentChest)) {
    session_.setTask(hand, Task::punch(p.kind == PickKind::OpponentHead ? HitTarget::Head
                                                                        : HitTarget::Chest));  // the session stamps the frame
    return;
  }
  // Place a Move target: on the opponent's surface where one was clicked, else in the plane
  // facing the camera through the hand. Holding the button and moving adjusts it.
  plane_point_ = w.handPosition(picker_.local(), hand);
  const bool on_opponent =
      p.kind == PickKind::OpponentBody || p.kind == PickKind::OpponentHead || p.kind == PickKind::OpponentChest;
  const Eigen::Vector3d target = reachable(hand, on_opponent ? p.point : rayPlane(ray, plane_point_, plane_normal_));
  drag_ = HandDrag{hand, false, false, target, {}};
  drag_button_ = e.button;
  sendMove(target, true);
}

void Controls::mouseMove(const InputEvent& e) {
  if (!drag_) return;
  const Eigen::Vector2d pixel(e.x, e.y);
  if (!drag_->moved && (pixel - press_pixel_).norm() < kClickPixels) return;
  drag_->moved = true;
  const Eigen::Vector3d on_plane = rayPlane(camera_.ray(pixel, viewport_), plane_point_, plane_normal_);
  // A grabbed hand keeps its offset from the mouse, so grabbing off-centre does not jump.
  const Eigen::Vector3d target = drag_->grabbed ? hand_start_ + (on_plane - anchor_) : on_plane;
  if (drag_->grabbed) drag_->trail.push_back(target);
  drag_->target = reachable(drag_->hand, target);
  sendMove(drag_->target, false);
}

void Controls::mouseUp(const InputEvent& e) {
  if (!drag_ || e.button != drag_button_) return;
  mouseMove(InputEvent::moveTo(e.x, e.y));
  const Pick p = picker_.opponentAt(camera_, viewport_, Eigen::Vector2d(e.x, e.y));
  const bool on_target = p.kind == PickKind::OpponentHead || p.kind == PickKind::OpponentChest;
  if (drag_->grabbed && !drag_->moved) {
    session_.setTask(drag_->hand, Task{});
  } else if (drag_->grabbed && on_target && !e.shift) {
    // Drawn from the hand onto a target: a curved punch along the path drawn. The last trail
    // point is where the mouse was released, on the plane: the target's surface point ends
    // the path instead.
    std::vector<Eigen::Vector3d> trail = drag_->trail;
    if (!trail.empty()) trail.pop_back();
    const std::vector<Eigen::Vector3d> drawn = drawnPath(hand_start_, trail, p.point, camera_.eye(), camera_.forward());
    const HitTarget target = p.kind == PickKind::OpponentHead ? HitTarget::Head : HitTarget::Chest;
    session_.setTask(drag_->hand, Task::curvedPunch(target, fighterPath(picker_.world(), picker_.local(),
                                                                        drawn)));  // the session stamps the frame
  } else {
    sendMove(drag_->target, true);
  }
  drag_.reset();
}

void Controls::sendMove(const Eigen::Vector3d& target, bool force) {
  if (!drag_) return;
  if (!force && last_sent_ && (*last_sent_ - target).norm() < kResendMetres) return;
  if (force && last_sent_ && *last_sent_ == target) return;
  session_.setTask(drag_->hand, Task::move(target));
  last_sent_ = target;
}

void Controls::sendRail() {
  const double rail = (forward_ ? 1.0 : 0.0) - (back_ ? 1.0 : 0.0);
  if (rail == rail_) return;
  rail_ = rail;
  session_.setRail(rail);
}

void Controls::sendCrouch() {
  const double crouch = (rise_ ? 1.0 : 0.0) - (duck_ ? 1.0 : 0.0);
  if (crouch == crouch_) return;
  crouch_ = crouch;
  session_.setCrouch(crouch);
}

void Controls::togglePause(bool with_help) {
  const bool pause = !(ui_.help || session_.paused());
  ui_.help = pause && with_help;
  session_.setPaused(pause);
}

void Controls::key(sf::Keyboard::Key k, bool down) {
  switch (k) {
    case sf::Keyboard::W:
      forward_ = down;
      sendRail();
      return;
    case sf::Keyboard::S:
      back_ = down;
      sendRail();
      return;
    case sf::Keyboard::F:
      duck_ = down;
      sendCrouch();
      return;
    case sf::Keyboard::E:
      rise_ = down;
      sendCrouch();
      return;
    case sf::Keyboard::A: left_ = down; return;
    case sf::Keyboard::D: right_ = down; return;
    case sf::Keyboard::Up: up_ = down; return;
    case sf::Keyboard::Down: down_ = down; return;
    default: break;
  }
  if (!down) return;
  const bool stopped = ui_.help || session_.paused() || matchOver();
  switch (k) {
    case sf::Keyboard::Escape: togglePause(true); break;
    case sf::Keyboard::Space: togglePause(false); break;
    case sf::Keyboard::T: camera_.setView(camera_.view() == CameraView::Top ? CameraView::Orbit : CameraView::Top); break;
    case sf::Keyboard::V: camera_.setView(camera_.view() == CameraView::Side ? CameraView::Orbit : CameraView::Side); break;
    case sf::Keyboard::C: camera_.setView(CameraView::Orbit); break;
    case sf::Keyboard::F3: ui_.overlay = !ui_.overlay; break;
    case sf::Keyboard::F12: ui_.screenshot = true; break;
    case sf::Keyboard::M: ui_.muted = !ui_.muted; break;
    case sf::Keyboard::Add:
    case sf::Keyboard::Equal: session_.setGameSpeed(stepSpeed(session_.gameSpeed(), +1)); break;
    case sf::Keyboard::Subtract:
    case sf::Keyboard::Hyphen: session_.setGameSpeed(stepSpeed(session_.gameSpeed(), -1)); break;
    case sf::Keyboard::R:
      // Only from the pause or match-over screen, so a stray key cannot end a match.
      if (stopped) {
        session_.restart();
        ++ui_.restarts;
        ui_.help = false;
        session_.setPaused(false);
        drag_.reset();
      }
      break;
    case sf::Keyboard::Q:
      if (stopped) ui_.quit = true;
      break;
    default:
      if (k >= sf::Keyboard::Num1 && k <= sf::Keyboard::Num6) {
        if (const auto s = speedForKey(k - sf::Keyboard::Num0)) session_.setGameSpeed(*s);
      } else if (k >= sf::Keyboard::Numpad1 && k <= sf::Keyboard::Numpad6) {
        if (const auto s = speedForKey(k - sf::Keyboard::Numpad0)) session_.setGameSpeed(*s);
      }
      break;
  }
}

void Controls::update(double wall_seconds) {
  const double dt = std::max(0.0, wall_seconds);
  const double turn = (right_ ? 1.0 : 0.0) - (left_ ? 1.0 : 0.0);
  const double tilt = (up_ ? 1.0 : 0.0) - (down_ ? 1.0 : 0.0);
  if (turn != 0) camera_.orbit(turn * kOrbitRate * dt);
  if (tilt != 0) camera_.tilt(tilt * kTiltRate * dt);
  camera_.update(dt);
}

}  // namespace kumite::client
