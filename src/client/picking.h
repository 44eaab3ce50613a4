#pragma once
// What is under the mouse: ray casts against the fighters' real collision capsules (the
// shapes that score, not a drawing of them), on a World holding the pose on screen.

#include <Eigen/Core>
#include <optional>

#include "client/camera.h"
#include "kumite/sim/world.h"

namespace kumite::client {

/// What a pick found.
enum class PickKind {
  Nothing,  ///< empty space or the floor
  OpponentHead,
  OpponentChest,
  OpponentBody,  ///< any other bone of the opponent (an arm to push away, the pelvis)
  OwnHand,       ///< one of the local fighter's hands (`hand` says which)
  OwnBody,       ///< any other bone of the local fighter
};

/// The result of a pick.
struct Pick {
  PickKind kind = PickKind::Nothing;
  int bone = -1;                                    ///< the bone hit (-1 for Nothing)
  int hand = -1;                                    ///< OwnHand: 0 left, 1 right
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< the surface point hit (Nothing: none)
};

/// Picks on a World that the caller keeps loaded with the pose being drawn.
class Picker {
 public:
  /// How far (pixels) from a hand's projected centre a press still grabs it: hands are
  /// small on screen and a drag should not have to hit them exactly.
  static constexpr double kHandGrabPixels = 16;

  /// Picks on `world` for the player controlling fighter `local`.
  Picker(const World& world, int local) : world_(world), local_(local) {}

  /// The first shape along `ray` (up to Camera::kFar).
  Pick pick(const Ray& ray) const;
  /// What a press at `pixel` means: the shape under it, except that a press near one of
  /// the player's own hands grabs that hand unless the opponent's head or chest is under it.
  Pick pickAt(const Camera& camera, const Viewport& viewport, const Eigen::Vector2d& pixel) const;
  /// The opponent's shape under `pixel`, seen through the player's own fighter (at the end of
  /// a drawn path the dragged hand is often in front of the target).
  Pick opponentAt(const Camera& camera, const Viewport& viewport, const Eigen::Vector2d& pixel) const;

  /// The World picked on.
  const World& world() const { return world_; }
  /// The local fighter.
  int local() const { return local_; }

 private:
  const World& world_;
  int local_;
};

/// Where `ray` meets the plane through `point` with normal `normal`; when it runs parallel
/// or the plane is behind the eye, the point of the ray nearest `point`.
Eigen::Vector3d rayPlane(const Ray& ray, const Eigen::Vector3d& point, const Eigen::Vector3d& normal);

/// `target` pulled towards `shoulder` so it lies within `reach`: a Move target the arm can
/// reach, however far away the player clicked.
Eigen::Vector3d clampToReach(const Eigen::Vector3d& target, const Eigen::Vector3d& shoulder, double reach);

/// The reach of arm `hand` of the model's fighter: shoulder pivot to hand centre, arm straight.
double armReach(const Model& model, int hand);
/// The shoulder pivot of `hand` of fighter `f`, world coordinates.
Eigen::Vector3d shoulderPosition(const World& world, int f, int hand);

}  // namespace kumite::client
