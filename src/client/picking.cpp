#include "client/picking.h"

#include <cmath>
#include <utility>

#include "kumite/sim/geometry.h"

namespace kumite::client {

Pick Picker::pick(const Ray& ray) const {
  Pick p;
  const auto hit = world_.rayCast(ray.origin, ray.origin + ray.direction * Camera::kFar);
  if (!hit) return p;
  const Model& m = world_.model();
  p.bone = hit->bone;
  p.point = hit->point;
  if (hit->fighter != local_) {
    p.kind = hit->bone == m.head    ? PickKind::OpponentHead
             : hit->bone == m.torso ? PickKind::OpponentChest
                                    : PickKind::OpponentBody;
    return p;
  }
  p.kind = PickKind::OwnBody;
  for (int h = 0; h < 2; ++h)
    if (hit->bone == m.hand[static_cast<std::size_t>(h)]) {
      p.kind = PickKind::OwnHand;
      p.hand = h;
    }
  return p;
}

Pick Picker::opponentAt(const Camera& camera, const Viewport& viewport, const Eigen::Vector2d& pixel) const {
  Pick p = pick(camera.ray(pixel, viewport));
  if (p.kind != PickKind::OwnHand && p.kind != PickKind::OwnBody) return p;
  // Behind the player's own shapes: the opponent's head or chest capsule the ray passes
  // through, nearest first. The distance from a point running along the ray to a capsule's
  // segment is convex, so the entry point is found by bisection before the closest approach.
  const Ray r = camera.ray(pixel, viewport);
  const Model& m = world_.model();
  Pick best;
  double best_t = Camera::kFar;
  for (const auto& [bone, kind] : {std::pair{m.head, PickKind::OpponentHead}, std::pair{m.torso, PickKind::OpponentChest}}) {
    const Capsule c = world_.boneCapsule(1 - local_, bone);
    auto gap = [&](double t) {
      return segmentDistance(r.origin + t * r.direction, r.origin + t * r.direction, c.a, c.b) - c.radius;
    };
    double lo = 0, hi = Camera::kFar;
    for (int i = 0; i < 100; ++i) {  // ternary search for the closest approach
      const double a = lo + (hi - lo) / 3, b = hi - (hi - lo) / 3;
      if (gap(a) < gap(b))
        hi = b;
      else
        lo = a;
    }
    if (gap(lo) > 0) continue;
    double in = lo, out = 0;
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (in + out);
      if (gap(mid) <= 0)
        in = mid;
      else
        out = mid;
    }
    if (in < best_t) best_t = in, best = {kind, bone, -1, r.origin + in * r.direction};
  }
  return best;
}

Pick Picker::pickAt(const Camera& camera, const Viewport& viewport, const Eigen::Vector2d& pixel) const {
  Pick p = pick(camera.ray(pixel, viewport));
  if (p.kind == PickKind::OwnHand || p.kind == PickKind::OpponentHead || p.kind == PickKind::OpponentChest) return p;
  // Near-misses of a hand: the nearest hand on screen within the grab radius.
  double best = kHandGrabPixels;
  for (int h = 0; h < 2; ++h) {
    const Eigen::Vector3d c = world_.handPosition(local_, h);
    const auto s = camera.project(c, viewport);
    if (!s) continue;
    const double d = (*s - pixel).norm();
    if (d <= best) {
      best = d;
      p.kind = PickKind::OwnHand;
      p.hand = h;
      p.bone = world_.model().hand[static_cast<std::size_t>(h)];
      p.point = c;
    }
  }
  return p;
}

Eigen::Vector3d rayPlane(const Ray& ray, const Eigen::Vector3d& point, const Eigen::Vector3d& normal) {
  const double denom = ray.direction.dot(normal);
  if (std::abs(denom) > 1e-6) {
    const double t = (point - ray.origin).dot(normal) / denom;
    if (t > 0) return ray.origin + t * ray.direction;
  }
  const double t = std::max(0.0, (point - ray.origin).dot(ray.direction));
  return ray.origin + t * ray.direction;
}

Eigen::Vector3d clampToReach(const Eigen::Vector3d& target, const Eigen::Vector3d& shoulder, double reach) {
  const Eigen::Vector3d d = target - shoulder;
  const double n = d.norm();
  if (n <= reach || n < 1e-12) return target;
  return shoulder + d * (reach / n);
}

double armReach(const Model& model, int hand) {
  // Sum of the pivot offsets from the shoulder to the hand bone, plus the hand's centre.
  double reach = 0;
  int b = model.hand[static_cast<std::size_t>(hand)];
  reach += model.bones[static_cast<std::size_t>(b)].com().norm();
  while (b >= 0 && model.bones[static_cast<std::size_t>(b)].parent != model.torso) {
    reach += model.bones[static_cast<std::size_t>(b)].pivot.norm();
    b = model.bones[static_cast<std::size_t>(b)].parent;
  }
  return reach;
}

Eigen::Vector3d shoulderPosition(const World& world, int f, int hand) {
  const Model& m = world.model();
  int b = m.hand[static_cast<std::size_t>(hand)];
  while (b >= 0 && m.bones[static_cast<std::size_t>(b)].parent != m.torso) b = m.bones[static_cast<std::size_t>(b)].parent;
  return world.bonePose(f, b).position;
}

}  // namespace kumite::client
