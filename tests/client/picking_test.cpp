// Picking by ray casts against the real collision capsules, and the Move-target geometry.

#include "client/picking.h"

#include <catch2/catch.hpp>

#include "../support.h"
#include "client/script_input.h"

using namespace kumite;
using namespace kumite::client;
using Eigen::Vector3d;

namespace {

// A ray that starts 1.5 m out from `bone` of fighter `f`, along `out`, aimed at its centre.
Ray rayAt(const World& w, int f, int bone, const Vector3d& out) {
  const Vector3d c = w.boneCenter(f, bone);
  return {c + 1.5 * out.normalized(), -out.normalized()};
}

// The camera the window starts with, around the pivot the window uses.
Camera startCamera(const World& w) {
  Camera cam;
  const Model& m = w.model();
  const Vector3d mine = w.bonePose(0, m.pelvis).position, theirs = w.bonePose(1, m.pelvis).position;
  Vector3d pivot = mine + 0.35 * (theirs - mine);
  pivot.z() = 1.2;
  cam.follow(pivot, w.fighterFrame(0).linear().col(0));
  return cam;
}

}  // namespace

TEST_CASE("rays find the opponent's head and chest and the player's own hands", "[picking]") {
  const Model& m = test::builtinModel();
  World w(m);
  w.load(initialState(m));
  for (int local : {0, 1}) {
    const Picker picker(w, local);
    const int opp = 1 - local;
    const Pick head = picker.pick(rayAt(w, opp, m.head, {0, 0, 1}));
    CHECK(head.kind == PickKind::OpponentHead);
    CHECK(head.bone == m.head);
    CHECK((head.point - w.boneCenter(opp, m.head)).norm() == Approx(m.bones[std::size_t(m.head)].radius + 0.02).margin(0.03));
    const Vector3d behind = -w.fighterFrame(opp).linear().col(0);
    CHECK(picker.pick(rayAt(w, opp, m.torso, behind)).kind == PickKind::OpponentChest);
    CHECK(picker.pick(rayAt(w, opp, m.pelvis, behind)).kind == PickKind::OpponentBody);
    for (int h = 0; h < 2; ++h) {
      const int bone = m.hand[std::size_t(h)];
      const Vector3d out = w.boneCenter(local, bone) - w.boneCenter(local, m.torso);
      const Pick p = picker.pick(rayAt(w, local, bone, out));
      CHECK(p.kind == PickKind::OwnHand);
      CHECK(p.hand == h);
    }
    CHECK(picker.pick({Vector3d(0, 0, 5), Vector3d(0, 1, 0)}).kind == PickKind::Nothing);
  }
}

TEST_CASE("a press near a hand on screen grabs it, and script aims land on visible points", "[picking]") {
  const Model& m = test::builtinModel();
  World w(m);
  w.load(initialState(m));
  const Camera cam = startCamera(w);
  const Viewport vp{1280, 720};
  const Picker picker(w, 0);
  for (int h = 0; h < 2; ++h) {
    const auto c = cam.project(w.handPosition(0, h), vp);
    REQUIRE(c);
    const Pick near = picker.pickAt(cam, vp, *c + Eigen::Vector2d(Picker::kHandGrabPixels * 0.6, 0));
    CHECK(near.kind == PickKind::OwnHand);
    // The visible point of the hand nearest its centre grabs the same hand.
    const auto v = visiblePixel(cam, vp, w, 0, m.hand[std::size_t(h)]);
    if (v) CHECK(picker.pickAt(cam, vp, *v).hand == h);
  }
  for (const auto& [bone, kind] : {std::pair{m.head, PickKind::OpponentHead}, std::pair{m.torso, PickKind::OpponentChest}}) {
    const auto v = visiblePixel(cam, vp, w, 1, bone);
    REQUIRE(v);  // the start view shows the opponent's head and chest
    CHECK(picker.pickAt(cam, vp, *v).kind == kind);
  }
  // Far from everything: the sky.
  CHECK(picker.pickAt(cam, vp, {5, 5}).kind == PickKind::Nothing);
}

TEST_CASE("ray-plane intersection and reach clamping", "[picking]") {
  const Ray r{{0, 0, 0}, {1, 0, 0}};
  CHECK((rayPlane(r, {2, 5, 5}, {1, 0, 0}) - Vector3d(2, 0, 0)).norm() < 1e-12);
  // Parallel to the plane: the nearest point of the ray.
  CHECK((rayPlane(r, {2, 1, 0}, {0, 1, 0}) - Vector3d(2, 0, 0)).norm() < 1e-12);
  // Plane behind the eye: never a point behind it.
  CHECK(rayPlane(r, {-2, 0, 0}, {1, 0, 0}).x() >= 0);
  CHECK((clampToReach({0.3, 0, 0}, {0, 0, 0}, 0.5) - Vector3d(0.3, 0, 0)).norm() < 1e-12);
  CHECK((clampToReach({3, 4, 0}, {0, 0, 0}, 0.5) - Vector3d(0.3, 0.4, 0)).norm() < 1e-12);
  const Model& m = test::builtinModel();
  // Shoulder to elbow, elbow to wrist, wrist to the hand's centre.
  const auto bone = [&](const char* n) { return m.bones[std::size_t(m.boneIndex(n))]; };
  CHECK(armReach(m, 0) ==
        Approx(bone("forearm_l").pivot.norm() + bone("hand_l").pivot.norm() + bone("hand_l").com().norm()).margin(1e-12));
  World w(m);
  w.load(initialState(m));
  // The hand is always within reach of its shoulder.
  for (int h = 0; h < 2; ++h) CHECK((w.handPosition(0, h) - shoulderPosition(w, 0, h)).norm() <= armReach(m, h) + 1e-9);
}
