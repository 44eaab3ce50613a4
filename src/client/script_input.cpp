#include "client/script_input.h"

#include <cmath>
#include <numbers>

namespace kumite::client {
namespace {

int px(double v) { return static_cast<int>(std::lround(v)); }

bool onScreen(const Eigen::Vector2d& p, const Viewport& v) {
  return p.x() >= 0 && p.y() >= 0 && p.x() < v.width && p.y() < v.height;
}

// The centre of the bone a click command aims at, its fighter and bone.
void clickBone(const ScriptCommand& c, const Picker& picker, int& fighter, int& bone) {
  const Model& m = picker.world().model();
  const int opp = 1 - picker.local();
  switch (c.target) {
    case ClickTarget::Head: fighter = opp, bone = m.head; break;
    case ClickTarget::Chest: fighter = opp, bone = m.torso; break;
    case ClickTarget::OpponentHand: fighter = opp, bone = m.hand[static_cast<std::size_t>(c.hand)]; break;
    case ClickTarget::OwnHand: fighter = picker.local(), bone = m.hand[static_cast<std::size_t>(c.hand)]; break;
    case ClickTarget::Pixel: fighter = -1, bone = -1; break;
  }
}

}  // namespace

std::optional<Eigen::Vector2d> visiblePixel(const Camera& camera, const Viewport& viewport, const World& world, int f, int bone) {
  const Capsule cap = world.boneCapsule(f, bone);
  const Eigen::Vector3d centre = 0.5 * (cap.a + cap.b);
  const Eigen::Vector3d axis = 0.5 * (cap.b - cap.a);
  const Eigen::Vector3d fwd = camera.forward();
  Eigen::Vector3d side = fwd.cross(Eigen::Vector3d::UnitZ());
  if (side.norm() < 1e-6) side = fwd.cross(Eigen::Vector3d::UnitX());
  side.normalize();
  const Eigen::Vector3d up = side.cross(fwd).normalized();
  // Rings of points around the centre, nearest first; the first one a ray reaches is chosen.
  for (double along : {0.0, 0.5, -0.5, 1.0, -1.0})
    for (double k : {0.0, 0.45, 0.8}) {
      const int n = k == 0 ? 1 : 8;
      for (int i = 0; i < n; ++i) {
        const double a = 2 * std::numbers::pi * i / n;
        const Eigen::Vector3d p = centre + along * axis + k * cap.radius * (std::cos(a) * side + std::sin(a) * up);
        const auto s = camera.project(p, viewport);
        if (!s || !onScreen(*s, viewport)) continue;
        const Ray r = camera.ray(*s, viewport);
        const auto hit = world.rayCast(r.origin, r.origin + r.direction * Camera::kFar);
        if (hit && hit->fighter == f && hit->bone == bone) return *s;
      }
    }
  return std::nullopt;
}

ScriptAim aimClick(const ScriptCommand& c, const Camera& camera, const Viewport& viewport, const Picker& picker) {
  if (c.target == ClickTarget::Pixel) return {Eigen::Vector2d(c.x, c.y), true};
  int f = 0, bone = 0;
  clickBone(c, picker, f, bone);
  if (const auto p = visiblePixel(camera, viewport, picker.world(), f, bone)) return {*p, true};
  const auto centre = camera.project(picker.world().boneCenter(f, bone), viewport);
  return {centre ? *centre : Eigen::Vector2d(viewport.width / 2.0, viewport.height / 2.0), false};
}

std::vector<InputEvent> scriptInput(const ScriptCommand& c, const Camera& camera, const Viewport& viewport,
                                    const Picker& picker) {
  std::vector<InputEvent> out;
  switch (c.kind) {
    case ScriptCommand::Kind::Click: {
      const Eigen::Vector2d p = aimClick(c, camera, viewport, picker).pixel;
      out.push_back(InputEvent::moveTo(px(p.x()), px(p.y())));
      out.push_back(InputEvent::mouse(InputKind::MouseDown, c.button, px(p.x()), px(p.y()), c.shift));
      out.push_back(InputEvent::mouse(InputKind::MouseUp, c.button, px(p.x()), px(p.y()), c.shift));
      break;
    }
    case ScriptCommand::Kind::Drag: {
      // Press on the hand, move in steps to where the offset point projects (keeping the
      // grab's offset from the hand's centre), release.
      const World& w = picker.world();
      const int bone = w.model().hand[static_cast<std::size_t>(c.hand)];
      const Eigen::Vector3d centre = w.boneCenter(picker.local(), bone);
      const auto centre_px = camera.project(centre, viewport);
      const Eigen::Vector3d goal = centre + w.fighterFrame(picker.local()).linear() * c.offset;
      const auto goal_px = camera.project(goal, viewport);
      if (!centre_px || !goal_px) break;
      const Eigen::Vector2d start = visiblePixel(camera, viewport, w, picker.local(), bone).value_or(*centre_px);
      const Eigen::Vector2d end = *goal_px + (start - *centre_px);
      out.push_back(InputEvent::moveTo(px(start.x()), px(start.y())));
      out.push_back(InputEvent::mouse(InputKind::MouseDown, sf::Mouse::Left, px(start.x()), px(start.y())));
      constexpr int kSteps = 4;
      for (int i = 1; i <= kSteps; ++i) {
        const Eigen::Vector2d p = start + (end - start) * (double(i) / kSteps);
        out.push_back(InputEvent::moveTo(px(p.x()), px(p.y())));
      }
      Eigen::Vector2d release = end;
      if (c.to_target) {
        // On from the offset point to the target's visible pixel, in as many steps again.
        const Eigen::Vector2d aim = aimClick(c, camera, viewport, picker).pixel;
        for (int i = 1; i <= kSteps; ++i) {
          const Eigen::Vector2d p = end + (aim - end) * (double(i) / kSteps);
          out.push_back(InputEvent::moveTo(px(p.x()), px(p.y())));
        }
        release = aim;
      }
      out.push_back(InputEvent::mouse(InputKind::MouseUp, sf::Mouse::Left, px(release.x()), px(release.y())));
      break;
    }
    case ScriptCommand::Kind::Key:
      if (c.press || c.down) out.push_back(InputEvent::keyEvent(InputKind::KeyDown, c.key));
      if (c.press || !c.down) out.push_back(InputEvent::keyEvent(InputKind::KeyUp, c.key));
      break;
    case ScriptCommand::Kind::Wheel: {
      InputEvent e = InputEvent::moveTo(viewport.width / 2, viewport.height / 2);
      e.kind = InputKind::Wheel;
      e.wheel = c.wheel;
      out.push_back(e);
      break;
    }
    case ScriptCommand::Kind::Report:
    case ScriptCommand::Kind::Screenshot:
    case ScriptCommand::Kind::Wait:
    case ScriptCommand::Kind::Quit: break;
  }
  return out;
}

}  // namespace kumite::client
