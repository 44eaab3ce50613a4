// Controls: every input goes through Controls::handle; the tests check the commands the
// Session receives, exactly as a player's mouse and keys would produce them.

#include "client/controls.h"

#include <catch2/catch.hpp>
#include <numbers>

#include "../support.h"
#include "client/script_input.h"
#include "kumite/control/punch_path.h"
#include "kumite/sim/geometry.h"
#include "recording_session.h"

using namespace kumite;
using namespace kumite::client;
using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

// A still match at its start, seen through the window's start camera.
struct Rig {
  explicit Rig(bool swap = false, int local = 0)
      : model(test::builtinModel()),
        session(model, local),
        world(model),
        picker(world, local),
        controls(session, camera, picker, {swap}) {
    world.load(session.state);
    const Vector3d mine = world.bonePose(local, model.pelvis).position, theirs = world.bonePose(1 - local, model.pelvis).position;
    Vector3d pivot = mine + 0.35 * (theirs - mine);
    pivot.z() = 1.2;
    camera.follow(pivot, world.fighterFrame(local).linear().col(0));
    controls.setViewport(viewport);
  }
  Vector2d visible(int f, int bone) {
    const auto p = visiblePixel(camera, viewport, world, f, bone);
    REQUIRE(p);
    return *p;
  }
  void click(sf::Mouse::Button b, const Vector2d& p, bool shift = false) {
    controls.handle(InputEvent::mouse(InputKind::MouseDown, b, int(p.x()), int(p.y()), shift));
    controls.handle(InputEvent::mouse(InputKind::MouseUp, b, int(p.x()), int(p.y()), shift));
  }
  void key(sf::Keyboard::Key k, bool down) {
    controls.handle(InputEvent::keyEvent(down ? InputKind::KeyDown : InputKind::KeyUp, k));
  }
  void press(sf::Keyboard::Key k) {
    key(k, true);
    key(k, false);
  }
  const Model& model;
  test::RecordingSession session;
  World world;
  Camera camera;
  Picker picker;
  Controls controls;
  Viewport viewport{1280, 720};
};

}  // namespace

TEST_CASE("left and right clicks on the head or chest punch with the left and right hand", "[controls]") {
  Rig rig;
  rig.session.state.frame = 42;
  rig.click(sf::Mouse::Left, rig.visible(1, rig.model.head));
  REQUIRE(rig.session.task_log.size() == 1);
  CHECK(rig.session.task_log[0].first == 0);
  CHECK(rig.session.task_log[0].second == Task::punch(HitTarget::Head));  // the session, not the client, stamps the start frame
  rig.click(sf::Mouse::Right, rig.visible(1, rig.model.torso));
  REQUIRE(rig.session.task_log.size() == 2);
  CHECK(rig.session.task_log[1].first == 1);
  CHECK(rig.session.task_log[1].second == Task::punch(HitTarget::Chest));
}

TEST_CASE("swapped buttons drive the other hands (--swap-buttons)", "[controls]") {
  Rig rig(true);
  rig.click(sf::Mouse::Left, rig.visible(1, rig.model.head));
  REQUIRE(rig.session.task_log.size() == 1);
  CHECK(rig.session.task_log[0].first == 1);
  CHECK(rig.session.task_log[0].second.kind == TaskKind::Punch);
  CHECK(rig.controls.handForButton(sf::Mouse::Right) == 0);
  CHECK(rig.controls.handForButton(sf::Mouse::Middle) == -1);
}

TEST_CASE("the second fighter's player punches the first fighter", "[controls]") {
  Rig rig(false, 1);
  rig.click(sf::Mouse::Right, rig.visible(0, rig.model.head));
  REQUIRE(rig.session.task_log.size() == 1);
  CHECK(rig.session.task_log[0] == std::pair{1, Task::punch(HitTarget::Head, 0)});
}

TEST_CASE("dragging a hand sets a Move target in the camera plane through the hand", "[controls]") {
  Rig rig;
  const Vector3d hand = rig.world.handPosition(0, 0);
  const Vector2d start = *rig.camera.project(hand, rig.viewport);
  rig.controls.handle(InputEvent::mouse(InputKind::MouseDown, sf::Mouse::Right, int(start.x()), int(start.y())));
  CHECK(rig.session.task_log.empty());  // a grab sends nothing until the mouse moves
  REQUIRE(rig.controls.drag());
  CHECK(rig.controls.drag()->grabbed);
  for (int i = 1; i <= 5; ++i) rig.controls.handle(InputEvent::moveTo(int(start.x()) + 8 * i, int(start.y()) - 6 * i));
  rig.controls.handle(InputEvent::mouse(InputKind::MouseUp, sf::Mouse::Right, int(start.x()) + 40, int(start.y()) - 30));
  REQUIRE_FALSE(rig.session.task_log.empty());
  const auto [h, task] = rig.session.task_log.back();
  CHECK(h == 0);  // the hand grabbed, whichever button
  REQUIRE(task.kind == TaskKind::Move);
  const Vector3d d = task.position - hand;
  CHECK(std::abs(d.dot(rig.camera.forward())) < 0.01 * d.norm() + 1e-6);  // in the plane facing the camera
  CHECK(d.norm() > 0.03);
  // The target is under the mouse's end point (start + 40, start - 30): it projects there.
  const auto end = rig.camera.project(task.position, rig.viewport);
  REQUIRE(end);
  CHECK((*end - (start + Vector2d(40, -30))).norm() < 2.5);
  CHECK_FALSE(rig.controls.drag());
}

TEST_CASE("clicking your own hand without dragging cancels its task", "[controls]") {
  Rig rig;
  const Vector2d p = *rig.camera.project(rig.world.handPosition(0, 1), rig.viewport);
  rig.click(sf::Mouse::Left, p);
  REQUIRE(rig.session.task_log.size() == 1);
  CHECK(rig.session.task_log[0].first == 1);
  CHECK(rig.session.task_log[0].second.kind == TaskKind::Null);
}

TEST_CASE("clicking empty space places a reachable Move target; Shift never punches", "[controls]") {
  Rig rig;
  rig.click(sf::Mouse::Left, {40, 40});  // top left: sky
  REQUIRE(rig.session.task_log.size() == 1);
  const auto [h, t] = rig.session.task_log[0];
  CHECK(h == 0);
  REQUIRE(t.kind == TaskKind::Move);
  CHECK((t.position - shoulderPosition(rig.world, 0, 0)).norm() <= armReach(rig.model, 0) + 1e-9);

  rig.click(sf::Mouse::Right, rig.visible(1, rig.model.head), true);
  REQUIRE(rig.session.task_log.size() == 2);
  CHECK(rig.session.task_log[1].first == 1);
  CHECK(rig.session.task_log[1].second.kind == TaskKind::Move);
}

TEST_CASE("W and S drive the rail, released keys stop it, lost focus lets go", "[controls]") {
  Rig rig;
  rig.key(sf::Keyboard::W, true);
  rig.key(sf::Keyboard::S, true);
  rig.key(sf::Keyboard::W, false);
  rig.key(sf::Keyboard::S, false);
  CHECK(rig.session.rails == std::vector<double>{1, 0, -1, 0});
  rig.key(sf::Keyboard::S, true);
  rig.controls.handle(InputEvent{InputKind::FocusLost});
  CHECK(rig.session.rails == std::vector<double>{1, 0, -1, 0, -1, 0});
}

TEST_CASE("A and D orbit the camera at real-time speed", "[controls]") {
  Rig rig;
  const double yaw0 = rig.camera.angles().yaw;
  rig.key(sf::Keyboard::A, true);
  rig.controls.update(0.5);
  rig.key(sf::Keyboard::A, false);
  rig.controls.update(0.5);
  CHECK(rig.camera.angles().yaw == Approx(yaw0 - 0.5 * Controls::kOrbitRate));
  rig.key(sf::Keyboard::D, true);
  rig.controls.update(1.0);
  CHECK(rig.camera.angles().yaw == Approx(yaw0 + 0.5 * Controls::kOrbitRate));
}

TEST_CASE("keys: views, speeds, pause with help, restart only when stopped, overlay", "[controls]") {
  Rig rig;
  rig.press(sf::Keyboard::T);
  CHECK(rig.camera.view() == CameraView::Top);
  rig.press(sf::Keyboard::T);
  CHECK(rig.camera.view() == CameraView::Orbit);
  rig.press(sf::Keyboard::V);
  CHECK(rig.camera.view() == CameraView::Side);

  rig.press(sf::Keyboard::Num1);
  CHECK(rig.session.gameSpeed() == 0.12);
  rig.press(sf::Keyboard::Add);
  CHECK(rig.session.gameSpeed() == 0.16);
  rig.press(sf::Keyboard::Num6);
  rig.press(sf::Keyboard::Add);
  CHECK(rig.session.gameSpeed() == 1.0);
  rig.press(sf::Keyboard::Hyphen);
  CHECK(rig.session.gameSpeed() == 0.5);

  rig.press(sf::Keyboard::R);
  CHECK(rig.session.restarts == 0);  // not mid-match
  rig.press(sf::Keyboard::Escape);
  CHECK(rig.session.paused());
  CHECK(rig.controls.ui().help);
  rig.click(sf::Mouse::Left, rig.visible(1, rig.model.head));
  CHECK(rig.session.task_log.empty());  // the help screen takes no clicks
  rig.press(sf::Keyboard::Escape);
  CHECK_FALSE(rig.session.paused());
  CHECK_FALSE(rig.controls.ui().help);
  rig.press(sf::Keyboard::Space);
  CHECK(rig.session.paused());
  CHECK_FALSE(rig.controls.ui().help);
  rig.press(sf::Keyboard::R);
  CHECK(rig.session.restarts == 1);
  CHECK_FALSE(rig.session.paused());

  rig.press(sf::Keyboard::F3);
  CHECK(rig.controls.ui().overlay);
  rig.press(sf::Keyboard::M);
  CHECK(rig.controls.ui().muted);
  rig.controls.handle(InputEvent{InputKind::Closed});
  CHECK(rig.controls.ui().quit);
}

TEST_CASE("no tasks once the match is over", "[controls]") {
  Rig rig;
  rig.session.state.result = MatchResult::FirstWins;
  rig.click(sf::Mouse::Left, rig.visible(1, rig.model.head));
  CHECK(rig.session.task_log.empty());
  rig.press(sf::Keyboard::R);
  CHECK(rig.session.restarts == 1);
}

TEST_CASE("scripted clicks and drags take the same path and give the same tasks", "[controls][script]") {
  Rig rig;
  ScriptCommand click;
  click.kind = ScriptCommand::Kind::Click;
  click.button = sf::Mouse::Right;
  click.target = ClickTarget::Head;
  for (const InputEvent& e : scriptInput(click, rig.camera, rig.viewport, rig.picker)) rig.controls.handle(e);
  REQUIRE(rig.session.task_log.size() == 1);
  CHECK(rig.session.task_log[0] == std::pair{1, Task::punch(HitTarget::Head, 0)});

  ScriptCommand drag;
  drag.kind = ScriptCommand::Kind::Drag;
  drag.hand = 0;
  drag.offset = {0.0, 0.0, 0.1};  // straight up, in the camera plane from the start view
  for (const InputEvent& e : scriptInput(drag, rig.camera, rig.viewport, rig.picker)) rig.controls.handle(e);
  const auto [h, t] = rig.session.task_log.back();
  CHECK(h == 0);
  REQUIRE(t.kind == TaskKind::Move);
  const Vector3d moved = t.position - rig.world.handPosition(0, 0);
  CHECK(moved.z() == Approx(0.1).margin(0.03));
}

namespace {

// The quadratic Bezier curve on screen from `a` to `b` bent towards `c`, at `t`.
Vector2d bezier(const Vector2d& a, const Vector2d& c, const Vector2d& b, double t) {
  return (1 - t) * (1 - t) * a + 2 * (1 - t) * t * c + t * t * b;
}

// Presses on fighter 0's right hand, draws an uppercut on screen (down, then up onto
// `release`) and releases there; returns the curve drawn.
std::vector<Vector2d> drawUppercut(Rig& rig, const Vector2d& release) {
  const Vector2d start = *rig.camera.project(rig.world.handPosition(0, 1), rig.viewport);
  const Vector2d bend = 0.5 * (start + release) + Vector2d(0, 220);
  std::vector<Vector2d> drawn;
  for (int i = 0; i <= 12; ++i) drawn.push_back(bezier(start, bend, release, i / 12.0));
  rig.controls.handle(InputEvent::mouse(InputKind::MouseDown, sf::Mouse::Left, int(start.x()), int(start.y())));
  for (std::size_t i = 1; i < drawn.size(); ++i) rig.controls.handle(InputEvent::moveTo(int(drawn[i].x()), int(drawn[i].y())));
  rig.controls.handle(InputEvent::mouse(InputKind::MouseUp, sf::Mouse::Left, int(release.x()), int(release.y())));
  return drawn;
}

}  // namespace

TEST_CASE("a drag from your own hand released on the opponent's head is a curved punch along the path drawn",
          "[controls][curve]") {
  Rig rig;
  const Vector2d head = rig.visible(1, rig.model.head);
  const std::vector<Vector2d> drawn = drawUppercut(rig, head);
  REQUIRE(rig.session.task_log.size() >= 2);
  // While drawing, the hand followed the mouse (Move tasks), as any drag of a hand.
  CHECK(rig.session.task_log.front().second.kind == TaskKind::Move);
  const auto [h, t] = rig.session.task_log.back();
  CHECK(h == 1);  // the hand grabbed
  REQUIRE(t.kind == TaskKind::Punch);
  CHECK(t.target == HitTarget::Head);
  REQUIRE(t.path.curved());
  const WorldPath path = worldPath(rig.world, 0, t.path);
  // From the hand to the head's surface where the mouse was released ...
  CHECK((path.front() - rig.world.handPosition(0, 1)).norm() < 0.03);
  const Capsule skull = rig.world.boneCapsule(1, rig.model.head);
  CHECK(segmentDistance(path.back(), path.back(), skull.a, skull.b) < skull.radius + 0.01);
  // ... looking on screen as drawn: every waypoint projects near the curve, and the middle
  // ones dip below both ends, as an uppercut from below does.
  for (const Eigen::Vector3d& p : path) {
    const auto s = rig.camera.project(p, rig.viewport);
    REQUIRE(s);
    double nearest = 1e9;
    for (int i = 0; i <= 200; ++i)
      nearest = std::min(nearest,
                         (*s - bezier(drawn.front(), 0.5 * (drawn.front() + head) + Vector2d(0, 220), head, i / 200.0)).norm());
    CHECK(nearest < 12);
  }
  CHECK(rig.camera.project(path[kPathPoints / 2], rig.viewport)->y() > drawn.front().y() + 40);
  CHECK_FALSE(rig.controls.drag());
}

TEST_CASE("a drag from your own hand released anywhere but the head or chest stays a Move", "[controls][curve]") {
  Rig rig;
  // The same uppercut, released in the empty space above the opponent's head.
  const Vector2d above = rig.visible(1, rig.model.head) - Vector2d(0, 160);
  REQUIRE(rig.picker.pickAt(rig.camera, rig.viewport, above).kind == PickKind::Nothing);
  drawUppercut(rig, above);
  const auto [h, t] = rig.session.task_log.back();
  CHECK(h == 1);
  CHECK(t.kind == TaskKind::Move);
  CHECK_FALSE(t.path.curved());
}

TEST_CASE("a scripted drag released on a target gives the curved punch a mouse gives", "[controls][script][curve]") {
  Rig rig;
  ScriptCommand drag;
  drag.kind = ScriptCommand::Kind::Drag;
  drag.hand = 1;
  drag.offset = {0.05, 0.0, -0.25};  // down: an uppercut
  drag.to_target = true;
  drag.target = ClickTarget::Head;
  for (const InputEvent& e : scriptInput(drag, rig.camera, rig.viewport, rig.picker)) rig.controls.handle(e);
  const auto [h, t] = rig.session.task_log.back();
  CHECK(h == 1);
  REQUIRE(t.kind == TaskKind::Punch);
  CHECK(t.target == HitTarget::Head);
  REQUIRE(t.path.curved());
  // On screen the path bows out from the straight line between its ends towards the drag's
  // offset point, as drawn.
  const WorldPath path = worldPath(rig.world, 0, t.path);
  const Vector2d a = *rig.camera.project(path.front(), rig.viewport), b = *rig.camera.project(path.back(), rig.viewport);
  const Vector2d n = Vector2d(b.y() - a.y(), a.x() - b.x()).normalized();
  const Vector3d via = rig.world.handPosition(0, 1) + rig.world.fighterFrame(0).linear() * drag.offset;
  const double drawn = n.dot(*rig.camera.project(via, rig.viewport) - a), side = drawn > 0 ? 1.0 : -1.0;
  REQUIRE(std::abs(drawn) > 20);
  double bow = 0;
  for (const Eigen::Vector3d& p : path) bow = std::max(bow, side * n.dot(*rig.camera.project(p, rig.viewport) - a));
  // Resampling to kPathPoints waypoints cuts the drawn corner, so less than the corner's bow.
  CHECK(bow > 0.4 * std::abs(drawn));
}
