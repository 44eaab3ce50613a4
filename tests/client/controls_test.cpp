// Controls: every input goes through Controls::handle; the tests check the commands the
// Session receives, exactly as a player's mouse and keys would produce them.

#include <catch2/catch.hpp>
#include <numbers>

#include "client/controls.h"
#include "client/script_input.h"
#include "recording_session.h"
#include "../support.h"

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
