// Camera: projection and ray casting agree, presets frame both fighters, A/D-style orbits.

#include "client/camera.h"

#include <catch2/catch.hpp>
#include <numbers>

using namespace kumite::client;
using Eigen::Vector2d;
using Eigen::Vector3d;

TEST_CASE("a projected point and the ray back through its pixel agree", "[camera]") {
  Camera cam;
  cam.follow({0.1, 0.2, 1.2}, {1, 0, 0});
  const Viewport vp{1280, 720};
  for (double yaw : {0.0, 1.0, 2.5, -2.0})
    for (double pitch : {0.0, 0.3, 1.5}) {
      cam.setAngles({yaw, pitch, 2.8});
      for (const Vector3d& p : {Vector3d(0.5, 0, 1.6), Vector3d(-0.5, 0.2, 1.0), Vector3d(0.1, -0.3, 0.4)}) {
        const auto px = cam.project(p, vp);
        REQUIRE(px);
        const Ray r = cam.ray(*px, vp);
        CHECK(r.direction.norm() == Approx(1).margin(1e-12));
        // The point lies on the ray: its distance from the ray is ~0.
        const Vector3d d = p - r.origin;
        CHECK((d - d.dot(r.direction) * r.direction).norm() < 1e-9);
        CHECK(d.dot(r.direction) > 0);
      }
    }
}

TEST_CASE("the pivot projects to the centre of the window and pixels follow SFML's axes", "[camera]") {
  Camera cam;
  const Vector3d pivot(0, 0, 1.2);
  cam.follow(pivot, {1, 0, 0});
  cam.setAngles({std::numbers::pi / 2, 0, 3});  // at the fighter's right side, level
  const Viewport vp{800, 600};
  const auto c = cam.project(pivot, vp);
  REQUIRE(c);
  CHECK(c->x() == Approx(400).margin(1e-9));
  CHECK(c->y() == Approx(300).margin(1e-9));
  // Seen from the right side, the opponent (+x) is to the right and up (+z) is up the screen.
  CHECK(cam.project(pivot + Vector3d(0.5, 0, 0), vp)->x() > 400);
  CHECK(cam.project(pivot + Vector3d(0, 0, 0.5), vp)->y() < 300);
  // Behind the eye: no pixel.
  CHECK_FALSE(cam.project(cam.eye() - cam.forward(), vp));
}

TEST_CASE("orbiting keeps the distance and the pivot, and presets ease in", "[camera]") {
  Camera cam;
  const Vector3d pivot(0.2, 0, 1.2);
  cam.follow(pivot, {1, 0, 0});
  const double d0 = (cam.eye() - pivot).norm();
  const Vector3d e0 = cam.eye();
  cam.orbit(0.5);
  CHECK((cam.eye() - pivot).norm() == Approx(d0));
  CHECK((cam.eye() - e0).norm() > 0.5);
  cam.setView(CameraView::Top);
  CHECK(cam.view() == CameraView::Top);
  for (int i = 0; i < 60; ++i) cam.update(1.0 / 60);
  CHECK(cam.angles().pitch == Approx(presetAngles(CameraView::Top).pitch).margin(1e-3));
  CHECK(cam.forward().z() < -0.99);  // looking straight down, still well defined
  const auto px = cam.project(pivot + Vector3d(0.3, 0, 0), {640, 480});
  REQUIRE(px);
  const Ray r = cam.ray(*px, {640, 480});
  CHECK(((pivot + Vector3d(0.3, 0, 0)) - r.origin).normalized().dot(r.direction) == Approx(1).margin(1e-9));
}

TEST_CASE("tilt and zoom are clamped", "[camera]") {
  Camera cam;
  cam.tilt(10);
  CHECK(cam.angles().pitch < std::numbers::pi / 2);
  cam.zoom(1e-3);
  CHECK(cam.angles().distance >= 1.0);
  cam.zoom(1e6);
  CHECK(cam.angles().distance <= 10.0);
}
